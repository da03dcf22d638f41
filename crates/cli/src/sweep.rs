//! `gtt sweep`: many flights over a grid or a Latin hypercube of scenario
//! fields, as parallel processes, in shards a batch scheduler can spread;
//! `gtt sweep merge` joins the shards into one table and plots.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use gtt_sim::field_path::FieldPath;
use gtt_sim::rng::Rng;
use gtt_sim::summary::Summary;
use serde::Deserialize;
use toml_edit::{DocumentMut, Value};

use crate::exit;
use crate::jobs::{Job, run_jobs};

pub const HELP: &str = "A sweep file (TOML; paths relative to it):

  base = \"../paper_flight_test.toml\"   # the script every run starts from
  plant = \"kinematic\"                   # optional
  duration_s = 400                      # optional
  design = \"grid\"                       # grid (every combination) or lhs
  samples = 20                          # lhs: how many runs
  seed = 1                              # lhs: sampling seed

  [[parameter]]
  field = [\"target.speed_mps\", \"target.leg[0].speed_mps\"]   # one field or several set together
  values = [0, 3.6, 7.2, 10.8, 14.4, 18]                        # grid values, or:
  # range = [0, 18]                     # lhs: uniform in range; grid: with steps
  # steps = 6
  [[parameter]]
  field = \"guidance.law\"
  values = [\"moving-path\", \"lgvf\", \"orbit\"]   # values: numbers, names or true/false

Each run goes to DIR/runs/rNNNN/ (its script, params.json, log, summary, figures). A run whose
summary is complete is skipped, so an interrupted sweep restarted goes on where it stopped; a
failing run leaves error.txt and does not stop the sweep. --shard K/N runs every N-th run from
the K-th, so GNU parallel can spread shards over machines; --shard slurm takes K and N from the
Slurm job array it runs in (`sbatch --array=0-7 …`, see the README); `gtt sweep
merge DIR...` joins them into DIR/merged.csv and plots each metric against each parameter.

Examples:
  gtt sweep scripts/sweeps/speed_ratio.toml --out runs/ratio --jobs 2
  gtt sweep scripts/sweeps/speed_ratio.toml --out runs/ratio --shard 3/8
  gtt sweep merge runs/ratio";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    base: PathBuf,
    #[serde(default)]
    plant: Option<String>,
    #[serde(default)]
    duration_s: Option<f64>,
    #[serde(default = "grid")]
    design: String,
    #[serde(default)]
    samples: Option<usize>,
    #[serde(default)]
    seed: u64,
    /// Draw each run's figures and map (off: a sweep is read through its
    /// merged table; `gtt plot` draws any run's later).
    #[serde(default)]
    figures: bool,
    parameter: Vec<Parameter>,
}

fn grid() -> String {
    "grid".into()
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Fields {
    One(String),
    Many(Vec<String>),
}

#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub(crate) enum PValue {
    Bool(bool),
    Num(f64),
    Text(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Parameter {
    field: Fields,
    #[serde(default)]
    values: Option<Vec<PValue>>,
    #[serde(default)]
    range: Option<[f64; 2]>,
    #[serde(default)]
    steps: Option<usize>,
}

impl Parameter {
    fn fields(&self) -> Vec<String> {
        match &self.field {
            Fields::One(f) => vec![f.clone()],
            Fields::Many(v) => v.clone(),
        }
    }
    fn name(&self) -> String {
        self.fields().last().cloned().unwrap_or_default()
    }
}

fn load(path: &Path) -> Result<(SweepFile, String)> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading sweep {}", path.display()))?;
    let mut sweep: SweepFile = gtt_sim::scenario::parse_located(&text, path)?;
    let base_dir = path.parent().unwrap_or(Path::new("")).to_owned();
    sweep.base = base_dir.join(&sweep.base);
    let mut issues = Vec::new();
    if !sweep.base.is_file() {
        issues.push((
            "base".into(),
            format!("file not found: {}", sweep.base.display()),
        ));
    }
    if !["grid", "lhs"].contains(&sweep.design.as_str()) {
        issues.push((
            "design".into(),
            format!("{:?}: must be grid or lhs", sweep.design),
        ));
    }
    if sweep.design == "lhs" && sweep.samples.is_none_or(|n| n == 0) {
        issues.push((
            "samples".into(),
            "design = \"lhs\" needs samples > 0".into(),
        ));
    }
    for (i, p) in sweep.parameter.iter().enumerate() {
        let ok = match (&p.values, &p.range, sweep.design.as_str()) {
            (Some(v), None, "grid") => !v.is_empty(),
            (None, Some(r), "grid") => p.steps.is_some_and(|s| s >= 1) && r[0] <= r[1],
            (None, Some(r), "lhs") => r[0] <= r[1],
            (Some(v), None, "lhs") => !v.is_empty(),
            _ => false,
        };
        if !ok {
            issues.push((
                format!("parameter[{i}]"),
                "needs `values = [...]` (non-empty), or `range = [min, max]` (with `steps` for a grid)".into(),
            ));
        }
        for f in p.fields() {
            if let Err(e) = FieldPath::parse(&f) {
                issues.push((format!("parameter[{i}].field"), e.to_string()));
            }
        }
    }
    if sweep.parameter.is_empty() {
        issues.push((
            "parameter".into(),
            "a sweep needs at least one [[parameter]]".into(),
        ));
    }
    if !issues.is_empty() {
        return Err(gtt_sim::scenario::locate_issues(&text, path, issues).into());
    }
    let base_text = std::fs::read_to_string(&sweep.base)?;
    Ok((sweep, base_text))
}

/// Every run's parameter values, in run order.
fn design(s: &SweepFile) -> Vec<Vec<PValue>> {
    let axis = |p: &Parameter| -> Vec<PValue> {
        match (&p.values, p.range) {
            (Some(v), _) => v.clone(),
            (None, Some([a, b])) => {
                let n = p.steps.unwrap_or(1).max(1);
                (0..n)
                    .map(|k| {
                        PValue::Num(if n == 1 {
                            a
                        } else {
                            a + (b - a) * k as f64 / (n - 1) as f64
                        })
                    })
                    .collect()
            }
            _ => Vec::new(),
        }
    };
    if s.design == "grid" {
        let mut runs: Vec<Vec<PValue>> = vec![Vec::new()];
        for p in &s.parameter {
            let vals = axis(p);
            runs = runs
                .into_iter()
                .flat_map(|r| {
                    vals.iter()
                        .map(move |v| [r.clone(), vec![v.clone()]].concat())
                })
                .collect();
        }
        return runs;
    }
    // Latin hypercube: each parameter's range cut in n strata, one sample
    // per stratum, strata shuffled independently per parameter.
    let n = s.samples.unwrap_or(1);
    // gtt's one versioned generator: the same design on every machine.
    let mut rng = Rng::stream(s.seed, "sweep-lhs");
    let mut cols: Vec<Vec<PValue>> = Vec::new();
    for p in &s.parameter {
        let mut strata: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            strata.swap(i, rng.below(i + 1));
        }
        cols.push(
            strata
                .into_iter()
                .map(|k| {
                    let u = (k as f64 + rng.uniform()) / n as f64;
                    match (&p.values, p.range) {
                        (Some(v), _) => v[((u * v.len() as f64) as usize).min(v.len() - 1)].clone(),
                        (None, Some([a, b])) => PValue::Num(a + (b - a) * u),
                        _ => PValue::Num(f64::NAN),
                    }
                })
                .collect(),
        );
    }
    (0..n)
        .map(|i| cols.iter().map(|c| c[i].clone()).collect())
        .collect()
}

/// The script `base_text` (read from `base_path`) with each `(field,
/// value)` of `sets` set and `name` as its name, ready to be written
/// anywhere: its relative paths (track and latency CSVs, a model folder)
/// are made absolute, since they are relative to the base script.
pub(crate) fn derive_script(
    base_text: &str,
    base_path: &Path,
    sets: &[(String, PValue)],
    name: &str,
) -> Result<DocumentMut> {
    let base_dir = base_path
        .parent()
        .unwrap_or(Path::new(""))
        .canonicalize()
        .unwrap_or_default();
    let mut doc: DocumentMut = base_text
        .parse()
        .with_context(|| format!("parsing {}", base_path.display()))?;
    for key in [
        ("target", "track_csv"),
        ("link", "latency_csv"),
        ("aircraft", "model"),
    ] {
        if let Some(p) = doc
            .get(key.0)
            .and_then(|t| t.get(key.1))
            .and_then(|v| v.as_str())
            .map(str::to_owned)
            && Path::new(&p).is_relative()
            // A model named (not a folder path beside the script) stays.
            && (key.0 != "aircraft" || base_dir.join(&p).is_dir())
        {
            doc[key.0][key.1] = toml_edit::value(base_dir.join(p).display().to_string());
        }
    }
    for (f, v) in sets {
        set(&mut doc, f, v).with_context(|| format!("setting {f}"))?;
    }
    doc["name"] = toml_edit::value(name);
    Ok(doc)
}

/// Sets `path` (`a.b[2].c`) in the document to `v`.
fn set(doc: &mut DocumentMut, path: &str, v: &PValue) -> Result<()> {
    let value: Value = match v {
        PValue::Bool(b) => Value::from(*b),
        PValue::Num(x) => Value::from(*x),
        PValue::Text(t) => Value::from(t.as_str()),
    };
    FieldPath::parse(path)?.set_toml(doc, value)?;
    Ok(())
}

fn cell(v: &PValue) -> String {
    match v {
        PValue::Bool(b) => b.to_string(),
        PValue::Num(x) => format!("{x}"),
        PValue::Text(t) => t.clone(),
    }
}

pub struct SweepArgs {
    pub file: PathBuf,
    pub out: PathBuf,
    pub jobs: usize,
    pub shard: Option<String>,
}

pub fn run(a: SweepArgs) -> u8 {
    match sweep(a) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            exit::USAGE
        }
    }
}

