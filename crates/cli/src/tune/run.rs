//! The tune itself: the defaults flown, the search driven, every
//! evaluation recorded and scored, the outputs written.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result, bail};
use gtt_sim::field_path::FieldPath;
use gtt_sim::summary::Summary;
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};

use super::TuneArgs;
use super::front::nondominated;
use super::optim::{self, Batch, Ended, Settings, Stop};
use super::spec::{self, Bound, Tune};
use crate::exit;
use crate::jobs::{Job, run_jobs};
use crate::rundir::RunDir;
use crate::signals::{self, Stops};

/// The cost of a candidate that broke a constraint, times (1 + its
/// relative violations): above any feasible cost (the defaults cost the
/// sum of the weights when the terms are scaled by them), and ranked
/// among the infeasible by how far they missed.
const INFEASIBLE: f64 = 1e6;
/// The cost of a candidate with a failed flight or a missing metric.
const FAILED: f64 = 1e12;
/// Log rate of the tune's flights, Hz: the summary does not depend on it
/// (its figures are sampled at `metrics.rate_hz` and at every plant step),
/// and a 1 Hz log keeps a few hundred flights' folders small.
const TUNE_LOG_HZ: f64 = 1.0;

/// One flight of an evaluation.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct FlightRecord {
    script: String,
    seed: u64,
    /// Relative to the tune's folder.
    dir: String,
    error: Option<String>,
}

/// `evals/ID/evaluation.json`: a finished evaluation.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Record {
    id: String,
    /// The parameters' values; `None` for the defaults.
    values: Option<Vec<f64>>,
    flights: Vec<FlightRecord>,
}

/// An evaluation, its flights' metrics and its score.
#[derive(Debug, Clone)]
struct Evaluation {
    record: Record,
    /// Read back from an earlier run rather than flown.
    reused: bool,
    score: Score,
}

/// How an evaluation scored.
#[derive(Debug, Clone)]
struct Score {
    cost: f64,
    feasible: bool,
    /// "ok", or what made it infeasible or failed.
    status: String,
    /// Mean over the flights of each metric (NaN where one is missing).
    means: Vec<f64>,
    /// Worst over the flights of each constraint's metric.
    worst: Vec<f64>,
}

/// A constraint with its bound on each flight (the same for all, or its
/// factor times the defaults' value of that flight).
struct Judged {
    metric: usize,
    written: Bound,
    relative: bool,
    /// The defaults' value on each flight (relative constraints).
    defaults: Vec<f64>,
}

impl Judged {
    fn bound(&self, flight: usize) -> Bound {
        if self.relative {
            let d = self.defaults.get(flight).copied().unwrap_or(f64::NAN);
            self.written.at(self.written.value() * d)
        } else {
            self.written
        }
    }

    /// The figure judged on one flight: the value, or its ratio to the
    /// defaults'.
    fn figure(&self, flight: usize, x: f64) -> f64 {
        if self.relative {
            x / self.defaults.get(flight).copied().unwrap_or(f64::NAN)
        } else {
            x
        }
    }

    fn describe(&self) -> String {
        self.written.describe(self.relative)
    }
}

/// The figures a candidate is judged by, resolved once the defaults flew.
struct Judge {
    /// Every metric read from the summaries.
    metrics: Vec<String>,
    paths: Vec<FieldPath>,
    /// Per objective term: its metric's index, weight and scale.
    terms: Vec<(usize, f64, f64)>,
    /// Per constraint: as written, and its bound on each flight.
    constraints: Vec<Judged>,
    /// The fronts' metrics: tracking, wear, energy (if the plant has it).
    tracking: usize,
    wear: usize,
    energy: Option<usize>,
}

impl Judge {
    fn index(&self, metric: &str) -> usize {
        self.metrics
            .iter()
            .position(|m| m == metric)
            .unwrap_or_default()
    }

    fn read(&self, summary: &serde_json::Value) -> Vec<Option<f64>> {
        self.paths
            .iter()
            .map(|p| p.get_json(summary).and_then(serde_json::Value::as_f64))
            .collect()
    }

