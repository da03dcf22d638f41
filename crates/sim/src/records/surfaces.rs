//! Surface-deflection figures: the seed's stated future work ("the control
//! system will be analysed from the control surface deflections profile
//! perspective … wear and tear", Oliveira & Encarnação §6), measured at the
//! plant's own rate.
//!
//! Per channel (aileron, elevator, rudder, bank, throttle): maximum |δ|,
//! 95th percentile of |δ|, RMS, RMS of the deflection rate, total
//! variation per minute (a wear proxy: the travel a servo makes per
//! minute), the time and fraction of time beyond the linear range and at
//! the travel limit, and the integral (for throttle, an energy proxy in
//! throttle·seconds; × the motor's rated power for joules).
//!
//! One implementation, [`ChannelMeter`], fed one sample at a time: the
//! runner feeds it every native plant step (so the figures do not depend
//! on the log's rate), and `gtt compare` on a logged series feeds it the
//! log's rows. Rates and total variation depend on the sampling: a 10 Hz
//! log of the paper flight understates the aileron's total variation by
//! 2.5× against the model's own 120 Hz, which is why the summary's figures
//! are the ones to trust.

use serde::{Deserialize, Serialize};

use crate::aircraft::plant::Surfaces;
use crate::records::quantiles::Quantiles;

/// How close to the travel limit counts as at it, in report units (deg):
/// the actuators clip at the limit exactly, so this only absorbs rounding.
pub const AT_LIMIT_MARGIN: f64 = 0.1;

/// The fraction of its rate limit at which a servo counts as slewing at
/// it: a rate-limited actuator sampled at its own step moves at the limit
/// exactly, so this only absorbs rounding.
pub const AT_RATE_LIMIT: f64 = 0.95;

/// How far past the bank limit (deg) the bank must go to count as beyond
/// it: the inner loop's own bound (antex_x02's autopilot holds the bank
/// within 1° of its limit through roll reversals, tests/cli/native.rs), so
/// that a flight is judged by what the loop promises, not by the tenths of
/// a degree a roll-in settles through.
pub const BANK_LIMIT_TOLERANCE_DEG: f64 = 1.0;

/// A channel of the figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SurfaceChannel {
    /// Aileron (the left one: the pair is antisymmetric), deg.
    Aileron,
    /// Elevator, deg.
    Elevator,
    /// Rudder, deg.
    Rudder,
    /// Bank angle, deg (a state, not a surface: what the inner loop makes
    /// of the surfaces, judged against the script's bank limit).
    Bank,
    /// Throttle, 0–1.
    Throttle,
}

impl SurfaceChannel {
    /// Every channel, in report order.
    pub const ALL: [SurfaceChannel; 5] = [
        SurfaceChannel::Aileron,
        SurfaceChannel::Elevator,
        SurfaceChannel::Rudder,
        SurfaceChannel::Bank,
        SurfaceChannel::Throttle,
    ];

    /// Name in reports and summary keys.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceChannel::Aileron => "aileron",
            SurfaceChannel::Elevator => "elevator",
            SurfaceChannel::Rudder => "rudder",
            SurfaceChannel::Bank => "bank",
            SurfaceChannel::Throttle => "throttle",
        }
    }

    /// Report units per SI unit: degrees per radian for angles, 1 for
    /// throttle.
    pub fn scale(self) -> f64 {
        if self == SurfaceChannel::Throttle {
            1.0
        } else {
            180.0 / std::f64::consts::PI
        }
    }

    /// Unit label (`deg`, or empty for throttle).
    pub fn unit(self) -> &'static str {
        if self == SurfaceChannel::Throttle {
            ""
        } else {
            "deg"
        }
    }

    /// The channel's value in a step sample, SI, where the plant has it.
    pub fn value(self, s: &StepSample) -> Option<f64> {
        let sf = s.surfaces.as_ref();
        match self {
            SurfaceChannel::Aileron => sf.map(|s| s.aileron_rad),
            SurfaceChannel::Elevator => sf.map(|s| s.elevator_rad),
            SurfaceChannel::Rudder => sf.map(|s| s.rudder_rad),
            SurfaceChannel::Bank => Some(s.bank_rad),
            SurfaceChannel::Throttle => sf.map(|s| s.throttle),
        }
    }
}

