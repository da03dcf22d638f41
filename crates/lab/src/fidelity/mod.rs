//! A fidelity suite: 6-DOF flights with pass/fail bounds, golden profiles
//! and kinematic-vs-6-DOF agreement, flown as parallel processes and
//! reported as Markdown, HTML and JUnit XML, each run optionally appended
//! to a SQLite history whose trends are reported too.
//!
//! ```no_run
//! # fn main() -> gtt_lab::Result<()> {
//! use gtt_lab::{Pool, fidelity};
//! let options = fidelity::Options::new("tests/fidelity/smoke.toml", "runs/fidelity");
//! let report = fidelity::plan(&options)?.run(&Pool::this_binary(2))?;
//! println!("{} checks, {} failed", report.checks.len(), report.failed());
//! # Ok(())
//! # }
//! ```

mod checks;
mod report;
mod trend;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use gtt_sim::field_path::FieldPath;
use gtt_sim::summary::Summary;
use serde::Deserialize;

use crate::check::Check;
use crate::error::{Context, Result};
use crate::history::DEFAULT_NIGHTS;
use crate::pool::{Job, Pool};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Suite {
    #[serde(default)]
    case: Vec<Case>,
    #[serde(default)]
    agreement: Vec<Agreement>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    script: PathBuf,
    #[serde(default)]
    plant: Option<String>,
    #[serde(default)]
    duration_s: Option<f64>,
    /// Bounds that state what the aircraft and the law can do (derived,
    /// with their derivation in the suite's comments).
    #[serde(default)]
    physical: BTreeMap<String, [f64; 2]>,
    /// Bounds that guard against change (a measured figure plus a margin).
    /// `bounds` is the older name.
    #[serde(default, alias = "bounds")]
    regression: BTreeMap<String, [f64; 2]>,
    #[serde(default)]
    golden: Option<GoldenRef>,
}

