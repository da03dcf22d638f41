//! What the two kinematic plants share: the step, the last command, the
//! altitude they hold at its reference (and the ISA ratio of true to
//! calibrated airspeed there), their local frame, the wind of the current
//! interval and the clock. Each plant keeps only its own dynamics.

use super::{AutopilotCommand, Environment, StepSample};
use crate::scenario::Scenario;
use crate::world::geo::LocalFrame;
use crate::world::wind::WindField;

/// Integration step of both kinematic plants, s.
pub(super) const STEP_S: f64 = 0.02;

/// The references, the held altitude, the frame, the wind and the clock.
#[derive(Debug, Clone)]
pub(super) struct Held {
    /// The last command.
    pub(super) cmd: AutopilotCommand,
    /// The held altitude above the origin's ground, m.
    pub(super) alt: f64,
    /// The origin's ground elevation above mean sea level, m.
    ground_elevation_m: f64,
    /// True over calibrated airspeed at the held altitude (ISA).
    pub(super) tas_per_cas: f64,
    pub(super) frame: LocalFrame,
    /// The wind of the current interval, NED, m/s.
    pub(super) wind: [f64; 3],
    /// Time flown, s.
    pub(super) t_s: f64,
}

impl Held {
    /// At the script's initial altitude and airspeed, wings level, in the
    /// script's wind at t = 0.
    pub(super) fn new(s: &Scenario) -> Self {
        let a = &s.aircraft;
        Self {
            cmd: AutopilotCommand {
                bank_rad: 0.0,
                airspeed_mps: a.airspeed_mps,
                altitude_m: a.altitude_m,
            },
            alt: a.altitude_m,
            ground_elevation_m: s.origin.ground_elevation_m,
            tas_per_cas: crate::world::atmosphere::tas_from_cas(
                1.0,
                s.origin.ground_elevation_m + a.altitude_m,
            ),
            frame: s.origin.frame(),
            wind: WindField::new(&s.wind).at(0.0),
            t_s: 0.0,
        }
    }

    /// Takes the references; a new altitude reference is held at once and
    /// its ISA ratio recomputed.
    pub(super) fn command(&mut self, cmd: &AutopilotCommand) {
        self.cmd = *cmd;
        if self.alt.to_bits() != cmd.altitude_m.to_bits() {
            self.alt = cmd.altitude_m;
            self.tas_per_cas =
                crate::world::atmosphere::tas_from_cas(1.0, self.ground_elevation_m + self.alt);
        }
    }

    /// The opening of an interval: its wind.
    pub(super) fn begin(&mut self, env: &Environment) {
        self.wind = env.wind_ned_mps;
    }

    /// The close of one step: the clock moves on and the step's sample
    /// (its bank; no surfaces) is appended.
    pub(super) fn stepped(&mut self, bank_rad: f64, trace: &mut Vec<StepSample>) {
        self.t_s += STEP_S;
        trace.push(StepSample {
            bank_rad,
            surfaces: None,
        });
    }
}
