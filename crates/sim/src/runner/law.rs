//! The law the loop flies: the script's built-in law, or a law the caller
//! brings ([`FlownLaw`]: one written in Python, or a process speaking the
//! external protocol), flown in its place at the same instants on the same
//! inputs, on the ground or onboard as the script's `placement` says.
//!
//! The two fail differently. A built-in law that refuses an input is one
//! of its guards: the last command is kept and the refusal is counted as
//! `law-error` ([`super::board::LawBook::count`]). A law that is not built
//! in is code gtt cannot vouch for, so its error, or a command that is not
//! a number in range, stops the flight ([`LawFailure`], a
//! [`super::RunFailure::Law`]); the log and summary of what was flown are
//! kept as for any failed run (crates/cli/src/fly.rs).

use std::cell::RefCell;
use std::rc::Rc;

use gtt_guidance::{GuidanceError, TrackingInput, TrackingLaw, TurnCommand};

use crate::ground::commitment::{self, TurnCommitment};

/// The airspeeds a law may command, m/s: those a script's
/// `aircraft.airspeed_mps` accepts (crates/sim/src/scenario/validate.rs).
pub const AIRSPEED_RANGE_MPS: (f64, f64) = (5.0, 80.0);

/// What a law that is not built in asks of the inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawCommand {
    /// The turn, as a built-in law gives it: its bank reference must be
    /// within the script's `guidance.bank_limit_deg`.
    pub turn: TurnCommand,
    /// An airspeed reference (calibrated, m/s, within
    /// [`AIRSPEED_RANGE_MPS`]) in place of the script's
    /// `aircraft.airspeed_mps`; `None` keeps the one in force.
    pub airspeed_mps: Option<f64>,
}

/// A law flown in place of the script's.
///
/// `command` takes `&mut self`: a law of the caller's may keep state (an
/// integrator, a process it talks to) and is called in time order. One
/// object serves the whole flight: where the script evaluates the law both
/// on the ground and onboard (`placement = "ground"` with the
/// `predicted-target` lost-comm fallback), both call this one object.
pub trait FlownLaw {
    /// The name errors and the log's readers know it by.
    fn name(&self) -> &str;

    /// The law at `t_s` (simulation time, s) on `input`, exactly what a
    /// built-in law receives there. An `Err` stops the flight with its
    /// text (for a Python law, the traceback).
    fn command(&mut self, t_s: f64, input: &TrackingInput) -> Result<LawCommand, String>;
}

/// A law that stopped the flight: which, when, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the law `{law}` failed at t = {t_s} s: {message}")]
pub struct LawFailure {
    /// The law's name.
    pub law: String,
    /// Simulation time of the evaluation, s.
    pub t_s: f64,
    /// What went wrong: the law's own error text, or why its command was
    /// refused.
    pub message: String,
}

impl LawFailure {
    /// `law` failed at `t_s` with `message`.
    pub fn new(law: impl Into<String>, t_s: f64, message: impl Into<String>) -> Self {
        Self {
            law: law.into(),
            t_s,
            message: message.into(),
        }
    }
}

/// Why `cmd` cannot be flown, if it cannot: a bank reference or course
/// rate that is not finite, a bank beyond `bank_limit_rad`, an airspeed
/// outside [`AIRSPEED_RANGE_MPS`]. The value is printed exactly (Rust's
/// shortest round-trip form), so it can be found in the law's own output.
pub fn check_command(cmd: &LawCommand, bank_limit_rad: f64) -> Result<(), String> {
    let bank = cmd.turn.bank_cmd_rad;
    if !bank.is_finite() || bank.abs() > bank_limit_rad {
        return Err(format!(
            "bank command {bank:?} rad refused: must be a finite number within the bank \
             limit ±{bank_limit_rad:?} rad (guidance.bank_limit_deg = {:?}°)",
            bank_limit_rad.to_degrees()
        ));
    }
    let rate = cmd.turn.psidot_cmd_rps;
    if !rate.is_finite() {
        return Err(format!(
            "course-rate command {rate:?} rad/s refused: must be a finite number"
        ));
    }
    if let Some(v) = cmd.airspeed_mps {
        let (lo, hi) = AIRSPEED_RANGE_MPS;
        if !(lo..=hi).contains(&v) {
            return Err(format!(
                "airspeed command {v:?} m/s refused: must be a finite number in [{lo:?}, {hi:?}] m/s"
            ));
        }
    }
    Ok(())
}

/// A caller's law shared by the stages that evaluate it (one object for
/// the flight: see [`FlownLaw`]).
pub(crate) type SharedLaw<'a> = Rc<RefCell<Box<dyn FlownLaw + 'a>>>;

/// The law a stage evaluates.
pub(crate) enum StationLaw<'a> {
    /// The script's: pure, its refusals are guards.
    Builtin(Box<dyn TrackingLaw>),
    /// The caller's, with the bank limit its commands are held to.
    Flown(SharedLaw<'a>, f64),
}

impl StationLaw<'_> {
    /// The law's answer to `input` at `t_s`, its turn held to
    /// `commitment` where one is kept (as
    /// [`commitment::command`] does for a built-in law). The outer error
    /// stops the flight; the inner is a built-in law's refusal.
    pub(crate) fn command(
        &self,
        t_s: f64,
        commitment: Option<&mut TurnCommitment>,
        input: &TrackingInput,
    ) -> Result<Result<LawCommand, GuidanceError>, LawFailure> {
        match self {
            StationLaw::Builtin(law) => Ok(commitment::command(law.as_ref(), commitment, input)
                .map(|turn| LawCommand {
                    turn,
                    airspeed_mps: None,
                })),
            StationLaw::Flown(law, bank_limit_rad) => {
                let mut law = law.borrow_mut();
                let cmd = law
                    .command(t_s, input)
                    .and_then(|cmd| check_command(&cmd, *bank_limit_rad).map(|()| cmd))
                    .map_err(|m| LawFailure::new(law.name(), t_s, m))?;
                Ok(Ok(LawCommand {
                    turn: match commitment {
                        Some(c) => c.apply(input, cmd.turn),
                        None => cmd.turn,
                    },
                    ..cmd
                }))
            }
        }
    }
}
