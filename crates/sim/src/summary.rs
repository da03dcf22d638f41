//! The run summary: convergence, error statistics after convergence, bank
//! saturation, guards and link figures, overall and per target leg.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::link::ChannelStats;
use crate::scenario::Metrics;

/// One log tick's figures, kept for the summary.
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
    /// Target leg.
    pub leg: usize,
}

/// Error statistics over a set of samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorStats {
    /// Samples (log ticks) counted.
    pub samples: usize,
    /// RMS of y₁, m.
    pub y1_rms_m: f64,
    /// 95th percentile of |y₁|, m.
    pub y1_p95_m: f64,
    /// Maximum |y₁|, m.
    pub y1_max_m: f64,
    /// RMS of ψ̃, rad.
    pub psi_tilde_rms_rad: f64,
    /// Maximum |ψ̃|, rad.
    pub psi_tilde_max_rad: f64,
    /// Fraction of samples with the bank reference at its limit.
    pub bank_saturation_fraction: f64,
}

impl ErrorStats {
    /// Statistics of `samples`, or `None` if there are none.
    pub fn of<'a>(samples: impl Iterator<Item = &'a Sample>) -> Option<Self> {
        let mut abs_y: Vec<f64> = Vec::new();
        let (mut sy, mut sp, mut mp, mut sat) = (0.0, 0.0, 0.0_f64, 0usize);
        for s in samples {
            abs_y.push(s.y1_m.abs());
            sy += s.y1_m * s.y1_m;
            sp += s.psi_tilde_rad * s.psi_tilde_rad;
            mp = mp.max(s.psi_tilde_rad.abs());
            sat += usize::from(s.saturated);
        }
        let n = abs_y.len();
        if n == 0 {
            return None;
        }
        abs_y.sort_by(f64::total_cmp);
        // Nearest-rank percentile.
        let p95 = abs_y[((0.95 * n as f64).ceil() as usize).clamp(1, n) - 1];
        Some(Self {
            samples: n,
            y1_rms_m: (sy / n as f64).sqrt(),
            y1_p95_m: p95,
            y1_max_m: abs_y[n - 1],
            psi_tilde_rms_rad: (sp / n as f64).sqrt(),
            psi_tilde_max_rad: mp,
            bank_saturation_fraction: sat as f64 / n as f64,
        })
    }
}

/// When the run converged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Convergence {
    /// Whether both errors stayed within bounds for `hold_s`.
    pub converged: bool,
    /// Start of the first such window, s.
    pub time_s: Option<f64>,
    /// |y₁| bound, m.
    pub y1_bound_m: f64,
    /// |ψ̃| bound, rad.
    pub psi_tilde_bound_rad: f64,
    /// Required window, s.
    pub hold_s: f64,
}

/// Per-leg figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegSummary {
    /// Leg index.
    pub leg: usize,
    /// First sample time in the leg, s.
    pub start_s: f64,
    /// Last sample time in the leg, s.
    pub end_s: f64,
    /// Statistics over the leg's samples after convergence.
    pub after_convergence: Option<ErrorStats>,
    /// Statistics over all the leg's samples.
    pub whole_leg: Option<ErrorStats>,
}

/// Link figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkSummary {
    /// Telemetry (UAV → ground).
    pub downlink: ChannelStats,
    /// Commands (ground → UAV).
    pub uplink: ChannelStats,
    /// Time in `hold`, s.
    pub hold_s: f64,
    /// Time in `lost-comm`, s.
    pub lost_comm_s: f64,
    /// Time in `recovering`, s.
    pub recovering_s: f64,
    /// Times the watchdog entered `lost-comm`.
    pub lost_comm_entries: u64,
}

/// What the plots and the KML need to know of the run's frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct Frame {
    /// Origin latitude, deg.
    pub origin_lat_deg: f64,
    /// Origin longitude, deg.
    pub origin_lon_deg: f64,
    /// Ground elevation at the origin, m.
    pub ground_elevation_m: f64,
    /// Circle radius, m.
    pub radius_m: f64,
    /// Bank limit, deg.
    pub bank_limit_deg: f64,
}

