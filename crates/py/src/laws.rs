//! `gtt.laws.evaluate`: any registered law (crates/sim/src/ground/laws/)
//! built from the fields a script's `[guidance]` would hold, read and
//! checked as the script's are (`build_named`), then evaluated at every
//! element of its state columns: the command `gtt law --law NAME` gives
//! for each line, from Python.

use gtt_guidance::{TargetKinematics, TrackingInput};
use gtt_sim::ground::law_lines;
use gtt_sim::ground::laws::build_named;
use gtt_sim::located::{Quote, did_you_mean};
use pyo3::buffer::PyBuffer;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyString};

/// The law's fields as the TOML table its `[guidance]` would be.
fn fields(params: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in params.iter() {
        let key: String = k.extract()?;
        let value = if let Ok(b) = v.cast::<PyBool>() {
            toml::Value::Boolean(b.is_true())
        } else if v.is_instance_of::<PyInt>() {
            toml::Value::Integer(v.extract()?)
        } else if v.is_instance_of::<PyFloat>() {
            toml::Value::Float(v.extract()?)
        } else if let Ok(s) = v.cast::<PyString>() {
            toml::Value::String(s.to_str()?.to_owned())
        } else {
            return Err(PyTypeError::new_err(format!(
                "params[{key:?}]: {} is not a [guidance] value (a bool, an int, a float or a str)",
                v.repr()?
            )));
        };
        t.insert(key, value);
    }
    Ok(t)
}

/// The state columns in the order of [`law_lines::state_fields`], each a
/// contiguous float64 buffer of one length.
fn columns(inputs: &Bound<'_, PyDict>) -> PyResult<(Vec<Vec<f64>>, usize)> {
    let names = law_lines::state_fields();
    for k in inputs.keys() {
        let key: String = k.extract()?;
        if !names.contains(&key.as_str()) {
            let near = did_you_mean(&key, names.iter().copied(), Quote::Key);
            return Err(PyValueError::new_err(format!(
                "inputs: unknown field `{key}`{near}; the state fields are {}",
                names.join(", ")
            )));
        }
    }
    let mut out = Vec::with_capacity(names.len());
    for name in names {
        let v = inputs.get_item(name)?.ok_or_else(|| {
            PyValueError::new_err(format!(
                "inputs: field `{name}` missing (a value is required)"
            ))
        })?;
        let buf = PyBuffer::<f64>::get(&v)
            .map_err(|e| PyTypeError::new_err(format!("inputs[{name:?}]: {e}")))?;
        out.push(buf.to_vec(inputs.py())?);
    }
    let n = out.first().map_or(0, Vec::len);
    if let Some((i, c)) = out.iter().enumerate().find(|(_, c)| c.len() != n) {
        return Err(PyValueError::new_err(format!(
            "inputs: `{}` has {} values, `{}` {n}: every field needs one per evaluation",
            names[i],
            c.len(),
            names[0]
        )));
    }
    Ok((out, n))
}

/// Element `i` of the columns as the law's input.
fn input(c: &[Vec<f64>], i: usize) -> TrackingInput {
    // The order of law_lines::state_fields().
    let v = |k: usize| c[k][i];
    TrackingInput {
        uav_n_m: v(0),
        uav_e_m: v(1),
        course_rad: v(2),
        airspeed_mps: v(3),
        wind_n_mps: v(4),
        wind_e_mps: v(5),
        target: TargetKinematics {
            n_m: v(6),
            e_m: v(7),
            vn_mps: v(8),
            ve_mps: v(9),
            speed_rate_mps2: v(10),
            course_rate_rps: v(11),
        },
    }
}

/// Native-endian float64 bytes (`numpy.frombuffer` reads them).
fn bytes_of(v: &[f64]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_ne_bytes()).collect()
}

/// `gtt._gtt.evaluate_law`: the law `name` with `params` at every element
/// of the `inputs` columns; `gtt.laws.evaluate` wraps it for numbers and
/// arrays alike.
#[pyfunction]
pub fn evaluate_law<'py>(
    py: Python<'py>,
    name: &str,
    inputs: &Bound<'py, PyDict>,
    params: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    law_lines::known_law(name).map_err(PyValueError::new_err)?;
    let law = build_named(name, fields(params)?)
        .map_err(|e| PyValueError::new_err(format!("law {name:?}: params: {e}")))?;
    let (c, n) = columns(inputs)?;
    let (mut psidot, mut bank, mut saturated, mut guard) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for i in 0..n {
        let cmd = law.command(&input(&c, i)).map_err(|e| {
            PyValueError::new_err(format!("law {name:?}: inputs at index {i}: {e}"))
        })?;
        psidot.push(cmd.psidot_cmd_rps);
        bank.push(cmd.bank_cmd_rad);
        saturated.push(u8::from(cmd.bank_saturated));
        guard.push(cmd.guards.to_string());
    }
    let d = PyDict::new(py);
    d.set_item("psidot_cmd_rps", PyBytes::new(py, &bytes_of(&psidot)))?;
    d.set_item("bank_cmd_rad", PyBytes::new(py, &bytes_of(&bank)))?;
    d.set_item("bank_saturated", PyBytes::new(py, &saturated))?;
    d.set_item("guard", guard)?;
    Ok(d)
}

/// The state fields every law reads, in the order of `gtt law`'s help.
#[pyfunction]
pub fn state_fields() -> Vec<&'static str> {
    law_lines::state_fields().to_vec()
}

/// The registered laws' names, in registry order: those a state can be
/// evaluated by, so not `external` (a program flown over a pipe, not a
/// pure function of the state).
#[pyfunction]
pub fn law_names() -> Vec<&'static str> {
    gtt_sim::ground::laws::LawSpec::NAMES
        .iter()
        .copied()
        .filter(|n| *n != gtt_sim::ground::laws::external::NAME)
        .collect()
}
