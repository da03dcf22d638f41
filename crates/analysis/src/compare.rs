//! Surface-deflection profiles compared between runs: the seed's stated
//! future work ("the control system will be analysed from the control
//! surface deflections profile perspective … wear and tear").
//!
//! Per channel (aileron, elevator, rudder, bank, throttle), over a common
//! time window: maximum |δ|, RMS, 95th percentile of |δ|, RMS of the
//! deflection rate, total variation per minute (a wear proxy: the travel a
//! servo makes per minute), the fraction of time beyond a linear-range
//! threshold and the time at the travel limit. Throttle also gets its
//! integral (an energy proxy: throttle·seconds; × the motor's rated power
//! for joules).

use gtt_sim::log::LogRow;
use gtt_sim::summary::Frame;
use serde::Serialize;

use crate::runlog::RunLog;

/// A channel of a profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Channel {
    /// `aileron_rad`.
    Aileron,
    /// `elevator_rad`.
    Elevator,
    /// `rudder_rad`.
    Rudder,
    /// `bank_rad`.
    Bank,
    /// `throttle` (0–1).
    Throttle,
}

impl Channel {
    /// Every channel, in report order.
    pub const ALL: [Channel; 5] = [
        Channel::Aileron,
        Channel::Elevator,
        Channel::Rudder,
        Channel::Bank,
        Channel::Throttle,
    ];

    /// The channel's value in a log row (SI: rad, or 0–1 for throttle),
    /// where the run has it.
    pub fn value(self, r: &LogRow) -> Option<f64> {
        match self {
            Channel::Aileron => r.aileron_rad,
            Channel::Elevator => r.elevator_rad,
            Channel::Rudder => r.rudder_rad,
            Channel::Bank => Some(r.bank_rad),
            Channel::Throttle => r.throttle,
        }
    }

    /// Name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Aileron => "aileron",
            Channel::Elevator => "elevator",
            Channel::Rudder => "rudder",
            Channel::Bank => "bank",
            Channel::Throttle => "throttle",
        }
    }

    /// Report unit: degrees for angles, the 0–1 range for throttle.
    pub fn scale(self) -> f64 {
        if self == Channel::Throttle {
            1.0
        } else {
            180.0 / std::f64::consts::PI
        }
    }

    /// Unit label.
    pub fn unit(self) -> &'static str {
        if self == Channel::Throttle { "" } else { "deg" }
    }
}

/// Thresholds of the metrics, in report units: a run's own, from its
/// model's adaptor file and its script's bank limit (both recorded in its
/// summary's frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limits {
    /// Where aileron, elevator and rudder leave their linear range (deg).
    pub linear_deg: [f64; 3],
    /// Travel limits (deg) of aileron, elevator, rudder; the bank limit.
    pub travel_deg: [f64; 4],
}

impl Limits {
    /// The limits of the run whose summary has `frame`.
    pub fn from_frame(frame: &Frame) -> Self {
        let sf = |name: &str| frame.surfaces.get(name).copied();
        let names = ["aileron", "elevator", "rudder"];
        let mut out = Self {
            linear_deg: [f64::NAN; 3],
            travel_deg: [f64::NAN, f64::NAN, f64::NAN, frame.bank_limit_deg],
        };
        for (k, name) in names.into_iter().enumerate() {
            if let Some(l) = sf(name) {
                out.linear_deg[k] = l.linear_deg;
                out.travel_deg[k] = l.travel_deg;
            }
        }
        out
    }

    /// The linear threshold of channel `k` of [`Channel::ALL`] (surfaces
    /// only).
    pub fn linear(&self, k: usize) -> Option<f64> {
        self.linear_deg.get(k).copied().filter(|v| v.is_finite())
    }

    /// The travel limit of channel `k` of [`Channel::ALL`] (surfaces and
    /// bank).
    pub fn travel(&self, k: usize) -> Option<f64> {
        self.travel_deg.get(k).copied().filter(|v| v.is_finite())
    }
}

/// The metrics of one channel of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelMetrics {
    /// Samples.
    pub samples: usize,
    /// Maximum |δ|.
    pub max_abs: f64,
    /// RMS of δ.
    pub rms: f64,
    /// 95th percentile of |δ| (nearest rank).
    pub p95_abs: f64,
    /// RMS of the deflection rate, per second.
    pub rate_rms: f64,
    /// Total variation per minute: Σ|Δδ| / minutes.
    pub tv_per_min: f64,
    /// Fraction of the time beyond the linear threshold (surfaces only).
    pub frac_beyond_linear: f64,
    /// Time at the travel limit, s (within 0.1 of it).
    pub time_at_limit_s: f64,
    /// ∫ δ dt: for throttle, the energy proxy in throttle·seconds.
    pub integral: f64,
}