/// The two kinds of bound, as suites, reports and JUnit name them.
const BOUND_KINDS: [&str; 2] = ["physical", "regression"];
impl Case {
    /// The bounds of each kind, physical first.
    fn bounds(&self) -> [(&'static str, &BTreeMap<String, [f64; 2]>); 2] {
        [
            (BOUND_KINDS[0], &self.physical),
            (BOUND_KINDS[1], &self.regression),
        ]
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GoldenRef {
    dir: PathBuf,
    tolerance: PathBuf,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Agreement {
    name: String,
    script: PathBuf,
    horizon_s: f64,
    max_distance_m: f64,
}

/// Issues found in a suite file: (field, message).
type Issues = Vec<(String, String)>;

impl Suite {
    /// Reads and checks the suite at `path`; its paths are relative to it.
    /// Every issue is reported at once, located in the file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("reading suite {}", path.display()))?;
        let mut suite: Suite = gtt_sim::scenario::parse_located(&text, path)?;
        let base = path.parent().unwrap_or(Path::new("")).to_owned();
        let mut issues = Vec::new();
        let mut names = BTreeSet::new();
        for (i, c) in suite.case.iter_mut().enumerate() {
            check_case(i, c, &base, &mut names, &mut issues);
        }
        for (i, a) in suite.agreement.iter_mut().enumerate() {
            check_agreement(i, a, &base, &mut names, &mut issues);
        }
        if suite.case.is_empty() && suite.agreement.is_empty() {
            issues.push((
                "case".into(),
                "the suite has no [[case]] and no [[agreement]]".into(),
            ));
        }
        if issues.is_empty() {
            Ok(suite)
        } else {
            Err(gtt_sim::scenario::locate_issues(&text, path, issues).into())
        }
    }

    /// The flights of the suite into `out`: each case's, then each
    /// agreement's kinematic and 6-DOF pair.
    fn jobs(&self, out: &Path) -> Vec<Job> {
        let mut jobs = Vec::new();
        for c in &self.case {
            jobs.push(Job::fly(
                &c.script,
                out.join(&c.name),
                c.plant.as_deref(),
                c.duration_s,
                true,
            ));
        }
        for g in &self.agreement {
            for plant in ["kinematic", "jsbsim"] {
                jobs.push(Job::fly(
                    &g.script,
                    out.join(format!("{}-{plant}", g.name)),
                    Some(plant),
                    Some(g.horizon_s),
                    true,
                ));
            }
        }
        jobs
    }
}

/// Case `i`'s paths made relative to the suite's folder `base`, and its
/// issues.
fn check_case(
    i: usize,
    c: &mut Case,
    base: &Path,
    names: &mut BTreeSet<String>,
    issues: &mut Issues,
) {
    c.script = base.join(&c.script);
    if !c.script.is_file() {
        issues.push((
            format!("case[{i}].script"),
            format!("file not found: {}", c.script.display()),
        ));
    }
    if !names.insert(c.name.clone()) {
        issues.push((
            format!("case[{i}].name"),
            format!("{:?} is used twice; names must be unique", c.name),
        ));
    }
    if let Some(p) = &c.plant
        && let Err(msg) = crate::plants::find(p)
    {
        issues.push((format!("case[{i}].plant"), msg));
    }
    if let Some(d) = c.duration_s
        && (!d.is_finite() || d <= 0.0 || d > 86_400.0)
    {
        issues.push((
            format!("case[{i}].duration_s"),
            format!("= {d}: must be in (0, 86400] s"),
        ));
    }
    for (kind, bounds) in c.bounds() {
        for (k, [lo, hi]) in bounds {
            if let Some(msg) = bound_issue(k, *lo, *hi) {
                issues.push((format!("case[{i}].{kind}"), msg));
            }
        }
    }
    if let Some(g) = &mut c.golden {
        g.dir = base.join(&g.dir);
        g.tolerance = base.join(&g.tolerance);
    }
}

/// Agreement `i`'s script made relative to the suite's folder `base`, and
/// its issues.
fn check_agreement(
    i: usize,
    a: &mut Agreement,
    base: &Path,
    names: &mut BTreeSet<String>,
    issues: &mut Issues,
) {
    a.script = base.join(&a.script);
    if !a.script.is_file() {
        issues.push((
            format!("agreement[{i}].script"),
            format!("file not found: {}", a.script.display()),
        ));
    }
    if !names.insert(a.name.clone()) {
        issues.push((
            format!("agreement[{i}].name"),
            format!("{:?} is used twice; names must be unique", a.name),
        ));
    }
    if !a.horizon_s.is_finite() || a.horizon_s <= 0.0 {
        issues.push((
            format!("agreement[{i}].horizon_s"),
            format!("= {}: must be > 0 s", a.horizon_s),
        ));
    }
    if !a.max_distance_m.is_finite() || a.max_distance_m <= 0.0 {
        issues.push((
            format!("agreement[{i}].max_distance_m"),
            format!("= {}: must be > 0 m", a.max_distance_m),
        ));
    }
}

/// What is wrong with the bound `key = [lo, hi]`, if anything: limits
/// not finite or crossed, or a key no summary has (with the nearest one).
fn bound_issue(k: &str, lo: f64, hi: f64) -> Option<String> {
    if !lo.is_finite() || !hi.is_finite() || lo > hi {
        return Some(format!(
            "{k:?} = [{lo}, {hi}]: both finite, min not above max"
        ));
    }
    match FieldPath::parse(k) {
        Err(e) => Some(e.to_string()),
        Ok(p) if !Summary::has_numeric_key(&p) => {
            let keys = Summary::numeric_keys();
            let nearest = keys
                .iter()
                .map(|n| (strsim::jaro_winkler(k, n), n))
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .filter(|(score, _)| *score > 0.8)
                .map(|(_, n)| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            Some(format!(
                "`{k}` is not a number in any summary.json{nearest}; \
                 the keys are the numeric ones of a run's summary.json"
            ))
        }
        Ok(_) => None,
    }
}

/// What to run: the suite, where its outputs go, and the history to
/// append to.
#[derive(Debug, Clone)]
pub struct Options {
    /// The suite file (TOML).
    pub suite: PathBuf,
    /// The output folder: a run folder per flight, the reports.
    pub out: PathBuf,
    /// A SQLite history to append this run's checks and metrics to, and
    /// to judge each metric's trend by.
    pub history: Option<PathBuf>,
    /// Runs of the history a metric's band is drawn from.
    pub nights: usize,
}

impl Options {
    /// The suite at `suite` into `out`, without a history.
    pub fn new(suite: impl Into<PathBuf>, out: impl Into<PathBuf>) -> Self {
        Self {
            suite: suite.into(),
            out: out.into(),
            history: None,
            nights: DEFAULT_NIGHTS,
        }
    }
}

/// A suite read and checked, its output folder made, its flights listed:
/// ready to [`Plan::run`].
pub struct Plan {
    options: Options,
    suite: Suite,
    jobs: Vec<Job>,
    started: SystemTime,
}

/// Reads and checks the suite of `options` and makes its output folder.
pub fn plan(options: &Options) -> Result<Plan> {
    let started = SystemTime::now();
    let suite = Suite::load(&options.suite)?;
    let out = &options.out;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    Ok(Plan {
        jobs: suite.jobs(out),
        options: options.clone(),
        suite,
        started,
    })
}

/// A suite's run: its checks and where its reports are.
#[derive(Debug)]
pub struct SuiteReport {
    /// Every check, case by case: the flight, the bounds, the golden
    /// profile; then each agreement.
    pub checks: Vec<Check>,
    /// The Markdown report.
    pub markdown: PathBuf,
    /// The JUnit XML report.
    pub junit: PathBuf,
    /// The self-contained HTML report.
    pub html: PathBuf,
}

impl SuiteReport {
    /// How many checks failed.
    pub fn failed(&self) -> usize {
        self.checks.iter().filter(|c| !c.passed()).count()
    }
}

/// A suite's flights flown: what its checks and reports are made of.
struct Flown<'a> {
    name: String,
    out: &'a Path,
    suite: &'a Suite,
    jobs: &'a [Job],
    results: &'a [crate::pool::Outcome],
    started: SystemTime,
}

impl Plan {
    /// The flights it will fly.
    pub fn flights(&self) -> usize {
        self.jobs.len()
    }

    /// Flies the suite in `pool`, checks every flight, appends the run to
    /// the history (if any) and writes report.md, report.html and
    /// junit.xml into the output folder.
    pub fn run(self, pool: &Pool) -> Result<SuiteReport> {
        let results = pool.run(&self.jobs);
        let out = self.options.out.as_path();
        let flown = Flown {
            name: self
                .options
                .suite
                .file_stem()
                .map_or_else(|| "suite".into(), |n| n.to_string_lossy().into_owned()),
            out,
            suite: &self.suite,
            jobs: &self.jobs,
            results: &results,
            started: self.started,
        };
        let checks = checks::all(&flown);
        let history = match &self.options.history {
            Some(db) => trend::record(db, self.options.nights, &flown, &checks)?,
            None => trend::Section::default(),
        };
        report::write(&flown, &checks, &history)?;
        Ok(SuiteReport {
            checks,
            markdown: out.join("report.md"),
            junit: out.join("junit.xml"),
            html: out.join("report.html"),
        })
    }
}
