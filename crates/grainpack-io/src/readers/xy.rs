//! `.xy` point lists (the Kiri2D silhouettes): a first line with the point count N, then N
//! lines `x y`. One ring, one part; a closing repeat of the first point is allowed.

use super::ReadError;
use grainpack_core::domain::Outline;
use grainpack_core::DVec2;

/// Parses `.xy` text into a one-ring outline.
pub fn parse(text: &str) -> Result<Outline, ReadError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (l0, first) = lines.next().ok_or_else(|| ReadError::new("the file is empty; expected a point count"))?;
    let n: usize = first.trim().parse().map_err(|_| {
        ReadError::at(format!("line {}", l0 + 1), format!("expected the point count, found `{}`", first.trim()))
    })?;
    let mut ring = Vec::with_capacity(n.min(1 << 20));
    for (i, line) in lines {
        let loc = || format!("line {}", i + 1);
        let mut it = line.split_whitespace();
        let mut num = |what: &str| -> Result<f64, ReadError> {
            let tok = it.next().ok_or_else(|| ReadError::at(loc(), format!("expected `x y`, {what} is missing")))?;
            tok.parse::<f64>().map_err(|_| ReadError::at(loc(), format!("{what} `{tok}` is not a number")))
        };
        let (x, y) = (num("x")?, num("y")?);
        if it.next().is_some() {
            return Err(ReadError::at(loc(), "expected two numbers `x y`"));
        }
        ring.push(DVec2::new(x, y));
    }
    if ring.len() != n {
        return Err(ReadError::new(format!("the first line says {n} points, the file has {}", ring.len())));
    }
    Ok(Outline::single(ring, vec![]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_checks_the_count() {
        let o = parse("4\n0 0\n1 0\n1 1\n0 0\n").unwrap();
        assert_eq!(o.parts[0].outer.len(), 4);
        assert!(parse("5\n0 0\n1 0\n1 1\n0 0\n").unwrap_err().message.contains("says 5"));
        assert_eq!(parse("3\n0 0\n1 x\n1 1\n").unwrap_err().location.as_deref(), Some("line 3"));
        assert!(parse("").is_err());
        assert!(parse("three\n").is_err());
    }
}
