//! Golden surface-deflection profiles: a small decimated CSV of a reference
//! run, and a check of a new run against it with per-metric tolerances.
//!
//! Both sides are judged on the same 1 Hz decimation (rate and total
//! variation depend on sampling), over the golden profile's time span.
//! Golden files are written only by an explicit `gtt golden` command.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::compare::{Channel, ChannelMetrics, Limits, metrics};
use crate::runlog::RunLog;

/// The decimation of golden profiles, s.
pub const GOLDEN_STEP_S: f64 = 1.0;

/// Per-metric tolerances: a metric passes if |run − golden| ≤ absolute +
/// relative·|golden|. Units are the report's (deg, deg/s, deg/min, a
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

/// Metric names a tolerance file may use.
pub const METRICS: [&str; 8] = [
    "max_abs",
    "rms",
    "p95_abs",
    "rate_rms",
    "tv_per_min",
    "frac_beyond_linear",
    "time_at_limit_s",
    "integral",
];

fn metric_value(m: &ChannelMetrics, name: &str) -> f64 {
    match name {
        "max_abs" => m.max_abs,
        "rms" => m.rms,
        "p95_abs" => m.p95_abs,
        "rate_rms" => m.rate_rms,
        "tv_per_min" => m.tv_per_min,
        "frac_beyond_linear" => m.frac_beyond_linear,
        "time_at_limit_s" => m.time_at_limit_s,
        _ => m.integral,
    }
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

impl ProfileRow {
    fn values(&self) -> [f64; 5] {
        [
            self.aileron_deg,
            self.elevator_deg,
            self.rudder_deg,
            self.bank_deg,
            self.throttle,
        ]
        .map(|v| v.unwrap_or(f64::NAN))
    }
}

/// Rounds to 4 decimals, the golden file's precision.
fn round4(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

/// The decimated profile: rows of (t, one value per channel, report units).
fn decimate(log: &RunLog) -> Vec<(f64, [f64; 5])> {
    let mut out = Vec::new();
    let mut next = log.rows().first().map_or(0.0, |r| r.t_s);
    for r in log.rows() {
        if r.t_s + 1e-9 >= next {
            let row = Channel::ALL.map(|c| c.value(r).map_or(f64::NAN, |v| v * c.scale()));
            out.push((r.t_s, row));
            next += GOLDEN_STEP_S;
        }
    }
    out
}

/// Writes the golden profile of `log` into `dir` (`profile.csv`).
pub fn write(log: &RunLog, dir: &Path) -> Result<PathBuf, GoldenError> {
    std::fs::create_dir_all(dir).map_err(|source| GoldenError::Io {
        file: dir.to_owned(),
        source,
    })?;
    let path = dir.join("profile.csv");
    let io = |e: csv::Error| GoldenError::Io {
        file: path.clone(),
        source: std::io::Error::other(e.to_string()),
    };
    let mut w = csv::Writer::from_path(&path).map_err(io)?;
    for (t, v) in decimate(log) {
        let cell = |x: f64| x.is_finite().then(|| round4(x));
        w.serialize(ProfileRow {
            t_s: t,
            aileron_deg: cell(v[0]),
            elevator_deg: cell(v[1]),
            rudder_deg: cell(v[2]),
            bank_deg: cell(v[3]),
            throttle: cell(v[4]),
        })
        .map_err(io)?;
    }
    w.flush().map_err(|source| GoldenError::Io {
        file: path.clone(),
        source,
    })?;
    Ok(path)
}

fn read_profile(dir: &Path) -> Result<Vec<(f64, [f64; 5])>, GoldenError> {
    let path = dir.join("profile.csv");
    let mut rdr = csv::Reader::from_path(&path).map_err(|e| GoldenError::Io {
        file: path.clone(),
        source: std::io::Error::other(e.to_string()),
    })?;
    rdr.deserialize::<ProfileRow>()
        .map(|r| {
            r.map(|r| (r.t_s, r.values())).map_err(|e| {
                GoldenError::Format(gtt_sim::csvin::CsvError::from_csv(&path, &e).to_string())
            })
        })
        .collect()
}

/// One metric out of tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Drift {
    /// Channel.
    pub channel: &'static str,
    /// Metric.
    pub metric: String,
    /// Golden value.
    pub golden: f64,
    /// The run's value.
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
                format!(
                    "{} {}: golden {:.4}, run {:.4}, |diff| {:.4} > allowed {:.4}",
                    d.channel,
                    d.metric,
                    d.golden,
                    d.run,
                    (d.run - d.golden).abs(),
                    d.allowed
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// Checks `log` against the golden profile in `dir`.
pub fn check(
    log: &RunLog,
    dir: &Path,
    tol: &Tolerance,
    limits: Limits,
) -> Result<GoldenCheck, GoldenError> {
    let golden = read_profile(dir)?;
    let (Some(first), Some(last)) = (golden.first(), golden.last()) else {
        return Err(GoldenError::Format(format!(
            "{}: the golden profile is empty",
            dir.join("profile.csv").display()
        )));
    };
    let span = (first.0, last.0);
    let run: Vec<(f64, [f64; 5])> = decimate(log)
        .into_iter()
        .filter(|(t, _)| *t >= span.0 - 1e-9 && *t <= span.1 + 1e-9)
        .collect();
    let mut out = GoldenCheck {
        compared: 0,
        drifts: Vec::new(),
    };
    for (k, ch) in Channel::ALL.into_iter().enumerate() {
        let (linear, limit) = (limits.linear(k), limits.travel(k));
        let series = |rows: &[(f64, [f64; 5])]| {
            let t: Vec<f64> = rows.iter().map(|r| r.0).collect();
            let v: Vec<f64> = rows.iter().map(|r| r.1[k]).collect();
            metrics(&t, &v, linear, limit)
        };
        match (series(&golden), series(&run)) {
            (Some(g), Some(r)) => {
                for (name, abs) in &tol.absolute {
                    let (gv, rv) = (metric_value(&g, name), metric_value(&r, name));
                    let allowed = abs + tol.relative.get(name).copied().unwrap_or(0.0) * gv.abs();
                    out.compared += 1;
                    if (rv - gv).abs() > allowed {
                        out.drifts.push(Drift {
                            channel: ch.name(),
                            metric: name.clone(),
                            golden: gv,
                            run: rv,
                            allowed,
                        });
                    }
                }
            }
            (Some(_), None) => out.drifts.push(Drift {
                channel: ch.name(),
                metric: "data".into(),
                golden: 1.0,
                run: 0.0,
                allowed: 0.0,
            }),
            _ => {}
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(amplitude: f64) -> RunLog {
        RunLog::from_rows(
            (0..=3000)
                .map(|k| {
                    let t = f64::from(k) * 0.1;
                    let a = amplitude * (0.2 * t).sin();
                    let mut r = gtt_sim::log::LogRow {
                        t_s: t,
                        bank_rad: 2.0 * a,
                        ..Default::default()
                    };
                    r.set_surfaces(Some(gtt_sim::plant::Surfaces {
                        aileron_rad: a,
                        elevator_rad: 0.5 * a,
                        rudder_rad: 0.1 * a,
                        throttle: 0.4,
                    }));
                    r
                })
                .collect(),
        )
    }

    use crate::compare::test_limits as limits;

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
        let golden = log(0.1); // 5.7° aileron amplitude
        write(&golden, &dir).unwrap();
        let same = check(&golden, &dir, &tolerance(), limits()).unwrap();
        assert!(same.drifts.is_empty() && same.compared == 10, "{same:?}");
        // +0.3° amplitude on the aileron: max |δ| moves 0.3 < 0.5, RMS 0.21 <
        // 0.3: within. Bank moves twice as much: out.
        let near = check(
            &log(0.1 + 0.3f64.to_radians()),
            &dir,
            &tolerance(),
            limits(),
        )
        .unwrap();
        let failing: Vec<_> = near
            .drifts
            .iter()
            .map(|d| (d.channel, d.metric.as_str()))
            .collect();
        assert!(
            !failing.contains(&("aileron", "max_abs")),
            "{}",
            near.describe()
        );
        assert!(
            failing.contains(&("bank", "max_abs")) && failing.contains(&("bank", "rms")),
            "{}",
            near.describe()
        );
        assert!(
            near.describe().contains("bank max_abs: golden"),
            "{}",
            near.describe()
        );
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