/// What a plant reports after each of its native steps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepSample {
    /// Bank, rad.
    pub bank_rad: f64,
    /// Surfaces and throttle, if the plant models them.
    pub surfaces: Option<Surfaces>,
}

/// A channel's thresholds, in report units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChannelLimits {
    /// Where the linear range ends (surfaces).
    pub linear: Option<f64>,
    /// The travel limit (surfaces; the bank limit for bank).
    pub travel: Option<f64>,
    /// The servo's slew-rate limit, per second (surfaces whose model
    /// states one).
    pub rate: Option<f64>,
    /// The level past which the channel counts as beyond its limit, with
    /// the stretches it spends there (the bank: its limit plus
    /// [`BANK_LIMIT_TOLERANCE_DEG`]).
    pub beyond: Option<f64>,
}

/// The thresholds of every channel of [`SurfaceChannel::ALL`], in its order.
pub type Limits = [ChannelLimits; 5];

/// The thresholds of the run whose summary has `frame`: its model's
/// surface limits (the adaptor file) and its script's bank limit.
pub fn limits_of(frame: &crate::records::frame::Frame) -> Limits {
    SurfaceChannel::ALL.map(|ch| match ch {
        SurfaceChannel::Bank => ChannelLimits {
            linear: None,
            travel: Some(frame.bank_limit_deg),
            rate: None,
            beyond: Some(frame.bank_limit_deg + BANK_LIMIT_TOLERANCE_DEG),
        },
        SurfaceChannel::Throttle => ChannelLimits::default(),
        surface => frame
            .surfaces
            .get(surface.name())
            .map(|l| ChannelLimits {
                linear: Some(l.linear_deg),
                travel: Some(l.travel_deg),
                rate: l.rate_deg_s,
                beyond: None,
            })
            .unwrap_or_default(),
    })
}

/// The figures of one channel, in report units (deg, or 0–1 for throttle).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelFigures {
    /// Samples counted.
    pub samples: u64,
    /// Time spanned by the samples, s.
    pub duration_s: f64,
    /// Maximum |δ|.
    pub max_abs: f64,
    /// 95th percentile of |δ| (nearest rank, within
    /// [`crate::records::stats::SKETCH_RELATIVE_ERROR`] = 0.1 % of exact: a
    /// logarithmic sketch, so that a day's flight at 120 Hz in a hundred
    /// legs needs kilobytes, not a sample store).
    pub p95_abs: f64,
    /// RMS of δ.
    pub rms: f64,
    /// RMS of the deflection rate, per second.
    pub rate_rms: f64,
    /// Total variation per minute: Σ|Δδ| over the minutes spanned.
    pub tv_per_min: f64,
    /// Fraction of the time beyond the linear range (`None` where the
    /// channel has none).
    pub beyond_linear_fraction: Option<f64>,
    /// Fraction of the time at the travel limit (within
    /// [`AT_LIMIT_MARGIN`] of it; `None` where the channel has none).
    pub at_limit_fraction: Option<f64>,
    /// Time at the travel limit, s.
    pub at_limit_s: Option<f64>,
    /// Fraction of the time the surface slews at its servo's rate limit
    /// (at least [`AT_RATE_LIMIT`] of it; `None` where the model states
    /// no limit).
    #[serde(default)]
    pub at_rate_limit_fraction: Option<f64>,
    /// ∫ δ dt (trapezoidal): for throttle, throttle·seconds.
    pub integral: f64,
    /// Fraction of the time beyond the channel's limit by more than its
    /// tolerance (the bank: |φ| > limit + [`BANK_LIMIT_TOLERANCE_DEG`]),
    /// where it has one: what the aircraft did, beside the bank
    /// reference's saturation, which counts only what it was asked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beyond_limit_fraction: Option<f64>,
    /// The longest such stretch, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beyond_limit_longest_s: Option<f64>,
}

