//! Well-known text: `POLYGON`, `MULTIPOLYGON` and `GEOMETRYCOLLECTION`s of them (the `wkt`
//! crate parses; Z and M values are ignored). Each polygon is a part; other geometry types
//! are skipped, and a text with no polygon is refused.

use super::ReadError;
use grainpack_core::domain::{Outline, PolygonWithHoles};
use grainpack_core::DVec2;
use std::str::FromStr;
use wkt::Wkt;

/// Parses WKT text into an outline.
pub fn parse(text: &str) -> Result<Outline, ReadError> {
    let trimmed = text.trim();
    if trimmed.is_empty() {
        return Err(ReadError::new("the file is empty; expected POLYGON (...) or MULTIPOLYGON (...)"));
    }
    // The crate's messages carry no position; say at least how the text starts.
    let start: String = trimmed.chars().take(40).collect();
    let geom = Wkt::<f64>::from_str(trimmed)
        .map_err(|e| ReadError::new(format!("invalid WKT ({e}); the text starts `{start}`")))?;
    let mut parts = Vec::new();
    collect(geom, "", &mut parts);
    if parts.is_empty() {
        return Err(ReadError::new(format!("the WKT holds no POLYGON or MULTIPOLYGON (it starts `{start}`)")));
    }
    Ok(Outline { parts })
}

fn collect(geom: Wkt<f64>, _path: &str, parts: &mut Vec<PolygonWithHoles>) {
    match geom {
        Wkt::Polygon(p) => parts.push(polygon(p)),
        Wkt::MultiPolygon(mp) => parts.extend(mp.into_inner().0.into_iter().map(polygon)),
        Wkt::GeometryCollection(gc) => {
            for g in gc.into_inner().0 {
                collect(g, _path, parts);
            }
        }
        _ => {}
    }
}

fn polygon(p: wkt::types::Polygon<f64>) -> PolygonWithHoles {
    let mut rings =
        p.into_inner().0.into_iter().map(|ls| ls.into_inner().0.into_iter().map(|c| DVec2::new(c.x, c.y)).collect());
    let outer = rings.next().unwrap_or_default();
    PolygonWithHoles { outer, holes: rings.collect() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_and_multipolygon() {
        let mut o = parse("POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0), (2 2, 2 4, 4 4, 4 2, 2 2))").unwrap();
        o.normalize();
        o.validate().unwrap();
        assert!((o.area() - 96.0).abs() < 1e-12);
        let o = parse("MULTIPOLYGON (((0 0, 1 0, 1 1, 0 0)), ((5 5, 6 5, 6 6, 5 5)))").unwrap();
        assert_eq!(o.parts.len(), 2);
        let o = parse("GEOMETRYCOLLECTION (POINT (1 1), POLYGON Z ((0 0 1, 1 0 1, 1 1 1, 0 0 1)))").unwrap();
        assert_eq!(o.parts.len(), 1);
    }

    #[test]
    fn garbage_and_other_types_are_refused() {
        assert!(parse("").unwrap_err().message.contains("empty"));
        assert!(parse("POLYGON ((0 0, 1 0").unwrap_err().message.contains("invalid WKT"));
        assert!(parse("hello").unwrap_err().message.contains("invalid WKT"));
        assert!(parse("LINESTRING (0 0, 1 1)").unwrap_err().message.contains("no POLYGON"));
    }
}
