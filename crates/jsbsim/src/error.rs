//! Errors of the bridge. A Python exception crosses with its type, message
//! and formatted traceback; JSBSim's own log lines come along where they
//! explain a failure.

use std::path::PathBuf;

use pyo3::prelude::*;

use crate::env::EnvError;

/// Why a bridge call failed.
#[derive(Debug, thiserror::Error)]
pub enum BridgeError {
    /// No usable Python environment.
    #[error(transparent)]
    Env(#[from] EnvError),
    /// CPython refused to start the embedded interpreter.
    #[error(
        "the embedded Python could not start as {} (pyvenv.cfg home: {}): {step} failed: {reason}; \
         the environment's interpreter or its standard library is missing or broken: recreate it, \
         or name another with GTT_PYTHON_ENV",
        executable.display(),
        home.as_deref().unwrap_or("none")
    )]
    InterpreterStart {
        /// CPython's step that failed (e.g. `init_fs_encoding`).
        step: String,
        /// CPython's reason.
        reason: String,
        /// The interpreter it was started as.
        executable: PathBuf,
        /// The `home` of the environment's `pyvenv.cfg`, where CPython
        /// looked for the standard library.
        home: Option<String>,
    },
    /// A Python exception.
    #[error("{context}: Python raised {kind}: {message}\n{traceback}")]
    Python {
        /// What the bridge was doing.
        context: String,
        /// The exception's type (e.g. `FileNotFoundError`).
        kind: String,
        /// Its message.
        message: String,
        /// The formatted traceback.
        traceback: String,
    },
    /// The model's XML was not found where JSBSim looks.
    #[error("JSBSim model `{model}` not found; tried: {}{}", tried.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "), jsbsim_log(log))]
    ModelNotFound {
        /// Model name.
        model: String,
        /// Paths tried.
        tried: Vec<PathBuf>,
        /// JSBSim's messages.
        log: Vec<String>,
    },
    /// JSBSim read the model but could not build it.
    #[error("JSBSim could not load model `{model}` from {}{}", path.display(), jsbsim_log(log))]
    ModelInvalid {
        /// Model name.
        model: String,
        /// The model file.
        path: PathBuf,
        /// JSBSim's messages.
        log: Vec<String>,
    },
    /// A property name the model does not have (JSBSim would silently
    /// create it).
    #[error(
        "unknown JSBSim property `{name}` in model `{model}`{}",
        suggest(suggestions)
    )]
    UnknownProperty {
        /// The name asked for.
        name: String,
        /// The loaded model.
        model: String,
        /// The nearest names in the model's catalog.
        suggestions: Vec<String>,
    },
    /// The trim did not converge.
    #[error("{mode} trim failed: {message}{}", jsbsim_log(log))]
    TrimFailed {
        /// `full` or `longitudinal`.
        mode: &'static str,
        /// The exception's message.
        message: String,
        /// JSBSim's messages.
        log: Vec<String>,
    },
    /// The simulation diverged, hit the ground or stopped.
    #[error("JSBSim {what} at t = {t_s:.3} s; state: {state}")]
    Diverged {
        /// What happened (`diverged: …`, `hit the ground`, `stopped`).
        what: String,
        /// Simulation time, s.
        t_s: f64,
        /// The state when detected.
        state: String,
    },
    /// A call made before a model was loaded.
    #[error("no JSBSim model is loaded: call load_model first")]
    NoModel,
    /// gtt's private model cache (crate::cache) cannot be used safely.
    #[error("gtt's model cache {}: {problem}", path.display())]
    Cache {
        /// The folder at fault.
        path: PathBuf,
        /// What is wrong with it, and what to do.
        problem: String,
    },
    /// A model's files cannot be composed for flight (crate::aircraft).
    #[error("{}: {problem}", file.display())]
    Compose {
        /// The file at fault.
        file: PathBuf,
        /// What is wrong with it.
        problem: String,
    },
    /// The aircraft could not be started as the script says.
    #[error("start: {0}")]
    Start(String),
}

fn jsbsim_log(log: &[String]) -> String {
    if log.is_empty() {
        String::new()
    } else {
        format!("\nJSBSim said:\n  {}", log.join("\n  "))
    }
}

fn suggest(s: &[String]) -> String {
    if s.is_empty() {
        String::new()
    } else {
        format!("; nearest names: {}", s.join(", "))
    }
}

/// Converts a Python exception into a [`BridgeError::Python`], formatting
/// its traceback (which `PyErr`'s Display drops).
pub fn from_pyerr(py: Python<'_>, context: impl Into<String>, err: &PyErr) -> BridgeError {
    let kind = err
        .get_type(py)
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "exception".into());
    let message = err
        .value(py)
        .str()
        .map(|s| s.to_string())
        .unwrap_or_default();
    let traceback = py
        .import("traceback")
        .and_then(|tb| {
            tb.call_method1(
                "format_exception",
                (err.get_type(py), err.value(py), err.traceback(py)),
            )
        })
        .and_then(|lines| lines.extract::<Vec<String>>())
        .map(|lines| lines.concat())
        .unwrap_or_else(|_| "(no traceback)".into());
    BridgeError::Python {
        context: context.into(),
        kind,
        message,
        traceback,
    }
}