    fn score(&self, record: &Record, metrics: &[Vec<Option<f64>>]) -> Score {
        let n = self.metrics.len();
        let mean = |k: usize| -> f64 {
            let v: Option<Vec<f64>> = metrics.iter().map(|m| m[k]).collect();
            v.map_or(f64::NAN, |v| v.iter().sum::<f64>() / v.len().max(1) as f64)
        };
        let means: Vec<f64> = (0..n).map(mean).collect();
        let worst: Vec<f64> = self
            .constraints
            .iter()
            .map(|c| {
                let v = metrics
                    .iter()
                    .enumerate()
                    .map(|(f, m)| c.figure(f, m[c.metric].unwrap_or(f64::NAN)));
                match c.written {
                    Bound::Max(_) => v.fold(f64::NEG_INFINITY, f64::max),
                    Bound::Min(_) => v.fold(f64::INFINITY, f64::min),
                }
            })
            .collect();
        let failed = |status: String| Score {
            cost: FAILED,
            feasible: false,
            status,
            means: means.clone(),
            worst: worst.clone(),
        };
        if let Some(f) = record.flights.iter().find(|f| f.error.is_some()) {
            return failed(format!(
                "failed: {} seed {}: {}",
                f.script,
                f.seed,
                f.error.as_deref().unwrap_or("")
            ));
        }
        let judged = self
            .terms
            .iter()
            .map(|t| t.0)
            .chain(self.constraints.iter().map(|c| c.metric));
        for k in judged {
            if let Some(f) = metrics.iter().position(|m| m[k].is_none()) {
                let fl = &record.flights[f];
                return failed(format!(
                    "{} is missing in {} seed {}",
                    self.metrics[k], fl.script, fl.seed
                ));
            }
        }
        let cost: f64 = self.terms.iter().map(|&(k, w, s)| w * means[k] / s).sum();
        let mut violation = 0.0;
        let mut broke = Vec::new();
        for (c, &w) in self.constraints.iter().zip(&worst) {
            let v = metrics
                .iter()
                .enumerate()
                .map(|(f, m)| c.bound(f).violation(m[c.metric].unwrap_or(f64::NAN)))
                .fold(0.0, f64::max);
            if v > 0.0 {
                violation += v;
                broke.push(format!(
                    "{} = {w:.4} not {}",
                    self.metrics[c.metric],
                    c.describe()
                ));
            }
        }
        if violation > 0.0 {
            return Score {
                cost: INFEASIBLE * (1.0 + violation),
                feasible: false,
                status: format!("broke {}", broke.join("; ")),
                means,
                worst,
            };
        }
        Score {
            cost,
            feasible: true,
            status: "ok".into(),
            means,
            worst,
        }
    }
}

/// Where an evaluation's flights go and whether they finished.
struct Folder<'a> {
    tune: &'a Tune,
    out: &'a Path,
}

impl Folder<'_> {
    fn evals(&self) -> PathBuf {
        self.out.join("evals")
    }

    /// The flights of evaluation `id` at `values`, their folders made and
    /// their scripts written.
    fn jobs(&self, id: &str, values: Option<&[f64]>) -> Result<(Vec<Job>, Record)> {
        let mut jobs = Vec::new();
        let mut flights = Vec::new();
        for s in &self.tune.scripts {
            for &seed in &s.seeds {
                let rel = format!("evals/{id}/{}-s{seed}", s.stem);
                let dir = self.out.join(&rel);
                std::fs::create_dir_all(&dir)
                    .with_context(|| format!("creating {}", dir.display()))?;
                let text = self.tune.script(
                    s,
                    values,
                    Some(seed),
                    Some(TUNE_LOG_HZ),
                    &format!("{id}-{}-s{seed}", s.stem),
                )?;
                let script = dir.join("script.toml");
                gtt_sim::files::write_atomic(&script, text.as_bytes())?;
                jobs.push(Job::fly(
                    &script,
                    dir,
                    self.tune.plant.as_deref(),
                    self.tune.duration_s,
                    false,
                ));
                flights.push(FlightRecord {
                    script: s.stem.clone(),
                    seed,
                    dir: rel,
                    error: None,
                });
            }
        }
        let record = Record {
            id: id.to_owned(),
            values: values.map(<[f64]>::to_vec),
            flights,
        };
        Ok((jobs, record))
    }

    /// A finished flight's summary, or `None` (not finished).
    fn summary(&self, f: &FlightRecord) -> Option<serde_json::Value> {
        let s = Summary::read(&self.out.join(&f.dir).join("summary.json")).ok()?;
        s.complete.then(|| s.to_value())
    }

    /// The metrics of a record's flights; `None` if a flight that did not
    /// fail has no complete summary (the record is then flown again).
    fn metrics(&self, r: &Record, judge: &Judge) -> Option<Vec<Vec<Option<f64>>>> {
        r.flights
            .iter()
            .map(|f| match &f.error {
                Some(_) => Some(vec![None; judge.metrics.len()]),
                None => self.summary(f).map(|v| judge.read(&v)),
            })
            .collect()
    }

    /// Flies `batch` (id, values), `jobs` at a time; returns the records
    /// of the evaluations that finished (each written to its folder), and
    /// the signal that arrived meanwhile, if one did: then the
    /// evaluations it may have cut short are not recorded.
    fn fly(
        &self,
        batch: &[(String, Option<Vec<f64>>)],
        jobs: usize,
        stops: &Stops,
    ) -> Result<(Vec<Record>, Option<&'static str>), Stop> {
        let mut all_jobs = Vec::new();
        let mut records = Vec::new();
        for (id, values) in batch {
            let (j, r) = self
                .jobs(id, values.as_deref())
                .map_err(|e| Stop::Failed(format!("{e:#}")))?;
            all_jobs.extend(j);
            records.push(r);
        }
        let outcomes = run_jobs(&all_jobs, jobs);
        let mut outcome = outcomes.into_iter();
        for r in &mut records {
            for f in &mut r.flights {
                if let Some(Err(e)) = outcome.next().map(|o| o.result) {
                    f.error = Some(first_line(&e));
                }
            }
        }
        let interrupted = stops.signal();
        let mut finished = Vec::new();
        for r in records {
            if interrupted.is_some() && r.flights.iter().any(|f| f.error.is_some()) {
                continue;
            }
            let file = self.evals().join(&r.id).join("evaluation.json");
            let json = serde_json::to_string_pretty(&r).unwrap_or_default();
            gtt_sim::files::write_atomic(&file, json.as_bytes())
                .map_err(|e| Stop::Failed(e.to_string()))?;
            finished.push(r);
        }
        Ok((finished, interrupted.map(signals::name)))
    }

    /// The finished evaluations an earlier run left, by their values; the
    /// folders of unfinished ones are removed. Also the next free number.
    fn finished(&self) -> Result<(HashMap<Vec<u64>, Record>, usize)> {
        let mut found = HashMap::new();
        let mut next = 0;
        let Ok(entries) = std::fs::read_dir(self.evals()) else {
            return Ok((found, next));
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(n) = name.strip_prefix('e').and_then(|n| n.parse::<usize>().ok()) {
                next = next.max(n + 1);
            }
            let rec: Option<Record> = std::fs::read_to_string(e.path().join("evaluation.json"))
                .ok()
                .and_then(|t| serde_json::from_str(&t).ok());
            match rec {
                Some(r) if r.id == name => {
                    found.insert(key(r.values.as_deref()), r);
                }
                _ => {
                    std::fs::remove_dir_all(e.path())
                        .with_context(|| format!("removing {}", e.path().display()))?;
                }
            }
        }
        Ok((found, next))
    }
}

