//! The ground station: the law, evaluated for every telemetry packet that
//! arrives, on the target estimate predicted to that instant and the
//! telemetry's true airspeed; every packet is answered, so that the link's
//! health is visible onboard even before the target estimate exists.
//!
//! With `[guidance] latency_compensation`, the law is evaluated instead
//! where the aircraft and the target will be when the command takes
//! effect: the telemetry's state flown forward from its time stamp, under
//! the commands already sent, to now plus the expected uplink latency
//! (the mean of what the aircraft reports measuring, never the
//! simulator's truth; before its first report, the telemetry's own age).

use std::collections::VecDeque;

use gtt_guidance::TurnCommand;

use crate::aircraft::plant::PlantState;
use crate::ground::commitment::TurnCommitment;
use crate::ground::geolocation::Measurement;
use crate::ground::sensing::Fix;
use crate::runner::board::{CommandPacket, GroundOut, LawBook, Mailbox, TargetTrack, Telemetry};
use crate::runner::clock::Tick;
use crate::runner::failure::RunFailure;
use crate::runner::law::StationLaw;
use crate::runner::stage::Stage;
use crate::scenario::EstimateSource;
use crate::world::target::TargetState;

/// The ground station.
pub struct GroundStation<'a> {
    /// The law, unless it runs onboard (then only the target estimate is
    /// sent up).
    law: Option<StationLaw<'a>>,
    /// The airspeed the law last asked for (a law not built in may).
    airspeed_mps: Option<f64>,
    seq: u64,
    predictor: Option<Predictor>,
    commitment: Option<TurnCommitment>,
}

impl<'a> GroundStation<'a> {
    /// Runs `law` (none: the law is onboard); with a predictor,
    /// latency-compensated; with a commitment, never reversing the turn at
    /// the wrap. Its first output: `track` with nothing measured yet.
    pub(crate) fn new(
        law: Option<StationLaw<'a>>,
        predictor: Option<Predictor>,
        commitment: Option<TurnCommitment>,
        track: TargetTrack,
    ) -> (Self, GroundOut) {
        let station = Self {
            law,
            airspeed_mps: None,
            seq: 0,
            predictor,
            commitment,
        };
        let out = GroundOut {
            track,
            law: LawBook::default(),
            sent: Mailbox::default(),
        };
        (station, out)
    }

    /// The fixes that arrived, into the estimator (and into the
    /// geolocation filter, fused).
    fn take_fixes(fixes: &[Fix], track: &mut TargetTrack) {
        for fix in fixes {
            track.estimator.update(fix);
            if track.source == EstimateSource::Fused
                && let Some(geo) = &mut track.geolocation
            {
                geo.insert(Measurement::Fix {
                    t_s: fix.t_s,
                    n_m: fix.n_m,
                    e_m: fix.e_m,
                });
            }
        }
    }

    /// One telemetry packet answered at `now`; a law that is not built in
    /// may stop the flight here.
    fn answer(
        &mut self,
        now_tick: Tick,
        now: f64,
        pkt: &Telemetry,
        truth: &TargetState,
        out: &mut GroundOut,
    ) -> Result<(), RunFailure> {
        // Where the law is evaluated: now, on the telemetry as it is, or
        // when the command will take effect, on the aircraft predicted
        // there.
        let (at_s, state) = match &mut self.predictor {
            None => (now, pkt.state),
            Some(p) => {
                let effect_s = now + p.uplink_latency(pkt, now);
                (
                    effect_s,
                    p.predict(&pkt.state, pkt.wind_est_ne_mps, pkt.sample_s, effect_s),
                )
            }
        };
        if let Some(geo) = &mut out.track.geolocation {
            for d in &pkt.detections {
                geo.insert(Measurement::Pixel(*d));
            }
        }
        // The estimate now goes up with the command; the law's is the
        // same unless it is evaluated later.
        let target_now = out.track.law_target(now, truth);
        if let Some(law) = &self.law
            && let Some(target) = if self.predictor.is_some() {
                out.track.law_target(at_s, truth)
            } else {
                target_now
            }
        {
            let input = state.tracking_input(pkt.wind_est_ne_mps, target);
            // Inputs are finite by construction; a built-in law's error
            // keeps the last command (and is counted as a guard of its own).
            let result = law.command(now, self.commitment.as_mut(), &input)?;
            if let Ok(c) = &result {
                self.airspeed_mps = c.airspeed_mps.or(self.airspeed_mps);
            }
            out.law.count(now, result.map(|c| c.turn));
        }
        self.seq += 1;
        let cmd = out.law.latest.map_or(
            TurnCommand {
                psidot_cmd_rps: 0.0,
                bank_cmd_rad: 0.0,
                bank_saturated: false,
                guards: Default::default(),
            },
            |(_, c)| c,
        );
        if let Some(p) = &mut self.predictor {
            p.record(at_s, cmd.bank_cmd_rad);
        }
        out.sent.post(
            now_tick,
            CommandPacket {
                seq: self.seq,
                telemetry_sample_s: pkt.sample_s,
                sent_s: now,
                cmd,
                airspeed_mps: self.airspeed_mps,
                target: target_now,
            },
        );
        Ok(())
    }
}

