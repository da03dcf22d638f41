//! Online statistics for the summary, in memory that does not grow with
//! the flight: sums for the RMS values, running maxima, and the quantiles
//! of [`crate::records::quantiles`] for the 95th percentile.

use std::collections::BTreeMap;

pub use crate::records::quantiles::{EXACT_SAMPLES, Quantiles, SKETCH_RELATIVE_ERROR};
use crate::records::summary::{Convergence, ErrorStats, LegSummary};
use crate::scenario::Metrics;

/// One summary sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// y₁, m.
    pub y1_m: f64,
    /// ψ̃, rad.
    pub psi_tilde_rad: f64,
    /// Bank reference at the limit.
    pub saturated: bool,
    /// Altitude minus the altitude reference, m.
    pub altitude_error_m: f64,
    /// Target leg.
    pub leg: usize,
}

/// Error statistics accumulated online.
#[derive(Debug, Clone, Default)]
pub struct ErrorAccumulator {
    n: usize,
    sum_y2: f64,
    sum_p2: f64,
    max_y: f64,
    max_p: f64,
    saturated: usize,
    abs_y: Quantiles,
    sum_h2: f64,
    max_h: f64,
}

impl ErrorAccumulator {
    /// Adds a sample.
    pub fn push(&mut self, s: &Sample) {
        self.n += 1;
        self.sum_y2 += s.y1_m * s.y1_m;
        self.sum_p2 += s.psi_tilde_rad * s.psi_tilde_rad;
        self.max_y = self.max_y.max(s.y1_m.abs());
        self.max_p = self.max_p.max(s.psi_tilde_rad.abs());
        self.saturated += usize::from(s.saturated);
        self.abs_y.push(s.y1_m.abs());
        self.sum_h2 += s.altitude_error_m * s.altitude_error_m;
        self.max_h = self.max_h.max(s.altitude_error_m.abs());
    }

    /// The statistics, or `None` with no samples.
    pub fn stats(&self) -> Option<ErrorStats> {
        let n = self.n;
        (n > 0).then(|| ErrorStats {
            samples: n,
            y1_rms_m: (self.sum_y2 / n as f64).sqrt(),
            y1_p95_m: self.abs_y.quantile(0.95),
            y1_max_m: self.max_y,
            psi_tilde_rms_rad: (self.sum_p2 / n as f64).sqrt(),
            psi_tilde_max_rad: self.max_p,
            bank_saturation_fraction: self.saturated as f64 / n as f64,
            altitude_error_rms_m: (self.sum_h2 / n as f64).sqrt(),
            altitude_error_max_m: self.max_h,
        })
    }
}

#[derive(Debug, Clone)]
struct LegAccumulator {
    leg: usize,
    start_s: f64,
    end_s: f64,
    whole: ErrorAccumulator,
    after: ErrorAccumulator,
}

/// Everything the summary says about y₁ and ψ̃: convergence, and the
/// statistics of the whole run, after settling, after convergence and per
/// leg, fed one sample at a time.
#[derive(Debug, Clone)]
pub struct TrackingStats {
    criteria: Metrics,
    whole: ErrorAccumulator,
    settled: ErrorAccumulator,
    after: ErrorAccumulator,
    /// Legs in order of first appearance.
    legs: Vec<LegAccumulator>,
    leg_index: BTreeMap<usize, usize>,
    /// Start of the current window within the bounds, and its samples
    /// (at most `hold_s` of them), until convergence.
    window_start: Option<f64>,
    window: Vec<Sample>,
    converged_at: Option<f64>,
    /// Samples after convergence outside the bounds.
    outside_after: usize,
}

impl TrackingStats {
    /// Empty statistics judged by `criteria`.
    pub fn new(criteria: &Metrics) -> Self {
        Self {
            criteria: *criteria,
            whole: ErrorAccumulator::default(),
            settled: ErrorAccumulator::default(),
            after: ErrorAccumulator::default(),
            legs: Vec::new(),
            leg_index: BTreeMap::new(),
            window_start: None,
            window: Vec::new(),
            converged_at: None,
            outside_after: 0,
        }
    }

    fn leg(&mut self, s: &Sample) -> &mut LegAccumulator {
        let next = self.legs.len();
        let i = *self.leg_index.entry(s.leg).or_insert(next);
        if i == next {
            self.legs.push(LegAccumulator {
                leg: s.leg,
                start_s: s.t_s,
                end_s: s.t_s,
                whole: ErrorAccumulator::default(),
                after: ErrorAccumulator::default(),
            });
        }
        &mut self.legs[i]
    }

    /// Whether `s` is within the convergence bounds.
    fn within(&self, s: &Sample) -> bool {
        let m = &self.criteria;
        s.y1_m.abs() <= m.converge_y1_m && s.psi_tilde_rad.abs() <= m.converge_psi_deg.to_radians()
    }

    fn push_after(&mut self, s: &Sample) {
        self.outside_after += usize::from(!self.within(s));
        self.after.push(s);
        self.leg(s).after.push(s);
    }