/// Metrics of a profile `(t, δ)` in report units (the samples must be in
/// time order; non-finite samples are skipped).
pub fn metrics(
    t: &[f64],
    v: &[f64],
    linear: Option<f64>,
    limit: Option<f64>,
) -> Option<ChannelMetrics> {
    let pts: Vec<(f64, f64)> = t
        .iter()
        .zip(v)
        .filter(|(t, v)| t.is_finite() && v.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len();
    let mut abs: Vec<f64> = pts.iter().map(|p| p.1.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let rms = (pts.iter().map(|p| p.1 * p.1).sum::<f64>() / n as f64).sqrt();
    let (mut tv, mut rate_sq, mut integral, mut beyond, mut at_limit, mut dur) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for w in pts.windows(2) {
        let dt = w[1].0 - w[0].0;
        if dt <= 0.0 {
            continue;
        }
        let d = w[1].1 - w[0].1;
        tv += d.abs();
        rate_sq += (d / dt).powi(2) * dt;
        integral += 0.5 * (w[0].1 + w[1].1) * dt;
        if linear.is_some_and(|l| w[0].1.abs() > l) {
            beyond += dt;
        }
        if limit.is_some_and(|l| w[0].1.abs() >= l - 0.1) {
            at_limit += dt;
        }
        dur += dt;
    }
    let dur = dur.max(f64::MIN_POSITIVE);
    Some(ChannelMetrics {
        samples: n,
        max_abs: abs[n - 1],
        rms,
        p95_abs: abs[((0.95 * n as f64).ceil() as usize).clamp(1, n) - 1],
        rate_rms: (rate_sq / dur).sqrt(),
        tv_per_min: tv / (dur / 60.0),
        frac_beyond_linear: beyond / dur,
        time_at_limit_s: at_limit,
        integral,
    })
}

/// How runs are aligned in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// On simulation time.
    Time,
    /// On the start of a target leg (each run's own).
    LegStart(usize),
}

/// One run's profile metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunProfile {
    /// The run's name (its folder).
    pub name: String,
    /// The limits it was judged with (its own model's).
    pub limits: Limits,
    /// Per channel; `None` where the run has no data (a kinematic plant has
    /// no surfaces).
    pub channels: Vec<(Channel, Option<ChannelMetrics>)>,
}

/// The comparison of several runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The window compared, in aligned time, s.
    pub window_s: (f64, f64),
    /// The runs.
    pub runs: Vec<RunProfile>,
    /// What the reader should know: length differences, missing data.
    pub notes: Vec<String>,
}

/// Why runs cannot be compared.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum CompareError {
    /// A run has no `t_s` or no rows.
    #[error("{0}: the log has no rows")]
    Empty(String),
    /// The alignment event is missing in a run.
    #[error("{run}: no target leg {leg} to align on (the run has legs {have})")]
    NoLeg {
        /// The run.
        run: String,
        /// The leg asked for.
        leg: usize,
        /// The legs it has.
        have: String,
    },
    /// The aligned runs do not overlap.
    #[error("the runs do not overlap in aligned time")]
    NoOverlap,
}

/// A run to compare: its name, log and limits.
pub struct RunInput<'a> {
    /// Name in reports.
    pub name: &'a str,
    /// Its log.
    pub log: &'a RunLog,
    /// Its limits.
    pub limits: Limits,
}

/// antex_x02's limits, for tests that need some: 15° linear range;
/// travel 20°, 26°, 20°; a 25° bank limit.
#[cfg(test)]
pub(crate) fn test_limits() -> Limits {
    Limits {
        linear_deg: [15.0; 3],
        travel_deg: [20.0, 26.0, 20.0, 25.0],
    }
}

/// The time at which `log`'s target leg `leg` starts.
pub fn leg_start(log: &RunLog, leg: usize) -> Option<f64> {
    log.rows()
        .iter()
        .find(|r| r.target_leg == leg)
        .map(|r| r.t_s)
}

