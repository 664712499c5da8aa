//! GeoJSON (RFC 7946) polygons: a `Polygon`, `MultiPolygon`, `GeometryCollection`,
//! `Feature` or `FeatureCollection`. Every polygon found is kept; each polygon (and each
//! polygon of a MultiPolygon) is a part. Other geometry types are skipped; a file with no
//! polygon at all is refused. Positions may carry a third coordinate, which is ignored.
//!
//! The text is read by serde_json (which reports the line and column of a syntax error)
//! and the objects by the `geojson` crate; its errors are put in this project's words
//! and placed at the feature or geometry that holds them.

use super::ReadError;
use geojson::{Feature, GeoJson, Geometry};
use grainpack_core::domain::{Outline, PolygonWithHoles};
use grainpack_core::DVec2;
use serde_json::Value as Json;

/// Parses GeoJSON text into an outline.
pub fn parse(text: &str) -> Result<Outline, ReadError> {
    let json: Json = serde_json::from_str(text).map_err(|e| {
        ReadError::at(format!("line {}, column {}", e.line(), e.column()), format!("invalid JSON: {e}"))
    })?;
    let doc = match GeoJson::from_json_value(json.clone()) {
        Ok(doc) => doc,
        Err(e) => {
            let (path, at) = locate(&json);
            return Err(ReadError::at(here(&path), describe(&e, at)));
        }
    };
    let mut parts = Vec::new();
    match &doc {
        GeoJson::FeatureCollection(fc) => {
            for (i, f) in fc.features.iter().enumerate() {
                feature(f, &format!("features[{i}]"), &mut parts)?;
            }
        }
        GeoJson::Feature(f) => feature(f, "", &mut parts)?,
        GeoJson::Geometry(g) => geometry(g, "", &mut parts)?,
    }
    if parts.is_empty() {
        return Err(ReadError::new("the GeoJSON holds no Polygon or MultiPolygon"));
    }
    Ok(Outline { parts })
}

/// The path and value of the innermost feature or geometry whose conversion fails
/// (found only once the whole document has failed, by converting its members one at a
/// time).
fn locate(json: &Json) -> (String, &Json) {
    let mut path = String::new();
    let mut v = json;
    loop {
        let (name, next) = match v.get("type").and_then(Json::as_str) {
            Some("FeatureCollection") => ("features", v.get("features")),
            Some("GeometryCollection") => ("geometries", v.get("geometries")),
            Some("Feature") => match v.get("geometry") {
                Some(g) if g.is_object() && Geometry::from_json_value(g.clone()).is_err() => {
                    path = join(&path, "geometry");
                    v = g;
                    continue;
                }
                _ => return (path, v),
            },
            _ => return (path, v),
        };
        let failing = next.and_then(Json::as_array).and_then(|members| {
            members.iter().enumerate().find(|(_, m)| {
                let m = (*m).clone();
                if name == "features" {
                    Feature::from_json_value(m).is_err()
                } else {
                    Geometry::from_json_value(m).is_err()
                }
            })
        });
        match failing {
            Some((i, m)) => {
                path = format!("{}[{i}]", join(&path, name));
                v = m;
            }
            None => return (path, v),
        }
    }
}

/// Every value of a GeoJSON object's "type".
const TYPES: [&str; 9] = [
    "FeatureCollection",
    "Feature",
    "GeometryCollection",
    "Polygon",
    "MultiPolygon",
    "Point",
    "MultiPoint",
    "LineString",
    "MultiLineString",
];

/// A `geojson` error at the object `at`, in this project's words (the object's own
/// "type" is checked here: the crate reports a missing and an unknown type alike).
fn describe(e: &geojson::Error, at: &Json) -> String {
    use geojson::Error as E;
    match at.get("type") {
        None if at.is_object() => return "a GeoJSON object needs a \"type\"".into(),
        Some(Json::String(t)) if !TYPES.contains(&t.as_str()) => return format!("`{t}` is not a GeoJSON type"),
        Some(t) if !t.is_string() => return format!("\"type\" must be a string, found {}", kind(t)),
        _ => {}
    }
    match e {
        E::GeoJsonExpectedObject(v) => format!("expected a GeoJSON object, found {}", kind(v)),
        E::NotAFeature(t) => format!("expected a Feature, found `{t}`"),
        E::ExpectedProperty(name) => format!("a GeoJSON object of this type needs \"{name}\""),
        E::ExpectedArrayValue(found) => format!("expected an array, found {found}"),
        E::ExpectedF64Value => "a coordinate is not a number".into(),
        E::PositionTooShort(n) => format!("a position needs [x, y], found {n} number(s)"),
        E::FeatureInvalidGeometryValue(v) => {
            format!("a Feature's \"geometry\" must be an object or null, found {}", kind(v))
        }
        E::ExpectedType { expected, actual } => format!("expected a {expected}, found {actual}"),
        other => other.to_string(),
    }
}

fn feature(f: &Feature, path: &str, parts: &mut Vec<PolygonWithHoles>) -> Result<(), ReadError> {
    match &f.geometry {
        Some(g) => geometry(g, &join(path, "geometry"), parts),
        None => Ok(()),
    }
}

