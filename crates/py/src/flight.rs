//! `gtt.fly`: one flight as `gtt fly` flies it (crates/cli/src/fly.rs):
//! the same plant registry, run folder, streamed log and command files,
//! summary and plant files. A flight without `out` is written to a
//! temporary folder and read back before it is removed, so the log a
//! Python user gets is always the bytes `log.csv` would hold.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use gtt_lab::rundir::{FLY_OUTPUTS, RunDir};
use gtt_lab::{flight, plants};
use gtt_sim::aircraft::plant::{Plant, PlantEntry, PlantError};
use gtt_sim::files::write_atomic;
use gtt_sim::runner::{FlownLaw, RunFailure, Stop};
use gtt_sim::scenario::Scenario;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::errors;
use crate::pylaw::PyLaw;
use crate::script::{Script, setup_error};

/// The plant a flight uses: `plant` if given (a name that is no plant is
/// the caller's `ValueError`), else the script's, else the default; the
/// script's own `plant` must name one even when overridden, as on the
/// command line.
fn plant_entry(
    py: Python<'_>,
    script: &Script,
    plant: Option<&str>,
) -> PyResult<&'static PlantEntry> {
    if let Some(p) = plant {
        plants::find(p).map_err(|m| PyValueError::new_err(format!("plant: {m}")))?;
    }
    plants::chosen(plant, script.scenario.plant.as_deref())
        .map_err(|m| errors::at_field(py, &script.path, "plant", m))
}

/// Starts the plant; a start that an input field makes fail is that
/// field's `ScriptError` (the adaptor's line when a property it names is
/// missing), any other a `FlightError`.
fn start(
    py: Python<'_>,
    script: &Script,
    s: &Scenario,
    entry: &PlantEntry,
) -> PyResult<Box<dyn Plant>> {
    (entry.build)(s).map_err(|e| match &e {
        PlantError::Start {
            field: Some(field),
            source,
            ..
        } => {
            let adaptor = match source.downcast_ref::<gtt_jsbsim::BridgeError>() {
                Some(gtt_jsbsim::BridgeError::UnknownProperty { name, .. }) => {
                    std::fs::read_to_string(&s.vehicle().adaptor_path)
                        .ok()
                        .and_then(|t| gtt_sim::located::field_with_value(&t, name))
                }
                _ => None,
            };
            match adaptor {
                Some(at) => errors::at_field(py, &s.vehicle().adaptor_path, &at, e.to_string()),
                None => errors::at_field(py, &script.path, field, e.to_string()),
            }
        }
        _ => errors::flight_error(
            py,
            format!(
                "{} ({} in {}): {}",
                script.path.display(),
                s.aircraft.model,
                s.vehicle().dir.display(),
                gtt_sim::located::chain(&e)
            ),
        ),
    })
}

/// The run folder, locked, with the script as flown in it.
fn open_dir(py: Python<'_>, script: &Script, out: &Path, force: bool) -> PyResult<RunDir> {
    let dir = RunDir::open(out, force, &FLY_OUTPUTS).map_err(|e| {
        if e.is_failure() {
            errors::flight_error(py, e.chain())
        } else {
            PyValueError::new_err(
                e.chain()
                    .replace("--force", "force=True")
                    .replace("--out", "out"),
            )
        }
    })?;
    write_atomic(&dir.join("script-as-flown.toml"), script.text.as_bytes())
        .map_err(|e| errors::flight_error(py, e.to_string()))?;
    Ok(dir)
}

/// What the flight left, for the Python side to make a `Run` of.
struct Flown {
    summary: String,
    log: Vec<u8>,
    commands: Vec<u8>,
    stop: Stop,
    /// A write failed during the run (the files are cut to whole rows).
    cut: bool,
    /// What a signal handler raised, if one stopped the flight.
    signal: Option<PyErr>,
}

/// The law of a flight: the script's, or one written in Python.
struct Law<'py> {
    flown: Option<Box<dyn FlownLaw + 'py>>,
    /// What the Python law raised, if it stopped the flight.
    raised: Option<std::rc::Rc<std::cell::RefCell<Option<PyErr>>>>,
}

impl<'py> Law<'py> {
    /// The script's law (`None`), or `f` flown in its place.
    fn new(f: Option<Bound<'py, PyAny>>, bank_limit_rad: f64) -> PyResult<Self> {
        let Some(f) = f else {
            return Ok(Self {
                flown: None,
                raised: None,
            });
        };
        let f = PyLaw::new(f, bank_limit_rad)?;
        let raised = std::rc::Rc::clone(&f.raised);
        Ok(Self {
            flown: Some(Box::new(f)),
            raised: Some(raised),
        })
    }
}

