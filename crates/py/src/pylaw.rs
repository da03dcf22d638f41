//! A law written in Python, flown in place of the script's through the
//! runner's seam (`gtt_sim::runner::FlownLaw`, crates/sim/src/runner/law.rs):
//! called where the built-in law would be, at the same instants, with the
//! same input (a [`LawInput`]); what it returns is checked there
//! (`check_command`), and its exception stops the flight with the Python
//! traceback, the log and summary kept.

use std::cell::RefCell;
use std::rc::Rc;

use gtt_guidance::law::STANDARD_GRAVITY_MPS2;
use gtt_guidance::{Guards, TrackingInput, TurnCommand};
use gtt_sim::runner::{FlownLaw, LawCommand};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// What a law receives at one evaluation: the simulation time and the
/// state every built-in law reads, named as `gtt.laws.STATE_FIELDS` (SI
/// units, radians, north–east from the origin).
#[pyclass(module = "gtt", frozen, get_all)]
pub struct LawInput {
    /// Simulation time of the evaluation, s.
    t_s: f64,
    /// The aircraft's north position, m.
    x_m: f64,
    /// Its east position, m.
    y_m: f64,
    /// Its course over ground, rad.
    course_rad: f64,
    /// Its true airspeed, m/s.
    airspeed_mps: f64,
    /// Wind toward north, m/s (the estimate the law is given).
    wind_n_mps: f64,
    /// Wind toward east, m/s.
    wind_e_mps: f64,
    /// The target's north position, m (the estimate).
    target_n_m: f64,
    /// Its east position, m.
    target_e_m: f64,
    /// Its north velocity, m/s.
    target_vn_mps: f64,
    /// Its east velocity, m/s.
    target_ve_mps: f64,
    /// Its speed rate, m/s².
    target_accel_mps2: f64,
    /// Its course rate, rad/s.
    target_course_rate_rps: f64,
}

impl LawInput {
    fn new(t_s: f64, i: &TrackingInput) -> Self {
        Self {
            t_s,
            x_m: i.uav_n_m,
            y_m: i.uav_e_m,
            course_rad: i.course_rad,
            airspeed_mps: i.airspeed_mps,
            wind_n_mps: i.wind_n_mps,
            wind_e_mps: i.wind_e_mps,
            target_n_m: i.target.n_m,
            target_e_m: i.target.e_m,
            target_vn_mps: i.target.vn_mps,
            target_ve_mps: i.target.ve_mps,
            target_accel_mps2: i.target.speed_rate_mps2,
            target_course_rate_rps: i.target.course_rate_rps,
        }
    }
}

#[pymethods]
impl LawInput {
    /// The state fields as a dict (as `gtt.laws.evaluate` takes them),
    /// without `t_s`.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        for (k, v) in [
            ("x_m", self.x_m),
            ("y_m", self.y_m),
            ("course_rad", self.course_rad),
            ("airspeed_mps", self.airspeed_mps),
            ("wind_n_mps", self.wind_n_mps),
            ("wind_e_mps", self.wind_e_mps),
            ("target_n_m", self.target_n_m),
            ("target_e_m", self.target_e_m),
            ("target_vn_mps", self.target_vn_mps),
            ("target_ve_mps", self.target_ve_mps),
            ("target_accel_mps2", self.target_accel_mps2),
            ("target_course_rate_rps", self.target_course_rate_rps),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "LawInput(t_s={:?}, x_m={:?}, y_m={:?}, course_rad={:?}, airspeed_mps={:?}, …)",
            self.t_s, self.x_m, self.y_m, self.course_rad, self.airspeed_mps
        )
    }
}

/// The Python callable, with what it raised (kept for the caller to chain
/// to the `FlightError`).
pub(crate) struct PyLaw<'py> {
    law: Bound<'py, PyAny>,
    name: String,
    bank_limit_rad: f64,
    pub(crate) raised: Rc<RefCell<Option<PyErr>>>,
}

