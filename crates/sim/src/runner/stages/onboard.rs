//! The onboard computer of a Piccolo-like autopilot, at its own rate (and
//! whenever a command arrives): applies the ground's commands, runs the
//! watchdog (hold the last command, then the lost-comm loiter, then
//! recovery), estimates the wind, and sets the inner loop's references.
//!
//! With `[guidance] placement = "onboard"` the law runs here instead, at
//! the onboard rate on the aircraft's own state, on the latest target
//! estimate from the ground dead-reckoned to the instant; the watchdog
//! then judges the age of the target data.

use gtt_guidance::{
    GuidanceError, MovingPathLaw, OrbitFollower, OrbitParams, TargetKinematics, TrackingLaw,
    TurnCommand,
};

use super::{Bus, RunFailure, Stage, Tick};
use crate::commitment::{self, TurnCommitment};
use crate::plant::AutopilotCommand;
use crate::runner::clock::{Clock, Every};
use crate::scenario::Scenario;
use crate::watchdog::{Watchdog, WatchdogState};

/// The onboard computer.
pub struct Onboard {
    clock: Clock,
    tick: Every,
    period_s: f64,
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
    /// fallback.
    law: Option<Box<dyn TrackingLaw>>,
    /// Whether the law runs here (`placement = "onboard"`) rather than on
    /// the ground.
    law_onboard: bool,
    /// `predicted-target` lost-comm: how long the target is dead-reckoned
    /// after its last estimate, s.
    fallback_horizon_s: Option<f64>,
    /// Turn-direction commitment of the law's commands here.
    commitment: Option<TurnCommitment>,
}