    /// Adds a sample (in time order).
    pub fn push(&mut self, s: Sample) {
        self.whole.push(&s);
        if s.t_s >= self.criteria.settle_s {
            self.settled.push(&s);
        }
        let leg = self.leg(&s);
        leg.start_s = leg.start_s.min(s.t_s);
        leg.end_s = leg.end_s.max(s.t_s);
        leg.whole.push(&s);
        if self.converged_at.is_some() {
            self.push_after(&s);
            return;
        }
        if !self.within(&s) {
            self.window_start = None;
            self.window.clear();
            return;
        }
        let t0 = *self.window_start.get_or_insert(s.t_s);
        self.window.push(s);
        if s.t_s - t0 >= self.criteria.converge_hold_s {
            self.converged_at = Some(t0);
            let window = std::mem::take(&mut self.window);
            for w in &window {
                self.push_after(w);
            }
        }
    }

    /// The convergence figures.
    pub fn convergence(&self) -> Convergence {
        Convergence {
            converged: self.converged_at.is_some(),
            time_s: self.converged_at,
            outside_after_fraction: self
                .after_convergence()
                .map(|a| self.outside_after as f64 / a.samples as f64),
            ..Convergence::pending(&self.criteria)
        }
    }

    /// Statistics over the whole run.
    pub fn whole_run(&self) -> Option<ErrorStats> {
        self.whole.stats()
    }

    /// Statistics after convergence.
    pub fn after_convergence(&self) -> Option<ErrorStats> {
        self.after.stats()
    }

    /// Statistics from `settle_s` on.
    pub fn after_settling(&self) -> Option<ErrorStats> {
        self.settled.stats()
    }

    /// Per-leg figures, in order of first appearance.
    pub fn legs(&self) -> Vec<LegSummary> {
        self.legs
            .iter()
            .map(|l| LegSummary {
                leg: l.leg,
                start_s: l.start_s,
                end_s: l.end_s,
                after_convergence: l.after.stats(),
                whole_leg: l.whole.stats(),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, y: f64, p: f64, leg: usize) -> Sample {
        Sample {
            t_s: t,
            y1_m: y,
            psi_tilde_rad: p,
            saturated: y > 50.0,
            altitude_error_m: 0.01 * y,
            leg,
        }
    }

    fn criteria(hold: f64) -> Metrics {
        Metrics {
            converge_y1_m: 5.0,
            converge_psi_deg: 10.0,
            converge_hold_s: hold,
            settle_s: 0.0,
            rate_hz: 10.0,
        }
    }

    #[test]
    fn stats_have_known_values() {
        let mut acc = ErrorAccumulator::default();
        for k in 1..=20 {
            acc.push(&sample(f64::from(k), f64::from(k), 0.1, 0));
        }
        let st = acc.stats().unwrap();
        assert_eq!(st.samples, 20);
        assert!((st.y1_p95_m - 19.0).abs() < 1e-12);
        assert!((st.y1_max_m - 20.0).abs() < 1e-12);
        let rms = ((1..=20).map(|k| f64::from(k * k)).sum::<f64>() / 20.0).sqrt();
        assert!((st.y1_rms_m - rms).abs() < 1e-12);
        assert!((st.psi_tilde_rms_rad - 0.1).abs() < 1e-12);
        assert!(ErrorAccumulator::default().stats().is_none());
    }

    #[test]
    fn convergence_needs_the_whole_window() {
        let ys = [100.0, 3.0, 2.0, 50.0, 2.0, 1.0, 1.0, 1.0, 60.0];
        let mut st = TrackingStats::new(&criteria(3.0));
        for (k, y) in ys.iter().enumerate() {
            st.push(sample(k as f64, *y, 0.0, k / 5));
        }
        assert_eq!(st.convergence().time_s, Some(4.0));
        let l = st.legs();
        assert_eq!(l.len(), 2);
        assert_eq!(l[0].after_convergence.unwrap().samples, 1);
        assert_eq!((l[1].start_s, l[1].end_s), (5.0, 8.0));
        // After convergence: samples 4..=8.
        assert_eq!(st.after_convergence().unwrap().samples, 5);
        assert_eq!(st.whole_run().unwrap().samples, 9);
        // Of those five, the last (60 m) is outside the 5 m bound.
        assert_eq!(st.convergence().outside_after_fraction, Some(0.2));
        let pending = TrackingStats::new(&criteria(3.0));
        assert_eq!(pending.convergence().outside_after_fraction, None);
    }

    /// Against the exact nearest-rank percentile of the same values: equal
    /// while exact, within the stated relative error once sketched.
    #[test]
    fn quantiles_are_exact_then_within_the_sketch_bound() {
        let mut rng = crate::rng::Rng::stream(5, "quantiles");
        let values: Vec<f64> = (0..EXACT_SAMPLES + 50_000)
            .map(|_| (30.0 * rng.normal()).abs())
            .collect();
        let exact = |v: &[f64], q: f64| {
            let mut s = v.to_vec();
            s.sort_by(f64::total_cmp);
            s[((q * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1]
        };
        let mut q = Quantiles::default();
        for v in &values[..1000] {
            q.push(*v);
        }
        assert!(q.is_exact());
        // Exact: the very same value as the sorted nearest rank.
        assert_eq!(
            q.quantile(0.95).to_bits(),
            exact(&values[..1000], 0.95).to_bits()
        );
        for v in &values[1000..] {
            q.push(*v);
        }
        assert!(!q.is_exact());
        for p in [0.5, 0.95, 0.99] {
            let (got, want) = (q.quantile(p), exact(&values, p));
            assert!(
                (got / want - 1.0).abs() <= SKETCH_RELATIVE_ERROR,
                "q{p}: sketch {got}, exact {want}"
            );
        }
    }
}
