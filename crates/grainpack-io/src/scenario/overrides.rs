//! Command-line overrides: `KEY=VALUE` with a dotted key, applied to the scenario table
//! before it is validated.
//!
//! The value is read as a TOML value (`7`, `0.5`, `true`, `"text"`, `["csv", "vtk"]`,
//! `{ porosity = 0.3 }`); when that fails it is taken as a plain string, so
//! `method.variant=AF16` needs no quotes. A value that starts like a TOML array, table
//! or quoted string (`[`, `{`, `"`, `'`) must parse, since a string fallback would
//! only hide the mistake.

use super::error::Problems;
use toml::{Table, Value};

/// One parsed override.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The key, split at dots: `method.ols_trigger.sides` gives three parts.
    pub path: Vec<String>,
    /// The value to set.
    pub value: Value,
}

/// Parses `KEY=VALUE`; the error is a message about the override.
pub fn parse_override(text: &str) -> Result<Override, String> {
    let Some((key, value)) = text.split_once('=') else {
        return Err("expected KEY=VALUE (for example seed=7 or method.variant=AF16)".to_string());
    };
    let key = key.trim();
    if key.is_empty() {
        return Err("the key before `=` is empty".to_string());
    }
    let path: Vec<String> = key.split('.').map(|s| s.trim().to_string()).collect();
    if path.iter().any(|s| s.is_empty()) {
        return Err(format!("`{key}` has an empty part between dots"));
    }
    let raw = value.trim();
    let value = match raw.parse::<Value>() {
        Ok(v) => v,
        Err(e) if raw.starts_with(['[', '{', '"', '\'']) => {
            return Err(format!("cannot read `{raw}` as a TOML value: {}", e.message().trim()));
        }
        Err(_) => Value::String(raw.to_string()),
    };
    Ok(Override { path, value })
}

/// Sets `ov` in `table`, creating intermediate tables; fails when a part of the key
/// names a value that is not a table.
pub fn apply_override(table: &mut Table, ov: &Override) -> Result<(), String> {
    // parse_override never gives an empty key, but an Override built by hand may
    let Some((last, parents)) = ov.path.split_last() else {
        return Err("the key before `=` is empty".to_string());
    };
    let mut t = table;
    for (i, part) in parents.iter().enumerate() {
        let entry = t.entry(part.clone()).or_insert_with(|| Value::Table(Table::new()));
        match entry {
            Value::Table(inner) => t = inner,
            other => {
                return Err(format!(
                    "`{}` is {}, not a table, so it has no key `{}`",
                    ov.path[..=i].join("."),
                    super::reader::describe(other),
                    ov.path[i + 1]
                ));
            }
        }
    }
    t.insert(last.clone(), ov.value.clone());
    Ok(())
}

/// Parses and applies every override in order, recording a problem for each that fails.
pub(crate) fn apply_all(table: &mut Table, overrides: &[String], p: &mut Problems) {
    for text in overrides {
        let result = parse_override(text).and_then(|ov| apply_override(table, &ov));
        if let Err(msg) = result {
            p.push(format!("override `{text}`"), msg);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_toml_or_plain_strings() {
        assert_eq!(parse_override("seed=7").unwrap().value, Value::Integer(7));
        assert_eq!(parse_override("a.b = 0.5").unwrap().value, Value::Float(0.5));
        assert_eq!(parse_override("method.variant=AF16").unwrap().value, Value::String("AF16".into()));
        assert_eq!(parse_override("name=\"x y\"").unwrap().value, Value::String("x y".into()));
        let ov = parse_override("output.formats=[\"csv\",\"vtk\"]").unwrap();
        assert_eq!(ov.path, vec!["output", "formats"]);
        assert_eq!(ov.value, Value::Array(vec![Value::String("csv".into()), Value::String("vtk".into())]));
        // a value with `=` in it keeps everything after the first `=`
        assert_eq!(parse_override("name=a=b").unwrap().value, Value::String("a=b".into()));
    }

    #[test]
    fn malformed_overrides_are_rejected() {
        assert!(parse_override("seed").is_err());
        assert!(parse_override("=7").is_err());
        assert!(parse_override("method..variant=AF16").is_err());
        assert!(parse_override("output.formats=[csv").is_err());
    }

    #[test]
    fn apply_creates_tables_and_refuses_to_descend_into_values() {
        let mut t: Table = "seed = 1".parse().unwrap();
        apply_override(&mut t, &parse_override("method.ols_trigger.sides=6").unwrap()).unwrap();
        assert_eq!(t["method"]["ols_trigger"]["sides"], Value::Integer(6));
        let err = apply_override(&mut t, &parse_override("seed.x=1").unwrap()).unwrap_err();
        assert!(err.contains("`seed` is an integer (1), not a table"), "{err}");
        // an override built by hand with no key is refused, not a panic
        let empty = Override { path: Vec::new(), value: Value::Integer(1) };
        assert_eq!(apply_override(&mut t, &empty).unwrap_err(), "the key before `=` is empty");
    }
}
