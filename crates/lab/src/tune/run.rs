//! The tune itself: the folder claimed, the defaults flown, the search
//! driven (the [`Tuner`] evaluates what the solver asks for, reading back
//! what an earlier run finished), then the outputs ([`super::report`]).

use std::collections::HashMap;
use std::io::{IsTerminal, Write};
use std::path::Path;

use crate::error::{Context as _, Result, bail};
use gtt_sim::scenario::Scenario;
use indicatif::{ProgressBar, ProgressStyle};

use super::judge::{Evaluation, Judge, best, judge};
use super::optim::{self, Batch, Ended, SearchStop, Settings};
use super::report::{Results, Status, finish, write_evaluations};
use super::spec::{self, Flight, Tune};
use super::store::{Folder, Record, claim, key};
use crate::pool::Pool;
use crate::rundir::RunDir;
use crate::signals::Stops;

/// The search's side of the tune: evaluates candidates for the optimiser.
pub(super) struct Tuner<'a> {
    pub(super) tune: &'a Tune,
    pub(super) folder: Folder<'a>,
    pub(super) judge: Judge,
    pub(super) pool: &'a Pool,
    pub(super) stops: &'a Stops,
    pub(super) earlier: HashMap<Vec<u64>, Record>,
    pub(super) next: usize,
    /// Every evaluation of this run, the defaults first.
    pub(super) evals: Vec<Evaluation>,
    pub(super) by_key: HashMap<Vec<u64>, usize>,
    pub(super) asked: usize,
    pub(super) bar: Option<ProgressBar>,
    /// Each script as it is, as the script checker reads it (none if it
    /// cannot be re-derived): what `is_defaults` compares a candidate with.
    pub(super) as_they_are: Vec<Option<Scenario>>,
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

    fn report(&self) {
        let best = best(&self.evals).map_or("none feasible yet".to_owned(), |b| {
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
    fn costs(&mut self, points: &[Vec<f64>]) -> Result<Vec<f64>, SearchStop> {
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
            if is_defaults(self.tune, &self.as_they_are, v) {
                self.by_key.insert(k, 0);
                continue;
            }
            let earlier = self
                .earlier
                .get(&k)
                .and_then(|r| Some((r.clone(), metrics_of(&self.folder, r, &self.judge)?)));
            match earlier {
                Some((r, m)) => self.push(r, true, &m),
                None => {
                    to_fly.push((format!("e{:04}", self.next), Some(v.clone())));
                    self.next += 1;
                }
            }
        }
        let (records, interrupted) = self.folder.fly(&to_fly, self.pool, self.stops)?;
        for r in records {
            let m = metrics_of(&self.folder, &r, &self.judge).ok_or_else(|| {
                SearchStop::Failed(format!(
                    "{}: a flight ended without a complete summary",
                    r.id
                ))
            })?;
            self.push(r, false, &m);
        }
        if let Some(sig) = interrupted {
            return Err(SearchStop::Interrupted(sig));
        }
        self.asked += points.len();
        self.report();
        values
            .iter()
            .map(|v| {
                self.by_key
                    .get(&key(Some(v)))
                    .map(|&i| self.evals[i].score.cost)
                    .ok_or_else(|| SearchStop::Failed("tune: an evaluation went missing".into()))
            })
            .collect()
    }
}

/// Runs the tune `t` into the folder `out` (continuing a tune it holds,
/// unless `force`), its flights in `pool`, stopping early when `stops` is
/// raised; the outcome's table (and the comparison's) goes to `w`.
pub fn run(
    t: &Tune,
    out: &Path,
    force: bool,
    pool: &Pool,
    stops: &Stops,
    w: &mut dyn Write,
) -> Result<Status> {
    let lock = RunDir::open(out, true, &[])?;
    let out = lock.path().to_owned();
    claim(&out, t, force)?;
    let folder = Folder { tune: t, out: &out };
    let (earlier, next) = folder.finished()?;
    eprintln!(
        "gtt tune: {} parameters, {} flights per evaluation, {} evaluations by {}; {} finished evaluations in {}",
        t.params.len(),
        t.flights_per_evaluation(),
        t.budget,
        t.solver.name(),
        earlier.len(),
        out.display()
    );

    // The defaults: the scripts as they are.
    let (defaults, defaults_reused) = match fly_defaults(&folder, &earlier, pool, stops)? {
        Ok(d) => d,
        Err(status) => return Ok(status),
    };
    if let Some(f) = defaults.flights.iter().find(|f| f.error.is_some()) {
        eprintln!(
            "error: the scripts as they are do not fly: {}: {}; its folder is kept: {}",
            f.what(),
            f.error.as_deref().unwrap_or(""),
            out.join(&f.dir).display()
        );
        return Ok(Status::Failed);
    }
    let summaries: Vec<serde_json::Value> = defaults
        .flights
        .iter()
        .map(|f| folder.summary(f))
        .collect::<Option<_>>()
        .context("the defaults' summaries went missing")?;
    let judge = judge(t, &summaries, &defaults.flights)?;
    let default_metrics: Vec<Vec<Option<f64>>> = summaries.iter().map(|v| judge.read(v)).collect();
    let mut tuner = Tuner {
        tune: t,
        folder,
        judge,
        pool,
        stops,
        earlier,
        next,
        evals: Vec::new(),
        by_key: HashMap::new(),
        asked: 0,
        bar: progress_bar(t.budget),
        as_they_are: scripts_as_they_are(t),
    };
    tuner.push(defaults, defaults_reused, &default_metrics);
    search(tuner, &out, w)
}

/// The search from the defaults, then its outputs.
fn search(mut tuner: Tuner<'_>, out: &Path, w: &mut dyn Write) -> Result<Status> {
    let t = tuner.tune;
    tuner.report();
    let ended = optim::search(
        &mut tuner,
        &Settings {
            solver: t.solver,
            budget: t.budget,
            particles: t.particles,
            seed: t.seed,
            start: defaults_in_cube(t),
        },
    );
    if let Some(bar) = tuner.bar.take() {
        bar.finish_and_clear();
    }
    let results = Results {
        tune: t,
        judge: &tuner.judge,
        evals: &tuner.evals,
        asked: tuner.asked,
    };
    conclude(ended, &results, out, tuner.pool, tuner.stops, w)
}

/// The scripts as they are: read back if an earlier run finished them
/// (then `true`), else flown; or the status if a signal stopped them.
fn fly_defaults(
    folder: &Folder<'_>,
    earlier: &HashMap<Vec<u64>, Record>,
    pool: &Pool,
    stops: &Stops,
) -> Result<Result<(Record, bool), Status>> {
    if let Some(r) = earlier.get(&key(None))
        && r.flights.iter().all(|f| folder.summary(f).is_some())
    {
        return Ok(Ok((r.clone(), true)));
    }
    match folder.fly(&[("defaults".into(), None)], pool, stops) {
        Ok((_, Some(sig))) => {
            eprintln!("gtt tune: interrupted by {sig} while flying the defaults");
            Ok(Err(Status::Interrupted(stops.signal())))
        }
        Ok((mut r, None)) if !r.is_empty() => Ok(Ok((r.remove(0), false))),
        Ok(_) => bail!("the defaults were not flown"),
        Err(e) => bail!("{e}"),
    }
}

/// On a terminal: evaluations done of the budget, and the best so far.
fn progress_bar(budget: usize) -> Option<ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(budget as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos:>4}/{len} evaluations  {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    })
}