fn geometry(g: &Geometry, path: &str, parts: &mut Vec<PolygonWithHoles>) -> Result<(), ReadError> {
    use geojson::Value as G;
    match &g.value {
        G::Polygon(rings) => parts.push(polygon(rings, &join(path, "coordinates"))?),
        G::MultiPolygon(polys) => {
            let p = join(path, "coordinates");
            for (i, rings) in polys.iter().enumerate() {
                parts.push(polygon(rings, &format!("{p}[{i}]"))?);
            }
        }
        G::GeometryCollection(members) => {
            let p = join(path, "geometries");
            for (i, m) in members.iter().enumerate() {
                geometry(m, &format!("{p}[{i}]"), parts)?;
            }
        }
        G::Point(_) | G::MultiPoint(_) | G::LineString(_) | G::MultiLineString(_) => {}
    }
    Ok(())
}

fn polygon(rings: &[Vec<geojson::Position>], path: &str) -> Result<PolygonWithHoles, ReadError> {
    let mut it = rings.iter().map(|ring| ring.iter().map(|p| DVec2::new(p[0], p[1])).collect::<Vec<_>>());
    let outer = it.next().ok_or_else(|| ReadError::at(path, "a polygon needs at least its outer ring"))?;
    Ok(PolygonWithHoles { outer, holes: it.collect() })
}

fn here(path: &str) -> String {
    if path.is_empty() {
        "the top-level object".to_string()
    } else {
        path.to_string()
    }
}

fn join(path: &str, name: &str) -> String {
    if path.is_empty() {
        name.to_string()
    } else {
        format!("{path}.{name}")
    }
}

fn kind(v: &Json) -> &'static str {
    match v {
        Json::Null => "null",
        Json::Bool(_) => "a boolean",
        Json::Number(_) => "a number",
        Json::String(_) => "a string",
        Json::Array(_) => "an array",
        Json::Object(_) => "an object",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feature_collection_keeps_every_polygon_part() {
        let text = r#"{"type": "FeatureCollection", "features": [
            {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
              "coordinates": [[[0,0],[10,0],[10,10],[0,10],[0,0]], [[2,2],[2,4],[4,4],[4,2],[2,2]]]}},
            {"type": "Feature", "geometry": {"type": "LineString", "coordinates": [[0,0],[1,1]]}},
            {"type": "Feature", "geometry": null},
            {"type": "Feature", "geometry": {"type": "MultiPolygon", "coordinates": [
              [[[20,0],[21,0],[21,1,5],[20,1]]], [[[30,0],[31,0],[31,1],[30,1]]]]}}]}"#;
        let mut o = parse(text).unwrap();
        assert_eq!(o.parts.len(), 3);
        assert_eq!(o.parts[0].holes.len(), 1);
        o.normalize();
        o.validate().unwrap();
        assert!((o.area() - (100.0 - 4.0 + 1.0 + 1.0)).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_place() {
        let e = parse("{\"type\": \"Polygon\",\n \"coordinates\": [[[0,0],[1,0],[1").unwrap_err();
        assert!(e.location.as_deref().unwrap().starts_with("line 2"), "{e}");
        let e = parse(r#"{"type": "Polygon", "coordinates": [[[0,0],[1,"a"],[1,1]]]}"#).unwrap_err();
        assert_eq!(e.location.as_deref(), Some("the top-level object"));
        assert!(e.message.contains("not a number"), "{e}");
        let e = parse(r#"{"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0,0],[1],[1,1]]]}}"#)
            .unwrap_err();
        assert_eq!(e.location.as_deref(), Some("geometry"));
        assert!(e.message.contains("a position needs [x, y], found 1"), "{e}");
        let e = parse(
            r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": null},
            {"type": "Feature", "geometry": {"type": "GeometryCollection", "geometries": [
              {"type": "Point", "coordinates": [0, 0]}, {"type": "Polygon"}]}}]}"#,
        )
        .unwrap_err();
        assert_eq!(e.location.as_deref(), Some("features[1].geometry.geometries[1]"));
        assert!(e.message.contains("needs \"coordinates\""), "{e}");
        let e = parse(r#"{"type": "LineString", "coordinates": [[0,0],[1,1]]}"#).unwrap_err();
        assert!(e.message.contains("no Polygon"), "{e}");
        let e = parse(r#"{"type": "Polygon", "coordinates": []}"#).unwrap_err();
        assert!(e.message.contains("outer ring"), "{e}");
        assert_eq!(e.location.as_deref(), Some("coordinates"));
        let e = parse(r#"{"type": "MultiPolygon", "coordinates": [[[[0,0],[1,0],[1,1]]], []]}"#).unwrap_err();
        assert_eq!(e.location.as_deref(), Some("coordinates[1]"));
        let e = parse(r#"{"type": "Polyg", "coordinates": []}"#).unwrap_err();
        assert!(e.message.contains("not a GeoJSON type"), "{e}");
        let e = parse(r#"{"coordinates": []}"#).unwrap_err();
        assert!(e.message.contains("needs a \"type\""), "{e}");
        assert!(parse("[1, 2]").unwrap_err().message.contains("expected a GeoJSON object, found an array"));
        // nesting as deep as JSON allows is an error, not a stack overflow
        let deep = "{\"type\": \"GeometryCollection\", \"geometries\": [".repeat(200) + &"]}".repeat(200);
        assert!(parse(&deep).is_err());
    }
}
