//! A sweep: many flights over a grid or a Latin hypercube of script
//! fields, as parallel processes, in shards a batch scheduler can spread;
//! [`merge`] joins the shards into one table and plots.
//!
//! ```no_run
//! # fn main() -> gtt_lab::Result<()> {
//! use std::path::Path;
//! use gtt_lab::{Pool, signals::Stops, sweep};
//! let s = sweep::Sweep::load(Path::new("scripts/sweeps/speed_ratio.toml"))?;
//! let stops = Stops::install();
//! let batch = s.prepare(Path::new("runs/ratio"), sweep::Shard::WHOLE)?;
//! let flown = batch.run(&Pool::this_binary(2), &stops)?;
//! let merged = sweep::merge(&[Path::new("runs/ratio").to_owned()], &sweep::MapOptions::default())?;
//! println!("{} failed; {}", flown.failed.len(), merged.table.display());
//! # Ok(())
//! # }
//! ```

mod map;
mod merge;
mod shard;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gtt_sim::field_path::FieldPath;
use gtt_sim::records::summary::Summary;
use gtt_sim::rng::Rng;
use serde::Deserialize;

pub use map::MapOptions;
pub use merge::{Merged, merge};
pub use shard::Shard;

use gtt_sim::files::{write_atomic, write_atomic_via};

use crate::error::{Context, Result, output};
use crate::pool::{Job, Pool};
use crate::rundir::RunDir;
use crate::script::{PValue, check_flyable, derive_script};
use crate::signals::Stops;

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

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Parameter {
    field: Fields,
    #[serde(default)]
    values: Option<Vec<PValue>>,
    #[serde(default, deserialize_with = "gtt_sim::located::exactly_opt")]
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

/// The file in a sweep's folder that lists its swept fields in the sweep
/// file's order.
const PARAMETERS: &str = "parameters.json";

/// The most runs a sweep may have (a grid's combinations, or `samples`):
/// each is a process and a folder, and the design is held in memory
/// (100 000 kinematic flights are a day of a 2-core machine).
pub const MAX_RUNS: usize = 100_000;

fn load(path: &Path) -> Result<(SweepFile, String, String)> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading sweep {}", path.display()))?;
    let mut sweep: SweepFile = gtt_sim::scenario::parse_located(&text, path)?;
    let base_dir = path.parent().unwrap_or(Path::new("")).to_owned();
    sweep.base = base_dir.join(&sweep.base);
    let mut issues = file_issues(&sweep);
    let base_text = if sweep.base.is_file() {
        std::fs::read_to_string(&sweep.base)
            .with_context(|| format!("reading {}", sweep.base.display()))?
    } else {
        String::new()
    };
    if issues.is_empty() {
        issues = value_issues(&sweep, &base_text);
    }
    if !issues.is_empty() {
        return Err(gtt_sim::scenario::locate_issues(&text, path, issues).into());
    }
    Ok((sweep, text, base_text))
}

