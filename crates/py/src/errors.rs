//! gtt's errors as the Python exceptions of `gtt/_errors.py`: a script's
//! problems as `ScriptError` (file, line, column, field and message of
//! each), a flight that failed as `FlightError`.

use std::path::Path;

use gtt_sim::located::{LoadError, ScriptError as Issue};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError};
use pyo3::prelude::*;

/// An instance of the exception class `name` of `gtt._errors`, made with
/// `args`, as an error to raise.
fn raise<'py>(py: Python<'py>, name: &str, args: impl IntoPyObject<'py>) -> PyErr {
    let made = py
        .import("gtt._errors")
        .and_then(|m| m.getattr(name))
        .and_then(|cls| cls.call1((args,)));
    match made {
        Ok(value) => PyErr::from_value(value),
        Err(e) => e,
    }
}

/// One problem as `(file, line, column, field, message)`; line and column
/// are `None` where the script's file does not hold the field (one that
/// [`crate::script::Script::with_`] added).
pub(crate) type IssueTuple = (String, Option<usize>, Option<usize>, String, String);

/// A located problem as its tuple.
pub(crate) fn issue(e: &Issue) -> IssueTuple {
    (
        e.file.display().to_string(),
        Some(e.line),
        Some(e.column),
        e.field.clone(),
        e.message.clone(),
    )
}

/// `gtt.ScriptError` with these problems.
pub(crate) fn script_error(py: Python<'_>, issues: Vec<IssueTuple>) -> PyErr {
    raise(py, "ScriptError", issues)
}

/// A script that could not be loaded: an unreadable file as the OS error
/// Python would raise, an invalid one as `gtt.ScriptError`.
pub(crate) fn load_error(py: Python<'_>, e: &LoadError) -> PyErr {
    match e {
        LoadError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        LoadError::Io { .. } => PyOSError::new_err(e.to_string()),
        LoadError::Invalid { errors, .. } => script_error(py, errors.iter().map(issue).collect()),
    }
}

/// A problem at `field` of `file`, located there.
pub(crate) fn at_field(py: Python<'_>, file: &Path, field: &str, message: String) -> PyErr {
    load_error(py, &gtt_sim::located::locate_field(file, field, message))
}

/// `gtt.FlightError(message)`: the run or a write failed (the command
/// line's exit code 1).
pub(crate) fn flight_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "FlightError", message)
}