/// The table written whatever happened, then the outputs of a finished
/// search, or where an interrupted or failed one left its evaluations.
fn conclude(
    ended: Result<Ended, SearchStop>,
    results: &Results<'_>,
    out: &Path,
    pool: &Pool,
    stops: &Stops,
    w: &mut dyn Write,
) -> Result<Status> {
    let written = write_evaluations(results, out);
    match ended {
        Ok(how) => {
            written?;
            finish(results, out, &how, pool, w)
        }
        Err(SearchStop::Interrupted(sig)) => {
            let _ = written;
            eprintln!(
                "gtt tune: interrupted by {sig}; {} finished evaluations are kept in {} (evaluations.csv); run the same command again to go on",
                results.evals.len(),
                out.join("evals").display()
            );
            Ok(Status::Interrupted(stops.signal()))
        }
        Err(e) => {
            written?;
            eprintln!(
                "error: {e}; the finished evaluations are kept in {}",
                out.join("evals").display()
            );
            Ok(Status::Failed)
        }
    }
}

/// The first script's values of the parameters, in the unit cube (the
/// simplex's first vertex); the range's middle where it does not set one.
fn defaults_in_cube(t: &Tune) -> Vec<f64> {
    t.params
        .iter()
        .map(|p| t.first_script_value(p).map_or(0.5, |x| p.unit(x)))
        .collect()
}

/// Each script as it is, derived as a candidate's is (so that the two
/// compare like for like) and read by the script checker.
fn scripts_as_they_are(t: &Tune) -> Vec<Option<Scenario>> {
    t.scripts
        .iter()
        .map(|s| derived_scenario(t, s, None))
        .collect()
}

/// Script `s` with `values` (none: as it is), as the script checker reads it.
fn derived_scenario(t: &Tune, s: &spec::ScriptRef, values: Option<&[f64]>) -> Option<Scenario> {
    let at = Flight {
        values,
        ..Flight::default()
    };
    t.script(s, at, "defaults")
        .ok()
        .and_then(|text| gtt_sim::scenario::parse_str(&text, &s.path).ok())
}

/// Whether `values` fly every script exactly as it is (`as_they_are`; the
/// script sets them, or they are the code's defaults): then the candidate
/// is the defaults, not flown again (the simplex starts there).
fn is_defaults(t: &Tune, as_they_are: &[Option<Scenario>], values: &[f64]) -> bool {
    t.scripts.iter().zip(as_they_are).all(|(s, own)| {
        matches!((own, derived_scenario(t, s, Some(values))), (Some(a), Some(b)) if *a == b)
    })
}

/// The metrics of a record's flights; `None` if a flight that did not
/// fail has no complete summary (the record is then flown again).
fn metrics_of(folder: &Folder<'_>, r: &Record, judge: &Judge) -> Option<Vec<Vec<Option<f64>>>> {
    r.flights
        .iter()
        .map(|f| match &f.error {
            Some(_) => Some(vec![None; judge.metrics.len()]),
            None => folder.summary(f).map(|v| judge.read(&v)),
        })
        .collect()
}
