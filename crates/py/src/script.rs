//! `gtt.load` and `Script.with_`: a script read and checked as `gtt fly`
//! reads it (crates/sim/src/scenario/load.rs, then the runner's preflight),
//! and fields set by path (crates/sim/src/field_path.rs) checked again by
//! the same code.

use std::path::{Path, PathBuf};

use gtt_sim::field_path::{FieldPath, Segment};
use gtt_sim::located::{ScriptError as Issue, locate_issues};
use gtt_sim::runner::{self, SetupError};
use gtt_sim::scenario::{self, Scenario};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

use crate::errors::{self, IssueTuple};

/// A flight script, checked; immutable (`with_` makes another).
#[pyclass(module = "gtt", frozen)]
pub struct Script {
    /// The script's file, absolute.
    pub(crate) path: PathBuf,
    /// The text as flown: the file's with the overrides set.
    pub(crate) text: String,
    /// The file's own text, where problems are located.
    original: String,
    /// Every field set by `with_`, with its value as TOML writes it.
    overrides: Vec<(String, String)>,
    pub(crate) scenario: Scenario,
}

/// `gtt.load(path)`: the script at `path`, read and checked.
#[pyfunction]
pub fn load(py: Python<'_>, path: PathBuf) -> PyResult<Script> {
    let path = std::path::absolute(&path).unwrap_or(path);
    let s = scenario::load(&path).map_err(|e| errors::load_error(py, &e))?;
    let text = std::fs::read_to_string(&path).map_err(|e| {
        pyo3::exceptions::PyOSError::new_err(format!("reading {}: {e}", path.display()))
    })?;
    preflight(py, &path, &s)?;
    Ok(Script {
        path,
        original: text.clone(),
        text,
        overrides: Vec::new(),
        scenario: s,
    })
}

/// The runner's checks before a flight (track and latency files, the
/// law's parameters), located in the script as `gtt fly` locates them.
fn preflight(py: Python<'_>, path: &Path, s: &Scenario) -> PyResult<()> {
    runner::preflight(s).map_err(|e| setup_error(py, path, s, e))
}

/// A setup error: a rate located in the file that holds it (the script, or
/// the model's adaptor for `onboard.`), any other as the script's whole.
pub(crate) fn setup_error(py: Python<'_>, script: &Path, s: &Scenario, e: SetupError) -> PyErr {
    match &e {
        SetupError::Rate {
            field,
            rate_hz,
            message,
        } => {
            let file = if field.starts_with("onboard.") {
                s.vehicle().adaptor_path.as_path()
            } else {
                script
            };
            errors::at_field(py, file, field, format!("= {rate_hz} Hz: {message}"))
        }
        _ => errors::script_error(
            py,
            vec![(
                script.display().to_string(),
                None,
                None,
                String::new(),
                e.to_string(),
            )],
        ),
    }
}

/// A Python value as the TOML value a script would hold.
fn toml_value(field: &str, v: &Bound<'_, PyAny>) -> PyResult<toml_edit::Value> {
    // bool before int: True is an int to Python.
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(b.is_true().into());
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(v.extract::<i64>()?.into());
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(v.extract::<f64>()?.into());
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(s.to_str()?.into());
    }
    Err(PyTypeError::new_err(format!(
        "{field}: {} is not a script value (a bool, an int, a float or a str)",
        v.repr()?
    )))
}

/// Whether the TOML text holds the field at `path`.
fn holds(text: &str, path: &str) -> bool {
    let (Ok(doc), Ok(path)) = (text.parse::<toml::Table>(), FieldPath::parse(path)) else {
        return false;
    };
    let mut at = toml::Value::Table(doc);
    for seg in path.segments() {
        let next = match seg {
            Segment::Key(k) => at.get(k.as_str()).cloned(),
            Segment::Index(i) => at.get(*i).cloned(),
        };
        match next {
            Some(v) => at = v,
            None => return false,
        }
    }
    true
}

/// The value at `path` in `doc`, as TOML writes it.
fn value_at(doc: &toml_edit::DocumentMut, path: &FieldPath) -> Option<String> {
    let mut item = doc.as_item();
    for seg in path.segments() {
        item = match seg {
            Segment::Key(k) => item.get(k.as_str())?,
            Segment::Index(i) => item.get(*i)?,
        };
    }
    item.as_value().map(ToString::to_string)
}

