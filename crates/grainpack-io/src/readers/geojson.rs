//! GeoJSON (RFC 7946) polygons: a `Polygon`, `MultiPolygon`, `GeometryCollection`,
//! `Feature` or `FeatureCollection`. Every polygon found is kept; each polygon (and each
//! polygon of a MultiPolygon) is a part. Other geometry types are skipped; a file with no
//! polygon at all is refused. Positions may carry a third coordinate, which is ignored.
//!
//! serde_json is used directly rather than the `geojson` crate: it is already a dependency,
//! reports line and column of syntax errors, and the walk below can name the JSON path of
//! each problem (`features[2].geometry.coordinates[0][5]`).

use super::ReadError;
use grainpack_core::domain::{Outline, PolygonWithHoles};
use grainpack_core::DVec2;
use serde_json::Value;

/// Parses GeoJSON text into an outline.
pub fn parse(text: &str) -> Result<Outline, ReadError> {
    let v: Value = serde_json::from_str(text).map_err(|e| {
        ReadError::at(format!("line {}, column {}", e.line(), e.column()), format!("invalid JSON: {e}"))
    })?;
    let mut parts = Vec::new();
    walk(&v, "", &mut parts, 0)?;
    if parts.is_empty() {
        return Err(ReadError::new("the GeoJSON holds no Polygon or MultiPolygon"));
    }
    Ok(Outline { parts })
}

/// Deepest nesting of collections followed (GeometryCollection inside Feature ...).
const MAX_DEPTH: usize = 32;

fn here(path: &str) -> String {
    if path.is_empty() {
        "the top-level object".to_string()
    } else {
        path.to_string()
    }
}

fn walk(v: &Value, path: &str, parts: &mut Vec<PolygonWithHoles>, depth: usize) -> Result<(), ReadError> {
    if depth > MAX_DEPTH {
        return Err(ReadError::at(here(path), "GeoJSON objects nested too deep"));
    }
    let Some(obj) = v.as_object() else {
        return Err(ReadError::at(here(path), format!("expected a GeoJSON object, found {}", kind(v))));
    };
    let ty = match obj.get("type") {
        Some(Value::String(t)) => t.as_str(),
        Some(other) => {
            return Err(ReadError::at(join(path, "type"), format!("expected a string, found {}", kind(other))))
        }
        None => return Err(ReadError::at(here(path), "a GeoJSON object needs a \"type\"")),
    };
    let field = |name: &str| -> Result<&Value, ReadError> {
        obj.get(name).ok_or_else(|| ReadError::at(here(path), format!("a {ty} needs \"{name}\"")))
    };
    match ty {
        "FeatureCollection" => {
            let p = join(path, "features");
            for (i, f) in array(field("features")?, &p)?.iter().enumerate() {
                walk(f, &format!("{p}[{i}]"), parts, depth + 1)?;
            }
        }
        "Feature" => match field("geometry")? {
            Value::Null => {}
            g => walk(g, &join(path, "geometry"), parts, depth + 1)?,
        },
        "GeometryCollection" => {
            let p = join(path, "geometries");
            for (i, g) in array(field("geometries")?, &p)?.iter().enumerate() {
                walk(g, &format!("{p}[{i}]"), parts, depth + 1)?;
            }
        }
        "Polygon" => {
            let p = join(path, "coordinates");
            parts.push(polygon(field("coordinates")?, &p)?);
        }
        "MultiPolygon" => {
            let p = join(path, "coordinates");
            for (i, poly) in array(field("coordinates")?, &p)?.iter().enumerate() {
                parts.push(polygon(poly, &format!("{p}[{i}]"))?);
            }
        }
        "Point" | "MultiPoint" | "LineString" | "MultiLineString" => {}
        other => {
            return Err(ReadError::at(join(path, "type"), format!("`{other}` is not a GeoJSON type")));
        }
    }
    Ok(())
}

fn join(path: &str, name: &str) -> String {
    if path.is_empty() {
        name.to_string()
    } else {
        format!("{path}.{name}")
    }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn array<'a>(v: &'a Value, path: &str) -> Result<&'a Vec<Value>, ReadError> {
    v.as_array().ok_or_else(|| ReadError::at(path, format!("expected an array, found {}", kind(v))))
}

fn polygon(v: &Value, path: &str) -> Result<PolygonWithHoles, ReadError> {
    let rings = array(v, path)?;
    if rings.is_empty() {
        return Err(ReadError::at(path, "a polygon needs at least its outer ring"));
    }
    let mut out = Vec::with_capacity(rings.len());
    for (i, r) in rings.iter().enumerate() {
        let rp = format!("{path}[{i}]");
        let pts = array(r, &rp)?;
        let mut ring = Vec::with_capacity(pts.len());
        for (j, p) in pts.iter().enumerate() {
            let pp = format!("{rp}[{j}]");
            let xy = array(p, &pp)?;
            if xy.len() < 2 {
                return Err(ReadError::at(pp, format!("a position needs [x, y], found {} number(s)", xy.len())));
            }
            let num = |k: usize| {
                xy[k]
                    .as_f64()
                    .ok_or_else(|| ReadError::at(&pp, format!("coordinate {k} is {}, not a number", kind(&xy[k]))))
            };
            ring.push(DVec2::new(num(0)?, num(1)?));
        }
        out.push(ring);
    }
    let mut it = out.into_iter();
    let outer = it.next().unwrap_or_default();
    Ok(PolygonWithHoles { outer, holes: it.collect() })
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
        assert_eq!(e.location.as_deref(), Some("coordinates[0][1]"));
        let e = parse(r#"{"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0,0],[1],[1,1]]]}}"#)
            .unwrap_err();
        assert_eq!(e.location.as_deref(), Some("geometry.coordinates[0][1]"));
        let e = parse(r#"{"type": "LineString", "coordinates": [[0,0],[1,1]]}"#).unwrap_err();
        assert!(e.message.contains("no Polygon"), "{e}");
        let e = parse(r#"{"type": "Polygon", "coordinates": []}"#).unwrap_err();
        assert!(e.message.contains("outer ring"), "{e}");
        let e = parse(r#"{"type": "Polyg", "coordinates": []}"#).unwrap_err();
        assert!(e.message.contains("not a GeoJSON type"), "{e}");
        assert!(parse("[1, 2]").is_err());
    }
}
