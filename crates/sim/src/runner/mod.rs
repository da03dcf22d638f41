//! The closed loop: the only place where the law and the plant meet.
//!
//! Time runs on the plant's step grid ([`clock`]). The loop is a scheduler
//! over stages that own their state, each at its own rate, in the spirit of
//! JSBSim's `FGFDMExec::Run` over its models: each stage reads views of
//! the others' outputs and writes only its own ([`stage`], [`board`]);
//! [`wiring`] builds them in order and hands each its inputs, at every
//! tick, in one function. The observers (the summary's statistics, the
//! camera's frames, the log) read the whole board and never write it; the
//! continuous parts (the target's motion and the plant) advance between
//! events. A costly plant does no work it need not; a plant advanced in two
//! calls flies as if in one, so the observers' ticks change nothing.
//!
//! Adding a stage: its file in [`stages`] (its state, its input and output
//! types, its step), its output on the [`board`], and its lines in
//! [`wiring`] (built, handed its inputs, asked for its next tick).

pub mod board;
pub mod clock;
pub mod failure;
pub mod law;
mod queue;
pub mod stage;
pub mod stages;
pub mod wiring;
pub mod yardstick;

use std::sync::atomic::AtomicBool;

use gtt_guidance::MovingPathLaw;

pub use failure::{RunFailure, SetupError, Stop};
pub use law::{FlownLaw, LawCommand, LawFailure};

use crate::aircraft::plant::Plant;
use crate::link::read_latency_trace;
use crate::records::log::{LogRow, LogSink};
use crate::records::summary::Summary;
use crate::scenario::Scenario;
use crate::world::target;
use clock::Clock;
use wiring::Schedule;

/// A finished (or stopped) run.
#[derive(Debug)]
pub struct RunReport {
    /// Figures of what was simulated; `complete` is false if it stopped
    /// early.
    pub summary: Summary,
    /// How it ended.
    pub stop: Stop,
    /// Log rows written.
    pub rows: usize,
    /// The surfaces' envelope at every plant step, for the surfaces
    /// figure (`surfaces.csv`; empty for a plant without surfaces).
    pub envelope: crate::records::envelope::SurfaceEnvelope,
}

/// Options of a run.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Raised (e.g. by Ctrl-C) to stop the run at the next event.
    pub interrupt: Option<&'a AtomicBool>,
    /// Called at every event with the simulation time.
    pub progress: Option<&'a mut dyn FnMut(f64)>,
    /// Where every change of the references given to the plant goes
    /// (`commands.csv`).
    pub commands: Option<&'a mut dyn crate::records::log::CommandSink>,
    /// Sensors (or any passive observers) added to the loop by the caller:
    /// each samples the board at its own ticks after the built-in
    /// observers, owns its state, never writes the board, and reports its
    /// figures in the summary's `sensors` (see [`stage::Observer`]). A
    /// flight with them flies exactly as without.
    pub sensors: Vec<Box<dyn stage::Observer + 'a>>,
    /// A law flown in place of the script's (a Python law, say): at the
    /// same instants, on the same inputs, on the ground or onboard as the
    /// script's `placement` says. Its error, or a command that is not a
    /// number in range, stops the run ([`LawFailure`]).
    pub law: Option<Box<dyn FlownLaw + 'a>>,
}

/// Checks that `rate_hz` divides the plant's step rate.
fn check_rate(clock: &Clock, field: &'static str, rate_hz: f64) -> Result<(), SetupError> {
    if clock.steps_per(rate_hz).is_some() {
        return Ok(());
    }
    let plant_hz = 1.0 / clock.dt_s();
    let allowed: Vec<String> = (1..=12)
        .filter_map(|n| {
            let r = plant_hz / f64::from(n);
            (clock.steps_per(r).is_some()).then(|| format!("{}", (r * 1000.0).round() / 1000.0))
        })
        .collect();
    Err(SetupError::Rate {
        field,
        rate_hz,
        message: format!(
            "must divide the plant's {} Hz step rate (one sample every whole number of steps): {} Hz, …",
            (plant_hz * 1000.0).round() / 1000.0,
            allowed.join(", ")
        ),
    })
}

/// Reads and checks everything a run reads besides the plant (the track
/// and latency files, the law's and the yardstick's parameters), so that
/// a bad input is refused before a plant starts or a file is written.
pub fn preflight(s: &Scenario) -> Result<(), SetupError> {
    MovingPathLaw::new(s.yardstick_params())?;
    if let Some(path) = s.link.latency_csv.as_deref() {
        read_latency_trace(path)?;
    }
    target::build(&s.target)?;
    if s.guidance.factory().flown(&s.guidance).is_none() {
        s.guidance.factory().build(&s.guidance)?;
    }
    Ok(())
}

/// Runs a scenario on a plant, writing rows to `log`.
///
/// Setup problems (bad law parameters, unreadable track or latency files,
/// rates that do not fit the plant's step) are errors; everything after
/// that — completion, interruption, plant failure — is a [`RunReport`]
/// whose summary covers what was simulated.
pub fn run<'a>(
    s: &Scenario,
    plant: &'a mut dyn Plant,
    log: &'a mut dyn LogSink,
    opts: RunOptions<'a>,
) -> Result<RunReport, SetupError> {
    let clock = Clock::new(plant.step_s());
    check_rate(&clock, "log_rate_hz", s.log_rate_hz)?;
    check_rate(&clock, "metrics.rate_hz", s.metrics.rate_hz)?;
    if let Some(c) = &s.camera {
        check_rate(&clock, "camera.frame_rate_hz", c.frame_rate_hz)?;
    }
    check_rate(
        &clock,
        "onboard.rate_hz",
        s.vehicle().adaptor.onboard.rate_hz,
    )?;
    let mut opts = opts;
    // Reborrowed for the schedule's lifetime, which ends before the rows
    // are read off the counting sink.
    let commands = opts
        .commands
        .take()
        .map(|c| -> &mut dyn crate::records::log::CommandSink { c });
    let plant: &mut dyn Plant = plant;
    let mut log = Counted { sink: log, rows: 0 };
    let (stop, summary, envelope) = {
        // The caller's law, else the script's own if it is not a pure
        // law (`law = "external"`), flies in place of a built-in one.
        let law = opts
            .law
            .take()
            .or_else(|| s.guidance.factory().flown(&s.guidance));
        let mut schedule = Schedule::build(s, clock, plant, commands, &mut log, opts.sensors, law)?;
        let (stop, end) = schedule.fly(clock.tick_at(s.duration_s), opts.interrupt, opts.progress);
        let stop = match (stop, schedule.flush()) {
            (Stop::Completed, Err(e)) => Stop::Failed {
                t_s: clock.time(end),
                error: e.into(),
            },
            (stop, _) => stop,
        };
        let summary = schedule.summary(s, clock.time(end), &stop);
        (stop, summary, schedule.envelope())
    };
    Ok(RunReport {
        summary,
        stop,
        rows: log.rows,
        envelope,
    })
}

/// The log sink, counting the rows it is given.
struct Counted<'a> {
    sink: &'a mut dyn LogSink,
    rows: usize,
}

impl LogSink for Counted<'_> {
    fn record(&mut self, row: &LogRow) -> std::io::Result<()> {
        self.sink.record(row)?;
        self.rows += 1;
        Ok(())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.sink.flush()
    }
}