fn first_line(e: &str) -> String {
    // `gtt fly exited with …: error: …`: the message, on one line.
    e.lines()
        .filter(|l| !l.trim().is_empty())
        .collect::<Vec<_>>()
        .join(" ")
        .chars()
        .take(400)
        .collect()
}

/// The cache key of an evaluation: its values' bits (none: the defaults).
fn key(values: Option<&[f64]>) -> Vec<u64> {
    values.unwrap_or(&[]).iter().map(|x| x.to_bits()).collect()
}

/// The search's side of the tune: evaluates candidates for the optimiser.
struct Tuner<'a> {
    tune: &'a Tune,
    folder: Folder<'a>,
    judge: Judge,
    jobs: usize,
    stops: &'a Stops,
    earlier: HashMap<Vec<u64>, Record>,
    next: usize,
    /// Every evaluation of this run, the defaults first.
    evals: Vec<Evaluation>,
    by_key: HashMap<Vec<u64>, usize>,
    asked: usize,
    bar: Option<ProgressBar>,
}

impl Tuner<'_> {
    fn push(&mut self, record: Record, reused: bool, metrics: &[Vec<Option<f64>>]) {
        let score = self.judge.score(&record, metrics);
        self.by_key
            .insert(key(record.values.as_deref()), self.evals.len());
        self.evals.push(Evaluation {
            record,
            reused,
            score,
        });
    }

    fn best(&self) -> Option<&Evaluation> {
        self.evals
            .iter()
            .filter(|e| e.score.feasible)
            .min_by(|a, b| a.score.cost.total_cmp(&b.score.cost))
    }

    /// Of the feasible evaluations that track as well as the defaults or
    /// better, the one least in metric `k`.
    fn least_at_defaults_tracking(&self, k: usize) -> Option<&Evaluation> {
        let x = self.judge.tracking;
        let bar = self.evals.first()?.score.means[x];
        self.evals
            .iter()
            .filter(|e| e.score.feasible && e.score.means[x] <= bar)
            .min_by(|a, b| a.score.means[k].total_cmp(&b.score.means[k]))
    }

    fn report(&self) {
        let best = self.best().map_or("none feasible yet".to_owned(), |b| {
            format!("best cost {:.4} ({})", b.score.cost, b.record.id)
        });
        match &self.bar {
            Some(bar) => {
                bar.set_position(self.asked as u64);
                bar.set_message(best);
            }
            None => eprintln!(
                "gtt tune: {}/{} evaluations; {best}",
                self.asked, self.tune.budget
            ),
        }
    }
}

impl Batch for Tuner<'_> {
    fn costs(&mut self, points: &[Vec<f64>]) -> Result<Vec<f64>, Stop> {
        let values: Vec<Vec<f64>> = points
            .iter()
            .map(|u| {
                self.tune
                    .params
                    .iter()
                    .zip(u)
                    .map(|(p, &x)| p.value(x))
                    .collect()
            })
            .collect();
        let mut to_fly: Vec<(String, Option<Vec<f64>>)> = Vec::new();
        for v in &values {
            let k = key(Some(v));
            if self.by_key.contains_key(&k) || to_fly.iter().any(|t| t.1.as_ref() == Some(v)) {
                continue;
            }
            if is_defaults(self.tune, v) {
                self.by_key.insert(k, 0);
                continue;
            }
            let earlier = self
                .earlier
                .get(&k)
                .and_then(|r| Some((r.clone(), self.folder.metrics(r, &self.judge)?)));
            match earlier {
                Some((r, m)) => self.push(r, true, &m),
                None => {
                    to_fly.push((format!("e{:04}", self.next), Some(v.clone())));
                    self.next += 1;
                }
            }
        }
        let (records, interrupted) = self.folder.fly(&to_fly, self.jobs, self.stops)?;
        for r in records {
            let m = self.folder.metrics(&r, &self.judge).ok_or_else(|| {
                Stop::Failed(format!(
                    "{}: a flight ended without a complete summary",
                    r.id
                ))
            })?;
            self.push(r, false, &m);
        }
        if let Some(sig) = interrupted {
            return Err(Stop::Interrupted(sig));
        }
        self.asked += points.len();
        self.report();
        values
            .iter()
            .map(|v| {
                self.by_key
                    .get(&key(Some(v)))
                    .map(|&i| self.evals[i].score.cost)
                    .ok_or_else(|| Stop::Failed("tune: an evaluation went missing".into()))
            })
            .collect()
    }
}

