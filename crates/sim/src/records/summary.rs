//! The run summary, `summary.json`: convergence, error statistics after
//! convergence, bank saturation, guards and link figures, overall and per
//! target leg. Written and read back through the same types.
//!
//! The statistics are computed online as the run goes ([`crate::records::stats`]),
//! on samples taken at `metrics.rate_hz` whatever the log rate, in memory
//! that does not grow with the flight's length.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::link::ChannelStats;
pub use crate::records::frame::{Frame, SurfaceLimits};
use crate::records::surfaces::{ChannelFigures, ChannelSet, LegSurfaces, SurfaceSummary};
use crate::scenario::feasible::Regime;

/// Error statistics over a set of samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorStats {
    /// Samples counted.
    pub samples: usize,
    /// RMS of y₁, m.
    pub y1_rms_m: f64,
    /// 95th percentile of |y₁|, m (nearest rank; exact up to
    /// [`crate::records::stats::EXACT_SAMPLES`] samples, within 0.1 % beyond).
    pub y1_p95_m: f64,
    /// Maximum |y₁|, m.
    pub y1_max_m: f64,
    /// RMS of ψ̃, rad.
    pub psi_tilde_rms_rad: f64,
    /// Maximum |ψ̃|, rad.
    pub psi_tilde_max_rad: f64,
    /// Fraction of samples with the bank reference at its limit.
    pub bank_saturation_fraction: f64,
    /// RMS of the altitude minus its reference, m (how well the inner
    /// loop holds altitude through the turns).
    pub altitude_error_rms_m: f64,
    /// Maximum |altitude − reference|, m.
    pub altitude_error_max_m: f64,
}

/// When the run converged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
    /// Fraction of the samples after convergence outside the bounds
    /// above (convergence is the first window held within them, not a
    /// promise that the errors stay there); none before convergence.
    #[serde(default)]
    pub outside_after_fraction: Option<f64>,
}

/// Per-leg figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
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

/// The whole summary (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Plant name.
    pub plant: String,
    /// The random generator's seed.
    pub seed: u64,
    /// The random generator's recipe ([`crate::rng::GENERATOR`]).
    pub generator: String,
    /// Scripted duration, s.
    pub duration_s: f64,
    /// Time actually simulated, s.
    pub simulated_s: f64,
    /// Whether the run reached its duration.
    pub complete: bool,
    /// Why it stopped early, if it did.
    pub stop_reason: Option<String>,
    /// The plant's step, s.
    pub plant_step_s: f64,
    /// Log rows per second.
    pub log_rate_hz: f64,
    /// Summary samples per second.
    pub metrics_rate_hz: f64,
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
    /// Surface, bank and throttle figures, measured at every plant step
    /// (not from the log: they do not depend on `log_rate_hz`), overall
    /// and per leg.
    pub surfaces: SurfaceSummary,
    /// What the aircraft could not fly but was flown anyway
    /// (`allow_infeasible`), and the hard regimes of the flight
    /// ([`crate::scenario::feasible`]); absent when there is neither.
    #[serde(default, skip_serializing_if = "Regime::is_empty")]
    pub regime: Regime,
    /// What the onboard camera saw and how well its pixels located the
    /// target (runs with a `[camera]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera: Option<crate::records::camera::CameraSummary>,
    /// The figures of the sensors a caller added to the run
    /// (`runner::RunOptions::sensors`), by sensor, then by figure (absent
    /// without any).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub sensors: BTreeMap<String, BTreeMap<String, f64>>,
    /// The run's frame (for plots and maps).
    pub frame: Frame,
    /// The physical bounds of the run's scenario, derived from its script
    /// and model ([`crate::scenario::bounds`]): what the report judges the
    /// figures above by (absent in summaries written before them).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub physical: Vec<crate::scenario::bounds::PhysicalBound>,
}

/// The surface name [`Summary::example`] uses.
const EXAMPLE_SURFACE: &str = "aileron";

/// Why a summary could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SummaryError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", file.display())]
    Io {
        /// The file.
        file: std::path::PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not a gtt summary.
    #[error("{}: not a gtt summary.json (written by gtt fly): {source}", file.display())]
    Format {
        /// The file.
        file: std::path::PathBuf,
        /// The underlying error (it names the line, column and field).
        source: serde_json::Error,
    },
}