/// Flies `s` on `plant` into `dir`; see the module docs.
fn fly_into(
    py: Python<'_>,
    script: &Script,
    s: &Scenario,
    plant: &mut dyn Plant,
    dir: &RunDir,
    law: Option<Box<dyn FlownLaw + '_>>,
) -> PyResult<Flown> {
    let failed = |e: &dyn std::fmt::Display| errors::flight_error(py, e.to_string());
    let stop_flag = AtomicBool::new(false);
    let mut signal: Option<PyErr> = None;
    // Python runs its signal handlers only when asked: at every event, so
    // that Ctrl-C (KeyboardInterrupt) stops the flight as SIGINT stops
    // `gtt fly`, keeping what was logged.
    let mut on_tick = |_t: f64| {
        if signal.is_none()
            && let Err(e) = py.check_signals()
        {
            signal = Some(e);
            stop_flag.store(true, Ordering::Relaxed);
        }
    };
    let hooks = flight::Hooks {
        interrupt: Some(&stop_flag),
        progress: Some(&mut on_tick),
        law,
    };
    let flown = flight::stream(dir, s, plant, hooks).map_err(|e| failed(&e))?;
    let (log_path, commands_path) = (flown.log.path, flown.commands.path);
    let cut = flown.log.cut.is_some() || flown.commands.cut.is_some();
    let report = flown
        .report
        .map_err(|e| setup_error(py, &script.path, s, e))?;
    let mut summary = report.summary;
    if let (Stop::Interrupted { t_s }, Some(e)) = (&report.stop, &signal) {
        summary.stop_reason = Some(format!(
            "interrupted by {} at t = {t_s:.2} s",
            interrupt_name(py, e)
        ));
    }
    let summary_json = summary.to_json();
    flight::write_outcome(dir, plant, &report.envelope, &summary_json)
        .map_err(|e| failed(&format!("{e}\nthe log is kept: {}", log_path.display())))?;
    // A file a failed write left without one whole line is removed
    // (crates/lab/src/flight.rs): its bytes are none, and the run is cut.
    let read = |p: &Path| match std::fs::read(p) {
        Err(e) if cut && e.kind() == std::io::ErrorKind::NotFound => Ok(Vec::new()),
        r => r.map_err(|e| PyOSError::new_err(format!("reading back {}: {e}", p.display()))),
    };
    Ok(Flown {
        summary: summary_json,
        log: read(&log_path)?,
        commands: read(&commands_path)?,
        stop: report.stop,
        cut,
        signal,
    })
}

/// What stopped a flight: `SIGINT` for Python's own KeyboardInterrupt,
/// else the exception a signal handler raised.
fn interrupt_name(py: Python<'_>, e: &PyErr) -> String {
    if e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) {
        "SIGINT".into()
    } else {
        e.get_type(py)
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "a signal handler".into())
    }
}

/// `gtt._gtt.fly`: the flight; `gtt.fly` (python/gtt/__init__.py) makes a
/// `Run` of the dictionary and raises for a flight that did not complete.
#[pyfunction]
#[pyo3(signature = (script, plant=None, seed=None, out=None, force=false, law=None))]
pub fn fly<'py>(
    py: Python<'py>,
    script: &Script,
    plant: Option<&str>,
    seed: Option<u64>,
    out: Option<PathBuf>,
    force: bool,
    law: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut s = script.scenario.clone();
    if let Some(seed) = seed {
        s.seed = seed;
    }
    let entry = plant_entry(py, script, plant)?;
    let law = Law::new(law, s.guidance.bank_limit_deg.to_radians())?;
    if !entry.turbulence && s.wind.turbulence.is_some() {
        let msg = format!(
            "wind.turbulence applies to the jsbsim plant only; the {} plant ignores it",
            entry.name
        );
        PyErr::warn(
            py,
            &py.get_type::<pyo3::exceptions::PyUserWarning>(),
            &std::ffi::CString::new(msg).unwrap_or_default(),
            1,
        )?;
    }
    // Without `out`, a temporary folder removed when the flight is read.
    let (folder, _temp) = match &out {
        Some(o) => (o.clone(), None),
        None => {
            let t = tempfile::tempdir()
                .map_err(|e| PyOSError::new_err(format!("a temporary run folder: {e}")))?;
            (t.path().to_path_buf(), Some(t))
        }
    };
    let dir = open_dir(py, script, &folder, force)?;
    let mut plant = start(py, script, &s, entry)?;
    let flown = fly_into(py, script, &s, plant.as_mut(), &dir, law.flown)?;
    let d = PyDict::new(py);
    d.set_item("summary", flown.summary)?;
    d.set_item("log", PyBytes::new(py, &flown.log))?;
    d.set_item("commands", PyBytes::new(py, &flown.commands))?;
    d.set_item("out", out.map(|_| dir.path().to_path_buf()))?;
    d.set_item("cut", flown.cut)?;
    let (stop, t_s, message) = match &flown.stop {
        Stop::Completed => ("completed", s.duration_s, String::new()),
        Stop::Interrupted { t_s } => ("interrupted", *t_s, String::new()),
        Stop::Failed { t_s, error } => ("failed", *t_s, gtt_sim::located::chain(error)),
    };
    d.set_item("stop", stop)?;
    d.set_item("t_s", t_s)?;
    d.set_item("message", message)?;
    d.set_item("signal", flown.signal.map(|e| e.into_value(py)))?;
    // The Python law's own exception, for `raise FlightError(…) from it`.
    let law_failed = matches!(
        &flown.stop,
        Stop::Failed {
            error: RunFailure::Law(_),
            ..
        }
    );
    let raised = law.raised.and_then(|r| r.borrow_mut().take());
    d.set_item(
        "raised",
        raised.filter(|_| law_failed).map(|e| e.into_value(py)),
    )?;
    Ok(d)
}