/// The shard of a Slurm job array: task `SLURM_ARRAY_TASK_ID` of the
/// array `SLURM_ARRAY_TASK_MIN..=SLURM_ARRAY_TASK_MAX` (any first index,
/// `--array=0-3` or `1-4`; a step such as `0-6:2` is refused, since its
/// tasks would not cover every shard).
fn slurm_shard(var: impl Fn(&str) -> Option<String>) -> Result<(usize, usize)> {
    let get = |name: &str| -> Result<usize> {
        let v = var(name).with_context(|| {
            format!("--shard slurm: {name} is not set; run it inside `sbatch --array=…`")
        })?;
        v.trim()
            .parse()
            .with_context(|| format!("--shard slurm: {name} = {v:?} is not an index"))
    };
    let (id, min, max) = (
        get("SLURM_ARRAY_TASK_ID")?,
        get("SLURM_ARRAY_TASK_MIN")?,
        get("SLURM_ARRAY_TASK_MAX")?,
    );
    if let Some(step) = var("SLURM_ARRAY_TASK_STEP")
        && step.trim() != "1"
    {
        bail!("--shard slurm: the array's step is {step}; give a contiguous --array such as 0-7");
    }
    if let Some(count) = var("SLURM_ARRAY_TASK_COUNT")
        && count.trim().parse::<usize>().ok() != Some(max.saturating_sub(min) + 1)
    {
        bail!(
            "--shard slurm: the array has {count} tasks from {min} to {max}; give a contiguous --array such as 0-7"
        );
    }
    if id < min || id > max {
        bail!("--shard slurm: SLURM_ARRAY_TASK_ID {id} is outside {min}..{max}");
    }
    Ok((id - min + 1, max - min + 1))
}