impl ChannelFigures {
    /// The figure named `name` (the field's name), if the channel has it.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "samples" => self.samples as f64,
            "duration_s" => self.duration_s,
            "max_abs" => self.max_abs,
            "p95_abs" => self.p95_abs,
            "rms" => self.rms,
            "rate_rms" => self.rate_rms,
            "tv_per_min" => self.tv_per_min,
            "beyond_linear_fraction" => return self.beyond_linear_fraction,
            "at_limit_fraction" => return self.at_limit_fraction,
            "at_limit_s" => return self.at_limit_s,
            "at_rate_limit_fraction" => return self.at_rate_limit_fraction,
            "integral" => self.integral,
            "beyond_limit_fraction" => return self.beyond_limit_fraction,
            "beyond_limit_longest_s" => return self.beyond_limit_longest_s,
            _ => return None,
        })
    }

    /// The names [`Self::get`] knows, in report order.
    pub const NAMES: [&'static str; 14] = [
        "samples",
        "duration_s",
        "max_abs",
        "p95_abs",
        "rms",
        "rate_rms",
        "tv_per_min",
        "beyond_linear_fraction",
        "at_limit_fraction",
        "at_limit_s",
        "at_rate_limit_fraction",
        "integral",
        "beyond_limit_fraction",
        "beyond_limit_longest_s",
    ];
}

/// The figures of one channel, accumulated online from samples in time
/// order, in memory that does not grow with the flight beyond the
/// quantile's bounded store.
#[derive(Debug, Clone)]
pub struct ChannelMeter {
    limits: ChannelLimits,
    last: Option<(f64, f64)>,
    first_t: f64,
    n: u64,
    sum_sq: f64,
    max_abs: f64,
    abs: Quantiles,
    tv: f64,
    rate_sq_dt: f64,
    integral: f64,
    beyond_s: f64,
    at_limit_s: f64,
    at_rate_s: f64,
    duration_s: f64,
    /// Time beyond `limits.beyond`, the current stretch there and the
    /// longest, s.
    past_s: f64,
    past_run_s: f64,
    past_longest_s: f64,
}

impl ChannelMeter {
    /// An empty meter judging by `limits` (report units).
    pub fn new(limits: ChannelLimits) -> Self {
        Self {
            limits,
            last: None,
            first_t: f64::NAN,
            n: 0,
            sum_sq: 0.0,
            max_abs: 0.0,
            abs: Quantiles::sketched(),
            tv: 0.0,
            rate_sq_dt: 0.0,
            integral: 0.0,
            beyond_s: 0.0,
            at_limit_s: 0.0,
            at_rate_s: 0.0,
            duration_s: 0.0,
            past_s: 0.0,
            past_run_s: 0.0,
            past_longest_s: 0.0,
        }
    }

    /// Adds the value `v` (report units) at time `t_s`. Non-finite values
    /// are skipped; a sample not later than the last adds to the level
    /// figures only (no interval).
    pub fn push(&mut self, t_s: f64, v: f64) {
        if !(t_s.is_finite() && v.is_finite()) {
            return;
        }
        if self.n == 0 {
            self.first_t = t_s;
        }
        self.n += 1;
        self.sum_sq += v * v;
        self.max_abs = self.max_abs.max(v.abs());
        self.abs.push(v.abs());
        if let Some((t0, v0)) = self.last
            && t_s > t0
        {
            let dt = t_s - t0;
            let d = v - v0;
            self.tv += d.abs();
            self.rate_sq_dt += d * d / dt;
            self.integral += 0.5 * (v0 + v) * dt;
            // Each interval is judged by its opening sample (a zero-order
            // hold, as the actuator holds between steps).
            if self.limits.linear.is_some_and(|l| v0.abs() > l) {
                self.beyond_s += dt;
            }
            if self
                .limits
                .travel
                .is_some_and(|l| v0.abs() >= l - AT_LIMIT_MARGIN)
            {
                self.at_limit_s += dt;
            }
            if self
                .limits
                .rate
                .is_some_and(|r| d.abs() >= AT_RATE_LIMIT * r * dt)
            {
                self.at_rate_s += dt;
            }
            if let Some(b) = self.limits.beyond {
                self.past(v0.abs() > b, dt);
            }
            self.duration_s += dt;
        }
        if self.last.is_none_or(|(t0, _)| t_s > t0) {
            self.last = Some((t_s, v));
        }
    }

