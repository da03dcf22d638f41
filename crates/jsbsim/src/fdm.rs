//! One JSBSim flight dynamics model: created with its paths, a model
//! loaded, initial conditions set, trimmed, stepped, reset, dropped.

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use pyo3::prelude::*;

use crate::error::{BridgeError, from_pyerr};
use crate::runtime::{Runtime, runtime};
use crate::units::Unit;

/// Where JSBSim finds a model and its parts: a root folder and, relative
/// to it, the aircraft, engine and systems folders.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FdmPaths {
    /// The root folder.
    pub root_dir: PathBuf,
    /// Aircraft folder, relative to the root (models in `<it>/<name>/<name>.xml`).
    pub aircraft: PathBuf,
    /// Engine folder, relative to the root.
    pub engine: PathBuf,
    /// Systems folder, relative to the root.
    pub systems: PathBuf,
}

impl FdmPaths {
    /// The standard layout under `root_dir`: `aircraft/`, `engine/`,
    /// `systems/`.
    pub fn standard(root_dir: impl Into<PathBuf>) -> Self {
        Self {
            root_dir: root_dir.into(),
            aircraft: "aircraft".into(),
            engine: "engine".into(),
            systems: "systems".into(),
        }
    }

    /// The model file JSBSim opens for `model`.
    pub fn model_file(&self, model: &str) -> PathBuf {
        self.root_dir
            .join(&self.aircraft)
            .join(model)
            .join(format!("{model}.xml"))
    }
}

/// A property handle: validated against the model's catalog, reading and
/// writing SI units.
///
/// Reads go through the property node (fast: no name lookup), calling
/// the class's `FGPropertyNode.get_double_value` with the node as its
/// argument: the same function as the node's bound method, without the
/// bound method's extra call layer (some 12 % of a read's instructions;
/// the rest is Cython's call protocol, JSBSim's getter and the Python
/// float, which no Python-side batching avoids). Writes go through `FGFDMExec.set_property_value`, which
/// translates JSBSim's C++ exceptions (a failed trim) into Python ones;
/// the node's own `set_double_value` does not, and a C++ exception through
/// it would abort the process.
pub struct Property {
    name: String,
    node: Py<PyAny>,
    get: Py<PyAny>,
    set: Py<PyAny>,
    to_si: f64,
    journal: Journal,
}

/// One thing done to an FDM that changes it, in JSBSim's own units.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum JournalEntry {
    /// `set_property_value(name, value)`.
    Set {
        /// The property.
        name: String,
        /// The value written, in the property's JSBSim unit.
        value: f64,
    },
    /// `run_ic()`.
    RunIc,
    /// `run()`, `steps` times.
    Run {
        /// How many steps.
        steps: u64,
    },
    /// `reset_to_initial_conditions(0)`.
    Reset,
}

/// The record of every write, `run_ic` and step made to an FDM, in order:
/// what a plain jsbsim script needs to fly the same flight, bit for bit.
#[derive(Debug, Clone, Default)]
pub struct Journal(Rc<RefCell<Vec<JournalEntry>>>);

impl Journal {
    fn push(&self, e: JournalEntry) {
        let mut v = self.0.borrow_mut();
        if let (JournalEntry::Run { steps }, Some(JournalEntry::Run { steps: last })) =
            (&e, v.last_mut())
        {
            *last += steps;
            return;
        }
        v.push(e);
    }

    /// The entries so far.
    pub fn entries(&self) -> Vec<JournalEntry> {
        self.0.borrow().clone()
    }

    /// How many entries so far.
    pub fn len(&self) -> usize {
        self.0.borrow().len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.0.borrow().is_empty()
    }

    /// The steps run so far.
    pub fn steps(&self) -> u64 {
        self.0
            .borrow()
            .iter()
            .map(|e| match e {
                JournalEntry::Run { steps } => *steps,
                _ => 0,
            })
            .sum()
    }
}

impl Property {
    /// The JSBSim name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The value, SI.
    pub fn get(&self) -> Result<f64, BridgeError> {
        Python::attach(|py| self.get_with(py))
    }

    /// Sets the value, SI.
    pub fn set(&self, value_si: f64) -> Result<(), BridgeError> {
        Python::attach(|py| self.set_with(py, value_si))
    }

    pub(crate) fn get_with(&self, py: Python<'_>) -> Result<f64, BridgeError> {
        self.get
            .bind(py)
            .call1((self.node.bind(py),))
            .and_then(|v| v.extract::<f64>())
            .map(|v| v * self.to_si)
            .map_err(|e| from_pyerr(py, format!("reading {}", self.name), &e))
    }