/// What names the folder's flights: if it differs, what it holds was
/// flown for another tune and cannot be reused.
fn setup_of(t: &Tune) -> serde_json::Value {
    serde_json::json!({
        "scripts": t.scripts.iter().map(|s| serde_json::json!({
            "path": s.path.display().to_string(),
            "text": s.text,
            "seeds": s.seeds,
        })).collect::<Vec<_>>(),
        "plant": t.plant,
        "duration_s": t.duration_s,
        "parameters": t.params.iter().map(|p| serde_json::json!({
            "name": p.name, "fields": p.fields,
        })).collect::<Vec<_>>(),
    })
}

/// Checks (or records) that `out` holds this tune's flights.
fn claim(out: &Path, t: &Tune, force: bool) -> Result<()> {
    let file = out.join("tune-setup.json");
    let setup = setup_of(t);
    if force {
        for p in [out.join("evals"), out.join("compare"), out.join("chosen")] {
            if p.exists() {
                std::fs::remove_dir_all(&p).with_context(|| format!("removing {}", p.display()))?;
            }
        }
    } else if let Ok(text) = std::fs::read_to_string(&file) {
        let old: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("reading {}", file.display()))?;
        if old != setup {
            let what: Vec<&str> = ["scripts", "plant", "duration_s", "parameters"]
                .into_iter()
                .filter(|k| old.get(k) != setup.get(k))
                .collect();
            bail!(
                "{} holds the flights of another tune (its {} differ); pass --force to start over or choose another --out",
                out.display(),
                what.join(", ")
            );
        }
    }
    gtt_sim::files::write_atomic(
        &file,
        serde_json::to_string_pretty(&setup)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    gtt_sim::files::write_atomic(&out.join("tune-as-run.toml"), t.text.as_bytes())?;
    Ok(())
}

/// A located error about a metric of the tune file.
fn metric_error(t: &Tune, field: String, message: String) -> anyhow::Error {
    gtt_sim::scenario::locate_issues(&t.text, &t.file, vec![(field, message)]).into()
}

/// The numbers a summary has under the deepest part of `path` it has.
fn hint(summary: &serde_json::Value, path: &str) -> String {
    let Ok(p) = FieldPath::parse(path) else {
        return String::new();
    };
    let segs = p.to_string();
    let parts: Vec<&str> = segs.split('.').collect();
    for n in (0..parts.len()).rev() {
        let prefix = parts[..n].join(".");
        let node = if prefix.is_empty() {
            Some(summary)
        } else {
            FieldPath::parse(&prefix)
                .ok()
                .and_then(|q| q.get_json(summary))
        };
        if let Some(serde_json::Value::Object(m)) = node {
            let keys: Vec<String> = m
                .iter()
                .filter(|(_, v)| v.is_number() || v.is_object())
                .map(|(k, _)| k.clone())
                .collect();
            let at = if prefix.is_empty() {
                "at the top".to_owned()
            } else {
                format!("under `{prefix}`")
            };
            return format!("; the summary has {at}: {}", keys.join(", "));
        }
    }
    String::new()
}