impl Onboard {
    /// An onboard computer at `rate_hz`, flying `nominal` until told
    /// otherwise, with its watchdog, lost-comm loiter and wind estimator.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        clock: Clock,
        rate_hz: f64,
        watchdog: Watchdog,
        loiter: OrbitFollower,
        loiter_centre: TargetKinematics,
        nominal: AutopilotCommand,
        wind_tau_s: f64,
        bus: &mut Bus,
    ) -> Self {
        bus.onboard.reference = nominal;
        let mut onboard = Self {
            clock,
            tick: Every::new(1.0 / rate_hz),
            period_s: 1.0 / rate_hz,
            watchdog,
            loiter,
            loiter_centre,
            nominal,
            applied: nominal,
            last_applied_seq: 0,
            loiter_bank_rad: 0.0,
            wind_tau_s,
            wind_truth: false,
            wind_est: None,
            last_run_s: 0.0,
            law: None,
            law_onboard: false,
            fallback_horizon_s: None,
            commitment: None,
        };
        // The estimator starts from its first measurement, so that the
        // first telemetry already carries it.
        bus.onboard.wind_est_ne_mps = onboard.estimate_wind(bus);
        onboard
    }

    /// The onboard computer of `s`'s aircraft (its adaptor's rate and wind
    /// estimator), with the script's watchdog and lost-comm loiter.
    pub fn for_scenario(s: &Scenario, clock: Clock, bus: &mut Bus) -> Result<Self, GuidanceError> {
        let onboard = &s.vehicle().adaptor.onboard;
        let lc = &s.link.lost_comm;
        let loiter = OrbitFollower::new(OrbitParams {
            bank_limit_rad: s.guidance.bank_limit_deg.to_radians(),
            ..OrbitParams::new(lc.radius_m, lc.direction)
        })?;
        let mut o = Self::new(
            clock,
            onboard.rate_hz,
            Watchdog::new(1.0 / s.link.rate_hz, s.link.hold_s, s.link.recovery_packets),
            loiter,
            TargetKinematics {
                n_m: lc.north_m,
                e_m: lc.east_m,
                ..Default::default()
            },
            bus.onboard.reference,
            onboard.wind_estimate_tau_s,
            bus,
        );
        if s.aircraft.wind_estimator == crate::scenario::WindEstimatorKind::Truth {
            o.wind_truth = true;
            bus.onboard.wind_est_ne_mps = o.estimate_wind(bus);
        }
        o.law_onboard = s.guidance.placement == crate::scenario::Placement::Onboard;
        if lc.mode == crate::scenario::LostCommMode::PredictedTarget {
            o.fallback_horizon_s = Some(lc.horizon_s);
        }
        if o.law_onboard || o.fallback_horizon_s.is_some() {
            o.law = Some(s.guidance.factory().build(&s.guidance)?);
            if s.guidance.turn_commitment {
                o.commitment = Some(TurnCommitment::new(MovingPathLaw::new(
                    crate::runner::metric_params(s),
                )?));
            }
        }
        Ok(o)
    }

    /// Applies the commands that arrived (the newest wins).
    fn receive(&mut self, t: f64, bus: &mut Bus) {
        for pkt in bus.onboard_inbox.drain(..) {
            self.watchdog.on_packet(t);
            bus.onboard.uplink_latency_s = Some(t - pkt.sent_s);
            if pkt.seq > self.last_applied_seq {
                self.last_applied_seq = pkt.seq;
                bus.onboard.applied_latency_s = Some(t - pkt.telemetry_sample_s);
                if let Some(k) = pkt.target {
                    bus.onboard.target_cue = Some((pkt.sent_s, k));
                }
                if !self.law_onboard {
                    self.applied.bank_rad = pkt.cmd.bank_cmd_rad;
                    bus.onboard.applied_saturated = pkt.cmd.bank_saturated;
                }
            }
        }
    }

    /// Ground velocity minus the air data's air velocity, low-passed (or
    /// the truth, if the script asks).
    fn estimate_wind(&mut self, bus: &Bus) -> [f64; 2] {
        if self.wind_truth {
            return [bus.wind[0], bus.wind[1]];
        }
        let a = &bus.aircraft;
        let g = a.ground_velocity_ne_mps();
        let raw = [
            g[0] - a.air_velocity_ne_mps[0],
            g[1] - a.air_velocity_ne_mps[1],
        ];
        let k = 1.0 - (-self.period_s / self.wind_tau_s).exp();
        let est = match self.wind_est {
            None => raw,
            Some(e) => [e[0] + k * (raw[0] - e[0]), e[1] + k * (raw[1] - e[1])],
        };
        self.wind_est = Some(est);
        est
    }

    /// The law here, on the aircraft's state now and the target
    /// dead-reckoned to now (none if the target is older than `horizon_s`
    /// or there is none): its command, counted with the ground's.
    fn law_command(&mut self, t: f64, horizon_s: f64, bus: &mut Bus) -> Option<TurnCommand> {
        let (Some(law), Some((t0, k))) = (&self.law, bus.onboard.target_cue) else {
            return None;
        };
        if t - t0 > horizon_s {
            return None;
        }
        let target = dead_reckon(&k, t - t0);
        let input = bus
            .aircraft
            .tracking_input(bus.onboard.wind_est_ne_mps, target);
        let result = commitment::command(law.as_ref(), self.commitment.as_mut(), &input);
        bus.ground.count(result);
        result.ok()
    }

    fn loiter_bank(&self, bus: &Bus) -> Option<f64> {
        let input = bus
            .aircraft
            .tracking_input(bus.onboard.wind_est_ne_mps, self.loiter_centre);
        self.loiter.command(&input).ok().map(|c| c.bank_cmd_rad)
    }
}

/// The target `k` flown `dt` ahead at its speed and course rates: along
/// the arc its course rate draws (exact for a steady turn), at the mean of
/// its speed over the interval (exact for a steady speed change on a
/// straight), the speed never below zero.
pub fn dead_reckon(k: &TargetKinematics, dt: f64) -> TargetKinematics {
    if dt <= 0.0 {
        return *k;
    }
    let v0 = k.vn_mps.hypot(k.ve_mps);
    let c0 = k.ve_mps.atan2(k.vn_mps);
    let v1 = (v0 + k.speed_rate_mps2 * dt).max(0.0);
    let w = k.course_rate_rps;
    let c1 = c0 + w * dt;
    let vm = 0.5 * (v0 + v1);
    let (dn, de) = if (w * dt).abs() > 1e-9 {
        (
            vm / w * (c1.sin() - c0.sin()),
            vm / w * (c0.cos() - c1.cos()),
        )
    } else {
        (vm * c0.cos() * dt, vm * c0.sin() * dt)
    };
    TargetKinematics {
        n_m: k.n_m + dn,
        e_m: k.e_m + de,
        vn_mps: v1 * c1.cos(),
        ve_mps: v1 * c1.sin(),
        ..*k
    }
}

