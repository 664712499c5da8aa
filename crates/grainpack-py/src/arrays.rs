//! The numpy arguments of `Packing.from_arrays` and `grainpack.measure`, checked with
//! messages that name the parameter (`centers: expected shape (n, 2) or (n, 3), got (4,)`).

use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A `ValueError` whose message starts with the parameter's name.
fn bad(name: &str, message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{name}: {message}"))
}

/// A shape as Python writes it: `(4,)`, `(4, 2)`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// `numpy.asarray(obj, dtype="float64")`, its shape and its numbers in C order.
fn float_array(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let py = obj.py();
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let arr = py
        .import("numpy")?
        .call_method("asarray", (obj,), Some(&kwargs))
        .map_err(|e| bad(name, format!("expected an array of numbers ({e})")))?;
    let arr = arr.cast_into::<PyArrayDyn<f64>>().map_err(|e| bad(name, e))?;
    let ro = arr.readonly();
    let view = ro.as_array();
    Ok((view.shape().to_vec(), view.iter().copied().collect()))
}

/// A number as Python's `repr` writes it (`-1.0`, `nan`, `inf`).
fn py_repr(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else {
        format!("{v:?}")
    }
}

/// The first index (C order, as Python writes it) of a value that fails `ok`, and the value.
fn first_bad(shape: &[usize], values: &[f64], ok: impl Fn(f64) -> bool) -> Option<(String, String)> {
    let k = values.iter().position(|&v| !ok(v))?;
    let index = match shape {
        [_, cols] => format!("[{}, {}]", k / cols, k % cols),
        _ => format!("[{k}]"),
    };
    Some((index, py_repr(values[k])))
}

/// Particle centres: shape `(n, 2)` or `(n, 3)`, finite, at least one row. Returns the
/// dimension and the centres with `z = 0` in 2D.
pub fn centers_arg(obj: &Bound<'_, PyAny>) -> PyResult<(u8, Vec<[f64; 3]>)> {
    let (shape, values) = float_array("centers", obj)?;
    let d = match shape[..] {
        [_, d @ (2 | 3)] => d,
        _ => return Err(bad("centers", format!("expected shape (n, 2) or (n, 3), got {}", shape_text(&shape)))),
    };
    if shape[0] == 0 {
        return Err(bad("centers", "expected at least one particle, got shape (0, d)"));
    }
    if let Some((at, v)) = first_bad(&shape, &values, f64::is_finite) {
        return Err(bad("centers", format!("every coordinate must be finite, centers{at} = {v}")));
    }
    let rows = values.chunks_exact(d).map(|c| [c[0], c[1], if d == 3 { c[2] } else { 0.0 }]).collect();
    Ok((d as u8, rows))
}

/// Particle radii: shape `(n,)` with `n` the number of centres, positive and finite.
pub fn radii_arg(obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<f64>> {
    let (shape, values) = float_array("radii", obj)?;
    if shape[..] != [n] {
        return Err(bad("radii", format!("expected shape (n,) = ({n},) as centers has, got {}", shape_text(&shape))));
    }
    if let Some((at, v)) = first_bad(&shape, &values, |r| r.is_finite() && r > 0.0) {
        return Err(bad("radii", format!("every radius must be positive and finite, radii{at} = {v}")));
    }
    Ok(values)
}

/// The contact tolerance of the metrics: in (0, 1], as the scenario key
/// `method.contact_tolerance`.
pub fn contact_tolerance_arg(x: f64) -> PyResult<f64> {
    if x > 0.0 && x <= 1.0 {
        Ok(x)
    } else {
        Err(bad("contact_tolerance", format!("must lie in (0, 1], got {}", py_repr(x))))
    }
}