/// The judge of this tune, from the defaults' summaries: each metric must
/// be a number in every one of them; the fronts' defaults follow the
/// plant (the aileron's wear, else the bank's; the throttle's energy if
/// there is a throttle).
fn judge(t: &Tune, defaults: &[serde_json::Value], flights: &[FlightRecord]) -> Result<Judge> {
    let has = |m: &str| -> Option<usize> {
        let p = FieldPath::parse(m).ok()?;
        defaults
            .iter()
            .position(|s| p.get_json(s).and_then(serde_json::Value::as_f64).is_none())
    };
    let check = |field: String, m: &str| -> Result<()> {
        match has(m) {
            None => Ok(()),
            Some(i) => Err(metric_error(
                t,
                field,
                format!(
                    "`{m}` is not a number in the summary of {} seed {}{}",
                    flights[i].script,
                    flights[i].seed,
                    hint(&defaults[i], m)
                ),
            )),
        }
    };
    for (i, o) in t.objective.iter().enumerate() {
        check(format!("objective[{i}].metric"), &o.metric)?;
    }
    for (i, c) in t.constraints.iter().enumerate() {
        check(format!("constraint[{i}].metric"), &c.metric)?;
    }
    let chosen =
        |field: &str, named: &Option<String>, fallbacks: &[&str]| -> Result<Option<String>> {
            match named {
                Some(m) => check(format!("front.{field}"), m).map(|()| Some(m.clone())),
                None => Ok(fallbacks
                    .iter()
                    .find(|m| has(m).is_none())
                    .map(|m| (*m).to_owned())),
            }
        };
    let tracking = chosen("tracking", &t.front.tracking, &["after_settling.y1_rms_m"])?
        .context("the summaries have no after_settling.y1_rms_m")?;
    let wear = chosen(
        "wear",
        &t.front.wear,
        &[
            "surfaces.whole_run.aileron.tv_per_min",
            "surfaces.whole_run.bank.tv_per_min",
        ],
    )?
    .context("the summaries have no surface or bank figures")?;
    let energy = chosen(
        "energy",
        &t.front.energy,
        &["surfaces.whole_run.throttle.integral"],
    )?;
    let mut metrics = t.metrics();
    for m in [Some(&tracking), Some(&wear), energy.as_ref()]
        .into_iter()
        .flatten()
    {
        if !metrics.contains(m) {
            metrics.push(m.clone());
        }
    }
    let paths = metrics
        .iter()
        .map(|m| FieldPath::parse(m))
        .collect::<Result<Vec<_>, _>>()?;
    let mut j = Judge {
        metrics,
        paths,
        terms: Vec::new(),
        constraints: Vec::new(),
        tracking: 0,
        wear: 0,
        energy: None,
    };
    j.tracking = j.index(&tracking);
    j.wear = j.index(&wear);
    j.energy = energy.as_deref().map(|m| j.index(m));
    j.constraints = t
        .constraints
        .iter()
        .map(|c| {
            let k = j.index(&c.metric);
            Judged {
                metric: k,
                written: c.bound,
                relative: c.relative,
                defaults: defaults
                    .iter()
                    .map(|s| {
                        j.paths[k]
                            .get_json(s)
                            .and_then(serde_json::Value::as_f64)
                            .unwrap_or(f64::NAN)
                    })
                    .collect(),
            }
        })
        .collect();
    for (i, o) in t.objective.iter().enumerate() {
        let k = j.index(&o.metric);
        let scale = match o.scale {
            Some(s) => s,
            None => {
                let p = &j.paths[k];
                let mean = defaults
                    .iter()
                    .filter_map(|s| p.get_json(s)?.as_f64())
                    .sum::<f64>()
                    / defaults.len().max(1) as f64;
                if !(mean.is_finite() && mean > 0.0) {
                    return Err(metric_error(
                        t,
                        format!("objective[{i}]"),
                        format!(
                            "the defaults' mean of `{}` is {mean}, which cannot scale the term; give `scale = …` (a typical value)",
                            o.metric
                        ),
                    ));
                }
                mean
            }
        };
        j.terms.push((k, o.weight, scale));
    }
    Ok(j)
}

/// `gtt tune`: exit code as documented in its help.
pub fn tune(a: TuneArgs) -> u8 {
    match run(&a) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            exit::USAGE
        }
    }
}

fn run(a: &TuneArgs) -> Result<u8> {
    let t = spec::load(&a.file)?;
    let per = t.scripts.iter().map(|s| s.seeds.len()).sum::<usize>();
    if a.check {
        outln!(
            "{}: {} parameters ({}), {} scripts, {per} flights per evaluation; at most {} flights with the defaults, by {}",
            a.file.display(),
            t.params.len(),
            t.params
                .iter()
                .map(|p| format!("{} in [{}, {}]", p.name, p.lo, p.hi))
                .collect::<Vec<_>>()
                .join(", "),
            t.scripts.len(),
            per * (t.budget + 1),
            t.solver.name()
        );
        return Ok(exit::OK);
    }
    // Handlers first: a signal from here on ends the tune keeping what
    // finished.
    let stops = Stops::install();
    let lock = RunDir::open(&a.out, true, &[])?;
    let out = lock.path().to_owned();
    claim(&out, &t, a.force)?;
    let folder = Folder {
        tune: &t,
        out: &out,
    };
    let (earlier, next) = folder.finished()?;
    eprintln!(
        "gtt tune: {} parameters, {} flights per evaluation, {} evaluations by {}; {} finished evaluations in {}",
        t.params.len(),
        t.scripts.iter().map(|s| s.seeds.len()).sum::<usize>(),
        t.budget,
        t.solver.name(),
        earlier.len(),
        out.display()
    );

    // The defaults: the scripts as they are.
    let defaults_reused = earlier
        .get(&key(None))
        .is_some_and(|r| r.flights.iter().all(|f| folder.summary(f).is_some()));
    let defaults = match earlier.get(&key(None)) {
        Some(r) if defaults_reused => r.clone(),
        _ => match folder.fly(&[("defaults".into(), None)], a.jobs, &stops) {
            Ok((_, Some(sig))) => {
                eprintln!("gtt tune: interrupted by {sig} while flying the defaults");
                return Ok(stops.signal().map_or(exit::INTERRUPTED, signals::exit_code));
            }
            Ok((mut r, None)) if !r.is_empty() => r.remove(0),
            Ok(_) => bail!("the defaults were not flown"),
            Err(e) => bail!("{e}"),
        },
    };
    if let Some(f) = defaults.flights.iter().find(|f| f.error.is_some()) {
        eprintln!(
            "error: the scripts as they are do not fly: {} seed {}: {}; its folder is kept: {}",
            f.script,
            f.seed,
            f.error.as_deref().unwrap_or(""),
            out.join(&f.dir).display()
        );
        return Ok(exit::FAILED);
    }
    let summaries: Vec<serde_json::Value> = defaults
        .flights
        .iter()
        .filter_map(|f| folder.summary(f))
        .collect();
    let judge = judge(&t, &summaries, &defaults.flights)?;
    let default_metrics = folder
        .metrics(&defaults, &judge)
        .context("the defaults' summaries went missing")?;

    let bar = std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(t.budget as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos:>4}/{len} evaluations  {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    });
    let mut tuner = Tuner {
        tune: &t,
        folder,
        judge,
        jobs: a.jobs,
        stops: &stops,
        earlier,
        next,
        evals: Vec::new(),
        by_key: HashMap::new(),
        asked: 0,
        bar,
    };
    tuner.push(defaults, defaults_reused, &default_metrics);

    tuner.report();
    let start = defaults_in_cube(&t);
    let ended = optim::search(
        &mut tuner,
        &Settings {
            solver: t.solver,
            budget: t.budget,
            particles: t.particles,
            seed: t.seed,
            start,
        },
    );
    if let Some(bar) = tuner.bar.take() {
        bar.finish_and_clear();
    }
    let written = write_evaluations(&tuner, &out);
    match ended {
        Ok(how) => {
            written?;
            finish(&tuner, &out, &how, a.jobs)
        }
        Err(Stop::Interrupted(sig)) => {
            let _ = written;
            let done = tuner.evals.len();
            eprintln!(
                "gtt tune: interrupted by {sig}; {done} finished evaluations are kept in {} (evaluations.csv); run the same command again to go on",
                out.join("evals").display()
            );
            Ok(stops.signal().map_or(exit::INTERRUPTED, signals::exit_code))
        }
        Err(e) => {
            written?;
            eprintln!(
                "error: {e}; the finished evaluations are kept in {}",
                out.join("evals").display()
            );
            Ok(exit::FAILED)
        }
    }
}

