//! A sweep: many flights over a grid or a Latin hypercube of script
//! fields, as parallel processes, in shards a batch scheduler can spread;
//! [`merge`] joins the shards into one table and plots.
//!
//! ```no_run
//! # fn main() -> gtt_lab::Result<()> {
//! use std::path::Path;
//! use gtt_lab::{Pool, sweep};
//! let s = sweep::Sweep::load(Path::new("scripts/sweeps/speed_ratio.toml"))?;
//! let batch = s.prepare(Path::new("runs/ratio"), sweep::Shard::WHOLE)?;
//! let flown = batch.run(&Pool::this_binary(2))?;
//! let merged = sweep::merge(&[Path::new("runs/ratio").to_owned()])?;
//! println!("{} failed; {}", flown.failed.len(), merged.table.display());
//! # Ok(())
//! # }
//! ```

mod merge;
mod shard;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gtt_sim::field_path::FieldPath;
use gtt_sim::records::summary::Summary;
use gtt_sim::rng::Rng;
use serde::Deserialize;

pub use merge::{Merged, merge};
pub use shard::Shard;

use crate::error::{Context, Result};
use crate::pool::{Job, Pool};
use crate::script::{PValue, derive_script};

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

/// A sweep file read and checked, with its base script's text.
pub struct Sweep {
    file: SweepFile,
    base_text: String,
}

/// A shard's flights, their folders made and scripts written: ready to
/// [`Batch::run`].
pub struct Batch {
    jobs: Vec<Job>,
    /// Runs of the whole sweep.
    pub total: usize,
    /// This shard's runs already done (a complete summary), not flown again.
    pub skipped: usize,
}

/// What a shard's flights did.
#[derive(Debug)]
pub struct Flown {
    /// Flights flown.
    pub flown: usize,
    /// The failed ones: their folder (with error.txt) and what gtt said.
    pub failed: Vec<(PathBuf, String)>,
}

impl Sweep {
    /// Reads and checks the sweep file at `path`; its paths are relative to
    /// it.
    pub fn load(path: &Path) -> Result<Self> {
        let (file, base_text) = load(path)?;
        Ok(Self { file, base_text })
    }

    /// Runs of the whole sweep.
    pub fn runs(&self) -> usize {
        design(&self.file).len()
    }

    /// The runs of `shard` into `out/runs/rNNNN/`: each one's script and
    /// params.json written, those already done skipped.
    pub fn prepare(&self, out: &Path, shard: Shard) -> Result<Batch> {
        let s = &self.file;
        let runs = design(s);
        let mut jobs = Vec::new();
        let mut skipped = 0;
        for (i, values) in runs.iter().enumerate() {
            if !shard.holds(i) {
                continue;
            }
            let dir = out.join("runs").join(format!("r{i:04}"));
            let done = Summary::read(&dir.join("summary.json")).is_ok_and(|s| s.complete);
            if done {
                skipped += 1;
                continue;
            }
            jobs.push(self.write_run(i, values, dir)?);
        }
        Ok(Batch {
            jobs,
            total: runs.len(),
            skipped,
        })
    }

    /// Run `i` with `values` into `dir`: its script and params.json.
    fn write_run(&self, i: usize, values: &[PValue], dir: PathBuf) -> Result<Job> {
        let s = &self.file;
        std::fs::create_dir_all(&dir)?;
        let mut params = BTreeMap::new();
        let mut sets = Vec::new();
        for (p, v) in s.parameter.iter().zip(values) {
            sets.extend(p.fields().into_iter().map(|f| (f, v.clone())));
            params.insert(p.name(), v.clone());
        }
        let doc = derive_script(&self.base_text, &s.base, &sets, &format!("r{i:04}"))
            .with_context(|| format!("run r{i:04}"))?;
        let script = dir.join("script.toml");
        std::fs::write(&script, doc.to_string())?;
        std::fs::write(
            dir.join("params.json"),
            serde_json::to_string_pretty(&params)?,
        )?;
        let _ = std::fs::remove_file(dir.join("error.txt"));
        Ok(Job::fly(
            &script,
            dir,
            s.plant.as_deref(),
            s.duration_s,
            s.figures,
        ))
    }
}

impl Batch {
    /// Flights to fly.
    pub fn flights(&self) -> usize {
        self.jobs.len()
    }

    /// Flies the batch in `pool`; a failed flight's message is left in its
    /// folder's error.txt.
    pub fn run(self, pool: &Pool) -> Result<Flown> {
        let results = pool.run(&self.jobs);
        let mut failed = Vec::new();
        for (j, r) in self.jobs.iter().zip(&results) {
            if let Err(e) = &r.result {
                std::fs::write(j.out.join("error.txt"), e)?;
                failed.push((j.out.clone(), e.clone()));
            }
        }
        Ok(Flown {
            flown: self.jobs.len() - failed.len(),
            failed,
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
                    PValue::Text(_) | PValue::Bool(_) => usize::MAX,
                })
                .collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..10).collect::<Vec<_>>(), "parameter {k}");
        }
        assert_eq!(design(&s), d, "deterministic");
    }
}