    pub(crate) fn set_with(&self, py: Python<'_>, value_si: f64) -> Result<(), BridgeError> {
        let value = value_si / self.to_si;
        self.set
            .bind(py)
            .call1((self.name.as_str(), value))
            .map_err(|e| from_pyerr(py, format!("writing {}", self.name), &e))?;
        self.journal.push(JournalEntry::Set {
            name: self.name.clone(),
            value,
        });
        Ok(())
    }

    /// SI per JSBSim unit of this property.
    pub fn to_si(&self) -> f64 {
        self.to_si
    }
}

/// Reads several properties in one interpreter entry.
pub fn read_all(props: &[&Property], out: &mut [f64]) -> Result<(), BridgeError> {
    Python::attach(|py| {
        for (p, o) in props.iter().zip(out.iter_mut()) {
            *o = p.get_with(py)?;
        }
        Ok(())
    })
}

/// Trim modes (`simulation/do_simple_trim`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrimMode {
    /// Longitudinal only (0).
    Longitudinal,
    /// Full (1).
    Full,
}

impl TrimMode {
    fn code(self) -> f64 {
        match self {
            TrimMode::Longitudinal => 0.0,
            TrimMode::Full => 1.0,
        }
    }

    fn name(self) -> &'static str {
        match self {
            TrimMode::Longitudinal => "longitudinal",
            TrimMode::Full => "full",
        }
    }
}

/// Initial conditions, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialConditions {
    /// Geodetic latitude, rad.
    pub latitude_rad: f64,
    /// Longitude, rad.
    pub longitude_rad: f64,
    /// Terrain elevation above sea level, m.
    pub terrain_elevation_m: f64,
    /// Altitude above sea level, m.
    pub altitude_msl_m: f64,
    /// Calibrated airspeed, m/s.
    pub calibrated_airspeed_mps: f64,
    /// True heading, rad.
    pub heading_rad: f64,
}

/// A JSBSim flight dynamics model.
pub struct Fdm {
    exec: Py<PyAny>,
    run: Py<PyAny>,
    paths: FdmPaths,
    model: Option<String>,
    catalog: BTreeSet<String>,
    runtime: &'static Runtime,
    journal: Journal,
}

impl Fdm {
    /// Creates an FDM with `paths` (starting the embedded interpreter if
    /// needed).
    pub fn new(paths: FdmPaths) -> Result<Self, BridgeError> {
        let runtime = runtime()?;
        Python::attach(|py| {
            let exec = runtime
                .bridge(py)
                .call_method1(
                    "make_fdm",
                    (
                        paths.root_dir.to_string_lossy().as_ref(),
                        paths.aircraft.to_string_lossy().as_ref(),
                        paths.engine.to_string_lossy().as_ref(),
                        paths.systems.to_string_lossy().as_ref(),
                    ),
                )
                .map_err(|e| {
                    from_pyerr(
                        py,
                        format!("creating an FDM rooted at {}", paths.root_dir.display()),
                        &e,
                    )
                })?;
            let run = exec
                .getattr("run")
                .map_err(|e| from_pyerr(py, "FGFDMExec.run", &e))?;
            Ok(Self {
                exec: exec.unbind(),
                run: run.unbind(),
                paths,
                model: None,
                catalog: BTreeSet::new(),
                runtime,
                journal: Journal::default(),
            })
        })
    }

    /// The FDM's paths.
    pub fn paths(&self) -> &FdmPaths {
        &self.paths
    }

    /// The loaded model's name.
    pub fn model(&self) -> Option<&str> {
        self.model.as_deref()
    }

    /// Loads a model and reads its property catalog.
    pub fn load_model(&mut self, model: &str) -> Result<(), BridgeError> {
        let file = self.paths.model_file(model);
        self.runtime.drain_log();
        if !file.is_file() {
            return Err(BridgeError::ModelNotFound {
                model: model.into(),
                tried: vec![file],
                log: Vec::new(),
            });
        }
        let ok = Python::attach(|py| {
            self.exec
                .bind(py)
                .call_method1("load_model", (model,))
                .and_then(|r| r.is_truthy())
                .map_err(|e| from_pyerr(py, format!("loading model {model}"), &e))
        })?;
        if !ok {
            return Err(BridgeError::ModelInvalid {
                model: model.into(),
                path: file,
                log: self.runtime.drain_log(),
            });
        }
        self.catalog = Python::attach(|py| {
            self.runtime
                .bridge(py)
                .call_method1("catalog", (self.exec.bind(py),))
                .and_then(|c| c.extract::<Vec<String>>())
                .map_err(|e| from_pyerr(py, "reading the property catalog", &e))
        })?
        .into_iter()
        .collect();
        self.model = Some(model.into());
        Ok(())
    }