/// The first script's values of the parameters, in the unit cube (the
/// simplex's first vertex); the range's middle where it does not set one.
fn defaults_in_cube(t: &Tune) -> Vec<f64> {
    t.params
        .iter()
        .map(|p| default_value(t, p).map_or(0.5, |x| p.unit(x)))
        .collect()
}

/// Whether `values` fly every script exactly as it is (the script sets
/// them, or they are the code's defaults): then the candidate is the
/// defaults, not flown again (the simplex starts there).
fn is_defaults(t: &Tune, values: &[f64]) -> bool {
    t.scripts.iter().all(|s| {
        let scenario = |v: Option<&[f64]>| {
            t.script(s, v, None, None, "defaults")
                .ok()
                .and_then(|text| gtt_sim::scenario::parse_str(&text, &s.path).ok())
        };
        matches!((scenario(None), scenario(Some(values))), (Some(a), Some(b)) if a == b)
    })
}

/// A parameter's value in the first script, if it sets it.
fn default_value(t: &Tune, p: &spec::Param) -> Option<f64> {
    let s = t.scripts.first()?;
    let v: toml::Value = toml::from_str(&s.text).ok()?;
    let json = serde_json::to_value(v).ok()?;
    let f = FieldPath::parse(p.fields.first()?).ok()?;
    f.get_json(&json)?.as_f64()
}

