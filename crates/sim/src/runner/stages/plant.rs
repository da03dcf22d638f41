//! The plant, between events: the onboard references applied, then the
//! airframe and its inner loop advanced in the wind, and its new state
//! checked against what an aircraft can do.

use crate::aircraft::plant::{AutopilotCommand, Environment, Plant, PlantState, StepSample};
use crate::records::envelope::SurfaceEnvelope;
use crate::records::log::{CommandRow, CommandSink};
use crate::records::surfaces::{SurfaceMeter, SurfaceSummary};
use crate::runner::clock::Tick;
use crate::runner::failure::RunFailure;
use crate::runner::stage::Continuous;
use crate::world::wind::WindNed;

/// How far past its ground speed an aircraft may be found after an
/// advance, m/s: gusts, turbulence and a turn's change of speed stay well
/// inside it; a frame error (a longitude jump, a reset) does not.
pub const ENVELOPE_MARGIN_MPS: f64 = 50.0;

/// Whether the move from `a` to `b` over `span_s` could have been flown,
/// and what was wrong if not.
pub fn plausible_move(a: &PlantState, b: &PlantState, span_s: f64) -> Result<(), String> {
    let moved = (b.n_m - a.n_m).hypot(b.e_m - a.e_m);
    let reach = (a.ground_speed_mps.max(b.ground_speed_mps) + ENVELOPE_MARGIN_MPS) * span_s + 1.0;
    if moved.is_finite() && moved <= reach {
        return Ok(());
    }
    Err(format!(
        "the aircraft's position jumped {moved:.1} m in {span_s:.3} s, from ({:.1}, {:.1}) to \
         ({:.1}, {:.1}) m north and east (lat {:.6}, lon {:.6} to lat {:.6}, lon {:.6} deg), \
         where it could fly at most {reach:.1} m: the state left the plausible envelope, \
         and no figure after this is trustworthy",
        a.n_m, a.e_m, b.n_m, b.e_m, a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg
    ))
}

/// The plant stage: the only holder of the plant, and the only place
/// that sees every one of its steps (so it measures the surfaces).
pub struct PlantStage<'a> {
    plant: &'a mut dyn Plant,
    commands: Option<&'a mut dyn CommandSink>,
    written: Option<AutopilotCommand>,
    dt_s: f64,
    trace: Vec<StepSample>,
    meter: SurfaceMeter,
    envelope: SurfaceEnvelope,
    measured_start: bool,
    start_leg: usize,
}

impl<'a> PlantStage<'a> {
    /// Wraps `plant`, recording into `commands` every change of the
    /// references it is given and measuring its surfaces against
    /// `limits` (and their envelope over `span_s`, the flight's length),
    /// the target starting in leg `start_leg`; gives the plant its first
    /// references, and returns the plant's initial state.
    pub fn new(
        plant: &'a mut dyn Plant,
        commands: Option<&'a mut dyn CommandSink>,
        limits: crate::records::surfaces::Limits,
        span_s: f64,
        start_leg: usize,
        reference: &AutopilotCommand,
    ) -> Result<(Self, PlantState), RunFailure> {
        let dt_s = plant.step_s();
        let mut stage = Self {
            plant,
            commands,
            written: None,
            dt_s,
            trace: Vec::new(),
            meter: SurfaceMeter::new(limits, dt_s),
            envelope: SurfaceEnvelope::new(span_s),
            measured_start: false,
            start_leg,
        };
        stage.apply(0, reference)?;
        let state = stage.plant.state();
        Ok((stage, state))
    }

    /// Gives the plant the onboard references, recording them if they
    /// changed.
    fn apply(&mut self, now: Tick, reference: &AutopilotCommand) -> Result<(), RunFailure> {
        let r = *reference;
        self.plant.command(&r);
        if self.written != Some(r) {
            self.written = Some(r);
            if let Some(c) = self.commands.as_deref_mut() {
                c.record(&CommandRow {
                    t_s: now as f64 * self.dt_s,
                    bank_cmd_rad: r.bank_rad,
                    airspeed_cmd_mps: r.airspeed_mps,
                    altitude_cmd_m: r.altitude_m,
                })?;
            }
        }
        Ok(())
    }

    /// Flushes the command file.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.commands.as_deref_mut().map_or(Ok(()), |c| c.flush())
    }

    /// The plant's name.
    pub fn name(&self) -> &'static str {
        self.plant.name()
    }

    /// Measures the samples of the last advance, which started at tick
    /// `from`, in the target legs `legs` (one per step).
    fn measure(&mut self, from: Tick, legs: &[usize]) {
        for (i, (sample, leg)) in self.trace.iter().zip(legs).enumerate() {
            let t_s = (from + 1 + i as u64) as f64 * self.dt_s;
            self.meter.push(t_s, *leg, sample);
            self.envelope.push(t_s, sample);
        }
    }

    /// The surface figures so far, measured at every plant step.
    pub fn surfaces(&self) -> SurfaceSummary {
        self.meter.summary()
    }

    /// The surfaces' envelope so far, over the same steps.
    pub fn envelope(&self) -> &SurfaceEnvelope {
        &self.envelope
    }
}

/// What the plant reads.
pub struct PlantInput<'a> {
    /// The onboard computer's references.
    pub reference: &'a AutopilotCommand,
    /// The true wind.
    pub wind: &'a WindNed,
    /// The target's leg after each step of this advance (the target
    /// advances first), to split the surface figures by.
    pub step_legs: &'a [usize],
}

impl Continuous for PlantStage<'_> {
    type Input<'a> = PlantInput<'a>;
    type Output = PlantState;

    fn advance(
        &mut self,
        now: Tick,
        steps: u32,
        input: &PlantInput<'_>,
        aircraft: &mut PlantState,
    ) -> Result<(), RunFailure> {
        self.apply(now, input.reference)?;
        let env = Environment {
            wind_ned_mps: *input.wind,
        };
        if !self.measured_start {
            self.measured_start = true;
            let first = StepSample {
                bank_rad: aircraft.bank_rad,
                surfaces: aircraft.surfaces,
            };
            let t_s = now as f64 * self.dt_s;
            self.meter.push(t_s, self.start_leg, &first);
            self.envelope.push(t_s, &first);
        }
        self.trace.clear();
        self.plant.advance(steps, &env, &mut self.trace)?;
        if self.trace.len() != steps as usize {
            return Err(RunFailure::Envelope(format!(
                "the {} plant reported {} step samples for an advance of {steps} steps: \
                 its surface figures would be wrong",
                self.plant.name(),
                self.trace.len()
            )));
        }
        let before = *aircraft;
        *aircraft = self.plant.state();
        let span_s = f64::from(steps) * self.plant.step_s();
        plausible_move(&before, aircraft, span_s).map_err(RunFailure::Envelope)?;
        self.measure(now, input.step_legs);
        Ok(())
    }
}