    /// Whether the loaded model has `name`.
    pub fn has_property(&self, name: &str) -> bool {
        self.catalog.contains(name)
    }

    /// A handle on `name`, which must be in the model's catalog.
    pub fn property(&self, name: &str) -> Result<Property, BridgeError> {
        let model = self.model.clone().ok_or(BridgeError::NoModel)?;
        if !self.catalog.contains(name) {
            let mut near: Vec<(usize, &String)> = self
                .catalog
                .iter()
                .map(|c| (strsim::levenshtein(name, c), c))
                .collect();
            near.sort();
            return Err(BridgeError::UnknownProperty {
                name: name.into(),
                model,
                suggestions: near.into_iter().take(3).map(|(_, c)| c.clone()).collect(),
            });
        }
        Python::attach(|py| {
            let node = self
                .exec
                .bind(py)
                .call_method0("get_property_manager")
                .and_then(|pm| pm.call_method1("get_node", (name, false)))
                .map_err(|e| from_pyerr(py, format!("looking up {name}"), &e))?;
            let get = node
                .get_type()
                .getattr("get_double_value")
                .map_err(|e| from_pyerr(py, name.to_owned(), &e))?;
            let set = self
                .exec
                .bind(py)
                .getattr("set_property_value")
                .map_err(|e| from_pyerr(py, name.to_owned(), &e))?;
            Ok(Property {
                name: name.into(),
                node: node.unbind(),
                get: get.unbind(),
                set: set.unbind(),
                to_si: Unit::of(name).to_si(),
                journal: self.journal.clone(),
            })
        })
    }

    /// Sets the initial conditions (before [`run_ic`](Self::run_ic)), in
    /// still air: see [`WindControl`](crate::wind::WindControl) for wind.
    pub fn set_initial(&self, ic: &InitialConditions) -> Result<(), BridgeError> {
        for (name, value) in [
            ("ic/lat-geod-deg", ic.latitude_rad),
            ("ic/long-gc-deg", ic.longitude_rad),
            ("ic/terrain-elevation-ft", ic.terrain_elevation_m),
            ("ic/h-sl-ft", ic.altitude_msl_m),
            ("ic/vc-kts", ic.calibrated_airspeed_mps),
            ("ic/psi-true-deg", ic.heading_rad),
        ] {
            self.property(name)?.set(value)?;
        }
        Ok(())
    }

    /// Applies the initial conditions.
    pub fn run_ic(&self) -> Result<(), BridgeError> {
        self.call0("run_ic")?;
        self.journal.push(JournalEntry::RunIc);
        Ok(())
    }

    /// Everything done to this FDM so far that changed it.
    pub fn journal(&self) -> &Journal {
        &self.journal
    }

    /// Trims; a failed trim is [`BridgeError::TrimFailed`].
    pub fn trim(&self, mode: TrimMode) -> Result<(), BridgeError> {
        let prop = self.property("simulation/do_simple_trim")?;
        self.runtime.drain_log();
        Python::attach(|py| match prop.set_with(py, mode.code()) {
            Ok(()) => Ok(()),
            Err(err) => match err {
                BridgeError::Python { kind, message, .. } if kind == "TrimFailureError" => {
                    Err(BridgeError::TrimFailed {
                        mode: mode.name(),
                        message,
                        log: self.runtime.drain_log(),
                    })
                }
                other => Err(other),
            },
        })
    }

    /// Steps `n` times at the model's rate. Does no Python work beyond
    /// `run()`; JSBSim returning false (it stopped) is an error.
    pub fn step(&self, n: u32) -> Result<(), BridgeError> {
        self.step_sampling(n, &[], &mut Vec::new())
    }

    /// Steps `n` times, reading `sample` after each step and appending
    /// the values (SI, in `sample`'s order) to `out`: `n × sample.len()`
    /// values on success, all in one interpreter entry.
    pub fn step_sampling(
        &self,
        n: u32,
        sample: &[&Property],
        out: &mut Vec<f64>,
    ) -> Result<(), BridgeError> {
        let mut done = 0u64;
        let result = Python::attach(|py| {
            let run = self.run.bind(py);
            for _ in 0..n {
                let more = run
                    .call0()
                    .and_then(|r| r.is_truthy())
                    .map_err(|e| from_pyerr(py, "FGFDMExec.run()", &e))?;
                done += 1;
                for p in sample {
                    out.push(p.get_with(py)?);
                }
                if !more {
                    return Err(BridgeError::Diverged {
                        what: "stopped (run() returned false)".into(),
                        t_s: self.sim_time_with(py),
                        state: String::new(),
                    });
                }
            }
            Ok(())
        });
        if done > 0 {
            self.journal.push(JournalEntry::Run { steps: done });
        }
        result
    }

