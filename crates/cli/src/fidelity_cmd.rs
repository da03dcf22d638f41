//! `gtt fidelity`: a suite of 6-DOF flights with pass/fail bounds, golden
//! profiles and kinematic-vs-6-DOF agreement ([`gtt_lab::fidelity`]).

use std::path::PathBuf;

use gtt_lab::Pool;
use gtt_lab::fidelity::{Options, SuiteReport, plan};
use gtt_lab::history::DEFAULT_NIGHTS;
use gtt_lab::signals::{self, Stops};

use crate::exit;

pub const HELP: &str = "A suite file (TOML) lists cases and agreements; paths are relative to it:

  [[case]]
  name = \"paper_flight\"
  script = \"../../scripts/paper_flight_test.toml\"
  plant = \"jsbsim\"            # optional: the script's plant otherwise
  duration_s = 300            # optional: fly only this long
  # summary.json paths, [min, max]: what the aircraft and the law can do,
  # derived
  [case.physical]
  \"legs[0].after_convergence.y1_rms_m\" = [0, 19]
  \"surfaces.whole_run.aileron.beyond_linear_fraction\" = [0, 0.01]
  # the same, guarding against change (measured + margin)
  [case.regression]
  \"convergence.time_s\" = [0, 150]
  [case.golden]               # optional
  dir = \"../golden/paper_flight_test\"
  tolerance = \"../golden/tolerance.toml\"

  # the kinematic plant's UAV track within a distance of the 6-DOF one
  # over a horizon
  [[agreement]]
  name = \"paper_kinematic_vs_6dof\"
  script = \"../../scripts/paper_flight_test.toml\"
  horizon_s = 60
  max_distance_m = 100

Writes DIR/report.md, DIR/junit.xml and one run folder per flight; one suite at a time holds
DIR. Exit codes: 0 all checks passed, 1 a check or a write failed (each report is tried), 2 bad
input, 128+N stopped by signal N (every flight stopped; the reports judge what they left).

Examples:
  gtt fidelity --suite tests/fidelity/nightly.toml --out runs/nightly --jobs 2
  gtt fidelity --suite tests/fidelity/smoke.toml";
// The arguments of `gtt fidelity` (no doc comment: the subcommand's is its
// help).
#[derive(clap::Args)]
pub struct FidelityArgs {
    /// The suite (TOML).
    #[arg(long, default_value = "tests/fidelity/smoke.toml")]
    suite: PathBuf,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "runs/fidelity")]
    out: PathBuf,
    /// Flights at a time (processes: JSBSim's Python binding holds the
    /// GIL).
    #[arg(long, value_name = "J", default_value_t = 2, value_parser = crate::jobs_arg)]
    jobs: usize,
    /// Append this run's checks and metrics to a SQLite history and
    /// report each metric's trend, flagging drift.
    #[arg(long, value_name = "FILE.sqlite")]
    history: Option<PathBuf>,
    /// Runs of the history a metric's band is drawn from.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_NIGHTS)]
    nights: usize,
}

/// `gtt fidelity`: 0 all checks passed, 1 a check failed, 2 bad input.
pub fn run(a: FidelityArgs) -> u8 {
    let options = Options {
        suite: a.suite,
        out: a.out,
        history: a.history,
        nights: a.nights,
    };
    // Handlers before the first child: a signal from here on stops the
    // suite, passed on to every flight.
    let stops = Stops::install();
    let report = plan(&options).and_then(|p| {
        eprintln!(
            "gtt fidelity: {} flights, {} at a time",
            p.flights(),
            a.jobs
        );
        p.run(&Pool::this_binary(a.jobs), &stops)
    });
    match report {
        Ok(r) => said(&r, &options.out),
        Err(e) => exit::lab_error(e),
    }
}

/// Each check's verdict on stderr, the counts and reports on stdout, then
/// any report that could not be written, or the signal that stopped it.
fn said(r: &SuiteReport, out: &std::path::Path) -> u8 {
    for c in &r.checks {
        let verdict = if c.passed() { "  pass" } else { "  FAIL" };
        eprintln!("{verdict} {} / {}: {}", c.case, c.name, c.shown());
    }
    let failed = r.failed();
    outln!(
        "{} checks, {} failed; report: {}, {}",
        r.checks.len(),
        failed,
        r.markdown.display(),
        r.junit.display()
    );
    for e in &r.unwritten {
        eprintln!("error: {}", e.chain());
    }
    if let Some(sig) = r.signal {
        eprintln!(
            "gtt fidelity: interrupted by {}; every flight was stopped and ended; what they left and the reports of it are in {}",
            signals::name(sig),
            out.display()
        );
        return exit::signal(sig);
    }
    if failed > 0 || !r.unwritten.is_empty() {
        exit::FAILED
    } else {
        exit::OK
    }
}