impl Convergence {
    /// No convergence (yet), judged by `criteria`.
    pub fn pending(criteria: &crate::scenario::Metrics) -> Self {
        Self {
            converged: false,
            time_s: None,
            y1_bound_m: criteria.converge_y1_m,
            psi_tilde_bound_rad: criteria.converge_psi_deg.to_radians(),
            hold_s: criteria.converge_hold_s,
            outside_after_fraction: None,
        }
    }
}

impl Summary {
    /// The summary of a flight of `s` on `plant` (step `plant_step_s`)
    /// that simulated `simulated_s`, complete or stopped for `stop_reason`,
    /// with its surface figures: everything a run knows of itself, and
    /// nothing measured yet (not converged, no statistics, no law
    /// evaluations, no link traffic). The runner's stages and observers
    /// then fill in what they measured.
    pub fn begin(
        s: &crate::scenario::Scenario,
        plant: &str,
        plant_step_s: f64,
        simulated_s: f64,
        (complete, stop_reason): (bool, Option<String>),
        surfaces: SurfaceSummary,
    ) -> Self {
        Self {
            scenario: s.display_name().to_owned(),
            plant: plant.to_owned(),
            seed: s.seed,
            generator: crate::rng::GENERATOR.to_owned(),
            duration_s: s.duration_s,
            simulated_s,
            complete,
            stop_reason,
            plant_step_s,
            log_rate_hz: s.log_rate_hz,
            metrics_rate_hz: s.metrics.rate_hz,
            convergence: Convergence::pending(&s.metrics),
            after_convergence: None,
            whole_run: None,
            after_settling: None,
            law_evaluations: 0,
            guards: BTreeMap::new(),
            link: LinkSummary::default(),
            legs: Vec::new(),
            surfaces,
            regime: Regime::of(s),
            camera: None,
            sensors: BTreeMap::new(),
            frame: Frame::of(s),
            physical: crate::scenario::bounds::physical(s),
        }
    }

    /// A summary with every optional part present (each statistic, a leg,
    /// every guard, a surface): the schema of the keys a summary can have,
    /// for checking a key named elsewhere (a fidelity bound) before a run.
    pub fn example() -> Self {
        let stats = example_stats();
        Self {
            scenario: String::new(),
            plant: String::new(),
            seed: 0,
            generator: String::new(),
            duration_s: 0.0,
            simulated_s: 0.0,
            complete: true,
            stop_reason: Some(String::new()),
            plant_step_s: 0.0,
            log_rate_hz: 0.0,
            metrics_rate_hz: 0.0,
            convergence: Convergence {
                converged: true,
                time_s: Some(0.0),
                y1_bound_m: 0.0,
                psi_tilde_bound_rad: 0.0,
                hold_s: 0.0,
                outside_after_fraction: Some(0.0),
            },
            after_convergence: Some(stats),
            whole_run: Some(stats),
            after_settling: Some(stats),
            law_evaluations: 0,
            guards: gtt_guidance::law::Guard::ALL
                .iter()
                .map(|g| (g.name().to_owned(), 0))
                .collect(),
            link: LinkSummary::default(),
            legs: vec![LegSummary {
                leg: 0,
                start_s: 0.0,
                end_s: 0.0,
                after_convergence: Some(stats),
                whole_leg: Some(stats),
            }],
            surfaces: example_surfaces(),
            regime: Regime {
                infeasible: vec![String::new()],
                notes: vec![String::new()],
            },
            camera: Some(crate::records::camera::CameraSummary::example()),
            // Sensors are named by whoever adds them: no key is known
            // before a run.
            sensors: BTreeMap::new(),
            frame: example_frame(),
            physical: Vec::new(),
        }
    }

    /// Every numeric key a summary can have, as dotted paths (`legs[0]…`
    /// for any leg, `frame.surfaces.SURFACE…` for any surface).
    pub fn numeric_keys() -> Vec<String> {
        fn walk(v: &serde_json::Value, at: String, out: &mut Vec<String>) {
            match v {
                serde_json::Value::Object(m) => {
                    for (k, x) in m {
                        let name = if at.is_empty() {
                            k.clone()
                        } else {
                            format!("{at}.{k}")
                        };
                        walk(x, name, out);
                    }
                }
                serde_json::Value::Array(a) => {
                    if let Some(x) = a.first() {
                        walk(x, format!("{at}[0]"), out);
                    }
                }
                serde_json::Value::Number(_) => out.push(at),
                _ => {}
            }
        }
        let mut out = Vec::new();
        walk(&Self::example().to_value(), String::new(), &mut out);
        out.iter()
            .map(|k| k.replace(&format!("surfaces.{EXAMPLE_SURFACE}."), "surfaces.SURFACE."))
            .collect()
    }