fn parse_shard(s: &str) -> Result<(usize, usize)> {
    if s == "slurm" {
        return slurm_shard(|name| std::env::var(name).ok());
    }
    let (k, n) = s.split_once('/').context("--shard K/N")?;
    let (k, n): (usize, usize) = (
        k.parse().context("--shard K/N: K")?,
        n.parse().context("--shard K/N: N")?,
    );
    if n == 0 || k == 0 || k > n {
        bail!("--shard {s}: need 1 <= K <= N");
    }
    Ok((k, n))
}

fn sweep(a: SweepArgs) -> Result<u8> {
    let (s, base_text) = load(&a.file)?;
    let (k, n) = a
        .shard
        .as_deref()
        .map(parse_shard)
        .transpose()?
        .unwrap_or((1, 1));
    let runs = design(&s);
    let mut jobs = Vec::new();
    let mut skipped = 0;
    for (i, values) in runs.iter().enumerate() {
        if i % n != k - 1 {
            continue;
        }
        let dir = a.out.join("runs").join(format!("r{i:04}"));
        let done = Summary::read(&dir.join("summary.json")).is_ok_and(|s| s.complete);
        if done {
            skipped += 1;
            continue;
        }
        std::fs::create_dir_all(&dir)?;
        let mut params = BTreeMap::new();
        let mut sets = Vec::new();
        for (p, v) in s.parameter.iter().zip(values) {
            sets.extend(p.fields().into_iter().map(|f| (f, v.clone())));
            params.insert(p.name(), v.clone());
        }
        let doc = derive_script(&base_text, &s.base, &sets, &format!("r{i:04}"))
            .with_context(|| format!("run r{i:04}"))?;
        let script = dir.join("script.toml");
        std::fs::write(&script, doc.to_string())?;
        std::fs::write(
            dir.join("params.json"),
            serde_json::to_string_pretty(&params)?,
        )?;
        let _ = std::fs::remove_file(dir.join("error.txt"));
        jobs.push(Job::fly(
            &script,
            dir,
            s.plant.as_deref(),
            s.duration_s,
            s.figures,
        ));
    }
    eprintln!(
        "gtt sweep: {} runs in all; shard {k}/{n}: {} to fly, {skipped} already done; {} at a time",
        runs.len(),
        jobs.len(),
        a.jobs
    );
    let results = run_jobs(&jobs, a.jobs);
    let mut failed = 0;
    for (j, r) in jobs.iter().zip(&results) {
        if let Err(e) = &r.result {
            failed += 1;
            std::fs::write(j.out.join("error.txt"), e)?;
            eprintln!(
                "  failed {}: {}",
                j.out.display(),
                e.lines().next().unwrap_or("")
            );
        }
    }
    outln!(
        "{} flown, {skipped} skipped (done before), {failed} failed; merge with `gtt sweep merge {}`",
        jobs.len() - failed,
        a.out.display()
    );
    Ok(if failed == 0 { exit::OK } else { exit::FAILED })
}