    /// Counts an interval of `dt` beyond the limit (`beyond`) or not: a
    /// stretch ends at the first interval inside it.
    fn past(&mut self, beyond: bool, dt: f64) {
        if beyond {
            self.past_s += dt;
            self.past_run_s += dt;
            self.past_longest_s = self.past_longest_s.max(self.past_run_s);
        } else {
            self.past_run_s = 0.0;
        }
    }

    /// The figures, or `None` with fewer than two samples spanning time.
    pub fn figures(&self) -> Option<ChannelFigures> {
        if self.n < 2 || self.duration_s <= 0.0 {
            return None;
        }
        let dur = self.duration_s;
        Some(ChannelFigures {
            samples: self.n,
            duration_s: dur,
            max_abs: self.max_abs,
            p95_abs: self.abs.quantile(0.95),
            rms: (self.sum_sq / self.n as f64).sqrt(),
            rate_rms: (self.rate_sq_dt / dur).sqrt(),
            tv_per_min: self.tv / (dur / 60.0),
            beyond_linear_fraction: self.limits.linear.map(|_| self.beyond_s / dur),
            at_limit_fraction: self.limits.travel.map(|_| self.at_limit_s / dur),
            at_limit_s: self.limits.travel.map(|_| self.at_limit_s),
            at_rate_limit_fraction: self.limits.rate.map(|_| self.at_rate_s / dur),
            integral: self.integral,
            beyond_limit_fraction: self.limits.beyond.map(|_| self.past_s / dur),
            beyond_limit_longest_s: self.limits.beyond.map(|_| self.past_longest_s),
        })
    }
}

/// The figures of every channel; `None` where the run has no data (a
/// kinematic plant has no surfaces).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ChannelSet {
    /// Aileron, deg.
    pub aileron: Option<ChannelFigures>,
    /// Elevator, deg.
    pub elevator: Option<ChannelFigures>,
    /// Rudder, deg.
    pub rudder: Option<ChannelFigures>,
    /// Bank, deg.
    pub bank: Option<ChannelFigures>,
    /// Throttle, 0–1.
    pub throttle: Option<ChannelFigures>,
}

impl ChannelSet {
    /// The figures of `ch`.
    pub fn get(&self, ch: SurfaceChannel) -> Option<&ChannelFigures> {
        match ch {
            SurfaceChannel::Aileron => self.aileron.as_ref(),
            SurfaceChannel::Elevator => self.elevator.as_ref(),
            SurfaceChannel::Rudder => self.rudder.as_ref(),
            SurfaceChannel::Bank => self.bank.as_ref(),
            SurfaceChannel::Throttle => self.throttle.as_ref(),
        }
    }

    fn set(&mut self, ch: SurfaceChannel, f: Option<ChannelFigures>) {
        *match ch {
            SurfaceChannel::Aileron => &mut self.aileron,
            SurfaceChannel::Elevator => &mut self.elevator,
            SurfaceChannel::Rudder => &mut self.rudder,
            SurfaceChannel::Bank => &mut self.bank,
            SurfaceChannel::Throttle => &mut self.throttle,
        } = f;
    }
}

/// The five channels' meters.
#[derive(Debug, Clone)]
pub struct SetMeter([ChannelMeter; 5]);

impl SetMeter {
    /// Empty meters judging by `limits`.
    pub fn new(limits: &Limits) -> Self {
        Self(limits.map(ChannelMeter::new))
    }

    /// Adds a step sample at `t_s`.
    pub fn push(&mut self, t_s: f64, s: &StepSample) {
        for (m, ch) in self.0.iter_mut().zip(SurfaceChannel::ALL) {
            if let Some(v) = ch.value(s) {
                m.push(t_s, v * ch.scale());
            }
        }
    }

    /// The meter of `ch`.
    pub fn channel(&mut self, ch: SurfaceChannel) -> &mut ChannelMeter {
        &mut self.0[ch as usize]
    }

