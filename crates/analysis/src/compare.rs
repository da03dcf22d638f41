//! Surface-deflection profiles compared between runs: the seed's stated
//! future work ("the control system will be analysed from the control
//! surface deflections profile perspective … wear and tear").
//!
//! The figures compared are each run's own, measured by the runner at
//! every plant step ([`gtt_sim::records::surfaces`]) and kept in its
//! `summary.json`: over the whole flight when runs are aligned on time,
//! over a target leg when they are aligned on its start. The log is not
//! used for them (a 10 Hz log understates a 120 Hz model's aileron wear
//! 2.5×); it draws the overlays. [`from_log`] measures a log with the same
//! meter, for logs at the plant's rate and for tests.

use gtt_sim::records::summary::Summary;
pub use gtt_sim::records::surfaces::{
    ChannelFigures, ChannelLimits, ChannelSet, Limits, SetMeter, StepSample, SurfaceChannel,
    limits_of,
};
use serde::Serialize;

use crate::runlog::RunLog;

/// How runs are aligned in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// On simulation time: the whole flights are compared.
    Time,
    /// On the start of a target leg (each run's own): that leg is compared.
    LegStart(usize),
}

/// One run's profile figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunProfile {
    /// The run's name (its folder).
    pub name: String,
    /// The span the figures cover, s of the run's own time.
    pub span_s: (f64, f64),
    /// The rate they were measured at, Hz.
    pub sample_rate_hz: f64,
    /// The figures (judged by the run's own model's limits).
    pub channels: ChannelSet,
}

/// The comparison of several runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// What is compared: `whole run` or `leg N`.
    pub over: String,
    /// The runs.
    pub runs: Vec<RunProfile>,
    /// What the reader should know: length differences, missing data.
    pub notes: Vec<String>,
}

/// Why runs cannot be compared.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum CompareError {
    /// The alignment leg is missing in a run.
    #[error("{run}: no target leg {leg} to compare (the run has legs {have})")]
    NoLeg {
        /// The run.
        run: String,
        /// The leg asked for.
        leg: usize,
        /// The legs it has.
        have: String,
    },
}

/// A run to compare: its name and summary.
pub struct RunInput<'a> {
    /// Name in reports.
    pub name: &'a str,
    /// Its summary.
    pub summary: &'a Summary,
}

/// The time at which `log`'s target leg `leg` starts.
pub fn leg_start(log: &RunLog, leg: usize) -> Option<f64> {
    log.rows()
        .iter()
        .find(|r| r.target_leg == leg)
        .map(|r| r.t_s)
}

/// The figures of a logged series, measured row by row with the runner's
/// own meter and `limits`: equal to the summary's when the log was written
/// at the plant's rate, understated in rate and variation below it.
pub fn from_log(log: &RunLog, limits: &Limits) -> ChannelSet {
    let mut m = SetMeter::new(limits);
    for r in log.rows() {
        let s = StepSample {
            bank_rad: r.bank_rad,
            surfaces: r.surfaces(),
        };
        m.push(r.t_s, &s);
    }
    m.figures()
}

