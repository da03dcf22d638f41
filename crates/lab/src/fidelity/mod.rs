//! A fidelity suite: 6-DOF flights with pass/fail bounds, golden profiles
//! and kinematic-vs-6-DOF agreement, flown as parallel processes and
//! reported as Markdown, HTML and JUnit XML, each run optionally appended
//! to a SQLite history whose trends are reported too.
//!
//! ```no_run
//! # fn main() -> gtt_lab::Result<()> {
//! use gtt_lab::{Pool, fidelity, signals::Stops};
//! let options = fidelity::Options::new("tests/fidelity/smoke.toml", "runs/fidelity");
//! let report = fidelity::plan(&options)?.run(&Pool::this_binary(2), &Stops::install())?;
//! println!("{} checks, {} failed", report.checks.len(), report.failed());
//! # Ok(())
//! # }
//! ```

mod checks;
mod report;
mod suite;
mod trend;

use std::path::PathBuf;
use std::time::SystemTime;

pub use suite::Suite;

use crate::check::CheckOutcome;
use crate::error::{Error, Result};
use crate::history::DEFAULT_NIGHTS;
use crate::pool::{Job, Pool};
use crate::rundir::RunDir;
use crate::signals::Stops;
use suite::Flown;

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
    _held: RunDir,
}

/// Reads and checks the suite of `options`, and makes and holds its output
/// folder (one suite at a time in it: a second is refused naming the
/// first's PID).
pub fn plan(options: &Options) -> Result<Plan> {
    let started = SystemTime::now();
    let suite = Suite::load(&options.suite)?;
    let out = &options.out;
    let held = RunDir::hold(out, crate::rundir::LOCK)?;
    Ok(Plan {
        jobs: suite.jobs(out),
        options: options.clone(),
        suite,
        started,
        _held: held,
    })
}

/// A suite's run: its checks and where its reports are.
#[derive(Debug)]
pub struct SuiteReport {
    /// Every check, case by case: the flight, the bounds, the golden
    /// profile; then each agreement.
    pub checks: Vec<CheckOutcome>,
    /// The Markdown report.
    pub markdown: PathBuf,
    /// The JUnit XML report.
    pub junit: PathBuf,
    /// The self-contained HTML report.
    pub html: PathBuf,
    /// The reports that could not be written, each naming its file.
    pub unwritten: Vec<Error>,
    /// The stop signal, if one cut the suite short (its flights were
    /// stopped and reaped; the checks judge what they left).
    pub signal: Option<i32>,
}

impl SuiteReport {
    /// How many checks failed.
    pub fn failed(&self) -> usize {
        self.checks.iter().filter(|c| !c.passed()).count()
    }
}

impl Plan {
    /// The flights it will fly.
    pub fn flights(&self) -> usize {
        self.jobs.len()
    }

    /// Flies the suite in `pool` (stopped by `stops`: the signal passed on
    /// to every flight, each reaped), checks every flight, appends the run
    /// to the history (if any) and writes report.md, report.html and
    /// junit.xml into the output folder, as many of them as it can.
    pub fn run(self, pool: &Pool, stops: &Stops) -> Result<SuiteReport> {
        let results = pool.run_stoppable(&self.jobs, stops);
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
        let unwritten = report::write(&flown, &checks, &history);
        Ok(SuiteReport {
            checks,
            markdown: out.join("report.md"),
            junit: out.join("junit.xml"),
            html: out.join("report.html"),
            unwritten,
            signal: stops.signal(),
        })
    }
}
