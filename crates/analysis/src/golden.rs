//! Golden surface-deflection profiles: the full-rate surface figures of a
//! reference run (`surfaces.json`, overall and per leg, as its summary
//! measured them at every plant step) with a 1 Hz profile beside them for
//! the eye (`profile.csv`), and a check of a new run's figures against
//! them with per-metric tolerances.
//!
//! Both sides are the runner's own figures ([`gtt_sim::records::surfaces`]), so a
//! golden check compares what the model did at its own rate, not what a
//! log's sampling kept of it. Golden files are written only by an explicit
//! `gtt golden` command, and reviewed in the diff.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gtt_sim::records::summary::Summary;
use gtt_sim::records::surfaces::{ChannelFigures, ChannelSet, SurfaceChannel, SurfaceSummary};
use serde::{Deserialize, Serialize};

use crate::runlog::RunLog;

/// The decimation of the eye profile, s.
pub const PROFILE_STEP_S: f64 = 1.0;

/// The figures file of a golden folder.
pub const FIGURES_FILE: &str = "surfaces.json";

/// The eye profile of a golden folder.
pub const PROFILE_FILE: &str = "profile.csv";

/// Per-metric tolerances: a metric passes if |run − golden| ≤ absolute +
/// relative·|golden|. Units are the figures' (deg, deg/s, deg/min, a
/// fraction, s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Absolute tolerances by metric name.
    pub absolute: BTreeMap<String, f64>,
    /// Relative tolerances by metric name (default 0).
    #[serde(default)]
    pub relative: BTreeMap<String, f64>,
}

/// Metric names a tolerance file may use: the figures'
/// ([`ChannelFigures::NAMES`]).
pub const METRICS: [&str; ChannelFigures::NAMES.len()] = ChannelFigures::NAMES;

/// What a golden folder keeps of its reference run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoldenFigures {
    /// The reference run's scenario.
    pub scenario: String,
    /// Its plant.
    pub plant: String,
    /// Its seed.
    pub seed: u64,
    /// Time it simulated, s.
    pub simulated_s: f64,
    /// Its figures, at its plant's rate.
    pub surfaces: SurfaceSummary,
}

/// Why golden data could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum GoldenError {
    /// A file could not be read or written.
    #[error("{}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A golden or tolerance file is malformed.
    #[error("{0}")]
    Format(String),
}

/// Reads a tolerance file (TOML), every error located.
pub fn read_tolerance(path: &Path) -> Result<Tolerance, GoldenError> {
    let text = std::fs::read_to_string(path).map_err(|source| GoldenError::Io {
        file: path.to_owned(),
        source,
    })?;
    let tol: Tolerance = gtt_sim::scenario::parse_located(&text, path)
        .map_err(|e| GoldenError::Format(e.to_string()))?;
    let mut issues = Vec::new();
    for (table, map) in [("absolute", &tol.absolute), ("relative", &tol.relative)] {
        for (k, v) in map {
            if !METRICS.contains(&k.as_str()) {
                issues.push((
                    format!("{table}.{k}"),
                    format!("unknown metric; one of {}", METRICS.join(", ")),
                ));
            } else if !(v.is_finite() && *v >= 0.0) {
                issues.push((
                    format!("{table}.{k}"),
                    format!("= {v}: must be a finite number ≥ 0"),
                ));
            }
        }
    }
    if issues.is_empty() {
        Ok(tol)
    } else {
        Err(GoldenError::Format(
            gtt_sim::scenario::locate_issues(&text, path, issues).to_string(),
        ))
    }
}

/// One row of `profile.csv`, report units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct ProfileRow {
    t_s: f64,
    aileron_deg: Option<f64>,
    elevator_deg: Option<f64>,
    rudder_deg: Option<f64>,
    bank_deg: Option<f64>,
    throttle: Option<f64>,
}