const METRICS: [(&str, &str); 6] = [
    ("after_settling.y1_rms_m", "y1 RMS (m)"),
    ("after_settling.y1_max_m", "y1 max (m)"),
    ("after_settling.psi_tilde_rms_rad", "psi~ RMS (rad)"),
    ("after_settling.psi_tilde_max_rad", "psi~ max (rad)"),
    ("after_settling.bank_saturation_fraction", "bank saturation"),
    ("convergence.time_s", "convergence (s)"),
];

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

/// `gtt sweep merge DIR…`: every run of the shards into DIR₁/merged.csv and
/// one plot per metric against each numeric parameter, a line per law.
pub fn merge(dirs: &[PathBuf]) -> u8 {
    match merge_dirs(dirs) {
        Ok(()) => exit::OK,
        Err(e) => {
            eprintln!("error: {e:#}");
            exit::USAGE
        }
    }
}

/// One run of a merge: id, parameters, summary (as JSON, for lookups by
/// path), whether it completed, error.
type MergedRun = (
    String,
    BTreeMap<String, PValue>,
    Option<(serde_json::Value, bool)>,
    Option<String>,
);

/// The metrics a merge tabulates: the tracking's, and the camera's when
/// any run had one.
fn merged_metrics(rows: &[MergedRun]) -> Vec<(&'static str, &'static str)> {
    let with_camera = rows
        .iter()
        .any(|r| r.2.as_ref().is_some_and(|(s, _)| !s["camera"].is_null()));
    METRICS
        .iter()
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

fn merge_dirs(dirs: &[PathBuf]) -> Result<()> {
    let rows = read_runs(dirs)?;
    let pnames: Vec<String> = rows[0].1.keys().cloned().collect();
    let metrics = merged_metrics(&rows);
    let metric_paths: Vec<FieldPath> = metrics
        .iter()
        .map(|(m, _)| FieldPath::parse(m))
        .collect::<Result<_, _>>()?;
    let get = |s: &Option<(serde_json::Value, bool)>, k: usize| -> Option<f64> {
        metric_paths[k].get_json(&s.as_ref()?.0)?.as_f64()
    };
    let out = &dirs[0];
    let merged = out.join("merged.csv");
    let mut w = csv::Writer::from_path(&merged)
        .with_context(|| format!("creating {}", merged.display()))?;
    let header: Vec<&str> = std::iter::once("run")
        .chain(pnames.iter().map(String::as_str))
        .chain(metrics.iter().map(|m| m.0))
        .chain(std::iter::once("status"))
        .collect();
    w.write_record(&header)?;
    for (id, params, summary, error) in &rows {
        let mut rec = vec![id.clone()];
        for p in &pnames {
            rec.push(params.get(p).map(cell).unwrap_or_default());
        }
        for k in 0..metrics.len() {
            rec.push(get(summary, k).map(|v| v.to_string()).unwrap_or_default());
        }
        rec.push(match (summary, error) {
            (_, Some(e)) => format!("failed: {}", e.lines().next().unwrap_or("")),
            (Some((_, true)), _) => "ok".into(),
            (Some(_), _) => "incomplete".into(),
            (None, _) => "not run".into(),
        });
        w.write_record(&rec)?;
    }
    w.flush()
        .with_context(|| format!("writing {}", merged.display()))?;
    // Plots: each metric against each numeric parameter, a line per law (or
    // per value of the first text parameter).
    let group_key = pnames
        .iter()
        .find(|p| {
            rows.iter()
                .any(|r| matches!(r.1.get(*p), Some(PValue::Text(_) | PValue::Bool(_))))
        })
        .cloned();
    let mut files = 0;
    for x in pnames.iter().filter(|p| {
        rows.iter()
            .all(|r| matches!(r.1.get(*p), Some(PValue::Num(_))))
    }) {
        let mut panels = Vec::new();
        for (k, (_, label)) in metrics.iter().enumerate() {
            let mut groups: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
            for (_, params, summary, _) in &rows {
                let (Some(PValue::Num(xv)), Some(yv)) = (params.get(x), get(summary, k)) else {
                    continue;
                };
                let g = group_key
                    .as_ref()
                    .and_then(|k| params.get(k))
                    .map(cell)
                    .unwrap_or_else(|| "runs".into());
                groups.entry(g).or_default().push((*xv, yv));
            }
            for pts in groups.values_mut() {
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            }
            panels.push(((*label).to_owned(), groups.into_iter().collect::<Vec<_>>()));
        }
        let stem = format!("sweep_{}", x.replace(['.', '[', ']'], "_"));
        let written = gtt_analysis::plots::write_xy(
            &out.join(&stem),
            &format!("metrics against {x}"),
            x,
            panels,
        )?;
        files += written.len();
    }
    let failed = rows.iter().filter(|r| r.3.is_some()).count();
    outln!(
        "merged {} runs ({} failed) into {} and {files} plot files",
        rows.len(),
        failed,
        merged.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(design: &str, samples: Option<usize>, params: Vec<Parameter>) -> SweepFile {
        SweepFile {
            base: PathBuf::new(),
            plant: None,
            duration_s: None,
            design: design.into(),
            samples,
            seed: 3,
            figures: false,
            parameter: params,
        }
    }

    fn p(
        field: &str,
        values: Option<Vec<PValue>>,
        range: Option<[f64; 2]>,
        steps: Option<usize>,
    ) -> Parameter {
        Parameter {
            field: Fields::One(field.into()),
            values,
            range,
            steps,
        }
    }

    #[test]
    fn grid_is_every_combination() {
        let s = sweep(
            "grid",
            None,
            vec![
                p(
                    "a",
                    Some(vec![PValue::Num(1.0), PValue::Num(2.0)]),
                    None,
                    None,
                ),
                p("b", None, Some([0.0, 10.0]), Some(3)),
            ],
        );
        let d = design(&s);
        assert_eq!(d.len(), 6);
        assert_eq!(d[0], vec![PValue::Num(1.0), PValue::Num(0.0)]);
        assert_eq!(d[5], vec![PValue::Num(2.0), PValue::Num(10.0)]);
    }

    /// A Latin hypercube puts exactly one sample in each of n strata of
    /// every parameter, and is the same for the same seed.
    #[test]
    fn latin_hypercube_fills_every_stratum() {
        let s = sweep(
            "lhs",
            Some(10),
            vec![
                p("a", None, Some([0.0, 1.0]), None),
                p("b", None, Some([100.0, 200.0]), None),
            ],
        );
        let d = design(&s);
        assert_eq!(d.len(), 10);
        for (k, (lo, hi)) in [(0.0, 1.0), (100.0, 200.0)].into_iter().enumerate() {
            let mut strata: Vec<usize> = d
                .iter()
                .map(|r| match r[k] {
                    PValue::Num(x) => ((x - lo) / (hi - lo) * 10.0) as usize,
                    PValue::Text(_) | PValue::Bool(_) => usize::MAX,
                })
                .collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..10).collect::<Vec<_>>(), "parameter {k}");
        }
        assert_eq!(design(&s), d, "deterministic");
    }

    #[test]
    fn sets_nested_fields_keeping_integers() {
        let mut doc: DocumentMut = "seed = 1\n[target]\nspeed_mps = 1.0\n[[target.leg]]\nspeed_mps = 2.0\n[[target.leg]]\nspeed_mps = 3.0\n"
            .parse()
            .unwrap();
        set(&mut doc, "target.leg[1].speed_mps", &PValue::Num(9.5)).unwrap();
        set(&mut doc, "seed", &PValue::Num(7.0)).unwrap();
        set(&mut doc, "guidance.law", &PValue::Text("lgvf".into())).unwrap();
        set(
            &mut doc,
            "guidance.latency_compensation",
            &PValue::Bool(true),
        )
        .unwrap();
        let t = doc.to_string();
        assert!(
            t.contains("speed_mps = 9.5")
                && t.contains("seed = 7\n")
                && t.contains("law = \"lgvf\"")
                && t.contains("latency_compensation = true"),
            "{t}"
        );
        assert!(
            set(&mut doc, "target.leg[5].speed_mps", &PValue::Num(1.0))
                .unwrap_err()
                .to_string()
                .contains("no element 5")
        );
        assert!(set(&mut doc, "target.leg[x].speed_mps", &PValue::Num(1.0)).is_err());
    }

    /// `--shard K/N` syntax; that the shards partition the runs is tested
    /// end to end (`tests/cli/sweep.rs`).
    #[test]
    fn shard_syntax() {
        assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |name: &str| {
                pairs
                    .iter()
                    .find(|(k, _)| *k == name)
                    .map(|(_, v)| (*v).to_owned())
            }
        };
        let array = [
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        for id in 0..4usize {
            let mut vars = array.to_vec();
            let ids = ["0", "1", "2", "3"];
            vars.push(("SLURM_ARRAY_TASK_ID", ids[id]));
            let vars: &'static [(&str, &str)] = Box::leak(vars.into_boxed_slice());
            assert_eq!(slurm_shard(env(vars)).unwrap(), (id + 1, 4));
        }
        assert!(slurm_shard(env(&[("SLURM_ARRAY_TASK_ID", "2")])).is_err());
        assert!(
            slurm_shard(env(&[
                ("SLURM_ARRAY_TASK_ID", "2"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_MAX", "6"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
            ]))
            .is_err()
        );
        assert!(
            parse_shard("0/3").is_err() && parse_shard("4/3").is_err() && parse_shard("x").is_err()
        );
    }
}