impl Script {
    /// A problem of the script as flown, located in its file: at the field
    /// where the file holds it, with the value `with_` set named (the file
    /// does not show it); line and column `None` for a field only
    /// `with_` wrote.
    fn relocate(&self, e: &Issue) -> IssueTuple {
        let set = self
            .overrides
            .iter()
            .find(|(f, _)| e.field == *f || e.field.starts_with(&format!("{f}.")));
        let message = match set {
            Some((f, v)) => format!("{} (set by with_: {f} = {v})", e.message),
            None => e.message.clone(),
        };
        if set.is_some() && !holds(&self.original, &e.field) {
            return (
                self.path.display().to_string(),
                None,
                None,
                e.field.clone(),
                message,
            );
        }
        let located = locate_issues(&self.original, &self.path, vec![(e.field.clone(), message)]);
        errors::issue(&located.errors()[0])
    }

    /// The script's text with `overrides` set, and the overrides as TOML.
    fn edited(
        &self,
        py: Python<'_>,
        overrides: &Bound<'_, PyDict>,
    ) -> PyResult<(String, Vec<(String, String)>)> {
        let mut doc: toml_edit::DocumentMut = self
            .text
            .parse()
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("{e}")))?;
        let mut set = self.overrides.clone();
        for (k, v) in overrides.iter() {
            let field: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "with_: a field path is a str, not {}",
                    k.repr().map(|r| r.to_string()).unwrap_or_default()
                ))
            })?;
            let value = toml_value(&field, &v)?;
            let unset = |message: String| {
                errors::script_error(
                    py,
                    vec![(
                        self.path.display().to_string(),
                        None,
                        None,
                        field.clone(),
                        message,
                    )],
                )
            };
            let path = FieldPath::parse(&field).map_err(|e| unset(e.message))?;
            path.set_toml(&mut doc, value.clone())
                .map_err(|e| unset(e.message))?;
            // As the document now holds it (a whole number over a float
            // field is written as a float).
            let written = value_at(&doc, &path).unwrap_or_else(|| value.to_string());
            set.retain(|(f, _)| *f != field);
            set.push((field, written.trim().to_owned()));
        }
        Ok((doc.to_string(), set))
    }
}

#[pymethods]
impl Script {
    /// A new script: this one with each field path of `overrides` set.
    fn with_(&self, py: Python<'_>, overrides: &Bound<'_, PyDict>) -> PyResult<Script> {
        let (text, overrides) = self.edited(py, overrides)?;
        let mut next = Script {
            path: self.path.clone(),
            text,
            original: self.original.clone(),
            overrides,
            scenario: self.scenario.clone(),
        };
        let mut s = scenario::parse_str(&next.text, &next.path).map_err(|e| match &e {
            gtt_sim::located::LoadError::Invalid { errors, .. } => {
                errors::script_error(py, errors.iter().map(|x| next.relocate(x)).collect())
            }
            _ => errors::load_error(py, &e),
        })?;
        // `load` names a script without `name` after its file.
        if s.name.is_none() {
            s.name = self.scenario.name.clone();
        }
        preflight(py, &next.path, &s)?;
        next.scenario = s;
        Ok(next)
    }

    /// The script's file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The script as flown (the file's text with the overrides set).
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// Its name (the run folder's default name).
    #[getter]
    fn name(&self) -> &str {
        self.scenario.display_name()
    }

    /// The plant it names, if it names one.
    #[getter]
    fn plant(&self) -> Option<&str> {
        self.scenario.plant.as_deref()
    }

    /// Its duration, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.scenario.duration_s
    }

    /// The seed of every random process.
    #[getter]
    fn seed(&self) -> u64 {
        self.scenario.seed
    }

    /// The registered law it flies (`guidance.law`).
    #[getter]
    fn law(&self) -> &'static str {
        self.scenario.guidance.law.name()
    }

    /// The fields set by `with_`, each with its value as TOML writes it.
    #[getter]
    fn overrides(&self) -> Vec<(String, String)> {
        self.overrides.clone()
    }

    fn __repr__(&self) -> String {
        let set: Vec<String> = self
            .overrides
            .iter()
            .map(|(f, v)| format!("{f:?}: {v}"))
            .collect();
        let base = format!("gtt.load({:?})", self.path.display().to_string());
        if set.is_empty() {
            base
        } else {
            format!("{base}.with_({{{}}})", set.join(", "))
        }
    }
}