/// What the ground station reads.
pub struct GroundInput<'a> {
    /// Now, s.
    pub t_s: f64,
    /// Telemetry delivered this tick.
    pub telemetry: &'a [Telemetry],
    /// Target fixes arrived this tick.
    pub fixes: &'a [Fix],
    /// The target as it is (for the `truth` estimator).
    pub truth: &'a TargetState,
}

/// Weight of a new uplink-latency report in the running estimate.
const LATENCY_GAIN: f64 = 0.1;
/// Integration step of the prediction, s.
const PREDICTION_STEP_S: f64 = 0.02;
/// Commands kept for the prediction (older ones no longer matter: the
/// telemetry it starts from is younger).
const HISTORY: usize = 64;

/// The ground station's model of the aircraft between its telemetry and
/// the next command's effect: a coordinated turn at constant true
/// airspeed in the telemetry's wind estimate, the bank following the
/// commands in effect with the inner loop's time constant.
#[derive(Debug, Clone)]
pub struct Predictor {
    gravity_mps2: f64,
    bank_tau_s: f64,
    /// Expected uplink latency, s, once known.
    uplink_s: Option<f64>,
    /// Commands sent: (when each is expected to take effect, bank).
    sent: VecDeque<(f64, f64)>,
}

impl Predictor {
    /// For an inner loop holding bank with time constant `bank_tau_s`.
    pub fn new(gravity_mps2: f64, bank_tau_s: f64) -> Self {
        Self {
            gravity_mps2,
            bank_tau_s,
            uplink_s: None,
            sent: VecDeque::new(),
        }
    }

    /// The expected uplink latency: the aircraft's reports, smoothed; the
    /// telemetry's age until the first.
    fn uplink_latency(&mut self, pkt: &Telemetry, now_s: f64) -> f64 {
        if let Some(measured) = pkt.uplink_latency_s {
            let l = self.uplink_s.get_or_insert(measured);
            *l += LATENCY_GAIN * (measured - *l);
        }
        self.uplink_s.unwrap_or((now_s - pkt.sample_s).max(0.0))
    }

    /// The bank reference in effect at `t_s`: the last command expected
    /// to have taken effect by then, else `bank`.
    fn reference_at(&self, t_s: f64, bank: f64) -> f64 {
        self.sent
            .iter()
            .rev()
            .find(|(eff, _)| *eff <= t_s)
            .map_or(bank, |c| c.1)
    }

    /// `state` (sampled at `from_s`, in the wind `wind_ne`) flown forward
    /// to `to_s`.
    pub fn predict(
        &self,
        state: &PlantState,
        wind_ne: [f64; 2],
        from_s: f64,
        to_s: f64,
    ) -> PlantState {
        let u = state.tas_mps.max(1.0);
        let (mut n, mut e, mut h, mut phi) =
            (state.n_m, state.e_m, state.heading_rad, state.bank_rad);
        let mut t = from_s;
        while t < to_s - 1e-12 {
            let dt = PREDICTION_STEP_S.min(to_s - t);
            let reference = self.reference_at(t, state.bank_rad);
            // Exact over the step for the first-order bank; midpoint for
            // the heading and position.
            let phi_next = reference + (phi - reference) * (-dt / self.bank_tau_s).exp();
            let phi_mid = 0.5 * (phi + phi_next);
            let h_mid = h + 0.5 * dt * self.gravity_mps2 * phi_mid.tan() / u;
            n += dt * (u * h_mid.cos() + wind_ne[0]);
            e += dt * (u * h_mid.sin() + wind_ne[1]);
            h += dt * self.gravity_mps2 * phi_mid.tan() / u;
            phi = phi_next;
            t += dt;
        }
        let (vn, ve) = (u * h.cos() + wind_ne[0], u * h.sin() + wind_ne[1]);
        PlantState {
            n_m: n,
            e_m: e,
            heading_rad: gtt_guidance::angle::wrap_pi(h),
            course_rad: ve.atan2(vn),
            ground_speed_mps: vn.hypot(ve),
            bank_rad: phi,
            air_velocity_ne_mps: [u * h.cos(), u * h.sin()],
            ..*state
        }
    }