    /// Simulation time, s.
    pub fn sim_time(&self) -> f64 {
        Python::attach(|py| self.sim_time_with(py))
    }

    fn sim_time_with(&self, py: Python<'_>) -> f64 {
        self.exec
            .bind(py)
            .call_method0("get_sim_time")
            .and_then(|t| t.extract())
            .unwrap_or(f64::NAN)
    }

    /// The integration step, s.
    pub fn dt(&self) -> Result<f64, BridgeError> {
        self.call0("get_delta_t").and_then(|v| {
            Python::attach(|py| {
                v.bind(py)
                    .extract::<f64>()
                    .map_err(|e| from_pyerr(py, "get_delta_t", &e))
            })
        })
    }

    /// Back to the initial conditions.
    pub fn reset(&self) -> Result<(), BridgeError> {
        Python::attach(|py| {
            self.exec
                .bind(py)
                .call_method1("reset_to_initial_conditions", (0,))
                .map(|_| ())
                .map_err(|e| from_pyerr(py, "reset_to_initial_conditions", &e))
        })?;
        self.journal.push(JournalEntry::Reset);
        Ok(())
    }

    /// Checks the state: finite attitude, rates, speed and altitude, and
    /// above the ground. Call it at control or log ticks, not every step.
    pub fn check_health(&self, probe: &HealthProbe) -> Result<(), BridgeError> {
        let mut v = [0.0; 6];
        read_all(&probe.props(), &mut v)?;
        let names = ["h-agl", "vt", "phi", "theta", "psi", "q"];
        let state = || {
            names
                .iter()
                .zip(v)
                .map(|(n, x)| format!("{n} = {x:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        if let Some((n, x)) = names.iter().zip(v).find(|(_, x)| !x.is_finite()) {
            return Err(BridgeError::Diverged {
                what: format!("diverged ({n} = {x})"),
                t_s: self.sim_time(),
                state: state(),
            });
        }
        if v[0] <= 0.0 {
            return Err(BridgeError::Diverged {
                what: "hit the ground".into(),
                t_s: self.sim_time(),
                state: state(),
            });
        }
        Ok(())
    }

    /// Calls a no-argument FGFDMExec method.
    fn call0(&self, method: &str) -> Result<Py<PyAny>, BridgeError> {
        Python::attach(|py| {
            self.exec
                .bind(py)
                .call_method0(method)
                .map(|v| v.unbind())
                .map_err(|e| from_pyerr(py, format!("FGFDMExec.{method}()"), &e))
        })
    }

    /// The underlying Python object, for the benchmark's bare loop.
    #[doc(hidden)]
    pub fn bare_loop(&self, steps: u32) -> Result<bool, BridgeError> {
        Python::attach(|py| {
            self.runtime
                .bridge(py)
                .call_method1("bare_loop", (self.exec.bind(py), steps))
                .and_then(|r| r.is_truthy())
                .map_err(|e| from_pyerr(py, "bare_loop", &e))
        })
    }
}

/// The properties [`Fdm::check_health`] reads, looked up once.
pub struct HealthProbe {
    props: [Property; 6],
}

impl HealthProbe {
    /// Looks up the properties in `fdm`'s model.
    pub fn new(fdm: &Fdm) -> Result<Self, BridgeError> {
        Ok(Self {
            props: [
                fdm.property("position/h-agl-ft")?,
                fdm.property("velocities/vt-fps")?,
                fdm.property("attitude/phi-rad")?,
                fdm.property("attitude/theta-rad")?,
                fdm.property("attitude/psi-rad")?,
                fdm.property("velocities/q-rad_sec")?,
            ],
        })
    }

    fn props(&self) -> [&Property; 6] {
        [
            &self.props[0],
            &self.props[1],
            &self.props[2],
            &self.props[3],
            &self.props[4],
            &self.props[5],
        ]
    }
}

/// Whether `path` looks like a JSBSim root (has an aircraft folder).
pub fn is_root(path: &Path) -> bool {
    path.join("aircraft").is_dir()
}