/// The whole summary (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Plant name.
    pub plant: String,
    /// Seed.
    pub seed: u64,
    /// Scripted duration, s.
    pub duration_s: f64,
    /// Time actually simulated, s.
    pub simulated_s: f64,
    /// Whether the run reached its duration.
    pub complete: bool,
    /// Why it stopped early, if it did.
    pub stop_reason: Option<String>,
    /// Convergence.
    pub convergence: Convergence,
    /// Statistics after convergence (none if it never converged).
    pub after_convergence: Option<ErrorStats>,
    /// Statistics over the whole run.
    pub whole_run: Option<ErrorStats>,
    /// Statistics from `metrics.settle_s` on (the same window for every run).
    pub after_settling: Option<ErrorStats>,
    /// Law evaluations at the ground station.
    pub law_evaluations: u64,
    /// How many evaluations each guard acted in.
    pub guards: BTreeMap<String, u64>,
    /// Link.
    pub link: LinkSummary,
    /// Per target leg.
    pub legs: Vec<LegSummary>,
    /// The run's frame (for plots and maps).
    pub frame: Frame,
}

/// The first time both errors stay within bounds for `hold_s`.
pub fn convergence_time(samples: &[Sample], m: &Metrics) -> Option<f64> {
    let y_bound = m.converge_y1_m;
    let p_bound = m.converge_psi_deg.to_radians();
    let mut start: Option<f64> = None;
    for s in samples {
        let ok = s.y1_m.abs() <= y_bound && s.psi_tilde_rad.abs() <= p_bound;
        match (ok, start) {
            (true, None) => start = Some(s.t_s),
            (false, _) => start = None,
            _ => {}
        }
        if let Some(t0) = start
            && s.t_s - t0 >= m.converge_hold_s
        {
            return Some(t0);
        }
    }
    None
}

/// Per-leg statistics, legs in order of first appearance.
pub fn legs(samples: &[Sample], converged_at: Option<f64>) -> Vec<LegSummary> {
    let mut order: Vec<usize> = Vec::new();
    for s in samples {
        if order.last() != Some(&s.leg) && !order.contains(&s.leg) {
            order.push(s.leg);
        }
    }
    order
        .into_iter()
        .map(|leg| {
            let of_leg = || samples.iter().filter(move |s| s.leg == leg);
            let start_s = of_leg().map(|s| s.t_s).fold(f64::INFINITY, f64::min);
            let end_s = of_leg().map(|s| s.t_s).fold(f64::NEG_INFINITY, f64::max);
            LegSummary {
                leg,
                start_s,
                end_s,
                after_convergence: converged_at
                    .and_then(|t0| ErrorStats::of(of_leg().filter(|s| s.t_s >= t0))),
                whole_leg: ErrorStats::of(of_leg()),
            }
        })
        .collect()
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
            leg,
        }
    }

    #[test]
    fn stats_have_known_values() {
        let s: Vec<Sample> = (1..=20)
            .map(|k| sample(f64::from(k), f64::from(k), 0.1, 0))
            .collect();
        let st = ErrorStats::of(s.iter()).unwrap();
        assert_eq!(st.samples, 20);
        assert!((st.y1_p95_m - 19.0).abs() < 1e-12);
        assert!((st.y1_max_m - 20.0).abs() < 1e-12);
        let rms = ((1..=20).map(|k| f64::from(k * k)).sum::<f64>() / 20.0).sqrt();
        assert!((st.y1_rms_m - rms).abs() < 1e-12);
        assert!((st.psi_tilde_rms_rad - 0.1).abs() < 1e-12);
        assert!(ErrorStats::of([].iter()).is_none());
    }

    #[test]
    fn convergence_needs_the_whole_window() {
        let m = Metrics {
            converge_y1_m: 5.0,
            converge_psi_deg: 10.0,
            converge_hold_s: 3.0,
            settle_s: 0.0,
        };
        let ys = [100.0, 3.0, 2.0, 50.0, 2.0, 1.0, 1.0, 1.0, 60.0];
        let s: Vec<Sample> = ys
            .iter()
            .enumerate()
            .map(|(k, y)| sample(k as f64, *y, 0.0, k / 5))
            .collect();
        assert_eq!(convergence_time(&s, &m), Some(4.0));
        let l = legs(&s, Some(4.0));
        assert_eq!(l.len(), 2);
        assert_eq!(l[0].after_convergence.unwrap().samples, 1);
        assert_eq!((l[1].start_s, l[1].end_s), (5.0, 8.0));
    }
}