/// Compares the runs' full-rate figures: the whole flights, or one leg.
pub fn compare(runs: &[RunInput<'_>], align: Align) -> Result<Comparison, CompareError> {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    for run in runs {
        let sf = &run.summary.surfaces;
        let (span_s, channels) =
            match align {
                Align::Time => ((0.0, run.summary.simulated_s), sf.whole_run),
                Align::LegStart(leg) => {
                    let l = sf.legs.iter().find(|l| l.leg == leg).ok_or_else(|| {
                        CompareError::NoLeg {
                            run: run.name.to_owned(),
                            leg,
                            have: sf
                                .legs
                                .iter()
                                .map(|l| l.leg.to_string())
                                .collect::<Vec<_>>()
                                .join(", "),
                        }
                    })?;
                    ((l.start_s, l.end_s), l.channels)
                }
            };
        for ch in SurfaceChannel::ALL {
            if channels.get(ch).is_none() {
                notes.push(format!(
                    "{} has no {} data (a kinematic plant has no surfaces): left out",
                    run.name,
                    ch.name()
                ));
            }
        }
        out.push(RunProfile {
            name: run.name.to_owned(),
            span_s,
            sample_rate_hz: sf.sample_rate_hz,
            channels,
        });
    }
    let lengths: Vec<f64> = out.iter().map(|r| r.span_s.1 - r.span_s.0).collect();
    if lengths.iter().any(|l| (l - lengths[0]).abs() > 0.5) {
        notes.push(format!(
            "the spans differ in length ({}): maxima and integrals grow with it; rates, \
             RMS values and variation per minute do not",
            out.iter()
                .zip(&lengths)
                .map(|(r, l)| format!("{} {l:.1} s", r.name))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if out
        .iter()
        .any(|r| (r.sample_rate_hz - out[0].sample_rate_hz).abs() > 1e-9)
    {
        notes.push(
            "the runs were measured at different plant rates: rate RMS and variation \
             per minute grow with the rate"
                .into(),
        );
    }
    Ok(Comparison {
        over: match align {
            Align::Time => "whole run".into(),
            Align::LegStart(k) => format!("leg {k}"),
        },
        runs: out,
        notes,
    })
}

/// antex_x02's limits, for tests that need some: 15° linear range;
/// travel 20°, 26°, 20°; a 25° bank limit.
#[cfg(test)]
pub(crate) fn test_limits() -> Limits {
    let s = |travel| ChannelLimits {
        linear: Some(15.0),
        travel: Some(travel),
        rate: None,
        beyond: None,
    };
    [
        s(20.0),
        s(26.0),
        s(20.0),
        ChannelLimits {
            linear: None,
            travel: Some(25.0),
            rate: None,
            beyond: Some(26.0),
        },
        ChannelLimits::default(),
    ]
}

/// The example summary with the surface figures of `rows` metered at
/// `step_s` under [`test_limits`], for tests.
#[cfg(test)]
pub(crate) fn metered_example(rows: &[gtt_sim::records::log::LogRow], step_s: f64) -> Summary {
    let mut m = gtt_sim::records::surfaces::SurfaceMeter::new(test_limits(), step_s);
    for r in rows {
        let s = StepSample {
            bank_rad: r.bank_rad,
            surfaces: r.surfaces(),
        };
        m.push(r.t_s, r.target_leg, &s);
    }
    let mut s = Summary::example();
    s.surfaces = m.summary();
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use gtt_sim::records::log::LogRow;
    use gtt_sim::records::summary::Frame;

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
                        r.set_surfaces(Some(gtt_sim::aircraft::plant::Surfaces {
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

    /// A summary whose surface figures are the meter's of `log`.
    fn summary(log: &RunLog, step_s: f64) -> Summary {
        let mut s = metered_example(log.rows(), step_s);
        s.simulated_s = log.rows().last().map_or(0.0, |r| r.t_s);
        s
    }

    #[test]
    fn runs_are_compared_whole_or_by_leg_and_gaps_are_noted() {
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
        let (sa, sb) = (summary(&a, 1.0), summary(&b, 1.0));
        let runs = [
            RunInput {
                name: "a",
                summary: &sa,
            },
            RunInput {
                name: "b",
                summary: &sb,
            },
        ];
        let c = compare(&runs, Align::Time).unwrap();
        assert_eq!(c.over, "whole run");
        assert_eq!(c.runs[0].span_s, (0.0, 3.0));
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
        assert!(c.runs[1].channels.aileron.is_none() && c.runs[1].channels.bank.is_some());
        let c = compare(&runs, Align::LegStart(1)).unwrap();
        assert_eq!(c.runs[0].span_s, (2.0, 3.0));
        // b's leg 1 has one sample: no interval, no figures.
        assert!(c.runs[1].channels.bank.is_none());
        let err = compare(&runs, Align::LegStart(7)).unwrap_err();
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
                gtt_sim::records::summary::SurfaceLimits {
                    travel_deg: t,
                    linear_deg: l,
                    rate_deg_s: None,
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
            lost_comm: [0.0; 3],
        };
        let l = limits_of(&frame);
        // Copied, not computed: exact.
        let linear: Vec<Option<f64>> = l.iter().map(|c| c.linear).collect();
        let travel: Vec<Option<f64>> = l.iter().map(|c| c.travel).collect();
        assert_eq!(linear, [Some(15.0), Some(14.0), Some(12.0), None, None]);
        assert_eq!(
            travel,
            [Some(20.0), Some(26.0), Some(30.0), Some(30.0), None]
        );
    }
}