    /// The figures.
    pub fn figures(&self) -> ChannelSet {
        let mut out = ChannelSet::default();
        for (m, ch) in self.0.iter().zip(SurfaceChannel::ALL) {
            out.set(ch, m.figures());
        }
        out
    }
}

/// A target leg's figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LegSurfaces {
    /// Leg index.
    pub leg: usize,
    /// First sample time in the leg, s.
    pub start_s: f64,
    /// Last sample time in the leg, s.
    pub end_s: f64,
    /// The figures over the leg.
    pub channels: ChannelSet,
}

/// The summary's surface figures (`summary.json`'s `surfaces`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceSummary {
    /// Samples per second the figures were measured at (the plant's own
    /// rate).
    pub sample_rate_hz: f64,
    /// Over the whole flight.
    pub whole_run: ChannelSet,
    /// Per target leg, in order.
    pub legs: Vec<LegSurfaces>,
}

/// The surface figures of a flight, overall and per target leg, fed every
/// plant step.
#[derive(Debug, Clone)]
pub struct SurfaceMeter {
    limits: Limits,
    sample_rate_hz: f64,
    whole: SetMeter,
    legs: Vec<(usize, f64, f64, SetMeter)>,
}

impl SurfaceMeter {
    /// An empty meter for a plant stepping at `step_s`, judging by
    /// `limits`.
    pub fn new(limits: Limits, step_s: f64) -> Self {
        Self {
            limits,
            sample_rate_hz: 1.0 / step_s,
            whole: SetMeter::new(&limits),
            legs: Vec::new(),
        }
    }

    /// Adds the sample at `t_s`, in target leg `leg`.
    pub fn push(&mut self, t_s: f64, leg: usize, s: &StepSample) {
        self.whole.push(t_s, s);
        if self.legs.last().is_none_or(|l| l.0 != leg) {
            self.legs.push((leg, t_s, t_s, SetMeter::new(&self.limits)));
        }
        if let Some(l) = self.legs.last_mut() {
            l.2 = t_s;
            l.3.push(t_s, s);
        }
    }

