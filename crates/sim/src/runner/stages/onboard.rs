//! The onboard computer of a Piccolo-like autopilot, at its own rate (and
//! whenever a command arrives): applies the ground's commands, runs the
//! watchdog (hold the last command, then the lost-comm loiter, then
//! recovery), estimates the wind, and sets the inner loop's references.
//!
//! With `[guidance] placement = "onboard"` the law runs here instead, at
//! the onboard rate on the aircraft's own state, on the latest target
//! estimate from the ground dead-reckoned to the instant; the watchdog
//! then judges the age of the target data.

use gtt_guidance::{OrbitFollower, OrbitParams, TargetKinematics, TrackingLaw};

use crate::aircraft::plant::{AutopilotCommand, PlantState};
use crate::aircraft::watchdog::{Watchdog, WatchdogState};
use crate::ground::commitment::TurnCommitment;
use crate::runner::board::{CommandPacket, OnboardOut};
use crate::runner::clock::{Clock, Tick, Timer};
use crate::runner::failure::RunFailure;
use crate::runner::law::{LawCommand, SharedLaw, StationLaw};
use crate::runner::stage::Stage;
use crate::scenario::{LostCommMode, Placement, Scenario, WindEstimatorKind};
use crate::world::target::dead_reckon;
use crate::world::wind::WindNed;

/// The onboard computer.
pub struct Onboard<'a> {
    clock: Clock,
    tick: Timer,
    watchdog: Watchdog,
    loiter: OrbitFollower,
    loiter_centre: TargetKinematics,
    /// What the inner loop flies without the ground: the script's airspeed
    /// and altitude, wings level.
    nominal: AutopilotCommand,
    /// The ground's command in force.
    applied: AutopilotCommand,
    last_applied_seq: u64,
    loiter_bank_rad: f64,
    wind_tau_s: f64,
    wind_truth: bool,
    wind_est: Option<[f64; 2]>,
    last_run_s: f64,
    /// The law, when it runs onboard or flies the predicted-target
    /// fallback, with its turn-direction commitment.
    law: Option<(StationLaw<'a>, Option<TurnCommitment>)>,
    /// Whether the law runs here (`placement = "onboard"`) rather than on
    /// the ground.
    law_onboard: bool,
    /// `predicted-target` lost-comm: how long the target is dead-reckoned
    /// after its last estimate, s.
    fallback_horizon_s: Option<f64>,
}

/// What the onboard computer reads.
pub struct OnboardInput<'a> {
    /// Commands delivered this tick.
    pub commands: &'a [CommandPacket],
    /// The aircraft's state (its own sensors).
    pub aircraft: &'a PlantState,
    /// The true wind (for `wind_estimator = "truth"`).
    pub wind: &'a WindNed,
}

impl<'a> Onboard<'a> {
    /// What the inner loop flies before the ground is heard, and without
    /// it: wings level at the script's airspeed and altitude.
    pub fn nominal(s: &Scenario) -> AutopilotCommand {
        AutopilotCommand {
            bank_rad: 0.0,
            airspeed_mps: s.aircraft.airspeed_mps,
            altitude_m: s.aircraft.altitude_m,
        }
    }