impl<'py> PyLaw<'py> {
    /// `law`, whose commands are held to `bank_limit_rad`.
    pub(crate) fn new(law: Bound<'py, PyAny>, bank_limit_rad: f64) -> PyResult<Self> {
        if !law.is_callable() {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "law: {} is not callable (a function of a gtt.LawInput returning a gtt.Command)",
                law.repr()?
            )));
        }
        let name = law
            .getattr("__qualname__")
            .or_else(|_| law.getattr("__name__"))
            .and_then(|n| n.extract::<String>())
            .or_else(|_| law.get_type().name().map(|n| n.to_string()))?;
        Ok(Self {
            law,
            name,
            bank_limit_rad,
            raised: Rc::new(RefCell::new(None)),
        })
    }

    /// The exception as Python prints it, traceback included.
    fn traceback(&self, e: &PyErr) -> String {
        let py = self.law.py();
        py.import("traceback")
            .and_then(|tb| {
                tb.call_method1(
                    "format_exception",
                    (e.get_type(py), e.value(py), e.traceback(py)),
                )
            })
            .and_then(|lines| lines.extract::<Vec<String>>())
            .map(|lines| lines.concat().trim_end().to_owned())
            .unwrap_or_else(|_| e.to_string())
    }

    /// A number the law returned as `what`.
    fn number(what: &str, v: &Bound<'_, PyAny>) -> Result<f64, String> {
        v.extract::<f64>().map_err(|_| {
            format!(
                "returned {what} = {}: not a number",
                v.repr().map(|r| r.to_string()).unwrap_or_default()
            )
        })
    }

    /// The command from what the law returned: a `gtt.Command` (or any
    /// object with its fields), or a `(bank_cmd_rad, airspeed_mps)` pair.
    fn command_of(&self, out: &Bound<'py, PyAny>, airspeed_mps: f64) -> Result<LawCommand, String> {
        let field = |name: &str| -> Result<Option<f64>, String> {
            match out.getattr(name) {
                Ok(v) if v.is_none() => Ok(None),
                Ok(v) => Self::number(name, &v).map(Some),
                Err(_) => Ok(None),
            }
        };
        let (bank, airspeed, psidot, saturated) = if out.hasattr("bank_cmd_rad").unwrap_or(false) {
            let saturated = out
                .getattr("bank_saturated")
                .ok()
                .filter(|v| !v.is_none())
                .map(|v| v.is_truthy().unwrap_or(false));
            let bank =
                field("bank_cmd_rad")?.ok_or("returned bank_cmd_rad = None: not a number")?;
            (
                bank,
                field("airspeed_mps")?,
                field("psidot_cmd_rps")?,
                saturated,
            )
        } else if let Ok(pair) = out.cast::<PyTuple>()
            && pair.len() == 2
        {
            let item = |i: usize| pair.get_item(i).map_err(|e| e.to_string());
            let airspeed = item(1)?;
            let airspeed = (!airspeed.is_none())
                .then(|| Self::number("airspeed_mps", &airspeed))
                .transpose()?;
            (
                Self::number("bank_cmd_rad", &item(0)?)?,
                airspeed,
                None,
                None,
            )
        } else {
            return Err(format!(
                "returned {}: expected a gtt.Command or a (bank_cmd_rad, airspeed_mps) pair",
                out.repr().map(|r| r.to_string()).unwrap_or_default()
            ));
        };
        Ok(LawCommand {
            turn: TurnCommand {
                // The coordinated turn's rate at this bank, unless given.
                psidot_cmd_rps: psidot
                    .unwrap_or_else(|| STANDARD_GRAVITY_MPS2 * bank.tan() / airspeed_mps),
                bank_cmd_rad: bank,
                bank_saturated: saturated.unwrap_or(bank.abs() >= self.bank_limit_rad),
                guards: Guards::default(),
            },
            airspeed_mps: airspeed,
        })
    }
}

impl FlownLaw for PyLaw<'_> {
    fn name(&self) -> &str {
        &self.name
    }

    fn command(&mut self, t_s: f64, input: &TrackingInput) -> Result<LawCommand, String> {
        let out = self.law.call1((LawInput::new(t_s, input),)).map_err(|e| {
            let text = self.traceback(&e);
            *self.raised.borrow_mut() = Some(e);
            text
        })?;
        self.command_of(&out, input.airspeed_mps)
    }
}
