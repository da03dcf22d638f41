//! `gtt sweep merge`: the runs of a sweep's shards joined into one table
//! (merged.csv) and one plot per numeric parameter, each metric against
//! it, a line per law.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gtt_sim::field_path::FieldPath;
use gtt_sim::records::summary::Summary;

use crate::error::{Context, Error, Result, bail};
use crate::script::PValue;

use super::map::{MapOptions, write_map};

const METRICS: [(&str, &str); 7] = [
    ("after_settling.y1_rms_m", "y1 RMS (m)"),
    ("after_settling.y1_p95_m", "y1 p95 (m)"),
    ("after_settling.y1_max_m", "y1 max (m)"),
    ("after_settling.psi_tilde_rms_rad", "psi~ RMS (rad)"),
    ("after_settling.psi_tilde_max_rad", "psi~ max (rad)"),
    ("after_settling.bank_saturation_fraction", "bank saturation"),
    ("convergence.time_s", "convergence (s)"),
];

/// The aileron's wear, merged for runs that have an aileron (a 6-DOF
/// plant; the kinematic one has no surfaces).
const AILERON_METRICS: [(&str, &str); 1] = [(
    "surfaces.whole_run.aileron.tv_per_min",
    "aileron TV (deg/min)",
)];

/// What the camera got, merged for runs with one (the settled window, as
/// the tracking's).
const CAMERA_METRICS: [(&str, &str); 5] = [
    ("camera.after_settling.in_view_fraction", "in view"),
    (
        "camera.after_settling.pixel_offset_rms_px",
        "pixel offset RMS (px)",
    ),
    ("camera.after_settling.gsd_mean_m", "GSD (m/px)"),
    (
        "camera.after_settling.gimbal_limit_fraction",
        "gimbal at a stop",
    ),
    (
        "camera.after_settling.geolocation_rms_m",
        "geolocation RMS (m)",
    ),
];

/// One run of a merge: id, parameters, summary (as JSON, for lookups by
/// path), whether it completed, error.
pub(super) type MergedRun = (
    String,
    BTreeMap<String, PValue>,
    Option<(serde_json::Value, bool)>,
    Option<String>,
);

/// The metrics a merge tabulates: the tracking's, the aileron's when any
/// run had one, and the camera's when any run had one.
fn merged_metrics(rows: &[MergedRun]) -> Vec<(&'static str, &'static str)> {
    let any = |f: &dyn Fn(&serde_json::Value) -> bool| {
        rows.iter().any(|r| r.2.as_ref().is_some_and(|(s, _)| f(s)))
    };
    let with_camera = any(&|s| !s["camera"].is_null());
    let with_aileron = any(&|s| s["surfaces"]["whole_run"]["aileron"].is_object());
    METRICS
        .iter()
        .chain(AILERON_METRICS.iter().filter(|_| with_aileron))
        .chain(CAMERA_METRICS.iter().filter(|_| with_camera))
        .copied()
        .collect()
}