fn cell(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// An evaluation's parameter values as table cells (the defaults': the
/// first script's, blank where it leaves one to the code's default).
fn value_cells(t: &Tune, e: &Evaluation) -> Vec<String> {
    match &e.record.values {
        Some(v) => v.iter().map(|x| cell(*x)).collect(),
        None => t
            .params
            .iter()
            .map(|p| default_value(t, p).map(cell).unwrap_or_default())
            .collect(),
    }
}

/// `evaluations.csv`: every evaluation of this run, in the order asked.
fn write_evaluations(tuner: &Tuner<'_>, out: &Path) -> Result<()> {
    let t = tuner.tune;
    let j = &tuner.judge;
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["evaluation".into(), "read_back".into()];
    header.extend(t.params.iter().map(|p| p.name.clone()));
    header.extend(["cost".into(), "feasible".into(), "status".into()]);
    header.extend(j.metrics.iter().map(|m| format!("mean {m}")));
    header.extend(
        j.constraints
            .iter()
            .map(|c| format!("worst {} ({})", j.metrics[c.metric], c.describe())),
    );
    w.write_record(&header)?;
    for e in &tuner.evals {
        let mut row = vec![e.record.id.clone(), e.reused.to_string()];
        row.extend(value_cells(t, e));
        row.extend([
            cell(e.score.cost),
            e.score.feasible.to_string(),
            e.score.status.clone(),
        ]);
        row.extend(e.score.means.iter().map(|x| cell(*x)));
        row.extend(e.score.worst.iter().map(|x| cell(*x)));
        w.write_record(&row)?;
    }
    let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
    gtt_sim::files::write_atomic(&out.join("evaluations.csv"), &bytes)?;
    Ok(())
}

/// One trade-off: its CSV and its panel.
fn front_of(
    tuner: &Tuner<'_>,
    out: &Path,
    name: &str,
    y: usize,
    chosen: &Evaluation,
) -> Result<gtt_analysis::plots::FrontPanel> {
    let j = &tuner.judge;
    let x = j.tracking;
    let feasible: Vec<&Evaluation> = tuner.evals.iter().filter(|e| e.score.feasible).collect();
    let pts: Vec<(f64, f64)> = feasible
        .iter()
        .map(|e| (e.score.means[x], e.score.means[y]))
        .collect();
    let idx = nondominated(&pts);
    let t = tuner.tune;
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["evaluation".into()];
    header.extend(t.params.iter().map(|p| p.name.clone()));
    header.extend([j.metrics[x].clone(), j.metrics[y].clone(), "cost".into()]);
    w.write_record(&header)?;
    for &i in &idx {
        let e = feasible[i];
        let mut row = vec![e.record.id.clone()];
        row.extend(value_cells(t, e));
        row.extend([cell(pts[i].0), cell(pts[i].1), cell(e.score.cost)]);
        w.write_record(&row)?;
    }
    let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
    gtt_sim::files::write_atomic(&out.join(format!("front_{name}.csv")), &bytes)?;
    let at = |e: &Evaluation| (e.score.means[x], e.score.means[y]);
    Ok(gtt_analysis::plots::FrontPanel {
        x_label: format!("{} (mean)", j.metrics[x]),
        y_label: format!("{} (mean)", j.metrics[y]),
        feasible: pts.clone(),
        infeasible: tuner
            .evals
            .iter()
            .filter(|e| !e.score.feasible)
            .map(at)
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect(),
        front: idx.iter().map(|&i| pts[i]).collect(),
        marks: vec![
            ("defaults".into(), at(&tuner.evals[0])),
            (format!("chosen ({})", chosen.record.id), at(chosen)),
        ],
    })
}

/// The outputs of a finished search: best.json, the fronts, the chosen
/// scripts, the comparison; and the table on stdout.
fn finish(tuner: &Tuner<'_>, out: &Path, how: &Ended, jobs: usize) -> Result<u8> {
    let t = tuner.tune;
    let j = &tuner.judge;
    let defaults = &tuner.evals[0];
    let Some(chosen) = tuner.best() else {
        outln!(
            "gtt tune: none of {} evaluations met every constraint (evaluations.csv says why each failed)",
            tuner.evals.len()
        );
        return Ok(exit::FAILED);
    };
    let mut panels = vec![front_of(tuner, out, "wear", j.wear, chosen)?];
    if let Some(e) = j.energy {
        panels.push(front_of(tuner, out, "energy", e, chosen)?);
    }
    gtt_analysis::plots::write_fronts(
        &out.join("front"),
        &format!(
            "gtt tune: {} evaluations, the front of each trade-off",
            tuner.evals.len()
        ),
        panels,
    )?;
    let values: Option<&[f64]> = chosen.record.values.as_deref();
    let names: Vec<String> = t.params.iter().map(|p| p.name.clone()).collect();
    let as_map = |v: Option<&[f64]>| -> serde_json::Value {
        match v {
            Some(v) => serde_json::json!(
                names
                    .iter()
                    .zip(v)
                    .map(|(n, x)| (n.clone(), serde_json::json!(x)))
                    .collect::<serde_json::Map<_, _>>()
            ),
            None => serde_json::Value::Null,
        }
    };
    let metric_map = |e: &Evaluation| -> serde_json::Value {
        j.metrics
            .iter()
            .zip(&e.score.means)
            .map(|(m, x)| (m.clone(), serde_json::json!(x)))
            .collect::<serde_json::Map<_, _>>()
            .into()
    };
    let best = serde_json::json!({
        "tune": t.file.display().to_string(),
        "solver": t.solver,
        "budget": t.budget,
        "evaluations": tuner.evals.len(),
        "ended": match how { Ended::BudgetSpent => "budget spent", Ended::Converged => "converged" },
        "chosen": {
            "evaluation": chosen.record.id,
            "values": as_map(values),
            "cost": chosen.score.cost,
            "means": metric_map(chosen),
        },
        "defaults": {
            "cost": defaults.score.cost,
            "means": metric_map(defaults),
        },
        "at_defaults_tracking": at_defaults_tracking(tuner)
            .into_iter()
            .map(|(what, e)| (what.to_owned(), serde_json::json!({
                "evaluation": e.record.id,
                "values": as_map(e.record.values.as_deref()),
                "means": metric_map(e),
            })))
            .collect::<serde_json::Map<_, _>>(),
    });
    gtt_sim::files::write_atomic(
        &out.join("best.json"),
        serde_json::to_string_pretty(&best)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    // Each script with the chosen values, ready to fly anywhere.
    let chosen_dir = out.join("chosen");
    std::fs::create_dir_all(&chosen_dir)?;
    for s in &t.scripts {
        let text = t.script(s, values, None, None, &format!("{}_tuned", s.stem))?;
        let head = format!(
            "# {} with the values `gtt tune {}` chose ({}): {}\n",
            s.path.display(),
            t.file.display(),
            chosen.record.id,
            describe(&names, values)
        );
        gtt_sim::files::write_atomic(
            &chosen_dir.join(format!("{}.toml", s.stem)),
            format!("{head}{text}").as_bytes(),
        )?;
    }
    print_table(tuner, chosen, how);
    if chosen.record.values.is_none() {
        outln!("the defaults are the best evaluated: nothing to compare (see front.png)");
        return Ok(exit::OK);
    }
    compare(tuner, out, chosen, jobs)
}

/// The least wear and the least energy among the evaluations that track
/// as well as the defaults or better.
fn at_defaults_tracking<'a>(tuner: &'a Tuner<'_>) -> Vec<(&'static str, &'a Evaluation)> {
    let j = &tuner.judge;
    [("least_wear", Some(j.wear)), ("least_energy", j.energy)]
        .into_iter()
        .filter_map(|(what, k)| Some((what, tuner.least_at_defaults_tracking(k?)?)))
        .collect()
}

fn describe(names: &[String], values: Option<&[f64]>) -> String {
    match values {
        Some(v) => names
            .iter()
            .zip(v)
            .map(|(n, x)| format!("{n} = {x}"))
            .collect::<Vec<_>>()
            .join(", "),
        None => "the scripts' own values".into(),
    }
}

fn print_table(tuner: &Tuner<'_>, chosen: &Evaluation, how: &Ended) {
    let t = tuner.tune;
    let defaults = &tuner.evals[0];
    let names: Vec<String> = t.params.iter().map(|p| p.name.clone()).collect();
    let reused = tuner.evals.iter().filter(|e| e.reused).count();
    outln!(
        "gtt tune: {} evaluations asked, {} distinct and the defaults ({reused} read back), of {} flights each, by {}; {}",
        tuner.asked,
        tuner.evals.len() - 1,
        t.scripts.iter().map(|s| s.seeds.len()).sum::<usize>(),
        t.solver.name(),
        match how {
            Ended::BudgetSpent => "budget spent",
            Ended::Converged => "the simplex converged",
        }
    );
    outln!(
        "chosen {}: {}; cost {:.4} (defaults {:.4})",
        chosen.record.id,
        describe(&names, chosen.record.values.as_deref()),
        chosen.score.cost,
        defaults.score.cost
    );
    let width = tuner
        .judge
        .metrics
        .iter()
        .map(|m| m.len())
        .max()
        .unwrap_or(10)
        + 8;
    outln!(
        "{:<width$} {:>12} {:>12} {:>9}",
        "mean over flights",
        "defaults",
        "chosen",
        "change"
    );
    for (k, m) in tuner.judge.metrics.iter().enumerate() {
        let (d, c) = (defaults.score.means[k], chosen.score.means[k]);
        let change = if d.abs() > 0.0 {
            format!("{:+.1} %", 100.0 * (c - d) / d.abs())
        } else {
            String::new()
        };
        outln!("{m:<width$} {d:>12.4} {c:>12.4} {change:>9}");
    }
    let j = &tuner.judge;
    let pct = |k: usize, e: &Evaluation| -> String {
        let d = defaults.score.means[k];
        format!(
            "{} {:.4} ({:+.1} %)",
            j.metrics[k],
            e.score.means[k],
            100.0 * (e.score.means[k] - d) / d.abs().max(1e-300)
        )
    };
    outln!(
        "at the defaults' tracking or better ({} <= {:.4}):",
        j.metrics[j.tracking],
        defaults.score.means[j.tracking]
    );
    for (what, e) in at_defaults_tracking(tuner) {
        let k = if what == "least_wear" {
            j.wear
        } else {
            j.energy.unwrap_or(j.wear)
        };
        outln!(
            "  {} {} ({}): {}; {}",
            what.replace('_', " "),
            e.record.id,
            describe(&names, e.record.values.as_deref()),
            pct(k, e),
            pct(j.tracking, e)
        );
    }
}

/// The first script, first seed, flown with the defaults and the chosen
/// values at its own log rate with figures, and `gtt compare` of the two.
fn compare(tuner: &Tuner<'_>, out: &Path, chosen: &Evaluation, jobs: usize) -> Result<u8> {
    let t = tuner.tune;
    let Some(s) = t.scripts.first() else {
        return Ok(exit::OK);
    };
    let seed = s.seeds.first().copied();
    let dir = out.join("compare");
    let mut flights = Vec::new();
    for (name, values) in [
        ("defaults", None),
        ("chosen", chosen.record.values.as_deref()),
    ] {
        let run = dir.join(name);
        std::fs::create_dir_all(&run).with_context(|| format!("creating {}", run.display()))?;
        let script = run.join("script.toml");
        let text = t.script(s, values, seed, None, &format!("{}_{name}", s.stem))?;
        gtt_sim::files::write_atomic(&script, text.as_bytes())?;
        flights.push(Job::fly(
            &script,
            run,
            t.plant.as_deref(),
            t.duration_s,
            true,
        ));
    }
    for (f, o) in flights.iter().zip(run_jobs(&flights, jobs)) {
        if let Err(e) = o.result {
            eprintln!(
                "error: the comparison flight {} failed: {}",
                f.out.display(),
                first_line(&e)
            );
            return Ok(exit::FAILED);
        }
    }
    outln!("\n{} with the defaults and with the chosen values:", s.stem);
    Ok(crate::compare_cmd::run(crate::compare_cmd::CompareArgs {
        runs: flights.iter().map(|f| f.out.clone()).collect(),
        align: "time".into(),
        out: Some(dir),
        golden: None,
        tolerance: None,
    }))
}