    /// The onboard computer of `s`'s aircraft (its adaptor's rate and wind
    /// estimator), with the script's watchdog and lost-comm loiter, and
    /// its first output: the script's nominal references, and the wind
    /// estimated from `start` (the aircraft's state at launch) so that the
    /// first telemetry already carries it. `flown`, when given, is
    /// evaluated in place of the script's law.
    pub(crate) fn for_scenario(
        s: &Scenario,
        clock: Clock,
        start: &OnboardInput<'_>,
        flown: Option<SharedLaw<'a>>,
    ) -> Result<(Self, OnboardOut), gtt_guidance::GuidanceError> {
        let adaptor = &s.vehicle().adaptor.onboard;
        let lc = &s.link.lost_comm;
        // The loiter joins its circle turning the way it goes (a lost link
        // found the aircraft heading away from the point: the turn is not
        // left to which way is shorter by a few degrees):
        // crates/sim/tests/lost_comm_entry.rs.
        let loiter = OrbitFollower::new(OrbitParams {
            bank_limit_rad: s.guidance.bank_limit_deg.to_radians(),
            join_in_direction: true,
            ..OrbitParams::new(lc.radius_m, lc.direction)
        })?;
        let nominal = Self::nominal(s);
        let law_onboard = s.guidance.placement == Placement::Onboard;
        let fallback_horizon_s = (lc.mode == LostCommMode::PredictedTarget).then_some(lc.horizon_s);
        let law = if law_onboard || fallback_horizon_s.is_some() {
            let commitment = s
                .guidance
                .turn_commitment
                .then(|| s.yardstick().map(TurnCommitment::new))
                .transpose()?;
            let law = match flown {
                Some(f) => StationLaw::Flown(f, s.guidance.bank_limit_deg.to_radians()),
                None => StationLaw::Builtin(s.guidance.factory().build(&s.guidance)?),
            };
            Some((law, commitment))
        } else {
            None
        };
        let mut onboard = Self {
            clock,
            tick: Timer::at_rate(clock, adaptor.rate_hz),
            watchdog: Watchdog::new(1.0 / s.link.rate_hz, s.link.hold_s, s.link.recovery_packets),
            loiter,
            loiter_centre: TargetKinematics {
                n_m: lc.north_m,
                e_m: lc.east_m,
                ..Default::default()
            },
            nominal,
            applied: nominal,
            last_applied_seq: 0,
            loiter_bank_rad: 0.0,
            wind_tau_s: adaptor.wind_estimate_tau_s,
            wind_truth: s.aircraft.wind_estimator == WindEstimatorKind::Truth,
            wind_est: None,
            last_run_s: 0.0,
            law,
            law_onboard,
            fallback_horizon_s,
        };
        let mut out = OnboardOut::new(nominal);
        out.wind_est_ne_mps = onboard.estimate_wind(start);
        Ok((onboard, out))
    }

    /// Applies the commands that arrived (the newest wins).
    fn receive(&mut self, t: f64, commands: &[CommandPacket], out: &mut OnboardOut) {
        for pkt in commands {
            self.watchdog.on_packet(t);
            out.uplink_latency_s = Some(t - pkt.sent_s);
            if pkt.seq > self.last_applied_seq {
                self.last_applied_seq = pkt.seq;
                out.applied_latency_s = Some(t - pkt.telemetry_sample_s);
                if let Some(k) = pkt.target {
                    out.target_cue = Some((pkt.sent_s, k));
                }
                if !self.law_onboard {
                    self.applied.bank_rad = pkt.cmd.bank_cmd_rad;
                    if let Some(v) = pkt.airspeed_mps {
                        self.applied.airspeed_mps = v;
                    }
                    out.applied_saturated = pkt.cmd.bank_saturated;
                }
            }
        }
    }

    /// Ground velocity minus the air data's air velocity, low-passed (or
    /// the truth, if the script asks).
    fn estimate_wind(&mut self, input: &OnboardInput<'_>) -> [f64; 2] {
        if self.wind_truth {
            return [input.wind[0], input.wind[1]];
        }
        let a = input.aircraft;
        let g = a.ground_velocity_ne_mps();
        let raw = [
            g[0] - a.air_velocity_ne_mps[0],
            g[1] - a.air_velocity_ne_mps[1],
        ];
        let k = 1.0 - (-self.tick.period_s() / self.wind_tau_s).exp();
        let est = match self.wind_est {
            None => raw,
            Some(e) => [e[0] + k * (raw[0] - e[0]), e[1] + k * (raw[1] - e[1])],
        };
        self.wind_est = Some(est);
        est
    }

    /// The law here, on the aircraft's state now and the target
    /// dead-reckoned to now (none if the target is older than `horizon_s`
    /// or there is none): its command, counted in the onboard books. A
    /// law that is not built in may stop the flight here.
    fn law_command(
        &mut self,
        t: f64,
        horizon_s: f64,
        aircraft: &PlantState,
        out: &mut OnboardOut,
    ) -> Result<Option<LawCommand>, RunFailure> {
        let (Some((law, commitment)), Some((t0, k))) = (&mut self.law, out.target_cue) else {
            return Ok(None);
        };
        if t - t0 > horizon_s {
            return Ok(None);
        }
        let input = aircraft.tracking_input(out.wind_est_ne_mps, dead_reckon(&k, t - t0));
        let result = law.command(t, commitment.as_mut(), &input)?;
        out.law.count(t, result.map(|c| c.turn));
        Ok(result.ok())
    }

