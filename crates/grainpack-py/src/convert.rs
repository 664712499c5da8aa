//! Conversions between Python objects and the TOML / JSON values of scenarios and metrics.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyMapping, PyString, PyTuple};
use serde_json::Value as Json;
use toml::{Table, Value as Toml};

/// Where a value sits in the scenario, as a dotted key (`domain.min[1]`).
fn child(key: &str, part: &str) -> String {
    if key.is_empty() {
        part.to_string()
    } else {
        format!("{key}.{part}")
    }
}

/// A Python mapping (a dict) as a TOML table. Errors are `(key, message)`.
pub fn mapping_to_table(map: &Bound<'_, PyMapping>, key: &str) -> Result<Table, (String, String)> {
    let mut table = Table::new();
    let items = map.items().map_err(|e| (key.to_string(), format!("cannot read the mapping: {e}")))?;
    for item in items.iter() {
        let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) =
            item.extract().map_err(|e| (key.to_string(), format!("cannot read the mapping: {e}")))?;
        let Ok(k) = k.cast::<PyString>() else {
            let shown = k.repr().map(|r| r.to_string()).unwrap_or_default();
            return Err((key.to_string(), format!("keys must be strings, found {shown}")));
        };
        let k = k.to_string();
        let value = to_toml(&v, &child(key, &k))?;
        table.insert(k, value);
    }
    Ok(table)
}

/// A Python value as a TOML value: bool, int, float, str, os.PathLike (as its path
/// string), list/tuple (array), mapping (table), and numpy arrays and scalars (through
/// `tolist()`). `None` and anything else are errors naming `key`.
pub fn to_toml(v: &Bound<'_, PyAny>, key: &str) -> Result<Toml, (String, String)> {
    let err = |m: String| (key.to_string(), m);
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(Toml::Boolean(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<i64>().map(Toml::Integer).map_err(|_| err(format!("integer {v} does not fit in 64 bits")));
    }
    if let Ok(f) = v.cast::<PyFloat>() {
        return Ok(Toml::Float(f.value()));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Toml::String(s.to_string()));
    }
    if v.is_none() {
        return Err(err("None has no TOML equivalent; leave the key out to get its default".into()));
    }
    if let Ok(m) = v.cast::<PyMapping>() {
        return mapping_to_table(m, key).map(Toml::Table);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in v.try_iter().map_err(|e| err(e.to_string()))?.enumerate() {
            let item = item.map_err(|e| err(e.to_string()))?;
            out.push(to_toml(&item, &format!("{key}[{i}]"))?);
        }
        return Ok(Toml::Array(out));
    }
    if v.hasattr("__fspath__").unwrap_or(false) {
        let os = v.py().import("os").map_err(|e| err(e.to_string()))?;
        let p = os.call_method1("fspath", (v,)).map_err(|e| err(e.to_string()))?;
        if let Ok(s) = p.cast::<PyString>() {
            return Ok(Toml::String(s.to_string()));
        }
        return Err(err("a path must be a str path, not bytes".into()));
    }
    // numpy arrays and scalars (np.int64, np.bool_, ...): their Python equivalent.
    if v.hasattr("tolist").unwrap_or(false) {
        if let Ok(plain) = v.call_method0("tolist") {
            if !plain.is(v) && !plain.get_type().is(v.get_type()) {
                return to_toml(&plain, key);
            }
        }
    }
    let type_name = v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
    Err(err(format!(
        "a value of type {type_name} has no TOML equivalent (use bool, int, float, str, a list or a dict)"
    )))
}

/// A TOML value as a Python object (datetimes as their TOML text).
pub fn toml_to_py<'py>(py: Python<'py>, v: &Toml) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Toml::String(s) => s.into_pyobject(py)?.into_any(),
        Toml::Integer(i) => i.into_pyobject(py)?.into_any(),
        Toml::Float(f) => f.into_pyobject(py)?.into_any(),
        Toml::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Toml::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        Toml::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(toml_to_py(py, x)?)?;
            }
            list.into_any()
        }
        Toml::Table(t) => table_to_py(py, t)?.into_any(),
    })
}

/// A TOML table as a Python dict.
pub fn table_to_py<'py>(py: Python<'py>, t: &Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, x) in t {
        d.set_item(k, toml_to_py(py, x)?)?;
    }
    Ok(d)
}

/// A JSON value as a Python object (integers stay int, the rest of numbers float).
pub fn json_to_py<'py>(py: Python<'py>, v: &Json) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Json::Null => py.None().into_bound(py),
        Json::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Json::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Json::String(s) => s.into_pyobject(py)?.into_any(),
        Json::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(json_to_py(py, x)?)?;
            }
            list.into_any()
        }
        Json::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}