/// Compares runs over their common window after alignment.
pub fn compare(runs: &[RunInput<'_>], align: Align) -> Result<Comparison, CompareError> {
    let mut shifted: Vec<(&RunInput<'_>, Vec<f64>)> = Vec::new();
    for run in runs {
        let name = run.name;
        let rows = run.log.rows();
        if rows.is_empty() {
            return Err(CompareError::Empty(name.to_owned()));
        }
        let t0 = match align {
            Align::Time => 0.0,
            Align::LegStart(leg) => {
                let i = rows
                    .iter()
                    .position(|r| r.target_leg == leg)
                    .ok_or_else(|| {
                        let mut have: Vec<usize> = rows.iter().map(|r| r.target_leg).collect();
                        have.dedup();
                        CompareError::NoLeg {
                            run: name.to_owned(),
                            leg,
                            have: have
                                .iter()
                                .map(|l| l.to_string())
                                .collect::<Vec<_>>()
                                .join(", "),
                        }
                    })?;
                rows[i].t_s
            }
        };
        shifted.push((run, rows.iter().map(|r| r.t_s - t0).collect()));
    }
    let start = shifted
        .iter()
        .map(|s| s.1[0])
        .fold(f64::NEG_INFINITY, f64::max);
    let end = shifted
        .iter()
        .map(|s| s.1[s.1.len() - 1])
        .fold(f64::INFINITY, f64::min);
    if end <= start {
        return Err(CompareError::NoOverlap);
    }
    let mut notes = Vec::new();
    let lengths: Vec<f64> = shifted
        .iter()
        .map(|s| s.1[s.1.len() - 1] - s.1[0])
        .collect();
    if lengths.iter().any(|l| (l - lengths[0]).abs() > 0.5) {
        notes.push(format!(
            "the runs differ in length ({}); compared over their common {:.1} s",
            shifted
                .iter()
                .zip(&lengths)
                .map(|(s, l)| format!("{} {l:.1} s", s.0.name))
                .collect::<Vec<_>>()
                .join(", "),
            end - start
        ));
    }
    let mut out = Vec::new();
    for (run, t) in &shifted {
        let (name, rows, limits) = (run.name, run.log.rows(), run.limits);
        let idx: Vec<usize> = (0..t.len())
            .filter(|&i| t[i] >= start - 1e-9 && t[i] <= end + 1e-9)
            .collect();
        let tw: Vec<f64> = idx.iter().map(|&i| t[i]).collect();
        let mut channels = Vec::new();
        for (k, ch) in Channel::ALL.into_iter().enumerate() {
            let vw: Vec<f64> = idx
                .iter()
                .map(|&i| ch.value(&rows[i]).map_or(f64::NAN, |v| v * ch.scale()))
                .collect();
            let m = metrics(&tw, &vw, limits.linear(k), limits.travel(k));
            if m.is_none() {
                notes.push(format!(
                    "{name} has no {} data (a kinematic plant has no surfaces): left out",
                    ch.name()
                ));
            }
            channels.push((ch, m));
        }
        out.push(RunProfile {
            name: name.to_owned(),
            limits,
            channels,
        });
    }
    Ok(Comparison {
        window_s: (start, end),
        runs: out,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A sine of amplitude A (deg) and frequency f over whole periods has
    /// known metrics: max A, RMS A/√2, rate RMS 2πfA/√2, total variation
    /// 4A per period.
    #[test]
    fn sine_profile_has_known_metrics() {
        let (a, f) = (10.0, 0.2);
        let t: Vec<f64> = (0..=10_000).map(|k| f64::from(k) * 0.005).collect(); // 50 s, 10 periods
        let v: Vec<f64> = t.iter().map(|t| a * (2.0 * PI * f * t).sin()).collect();
        let m = metrics(&t, &v, Some(5.0), Some(10.0)).unwrap();
        assert!((m.max_abs - a).abs() < 1e-3);
        assert!((m.rms - a / 2f64.sqrt()).abs() < 1e-3, "{}", m.rms);
        assert!(
            (m.rate_rms - 2.0 * PI * f * a / 2f64.sqrt()).abs() < 1e-3,
            "{}",
            m.rate_rms
        );
        // 10 periods × 4A in 50 s = 400° in 5/6 min.
        assert!(
            (m.tv_per_min - 400.0 / (50.0 / 60.0)).abs() < 0.1,
            "{}",
            m.tv_per_min
        );
        // |sin| > 1/2 for 2/3 of the time.
        assert!(
            (m.frac_beyond_linear - 2.0 / 3.0).abs() < 1e-3,
            "{}",
            m.frac_beyond_linear
        );
        // p95 of |A sin|: A sin(0.95·π/2).
        assert!(
            (m.p95_abs - a * (0.95 * PI / 2.0).sin()).abs() < 0.01,
            "{}",
            m.p95_abs
        );
        assert!(m.integral.abs() < 1e-6);
    }

    #[test]
    fn constant_at_the_limit_and_throttle_integral() {
        let t: Vec<f64> = (0..=100).map(f64::from).collect();
        let at = metrics(&t, &[20.0; 101], Some(15.0), Some(20.0)).unwrap();
        assert!(
            (at.time_at_limit_s - 100.0).abs() < 1e-9
                && (at.frac_beyond_linear - 1.0).abs() < 1e-12
        );
        assert!(at.tv_per_min.abs() < 1e-12 && at.rate_rms.abs() < 1e-12);
        let thr = metrics(&t, &[0.4; 101], None, None).unwrap();
        assert!((thr.integral - 40.0).abs() < 1e-9);
        assert!(metrics(&[0.0], &[1.0], None, None).is_none());
    }

    /// A test log: rows at the given times with surfaces (a 6-DOF run) or
    /// without (a kinematic run), bank and target leg.
    fn log(rows: &[(f64, Option<f64>, f64, usize)]) -> RunLog {
        RunLog::from_rows(
            rows.iter()
                .map(|&(t, ail, bank, leg)| {
                    let mut r = LogRow {
                        t_s: t,
                        bank_rad: bank,
                        target_leg: leg,
                        ..LogRow::default()
                    };
                    if let Some(a) = ail {
                        r.set_surfaces(Some(gtt_sim::plant::Surfaces {
                            aileron_rad: a,
                            elevator_rad: 0.0,
                            rudder_rad: 0.0,
                            throttle: 0.4,
                        }));
                    }
                    r
                })
                .collect(),
        )
    }

    fn limits() -> Limits {
        test_limits()
    }

    fn input<'a>(name: &'a str, log: &'a RunLog) -> RunInput<'a> {
        RunInput {
            name,
            log,
            limits: limits(),
        }
    }

    #[test]
    fn runs_of_different_length_and_missing_columns_are_noted() {
        let a = log(&[
            (0.0, Some(0.0), 0.0, 0),
            (1.0, Some(0.1), 0.1, 0),
            (2.0, Some(0.0), 0.2, 1),
            (3.0, Some(0.1), 0.1, 1),
        ]);
        let b = log(&[
            (0.0, None, 0.0, 0),
            (1.0, None, 0.1, 0),
            (2.0, None, 0.1, 1),
        ]);
        let c = compare(&[input("a", &a), input("b", &b)], Align::Time).unwrap();
        assert_eq!(c.window_s, (0.0, 2.0));
        assert!(
            c.notes.iter().any(|n| n.contains("differ in length")),
            "{:?}",
            c.notes
        );
        assert!(
            c.notes.iter().any(|n| n.contains("b has no aileron")),
            "{:?}",
            c.notes
        );
        assert!(c.runs[1].channels[0].1.is_none() && c.runs[1].channels[3].1.is_some());
        // Aligned on leg 1 (at 2 s in both): the window is [−2, 0].
        let c = compare(&[input("a", &a), input("b", &b)], Align::LegStart(1)).unwrap();
        assert_eq!(c.window_s, (-2.0, 0.0));
        // x ends where its leg 1 starts; y's leg 1 starts at once: aligned,
        // they touch at one instant only.
        let x = log(&[(0.0, None, 0.0, 0), (1.0, None, 0.0, 1)]);
        let y = log(&[(0.0, None, 0.0, 1), (5.0, None, 0.0, 1)]);
        let err = compare(&[input("x", &x), input("y", &y)], Align::LegStart(1)).unwrap_err();
        assert_eq!(err, CompareError::NoOverlap);
        let err = compare(&[input("a", &a)], Align::LegStart(7)).unwrap_err();
        assert!(
            err.to_string().contains("no target leg 7") && err.to_string().contains("0, 1"),
            "{err}"
        );
    }

    #[test]
    fn limits_come_from_the_runs_frame() {
        let mut surfaces = std::collections::BTreeMap::new();
        for (n, t, l) in [
            ("aileron", 20.0, 15.0),
            ("elevator", 26.0, 14.0),
            ("rudder", 30.0, 12.0),
        ] {
            surfaces.insert(
                n.to_owned(),
                gtt_sim::summary::SurfaceLimits {
                    travel_deg: t,
                    linear_deg: l,
                },
            );
        }
        let frame = Frame {
            origin_lat_deg: 0.0,
            origin_lon_deg: 0.0,
            ground_elevation_m: 0.0,
            radius_m: 200.0,
            bank_limit_deg: 30.0,
            model: "x".into(),
            surfaces,
        };
        let l = Limits::from_frame(&frame);
        // Copied, not computed: exact.
        assert_eq!(
            l.linear_deg.map(f64::to_bits),
            [15.0, 14.0, 12.0].map(f64::to_bits)
        );
        assert_eq!(
            l.travel_deg.map(f64::to_bits),
            [20.0, 26.0, 30.0, 30.0].map(f64::to_bits)
        );
        assert_eq!(l.linear(3), None);
        assert_eq!(l.travel(4), None);
    }
}