    fn loiter_bank(&self, aircraft: &PlantState, wind_est_ne_mps: [f64; 2]) -> Option<f64> {
        let input = aircraft.tracking_input(wind_est_ne_mps, self.loiter_centre);
        self.loiter.command(&input).ok().map(|c| c.bank_cmd_rad)
    }

    /// The watchdog judged at `t`, the time since the last run booked to
    /// the state then in force.
    fn judge_link(&mut self, t: f64, out: &mut OnboardOut) -> WatchdogState {
        book_time(out, t - self.last_run_s);
        self.last_run_s = t;
        let before = out.watchdog;
        let state = self.watchdog.update(t);
        if state == WatchdogState::LostComm && before != WatchdogState::LostComm {
            out.lost_comm_entries += 1;
        }
        out.watchdog = state;
        state
    }

    /// The periodic work: the wind estimate, then the law onboard while
    /// the ground is heard, or the lost-comm bank (the predicted target
    /// while it is young enough, else the fixed point's loiter, at the
    /// script's airspeed).
    fn periodic(
        &mut self,
        t: f64,
        state: WatchdogState,
        input: &OnboardInput<'_>,
        out: &mut OnboardOut,
    ) -> Result<(), RunFailure> {
        out.wind_est_ne_mps = self.estimate_wind(input);
        if state.follows_ground() {
            if self.law_onboard
                && let Some(c) = self.law_command(t, f64::INFINITY, input.aircraft, out)?
            {
                self.applied.bank_rad = c.turn.bank_cmd_rad;
                if let Some(v) = c.airspeed_mps {
                    self.applied.airspeed_mps = v;
                }
                out.applied_saturated = c.turn.bank_saturated;
            }
        } else {
            let predicted = match self.fallback_horizon_s {
                Some(h) => self.law_command(t, h, input.aircraft, out)?,
                None => None,
            }
            .map(|c| c.turn.bank_cmd_rad);
            if let Some(bank) =
                predicted.or_else(|| self.loiter_bank(input.aircraft, out.wind_est_ne_mps))
            {
                self.loiter_bank_rad = bank;
            }
        }
        Ok(())
    }
}

/// `span_s` booked to the watchdog state in force.
fn book_time(out: &mut OnboardOut, span_s: f64) {
    match out.watchdog {
        WatchdogState::Hold => out.hold_s += span_s,
        WatchdogState::LostComm => out.lost_comm_s += span_s,
        WatchdogState::Recovering => out.recovering_s += span_s,
        WatchdogState::Normal => {}
    }
}

impl Stage for Onboard<'_> {
    type Input<'a> = OnboardInput<'a>;
    type Output = OnboardOut;

    fn due(&self, now: Tick, input: &OnboardInput<'_>) -> bool {
        self.tick.due(now) || !input.commands.is_empty()
    }

    fn step(
        &mut self,
        now: Tick,
        input: &OnboardInput<'_>,
        out: &mut OnboardOut,
    ) -> Result<(), RunFailure> {
        let t = self.clock.time(now);
        self.receive(t, input.commands, out);
        let state = self.judge_link(t, out);
        if self.tick.due(now) {
            self.tick.fire();
            self.periodic(t, state, input, out)?;
        }
        out.reference = if state.follows_ground() {
            self.applied
        } else {
            AutopilotCommand {
                bank_rad: self.loiter_bank_rad,
                ..self.nominal
            }
        };
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        self.tick.next_after(now)
    }

    /// The time since the last run goes to the state then in force.
    fn finish(&mut self, end: Tick, out: &mut OnboardOut) {
        book_time(out, (self.clock.time(end) - self.last_run_s).max(0.0));
    }
}