impl Stage for Onboard {
    fn due(&self, now: Tick, bus: &Bus) -> bool {
        self.tick.due(now, &self.clock) || !bus.onboard_inbox.is_empty()
    }

    fn run(&mut self, now: Tick, bus: &mut Bus) -> Result<(), RunFailure> {
        let t = self.clock.time(now);
        self.receive(t, bus);
        let o = &mut bus.onboard;
        // The time since the last run was spent in the state then set.
        let span = t - self.last_run_s;
        match o.watchdog {
            WatchdogState::Hold => o.hold_s += span,
            WatchdogState::LostComm => o.lost_comm_s += span,
            WatchdogState::Recovering => o.recovering_s += span,
            WatchdogState::Normal => {}
        }
        self.last_run_s = t;
        let before = o.watchdog;
        let state = self.watchdog.update(t);
        if state == WatchdogState::LostComm && before != WatchdogState::LostComm {
            o.lost_comm_entries += 1;
        }
        o.watchdog = state;
        if self.tick.due(now, &self.clock) {
            self.tick.fire();
            bus.onboard.wind_est_ne_mps = self.estimate_wind(bus);
            if state.follows_ground() {
                if self.law_onboard
                    && let Some(c) = self.law_command(t, f64::INFINITY, bus)
                {
                    self.applied.bank_rad = c.bank_cmd_rad;
                    bus.onboard.applied_saturated = c.bank_saturated;
                }
            } else {
                // Lost-comm: the predicted target while it is young
                // enough, else the fixed point's loiter.
                let predicted = self
                    .fallback_horizon_s
                    .and_then(|h| self.law_command(t, h, bus))
                    .map(|c| c.bank_cmd_rad);
                if let Some(bank) = predicted.or_else(|| self.loiter_bank(bus)) {
                    self.loiter_bank_rad = bank;
                }
            }
        }
        bus.onboard.reference = if state.follows_ground() {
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
        Some(self.tick.next_tick(&self.clock)).filter(|k| *k > now)
    }

    /// The time since the last run goes to the state then in force.
    fn finish(&mut self, end: Tick, bus: &mut Bus) {
        let span = (self.clock.time(end) - self.last_run_s).max(0.0);
        let o = &mut bus.onboard;
        match o.watchdog {
            WatchdogState::Hold => o.hold_s += span,
            WatchdogState::LostComm => o.lost_comm_s += span,
            WatchdogState::Recovering => o.recovering_s += span,
            WatchdogState::Normal => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A target in a steady turn, dead-reckoned a quarter of the way
    /// round, lands on its circle: 8 m/s at 6°/s is a 76.4 m radius.
    #[test]
    fn dead_reckoning_follows_a_steady_turn() {
        let (v, w) = (8.0, 6f64.to_radians());
        let r = v / w;
        let k = TargetKinematics {
            n_m: 0.0,
            e_m: 0.0,
            vn_mps: v,
            ve_mps: 0.0,
            speed_rate_mps2: 0.0,
            course_rate_rps: w,
        };
        // At once, and in 10 Hz steps (the onboard computer's): the same
        // point of the circle.
        let once = dead_reckon(&k, 15.0);
        let mut x = k;
        for _ in 0..150 {
            x = dead_reckon(&x, 0.1);
        }
        for p in [once, x] {
            assert!(
                (p.n_m - r).abs() < 1e-6 && (p.e_m - r).abs() < 1e-6,
                "{p:?} R {r:.2}"
            );
            assert!(p.vn_mps.abs() < 1e-9 && (p.ve_mps - v).abs() < 1e-9);
        }
        // Speeding up straight: s = v t + a t²/2.
        let a = dead_reckon(
            &TargetKinematics {
                course_rate_rps: 0.0,
                speed_rate_mps2: 0.5,
                ..k
            },
            4.0,
        );
        assert!(
            (a.n_m - 36.0).abs() < 1e-9 && (a.vn_mps - 10.0).abs() < 1e-9,
            "{a:?}"
        );
        // Never backwards when slowing past zero.
        let stop = dead_reckon(
            &TargetKinematics {
                course_rate_rps: 0.0,
                speed_rate_mps2: -4.0,
                ..k
            },
            4.0,
        );
        assert!(stop.vn_mps >= 0.0);
    }
}