/// Every run under the shards' `runs/` folders, in name order within
/// each; an error if there is none.
fn read_runs(dirs: &[PathBuf]) -> Result<Vec<MergedRun>> {
    let mut rows: Vec<MergedRun> = Vec::new();
    for d in dirs {
        let runs = d.join("runs");
        let mut entries: Vec<PathBuf> = std::fs::read_dir(&runs)
            .with_context(|| format!("reading {}", runs.display()))?
            .flatten()
            .map(|e| e.path())
            .collect();
        entries.sort();
        for r in entries {
            let Ok(p) = std::fs::read_to_string(r.join("params.json")) else {
                continue;
            };
            let params: BTreeMap<String, PValue> = serde_json::from_str(&p)
                .with_context(|| format!("{}", r.join("params.json").display()))?;
            let summary = Summary::read(&r.join("summary.json"))
                .ok()
                .map(|s| (s.to_value(), s.complete));
            let error = std::fs::read_to_string(r.join("error.txt")).ok();
            let id = r
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            rows.push((id, params, summary, error));
        }
    }
    if rows.is_empty() {
        bail!(
            "no runs found under {}",
            dirs.iter()
                .map(|d| d.join("runs").display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(rows)
}

/// What a merge wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Merged {
    /// Runs merged.
    pub runs: usize,
    /// Of which failed.
    pub failed: usize,
    /// The table.
    pub table: PathBuf,
    /// Plot files written.
    pub plot_files: usize,
    /// Files of the map of which law wins where (none unless the sweep
    /// varies the law, the seed and two numeric fields).
    pub map_files: usize,
}

/// The merge's rows and what is read of each.
struct Table {
    rows: Vec<MergedRun>,
    /// The parameters' names.
    pnames: Vec<String>,
    metrics: Vec<(&'static str, &'static str)>,
    paths: Vec<FieldPath>,
}

impl Table {
    /// Metric `k` of a run's summary, if it has a number there.
    fn get(&self, s: &Option<(serde_json::Value, bool)>, k: usize) -> Option<f64> {
        self.paths[k].get_json(&s.as_ref()?.0)?.as_f64()
    }
}

/// Every run of the shards `dirs` into `DIR₁/merged.csv`, and one plot per
/// numeric parameter of every metric against it, a line per law (or per
/// value of the first text parameter).
pub fn merge(dirs: &[PathBuf], map: &MapOptions) -> Result<Merged> {
    let rows = read_runs(dirs)?;
    // Every run's fields: shards of different sweeps (a law with options
    // the others refuse) merge into one table.
    let pnames: Vec<String> = rows
        .iter()
        .flat_map(|r| r.1.keys().cloned())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let metrics = merged_metrics(&rows);
    let paths: Vec<FieldPath> = metrics
        .iter()
        .map(|(m, _)| FieldPath::parse(m))
        .collect::<Result<_, _>>()?;
    let t = Table {
        rows,
        pnames,
        metrics,
        paths,
    };
    let out = &dirs[0];
    let merged = out.join("merged.csv");
    write_table(&t, &merged)?;
    let plot_files = write_plots(&t, out)?;
    let first_script = out.join("runs").join(&t.rows[0].0).join("script.toml");
    let map_files = write_map(
        &t.rows,
        &field_order(dirs, &t.pnames),
        map,
        out,
        &first_script,
    )?;
    Ok(Merged {
        runs: t.rows.len(),
        failed: t
            .rows
            .iter()
            .filter(|r| status(r).starts_with("failed"))
            .count(),
        table: merged,
        plot_files,
        map_files,
    })
}

/// The swept fields in the sweep files' order (each shard's
/// `parameters.json`, the first folder's first, then any field of a later
/// one it lacks), then any other in name order: a folder from before
/// parameters.json was written has only the latter.
fn field_order(dirs: &[PathBuf], pnames: &[String]) -> Vec<String> {
    let mut order: Vec<String> = Vec::new();
    for d in dirs {
        let listed: Vec<String> = std::fs::read_to_string(d.join(super::PARAMETERS))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
        for p in listed {
            if pnames.contains(&p) && !order.contains(&p) {
                order.push(p);
            }
        }
    }
    for p in pnames {
        if !order.contains(p) {
            order.push(p.clone());
        }
    }
    order
}

/// A run's status, from its own outputs: a complete summary (which `gtt
/// fly` writes after the whole log) is `ok` whatever else its folder
/// holds, so an error.txt an earlier attempt left cannot fail a run that
/// has since finished.
fn status(r: &MergedRun) -> String {
    match (&r.2, &r.3) {
        (Some((_, true)), _) => "ok".into(),
        (_, Some(e)) => format!("failed: {}", e.lines().next().unwrap_or("")),
        (Some(_), None) => "incomplete".into(),
        (None, None) => "not run".into(),
    }
}

/// merged.csv: a row per run, its parameters, metrics and status.
fn write_table(t: &Table, merged: &Path) -> Result<()> {
    // Made in memory and written whole: a failed write names the file once
    // and leaves no half table.
    let mut w = csv::Writer::from_writer(Vec::new());
    let header: Vec<&str> = std::iter::once("run")
        .chain(t.pnames.iter().map(String::as_str))
        .chain(t.metrics.iter().map(|m| m.0))
        .chain(std::iter::once("status"))
        .collect();
    w.write_record(&header)?;
    for row in &t.rows {
        let (id, params, summary, _) = row;
        let mut rec = vec![id.clone()];
        for p in &t.pnames {
            rec.push(params.get(p).map(PValue::cell).unwrap_or_default());
        }
        for k in 0..t.metrics.len() {
            rec.push(t.get(summary, k).map(|v| v.to_string()).unwrap_or_default());
        }
        rec.push(status(row));
        w.write_record(&rec)?;
    }
    let bytes = w.into_inner().map_err(|e| Error::msg(e.to_string()))?;
    gtt_sim::files::write_atomic(merged, &bytes)?;
    Ok(())
}

/// The plots: each metric against each numeric parameter, a line per law
/// (or per value of the first text parameter); returns the files written.
fn write_plots(t: &Table, out: &Path) -> Result<usize> {
    let rows = &t.rows;
    let group_key = t
        .pnames
        .iter()
        .find(|p| {
            rows.iter()
                .any(|r| matches!(r.1.get(*p), Some(PValue::Text(_) | PValue::Bool(_))))
        })
        .cloned();
    let mut files = 0;
    for x in t.pnames.iter().filter(|p| {
        rows.iter()
            .all(|r| r.1.get(*p).and_then(PValue::as_f64).is_some())
    }) {
        let mut panels = Vec::new();
        for (k, (_, label)) in t.metrics.iter().enumerate() {
            let mut groups: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
            for (_, params, summary, _) in rows {
                let (Some(xv), Some(yv)) =
                    (params.get(x).and_then(PValue::as_f64), t.get(summary, k))
                else {
                    continue;
                };
                let g = group_key
                    .as_ref()
                    .and_then(|k| params.get(k))
                    .map(PValue::cell)
                    .unwrap_or_else(|| "runs".into());
                groups.entry(g).or_default().push((xv, yv));
            }
            for pts in groups.values_mut() {
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            }
            panels.push(((*label).to_owned(), groups.into_iter().collect::<Vec<_>>()));
        }
        // A field path as a file name: anything but a letter, a digit, '_'
        // or '-' becomes '_', so that no field can name a path elsewhere.
        let safe = x.replace(
            |c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'),
            "_",
        );
        let stem = format!("sweep_{safe}");
        let written = gtt_analysis::plots::write_xy(
            &out.join(&stem),
            &format!("metrics against {x}"),
            x,
            panels,
        )?;
        files += written.len();
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(camera: bool) -> MergedRun {
        let summary = serde_json::json!({ "camera": if camera { serde_json::json!({}) } else { serde_json::Value::Null } });
        ("r0000".into(), BTreeMap::new(), Some((summary, true)), None)
    }

    /// The camera's metrics are merged only when a run had a camera.
    #[test]
    fn camera_metrics_only_with_a_camera() {
        assert_eq!(merged_metrics(&[run(false)]).len(), METRICS.len());
        assert_eq!(
            merged_metrics(&[run(false), run(true)]).len(),
            METRICS.len() + CAMERA_METRICS.len()
        );
    }

    #[test]
    fn no_runs_is_an_error_naming_the_folders() {
        let dir = std::env::temp_dir().join(format!("gtt-lab-merge-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("runs")).unwrap();
        let e = merge(std::slice::from_ref(&dir), &MapOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("no runs found under ") && e.contains("runs"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