/// Rounds to 4 decimals, the eye profile's precision.
fn round4(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

fn io_error(file: &Path, e: impl std::fmt::Display) -> GoldenError {
    GoldenError::Io {
        file: file.to_owned(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// Writes the golden folder of a run into `dir`: the summary's full-rate
/// figures (`surfaces.json`) and the log decimated to 1 Hz
/// (`profile.csv`, for the eye and for overlays). Returns the files.
pub fn write(summary: &Summary, log: &RunLog, dir: &Path) -> Result<Vec<PathBuf>, GoldenError> {
    std::fs::create_dir_all(dir).map_err(|source| GoldenError::Io {
        file: dir.to_owned(),
        source,
    })?;
    let figures = GoldenFigures {
        scenario: summary.scenario.clone(),
        plant: summary.plant.clone(),
        seed: summary.seed,
        simulated_s: summary.simulated_s,
        surfaces: summary.surfaces.clone(),
    };
    let fig_path = dir.join(FIGURES_FILE);
    let mut text = serde_json::to_string_pretty(&figures).map_err(|e| io_error(&fig_path, e))?;
    text.push('\n');
    gtt_sim::files::write_atomic(&fig_path, text.as_bytes()).map_err(|e| GoldenError::Io {
        file: e.path,
        source: e.reason,
    })?;
    let path = dir.join(PROFILE_FILE);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut next = log.rows().first().map_or(0.0, |r| r.t_s);
    for r in log.rows() {
        if r.t_s + 1e-9 < next {
            continue;
        }
        next += PROFILE_STEP_S;
        let cell = |ch: SurfaceChannel, v: Option<f64>| {
            v.map(|v| round4(v * ch.scale())).filter(|v| v.is_finite())
        };
        w.serialize(ProfileRow {
            t_s: r.t_s,
            aileron_deg: cell(SurfaceChannel::Aileron, r.aileron_rad),
            elevator_deg: cell(SurfaceChannel::Elevator, r.elevator_rad),
            rudder_deg: cell(SurfaceChannel::Rudder, r.rudder_rad),
            bank_deg: cell(SurfaceChannel::Bank, Some(r.bank_rad)),
            throttle: cell(SurfaceChannel::Throttle, r.throttle),
        })
        .map_err(|e| io_error(&path, e))?;
    }
    let bytes = w.into_inner().map_err(|e| io_error(&path, e))?;
    gtt_sim::files::write_atomic(&path, &bytes).map_err(|e| GoldenError::Io {
        file: e.path,
        source: e.reason,
    })?;
    Ok(vec![fig_path, path])
}

/// Reads a golden folder's figures.
pub fn read(dir: &Path) -> Result<GoldenFigures, GoldenError> {
    let path = dir.join(FIGURES_FILE);
    let text = std::fs::read_to_string(&path).map_err(|source| GoldenError::Io {
        file: path.clone(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| {
        GoldenError::Format(format!(
            "{}: not a golden figures file (written by gtt golden): {e}",
            path.display()
        ))
    })
}

/// One metric out of tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Drift {
    /// What span: `whole run` or `leg N`.
    pub over: String,
    /// Channel.
    pub channel: &'static str,
    /// Metric.
    pub metric: String,
    /// Golden value (NaN where the golden run has none).
    pub golden: f64,
    /// The run's value (NaN where the run has none).
    pub run: f64,
    /// Allowed |difference|.
    pub allowed: f64,
}

/// The outcome of a golden check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoldenCheck {
    /// Metrics compared.
    pub compared: usize,
    /// Those out of tolerance.
    pub drifts: Vec<Drift>,
}

impl GoldenCheck {
    /// The drifts as text, one per line.
    pub fn describe(&self) -> String {
        self.drifts
            .iter()
            .map(|d| {
                if d.golden.is_nan() || d.run.is_nan() {
                    format!(
                        "{} {} {}: golden {}, run {}",
                        d.over,
                        d.channel,
                        d.metric,
                        if d.golden.is_nan() {
                            "has none"
                        } else {
                            "has it"
                        },
                        if d.run.is_nan() { "has none" } else { "has it" },
                    )
                } else {
                    format!(
                        "{} {} {}: golden {:.4}, run {:.4}, |diff| {:.4} > allowed {:.4}",
                        d.over,
                        d.channel,
                        d.metric,
                        d.golden,
                        d.run,
                        (d.run - d.golden).abs(),
                        d.allowed
                    )
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    fn channels(&mut self, over: &str, golden: &ChannelSet, run: &ChannelSet, tol: &Tolerance) {
        for ch in SurfaceChannel::ALL {
            let (g, r) = (golden.get(ch), run.get(ch));
            for (name, abs) in &tol.absolute {
                let (gv, rv) = (g.and_then(|f| f.get(name)), r.and_then(|f| f.get(name)));
                let (gv, rv) = match (gv, rv) {
                    (None, None) => continue,
                    (gv, rv) => (gv.unwrap_or(f64::NAN), rv.unwrap_or(f64::NAN)),
                };
                let allowed = abs + tol.relative.get(name).copied().unwrap_or(0.0) * gv.abs();
                self.compared += 1;
                // NaN on either side (one has the figure, one not) fails.
                let within = (rv - gv).abs() <= allowed;
                if !within {
                    self.drifts.push(Drift {
                        over: over.to_owned(),
                        channel: ch.name(),
                        metric: name.clone(),
                        golden: gv,
                        run: rv,
                        allowed,
                    });
                }
            }
        }
    }
}

/// Checks the full-rate figures in `summary` against the golden folder
/// `dir`: over the whole run and over each of the golden run's legs.
/// A run of another plant, length or rate than the golden one cannot be
/// compared with it: that is an error, not a drift.
pub fn check(summary: &Summary, dir: &Path, tol: &Tolerance) -> Result<GoldenCheck, GoldenError> {
    let golden = read(dir)?;
    let file = dir.join(FIGURES_FILE);
    let (g, r) = (&golden.surfaces, &summary.surfaces);
    let step = 1.0 / g.sample_rate_hz.max(1e-9);
    if golden.plant != summary.plant
        || (golden.simulated_s - summary.simulated_s).abs() > 0.5 * step
        || (g.sample_rate_hz - r.sample_rate_hz).abs() > 1e-9
    {
        return Err(GoldenError::Format(format!(
            "{}: the golden run is {:.2} s of the {} plant measured at {} Hz; this run is \
             {:.2} s of the {} plant at {} Hz: a golden profile judges a run of the same \
             case (script, plant, duration)",
            file.display(),
            golden.simulated_s,
            golden.plant,
            g.sample_rate_hz,
            summary.simulated_s,
            summary.plant,
            r.sample_rate_hz
        )));
    }
    let mut out = GoldenCheck {
        compared: 0,
        drifts: Vec::new(),
    };
    out.channels("whole run", &g.whole_run, &r.whole_run, tol);
    for gl in &g.legs {
        let over = format!("leg {}", gl.leg);
        match r.legs.iter().find(|l| l.leg == gl.leg) {
            Some(rl) => out.channels(&over, &gl.channels, &rl.channels, tol),
            None => {
                out.compared += 1;
                out.drifts.push(Drift {
                    over,
                    channel: "all",
                    metric: "the leg".into(),
                    golden: 0.0,
                    run: f64::NAN,
                    allowed: 0.0,
                });
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run whose aileron swings with `amplitude` rad (bank twice it) over
    /// 300 s at 10 Hz, in two legs.
    fn run(amplitude: f64) -> (Summary, RunLog) {
        let rows: Vec<gtt_sim::records::log::LogRow> = (0..=3000)
            .map(|k| {
                let t = f64::from(k) * 0.1;
                let a = amplitude * (0.2 * t).sin();
                let mut r = gtt_sim::records::log::LogRow {
                    t_s: t,
                    bank_rad: 2.0 * a,
                    target_leg: usize::from(t >= 150.0),
                    ..Default::default()
                };
                r.set_surfaces(Some(gtt_sim::aircraft::plant::Surfaces {
                    aileron_rad: a,
                    elevator_rad: 0.5 * a,
                    rudder_rad: 0.1 * a,
                    throttle: 0.4,
                }));
                r
            })
            .collect();
        let mut s = crate::compare::metered_example(&rows, 0.1);
        s.plant = "jsbsim".into();
        s.simulated_s = 300.0;
        (s, RunLog::from_rows(rows))
    }

    fn tolerance() -> Tolerance {
        let mut absolute = BTreeMap::new();
        absolute.insert("max_abs".into(), 0.5);
        absolute.insert("rms".into(), 0.3);
        Tolerance {
            absolute,
            relative: BTreeMap::new(),
        }
    }

    #[test]
    fn passes_within_tolerance_and_fails_beyond() {
        let dir = std::env::temp_dir().join(format!("gtt-golden-{}", std::process::id()));
        let (gs, glog) = run(0.1); // 5.7° aileron amplitude
        let files = write(&gs, &glog, &dir).unwrap();
        assert_eq!(files.len(), 2);
        let same = check(&gs, &dir, &tolerance()).unwrap();
        // 2 metrics × 5 channels × (whole run + 2 legs).
        assert!(same.drifts.is_empty() && same.compared == 30, "{same:?}");
        // +0.3° amplitude on the aileron: max |δ| moves 0.3 < 0.5, RMS 0.21 <
        // 0.3: within. Bank moves twice as much: out, in the run and in
        // each leg.
        let (near, _) = run(0.1 + 0.3f64.to_radians());
        let near = check(&near, &dir, &tolerance()).unwrap();
        let failing: Vec<_> = near
            .drifts
            .iter()
            .map(|d| (d.over.as_str(), d.channel, d.metric.as_str()))
            .collect();
        assert!(
            !failing.iter().any(|f| f.1 == "aileron"),
            "{}",
            near.describe()
        );
        for over in ["whole run", "leg 0", "leg 1"] {
            assert!(
                failing.contains(&(over, "bank", "max_abs")),
                "{}",
                near.describe()
            );
        }
        assert!(
            near.describe().contains("whole run bank max_abs: golden"),
            "{}",
            near.describe()
        );
        // Another length: an error that says what differs.
        let (mut other, _) = run(0.1);
        other.simulated_s = 120.0;
        let e = check(&other, &dir, &tolerance()).unwrap_err().to_string();
        assert!(e.contains("300.00 s") && e.contains("120.00 s"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn tolerance_files_are_validated_with_locations() {
        let dir = std::env::temp_dir().join(format!("gtt-tol-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("tol.toml");
        std::fs::write(&p, "[absolute]\nrms = 0.5\nwobble = 1\n").unwrap();
        let e = read_tolerance(&p).unwrap_err().to_string();
        assert!(
            e.contains("tol.toml:3:")
                && e.contains("absolute.wobble")
                && e.contains("unknown metric"),
            "{e}"
        );
        std::fs::write(&p, "[absolute]\nrms = \"big\"\n").unwrap();
        let e = read_tolerance(&p).unwrap_err().to_string();
        assert!(
            e.contains("tol.toml:2:") && e.contains("absolute.rms"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