/// What is wrong with the sweep file itself: its base, plant, duration,
/// design, size and parameters.
fn file_issues(sweep: &SweepFile) -> Vec<(String, String)> {
    let mut issues = Vec::new();
    if !sweep.base.is_file() {
        issues.push((
            "base".into(),
            format!("file not found: {}", sweep.base.display()),
        ));
    }
    if let Some(p) = &sweep.plant
        && let Err(msg) = crate::plants::find(p)
    {
        issues.push(("plant".into(), msg));
    }
    if let Some(d) = sweep.duration_s
        && (!d.is_finite() || d <= 0.0 || d > 86_400.0)
    {
        issues.push((
            "duration_s".into(),
            format!("= {d}: must be in (0, 86400] s, as `gtt fly --duration`"),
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
    parameter_issues(sweep, &mut issues);
    let runs = run_count(sweep);
    if issues.is_empty() && runs > MAX_RUNS {
        let at = if sweep.design == "lhs" {
            "samples"
        } else {
            "parameter"
        };
        issues.push((
            at.into(),
            format!("the sweep has {runs} runs; at most {MAX_RUNS} (split it into several sweeps)"),
        ));
    }
    issues
}

/// Each `[[parameter]]`'s shape and field paths.
fn parameter_issues(sweep: &SweepFile, issues: &mut Vec<(String, String)>) {
    let mut seen = std::collections::BTreeMap::new();
    for (i, p) in sweep.parameter.iter().enumerate() {
        let ok = match (&p.values, &p.range, sweep.design.as_str()) {
            (Some(v), None, "grid") => !v.is_empty(),
            (None, Some(r), "grid") => {
                p.steps.is_some_and(|s| (1..=MAX_RUNS).contains(&s)) && r[0] <= r[1]
            }
            (None, Some(r), "lhs") => r[0] <= r[1],
            (Some(v), None, "lhs") => !v.is_empty(),
            _ => false,
        };
        if !ok {
            issues.push((
                format!("parameter[{i}]"),
                format!("needs `values = [...]` (non-empty), or `range = [min, max]` (with `steps` in 1..={MAX_RUNS} for a grid)"),
            ));
        }
        if p.range
            .is_some_and(|r| !r[0].is_finite() || !r[1].is_finite())
        {
            issues.push((format!("parameter[{i}].range"), "both ends finite".into()));
        }
        field_issues(i, &p.fields(), &mut seen, issues);
    }
    if sweep.parameter.is_empty() {
        issues.push((
            "parameter".into(),
            "a sweep needs at least one [[parameter]]".into(),
        ));
    }
}

/// Parameter `i`'s fields: each a field path, at least one, none set by
/// another parameter or twice by this one (`seen`: each field's first
/// parameter), and never the script's `name` (each run is named by the
/// sweep, `rNNNN`, so a swept name would be replaced without a word).
fn field_issues(
    i: usize,
    fields: &[String],
    seen: &mut std::collections::BTreeMap<String, usize>,
    issues: &mut Vec<(String, String)>,
) {
    let at = format!("parameter[{i}].field");
    if fields.is_empty() {
        issues.push((
            at.clone(),
            "names no field: give a field path, or a list of them".into(),
        ));
    }
    for f in fields {
        if let Err(e) = FieldPath::parse(f) {
            issues.push((at.clone(), e.to_string()));
        } else if f == "name" {
            issues.push((
                at.clone(),
                "`name` cannot be swept: each run is named by the sweep (runs/rNNNN)".into(),
            ));
        } else if let Some(first) = seen.insert(f.clone(), i) {
            issues.push((
                at.clone(),
                format!(
                    "`{f}` is also set by parameter[{first}]: each field is swept by one parameter \
                     (one would silently override the other)"
                ),
            ));
        }
    }
}

/// The sweep's runs, counted without making them (saturating: a grid of
/// many large axes is refused, not allocated).
fn run_count(s: &SweepFile) -> usize {
    if s.design == "lhs" {
        return s.samples.unwrap_or(0);
    }
    s.parameter
        .iter()
        .map(|p| p.values.as_ref().map_or(p.steps.unwrap_or(1), Vec::len))
        .fold(1usize, usize::saturating_mul)
}

/// Every value of every parameter set alone in the base script and checked
/// as `gtt fly` would check it, each refusal located at the sweep file's
/// value (a range at its ends).
fn value_issues(s: &SweepFile, base_text: &str) -> Vec<(String, String)> {
    let mut issues = Vec::new();
    for (i, p) in s.parameter.iter().enumerate() {
        let tried: Vec<(String, PValue)> = match (&p.values, p.range) {
            (Some(v), _) => v
                .iter()
                .enumerate()
                .map(|(j, v)| (format!("parameter[{i}].values[{j}]"), v.clone()))
                .collect(),
            (None, Some(r)) => r
                .iter()
                .map(|&x| (format!("parameter[{i}].range"), PValue::Num(x)))
                .collect(),
            _ => Vec::new(),
        };
        for (at, v) in tried {
            let sets: Vec<(String, PValue)> =
                p.fields().into_iter().map(|f| (f, v.clone())).collect();
            if let Err(msg) = check_run(s, base_text, &sets) {
                issues.push((at, format!("{} = {}: {msg}", p.name(), v.cell())));
            }
        }
    }
    issues
}

/// The base script with `sets` applied, checked as its flight will be.
fn check_run(
    s: &SweepFile,
    base_text: &str,
    sets: &[(String, PValue)],
) -> std::result::Result<(), String> {
    let doc = derive_script(base_text, &s.base, sets, "check").map_err(|e| e.chain())?;
    check_flyable(&doc.to_string(), &s.base, s.plant.as_deref(), s.duration_s)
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

/// A sweep file read and checked, with its base script's text.
pub struct Sweep {
    file: SweepFile,
    path: PathBuf,
    text: String,
    base_text: String,
}

/// What a sweep keeps of each run once it has flown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Keep {
    /// Everything `gtt fly` writes (the default): any run can be plotted
    /// or replayed later.
    #[default]
    All,
    /// Only what `gtt sweep merge` reads (the script, params.json, the
    /// summary, the report): each run's log, commands, surfaces and replay
    /// file are removed as soon as its flight has succeeded, which keeps
    /// a map of thousands of runs in megabytes where its logs take
    /// gigabytes (3 MB a 600 s kinematic flight).
    Summary,
}

impl Keep {
    /// The files a run's folder loses once its flight succeeded.
    pub const PRUNED: [&'static str; 4] =
        ["log.csv", "commands.csv", "surfaces.csv", "replay.json"];

    /// `all` or `summary`; anything else is refused naming both.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        match s {
            "all" => Ok(Self::All),
            "summary" => Ok(Self::Summary),
            _ => Err(format!("{s:?}: --keep takes all or summary")),
        }
    }
}

/// A shard's flights, their folders made and scripts written, the sweep's
/// folder held for the shard: ready to [`Batch::run`].
pub struct Batch {
    jobs: Vec<Job>,
    /// Runs of the whole sweep.
    pub total: usize,
    /// This shard's runs already done (a complete summary), not flown again.
    pub skipped: usize,
    _held: RunDir,
}

/// What a shard's flights did.
#[derive(Debug)]
pub struct Flown {
    /// Flights flown to their end.
    pub flown: usize,
    /// The failed ones: their folder (with error.txt) and what gtt said.
    pub failed: Vec<(PathBuf, String)>,
    /// Flights a stop signal cut short or kept from starting: flown again
    /// by the next run of the same command.
    pub stopped: usize,
    /// The stop signal, if one arrived.
    pub signal: Option<i32>,
}

/// A run of the shard: its number, its values and its script, checked.
type Planned = (usize, Vec<PValue>, toml_edit::DocumentMut);

impl Sweep {
    /// Reads and checks the sweep file at `path`; its paths are relative to
    /// it.
    pub fn load(path: &Path) -> Result<Self> {
        let (file, text, base_text) = load(path)?;
        Ok(Self {
            file,
            path: path.to_owned(),
            text,
            base_text,
        })
    }

    /// Runs of the whole sweep.
    pub fn runs(&self) -> usize {
        run_count(&self.file)
    }

    /// The lock file a shard holds in the sweep's folder: shards of one
    /// sweep run side by side in it (GNU parallel, a Slurm array), the
    /// same shard twice does not.
    pub fn lock_name(shard: Shard) -> String {
        format!(".gtt-sweep-{}-of-{}.lock", shard.k, shard.n)
    }

    /// The runs of `shard` into `out/runs/rNNNN/`: every one's script
    /// checked as `gtt fly` will check it (nothing is written if one is
    /// refused), the folder held for the shard, then each run's script and
    /// params.json written, those already done skipped.
    pub fn prepare(&self, out: &Path, shard: Shard) -> Result<Batch> {
        let planned = self.plan(out, shard)?;
        let held = RunDir::hold(out, &Self::lock_name(shard))?;
        // The fields in the sweep file's order, which each run's
        // params.json (a map) does not keep: the merge takes the map's
        // axes from it. Every shard writes the same bytes, each under a
        // temporary name of its own (shards start side by side in a Slurm
        // array: a shared one raced, one shard's rename finding the file
        // gone).
        let order: Vec<String> = self.file.parameter.iter().map(Parameter::name).collect();
        write_atomic_via(
            &out.join(format!(
                ".parameters.{}-of-{}.partial.json",
                shard.k, shard.n
            )),
            &out.join(PARAMETERS),
            serde_json::to_string_pretty(&order)?.as_bytes(),
        )?;
        let mut jobs = Vec::new();
        let mut skipped = 0;
        for (i, values, doc) in planned {
            let dir = out.join("runs").join(format!("r{i:04}"));
            if done(&dir) {
                skipped += 1;
                continue;
            }
            jobs.push(self.write_run(&values, &doc, dir)?);
        }
        Ok(Batch {
            jobs,
            total: self.runs(),
            skipped,
            _held: held,
        })
    }

    /// The shard's runs not yet done, each script derived and checked; the
    /// refusals located in the sweep file (the first few, and how many).
    fn plan(&self, out: &Path, shard: Shard) -> Result<Vec<Planned>> {
        let s = &self.file;
        let mut planned = Vec::new();
        let mut refused = Vec::new();
        for (i, values) in design(s).into_iter().enumerate() {
            if !shard.holds(i) || done(&out.join("runs").join(format!("r{i:04}"))) {
                planned.push((i, values, toml_edit::DocumentMut::new()));
                continue;
            }
            let sets = self.sets(&values);
            let checked = derive_script(&self.base_text, &s.base, &sets, &format!("r{i:04}"))
                .map_err(|e| e.chain())
                .and_then(|doc| {
                    check_flyable(&doc.to_string(), &s.base, s.plant.as_deref(), s.duration_s)
                        .map(|()| doc)
                });
            match checked {
                Ok(doc) => planned.push((i, values, doc)),
                Err(msg) => refused.push(format!("run r{i:04} ({}): {msg}", describe(&sets))),
            }
        }
        if !refused.is_empty() {
            let n = refused.len();
            refused.truncate(5);
            let more = if n > 5 {
                format!("; and {} more", n - 5)
            } else {
                String::new()
            };
            let issue = (
                "parameter".to_owned(),
                format!("{}{more}", refused.join("; ")),
            );
            return Err(
                gtt_sim::scenario::locate_issues(&self.text, &self.path, vec![issue]).into(),
            );
        }
        planned.retain(|(i, ..)| shard.holds(*i));
        Ok(planned)
    }

    /// Each field of the run's parameters with its value.
    fn sets(&self, values: &[PValue]) -> Vec<(String, PValue)> {
        self.file
            .parameter
            .iter()
            .zip(values)
            .flat_map(|(p, v)| p.fields().into_iter().map(move |f| (f, v.clone())))
            .collect()
    }

    /// A run with `values` and its checked script `doc` into `dir`: its
    /// script and params.json, whole or absent.
    fn write_run(
        &self,
        values: &[PValue],
        doc: &toml_edit::DocumentMut,
        dir: PathBuf,
    ) -> Result<Job> {
        let s = &self.file;
        std::fs::create_dir_all(&dir).map_err(output("creating", &dir))?;
        let params: BTreeMap<String, PValue> = s
            .parameter
            .iter()
            .zip(values)
            .map(|(p, v)| (p.name(), v.clone()))
            .collect();
        let script = dir.join("script.toml");
        write_atomic(&script, doc.to_string().as_bytes())?;
        write_atomic(
            &dir.join("params.json"),
            serde_json::to_string_pretty(&params)?.as_bytes(),
        )?;
        // An earlier attempt's failure says nothing of this one.
        let stale = dir.join("error.txt");
        if stale.exists() {
            std::fs::remove_file(&stale).map_err(output("removing", &stale))?;
        }
        Ok(Job::fly(
            &script,
            dir,
            s.plant.as_deref(),
            s.duration_s,
            s.figures,
        ))
    }
}

/// Whether the run in `dir` is done: its own outputs say so (a complete
/// summary.json, which `gtt fly` writes only after the whole log), whatever
/// else the folder holds.
fn done(dir: &Path) -> bool {
    Summary::read(&dir.join("summary.json")).is_ok_and(|s| s.complete)
}

/// `field = value, …` of a run.
fn describe(sets: &[(String, PValue)]) -> String {
    sets.iter()
        .map(|(f, v)| format!("{f} = {}", v.cell()))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Batch {
    /// Flights to fly.
    pub fn flights(&self) -> usize {
        self.jobs.len()
    }

    /// Keeps `keep` of each run once it has flown.
    pub fn keep(&mut self, keep: Keep) {
        let pruned = match keep {
            Keep::All => Vec::new(),
            Keep::Summary => Keep::PRUNED.to_vec(),
        };
        for j in &mut self.jobs {
            j.prune.clone_from(&pruned);
        }
    }

    /// Flies the batch in `pool` until done or stopped by `stops` (the
    /// signal passed on to every flight, each reaped); a failed flight's
    /// message is left in its folder's error.txt, a stopped one is left
    /// to the next run.
    pub fn run(self, pool: &Pool, stops: &Stops) -> Result<Flown> {
        let results = pool.run_stoppable(&self.jobs, stops);
        let signal = stops.signal();
        let mut failed = Vec::new();
        let mut stopped = 0;
        for (j, r) in self.jobs.iter().zip(&results) {
            let Err(e) = &r.result else { continue };
            if signal.is_some() && !done(&j.out) {
                stopped += 1;
                continue;
            }
            let file = j.out.join("error.txt");
            write_atomic(&file, e.as_bytes())?;
            failed.push((j.out.clone(), e.clone()));
        }
        Ok(Flown {
            flown: self.jobs.len() - failed.len() - stopped,
            failed,
            stopped,
            signal,
        })
    }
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
                    PValue::Int(_) | PValue::Text(_) | PValue::Bool(_) => usize::MAX,
                })
                .collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..10).collect::<Vec<_>>(), "parameter {k}");
        }
        assert_eq!(design(&s), d, "deterministic");
    }
}