    fn record(&mut self, effective_s: f64, bank: f64) {
        self.sent.push_back((effective_s, bank));
        while self.sent.len() > HISTORY {
            self.sent.pop_front();
        }
    }
}

impl Stage for GroundStation<'_> {
    type Input<'a> = GroundInput<'a>;
    type Output = GroundOut;

    fn due(&self, _now: Tick, input: &GroundInput<'_>) -> bool {
        !input.telemetry.is_empty() || !input.fixes.is_empty()
    }

    fn step(
        &mut self,
        now: Tick,
        input: &GroundInput<'_>,
        out: &mut GroundOut,
    ) -> Result<(), RunFailure> {
        Self::take_fixes(input.fixes, &mut out.track);
        for pkt in input.telemetry {
            self.answer(now, input.t_s, pkt, input.truth, out)?;
        }
        Ok(())
    }

    fn next(&self, _now: Tick) -> Option<Tick> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.80665;

    fn state(bank_deg: f64) -> PlantState {
        PlantState {
            n_m: 0.0,
            e_m: 0.0,
            lat_deg: 0.0,
            lon_deg: 0.0,
            alt_m: 200.0,
            course_rad: 0.0,
            heading_rad: 0.0,
            cas_mps: 18.0,
            tas_mps: 18.0,
            ground_speed_mps: 18.0,
            bank_rad: bank_deg.to_radians(),
            pitch_rad: 0.0,
            air_velocity_ne_mps: [18.0, 0.0],
            air_mass_ne_mps: None,
            surfaces: None,
        }
    }

    /// A steady 25° turn in still air is a circle of radius U²/(g tan φ):
    /// after a quarter of it the aircraft is at (R, R), heading east.
    #[test]
    fn a_held_bank_is_flown_on_its_circle() {
        let mut p = Predictor::new(G, 0.8);
        let phi = 25f64.to_radians();
        p.record(-1.0, phi);
        let r = 18.0 * 18.0 / (G * phi.tan());
        let quarter = std::f64::consts::FRAC_PI_2 * r / 18.0;
        let s = p.predict(&state(25.0), [0.0, 0.0], 0.0, quarter);
        assert!(
            (s.n_m - r).abs() < 0.05 && (s.e_m - r).abs() < 0.05,
            "{s:?} R {r}"
        );
        assert!((s.course_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-4);
    }

    /// Wings level in a 5 m/s wind from the west: straight north at 18 m/s
    /// through the air, drifting east at 5 m/s over the ground.
    #[test]
    fn a_straight_drifts_with_the_wind() {
        let p = Predictor::new(G, 0.8);
        let s = p.predict(&state(0.0), [0.0, 5.0], 10.0, 12.5);
        assert!(
            (s.n_m - 45.0).abs() < 1e-9 && (s.e_m - 12.5).abs() < 1e-9,
            "{s:?}"
        );
        assert!((s.ground_speed_mps - 18.0f64.hypot(5.0)).abs() < 1e-9);
    }

    /// A command sent meanwhile rolls the aircraft with the inner loop's
    /// time constant from the moment it takes effect: after one time
    /// constant the bank has gone 63 % of the way.
    #[test]
    fn a_command_in_flight_rolls_the_aircraft_when_it_takes_effect() {
        let mut p = Predictor::new(G, 0.8);
        p.record(1.0, 20f64.to_radians());
        let before = p.predict(&state(0.0), [0.0, 0.0], 0.0, 1.0);
        assert!(before.bank_rad.abs() < 1e-12 && before.e_m.abs() < 1e-9);
        let after = p.predict(&state(0.0), [0.0, 0.0], 0.0, 1.8);
        let expected = 20f64.to_radians() * (1.0 - (-1.0f64).exp());
        assert!(
            (after.bank_rad - expected).abs() < 1e-9,
            "{}",
            after.bank_rad
        );
    }

    /// The expected uplink latency is what the aircraft reports, smoothed,
    /// and the telemetry's age before its first report.
    #[test]
    fn the_uplink_latency_comes_from_the_aircraft_s_reports() {
        let mut p = Predictor::new(G, 0.8);
        let pkt = |report: Option<f64>| Telemetry {
            seq: 1,
            sample_s: 10.0,
            state: state(0.0),
            wind_est_ne_mps: [0.0, 0.0],
            uplink_latency_s: report,
            detections: Vec::new(),
        };
        assert!((p.uplink_latency(&pkt(None), 10.7) - 0.7).abs() < 1e-12);
        assert!((p.uplink_latency(&pkt(Some(1.5)), 10.7) - 1.5).abs() < 1e-12);
        let l = p.uplink_latency(&pkt(Some(2.5)), 10.7);
        assert!((l - 1.6).abs() < 1e-12, "{l}");
    }
}