    /// The figures so far.
    pub fn summary(&self) -> SurfaceSummary {
        SurfaceSummary {
            sample_rate_hz: self.sample_rate_hz,
            whole_run: self.whole.figures(),
            legs: self
                .legs
                .iter()
                .map(|(leg, start_s, end_s, m)| LegSurfaces {
                    leg: *leg,
                    start_s: *start_s,
                    end_s: *end_s,
                    channels: m.figures(),
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn lim(linear: Option<f64>, travel: Option<f64>) -> ChannelLimits {
        ChannelLimits {
            linear,
            travel,
            rate: None,
            beyond: None,
        }
    }

    fn figures(t: &[f64], v: &[f64], limits: ChannelLimits) -> Option<ChannelFigures> {
        let mut m = ChannelMeter::new(limits);
        for (t, v) in t.iter().zip(v) {
            m.push(*t, *v);
        }
        m.figures()
    }

    /// A sine of amplitude A (deg) and frequency f over whole periods has
    /// known figures: max A, RMS A/√2, rate RMS 2πfA/√2, total variation
    /// 4A per period, |sin| > 1/2 two thirds of the time.
    #[test]
    fn a_sine_has_its_closed_form_figures() {
        let (a, f) = (10.0, 0.2);
        let t: Vec<f64> = (0..=10_000).map(|k| f64::from(k) * 0.005).collect(); // 50 s
        let v: Vec<f64> = t.iter().map(|t| a * (2.0 * PI * f * t).sin()).collect();
        let m = figures(&t, &v, lim(Some(5.0), Some(10.0))).unwrap();
        assert!((m.max_abs - a).abs() < 1e-3);
        assert!((m.rms - a / 2f64.sqrt()).abs() < 1e-3, "{}", m.rms);
        let rate = 2.0 * PI * f * a / 2f64.sqrt();
        assert!((m.rate_rms - rate).abs() < 1e-3, "{}", m.rate_rms);
        // 10 periods × 4A in 50 s.
        assert!((m.tv_per_min - 400.0 / (50.0 / 60.0)).abs() < 0.1);
        assert!((m.beyond_linear_fraction.unwrap() - 2.0 / 3.0).abs() < 1e-3);
        assert!((m.p95_abs - a * (0.95 * PI / 2.0).sin()).abs() < 0.01);
        assert!(m.integral.abs() < 1e-6);
        assert_eq!(m.samples, 10_001);
        assert!((m.duration_s - 50.0).abs() < 1e-9);
    }

    #[test]
    fn a_constant_at_the_limit_and_the_throttle_integral() {
        let t: Vec<f64> = (0..=100).map(f64::from).collect();
        let at = figures(&t, &[20.0; 101], lim(Some(15.0), Some(20.0))).unwrap();
        assert!((at.at_limit_s.unwrap() - 100.0).abs() < 1e-9);
        assert!((at.at_limit_fraction.unwrap() - 1.0).abs() < 1e-12);
        assert!((at.beyond_linear_fraction.unwrap() - 1.0).abs() < 1e-12);
        assert!(at.tv_per_min.abs() < 1e-12 && at.rate_rms.abs() < 1e-12);
        let thr = figures(&t, &[0.4; 101], lim(None, None)).unwrap();
        assert!((thr.integral - 40.0).abs() < 1e-9);
        assert_eq!(thr.beyond_linear_fraction, None);
        assert_eq!(thr.at_limit_s, None);
        assert!(figures(&[0.0], &[1.0], lim(None, None)).is_none());
    }

    /// A bank that passes limit + tolerance in two stretches of known
    /// length: the fraction is their sum over the span and the longest is
    /// the longer, each interval judged by its opening sample.
    #[test]
    fn the_stretches_beyond_the_bank_limit() {
        let limits = ChannelLimits {
            travel: Some(25.0),
            beyond: Some(25.0 + BANK_LIMIT_TOLERANCE_DEG),
            ..ChannelLimits::default()
        };
        // 100 s at 10 Hz: 26.5 deg over 10-13 s, -27 deg over 50-58 s, 25.9
        // (inside the tolerance) over 70-90 s, 20 deg elsewhere.
        let t: Vec<f64> = (0..=1000).map(|k| f64::from(k) * 0.1).collect();
        let v: Vec<f64> = t
            .iter()
            .map(|&t| match t {
                t if (10.0..13.0 - 1e-9).contains(&t) => 26.5,
                t if (50.0..58.0 - 1e-9).contains(&t) => -27.0,
                t if (70.0..90.0).contains(&t) => 25.9,
                _ => 20.0,
            })
            .collect();
        let m = figures(&t, &v, limits).unwrap();
        assert!(
            (m.beyond_limit_fraction.unwrap() - 0.11).abs() < 1e-9,
            "{m:?}"
        );
        assert!(
            (m.beyond_limit_longest_s.unwrap() - 8.0).abs() < 1e-9,
            "{m:?}"
        );
        // A channel without the limit reports neither.
        let m = figures(&t, &v, lim(None, Some(25.0))).unwrap();
        assert_eq!(
            (m.beyond_limit_fraction, m.beyond_limit_longest_s),
            (None, None)
        );
    }

    /// Coarser sampling of the same signal understates its rate (why the
    /// runner measures every plant step): a sine of frequency f sampled at
    /// f_s has the finite-difference rate RMS (A/√2)·2f_s·sin(πf/f_s),
    /// against 2πf·A/√2: 0.858 of it for 3 Hz at 10 Hz, 0.9999 at 120 Hz.
    #[test]
    fn coarse_sampling_understates_the_rate_as_derived() {
        let (a, f) = (5.0, 3.0);
        for fs in [10.0, 120.0] {
            let t: Vec<f64> = (0..=(60.0 * fs) as u32)
                .map(|k| f64::from(k) / fs)
                .collect();
            let v: Vec<f64> = t.iter().map(|t| a * (2.0 * PI * f * t).sin()).collect();
            let m = figures(&t, &v, lim(None, None)).unwrap();
            let want = a / 2f64.sqrt() * 2.0 * fs * (PI * f / fs).sin();
            assert!(
                (m.rate_rms / want - 1.0).abs() < 1e-3,
                "{fs} Hz: {} vs {want}",
                m.rate_rms
            );
        }
    }

    /// A triangle wave slewing at 200 deg/s against a 200 deg/s servo is at
    /// its rate limit but across its corners; a sine whose peak rate is
    /// the limit is at 0.95 of it or more where |cos| ≥ 0.95:
    /// 2·acos(0.95)/π ≈ 0.20 of the time.
    #[test]
    fn the_time_at_the_servo_rate_limit() {
        let dt = 1.0 / 120.0;
        let tri = |t: f64| {
            let x = (t * 10.0).rem_euclid(1.0); // 0.1 s period, ±5 deg
            if x < 0.5 {
                -5.0 + 20.0 * x
            } else {
                15.0 - 20.0 * x
            }
        };
        let limits = ChannelLimits {
            linear: None,
            travel: None,
            rate: Some(200.0),
            beyond: None,
        };
        let t: Vec<f64> = (0..=1200).map(|k| f64::from(k) * dt).collect();
        let v: Vec<f64> = t.iter().map(|t| tri(*t)).collect();
        let f = figures(&t, &v, limits).unwrap();
        // Only the intervals across a corner slew slower.
        assert!(f.at_rate_limit_fraction.unwrap() > 0.75, "{f:?}");
        // 50 sin(2πt): peak rate 100π deg/s, sampled 120 times a period.
        let limits = ChannelLimits {
            rate: Some(100.0 * PI),
            ..limits
        };
        let v: Vec<f64> = t.iter().map(|t| 50.0 * (2.0 * PI * t).sin()).collect();
        let f = figures(&t, &v, limits).unwrap();
        let want = 2.0 * 0.95f64.acos() / PI;
        assert!(
            (f.at_rate_limit_fraction.unwrap() - want).abs() < 0.01,
            "{} vs {want}",
            f.at_rate_limit_fraction.unwrap()
        );
        assert_eq!(
            figures(&t, &v, lim(None, None))
                .unwrap()
                .at_rate_limit_fraction,
            None
        );
    }

    #[test]
    fn legs_are_measured_apart_and_the_whole_run_across_them() {
        let mut m = SurfaceMeter::new([ChannelLimits::default(); 5], 0.5);
        for k in 0..=20 {
            let t = f64::from(k) * 0.5;
            let leg = usize::from(t >= 5.0);
            let s = StepSample {
                bank_rad: if leg == 0 { 0.1 } else { -0.2 },
                surfaces: None,
            };
            m.push(t, leg, &s);
        }
        let s = m.summary();
        assert!((s.sample_rate_hz - 2.0).abs() < 1e-12);
        assert_eq!(s.legs.len(), 2);
        assert_eq!(
            (s.legs[1].leg, s.legs[1].start_s, s.legs[1].end_s),
            (1, 5.0, 10.0)
        );
        let b0 = s.legs[0].channels.bank.unwrap();
        let b1 = s.legs[1].channels.bank.unwrap();
        assert!((b0.max_abs - 0.1f64.to_degrees()).abs() < 1e-12);
        assert!((b1.max_abs - 0.2f64.to_degrees()).abs() < 1e-12);
        // The step between legs is in the whole run's variation only.
        assert!(b0.tv_per_min == 0.0 && b1.tv_per_min == 0.0);
        let whole = s.whole_run.bank.unwrap();
        assert!((whole.tv_per_min - 0.3f64.to_degrees() / (10.0 / 60.0)).abs() < 1e-9);
        assert!(s.whole_run.aileron.is_none());
    }

    #[test]
    fn non_finite_and_repeated_samples_do_not_corrupt_the_figures() {
        let mut m = ChannelMeter::new(lim(None, None));
        m.push(0.0, 1.0);
        m.push(1.0, f64::NAN);
        m.push(1.0, 1.0);
        m.push(1.0, 3.0); // same instant: a level, not an interval
        m.push(2.0, 1.0);
        let f = m.figures().unwrap();
        assert_eq!(f.samples, 4);
        assert!((f.duration_s - 2.0).abs() < 1e-12);
        assert!((f.max_abs - 3.0).abs() < 1e-12);
        assert!((f.tv_per_min - 0.0).abs() < 1e-12, "{}", f.tv_per_min);
    }
}