    /// Whether `path` names a numeric key some summary has: any index of
    /// `legs`, any surface name.
    pub fn has_numeric_key(path: &crate::field_path::FieldPath) -> bool {
        use crate::field_path::Segment;
        let mut text = String::new();
        let mut after_surfaces = false;
        for seg in path.segments() {
            match seg {
                Segment::Index(_) => text.push_str("[0]"),
                Segment::Key(k) => {
                    if !text.is_empty() {
                        text.push('.');
                    }
                    text.push_str(if after_surfaces { "SURFACE" } else { k });
                    after_surfaces = text == "frame.surfaces";
                }
            }
        }
        Self::numeric_keys().contains(&text)
    }

    /// Reads a `summary.json`.
    pub fn read(path: &Path) -> Result<Self, SummaryError> {
        let text = std::fs::read_to_string(path).map_err(|source| SummaryError::Io {
            file: path.to_owned(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|source| SummaryError::Format {
            file: path.to_owned(),
            source,
        })
    }

    /// The summary as JSON text (pretty, with a final newline).
    pub fn to_json(&self) -> String {
        // A summary holds only maps with string keys and finite or null
        // numbers: serialization cannot fail.
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }

    /// The summary as a JSON value, for lookups by field path.
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
}

/// The example's error statistics: every one present.
fn example_stats() -> ErrorStats {
    ErrorStats {
        samples: 1,
        y1_rms_m: 0.0,
        y1_p95_m: 0.0,
        y1_max_m: 0.0,
        psi_tilde_rms_rad: 0.0,
        psi_tilde_max_rad: 0.0,
        bank_saturation_fraction: 0.0,
        altitude_error_rms_m: 0.0,
        altitude_error_max_m: 0.0,
    }
}

/// The example's surface figures: every channel with every figure, over
/// the whole run and one leg.
fn example_surfaces() -> SurfaceSummary {
    let figures = Some(ChannelFigures {
        samples: 0,
        duration_s: 0.0,
        max_abs: 0.0,
        p95_abs: 0.0,
        rms: 0.0,
        rate_rms: 0.0,
        tv_per_min: 0.0,
        beyond_linear_fraction: Some(0.0),
        at_limit_fraction: Some(0.0),
        at_limit_s: Some(0.0),
        at_rate_limit_fraction: Some(0.0),
        integral: 0.0,
        beyond_limit_fraction: Some(0.0),
        beyond_limit_longest_s: Some(0.0),
    });
    let channels = ChannelSet {
        aileron: figures,
        elevator: figures,
        rudder: figures,
        bank: figures,
        throttle: figures,
    };
    SurfaceSummary {
        sample_rate_hz: 0.0,
        whole_run: channels,
        legs: vec![LegSurfaces {
            leg: 0,
            start_s: 0.0,
            end_s: 0.0,
            channels,
        }],
    }
}

/// The example's frame: one surface with a rate limit.
fn example_frame() -> Frame {
    let surface = SurfaceLimits {
        travel_deg: 0.0,
        linear_deg: 0.0,
        rate_deg_s: Some(0.0),
    };
    Frame {
        origin_lat_deg: 0.0,
        origin_lon_deg: 0.0,
        ground_elevation_m: 0.0,
        radius_m: 0.0,
        bank_limit_deg: 0.0,
        model: String::new(),
        surfaces: [(EXAMPLE_SURFACE.to_owned(), surface)].into(),
        lost_comm: [0.0; 3],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A summary read back is the summary written, to the bit: serde_json
    /// parses floats exactly (`float_roundtrip`), which its default parser
    /// does not (441.90000000000003 = 22095 × 0.02 read back as 441.9).
    #[test]
    fn a_summary_reads_back_to_the_bit() {
        let mut s = Summary::example();
        s.simulated_s = 22_095.0 * 0.02;
        s.duration_s = 0.1 + 0.2;
        let back: Summary = serde_json::from_str(&s.to_json()).unwrap();
        assert_eq!(back.simulated_s.to_bits(), s.simulated_s.to_bits());
        assert_eq!(back.duration_s.to_bits(), s.duration_s.to_bits());
        assert_eq!(back, s);
    }
}
