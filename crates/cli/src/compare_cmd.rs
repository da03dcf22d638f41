//! `gtt compare` and `gtt golden`: surface-deflection profiles between runs
//! and against golden profiles ([`gtt_lab::compare`]).

use std::path::PathBuf;

use gtt_lab::compare::{Options, compare_runs, parse_align, write_golden};

use crate::exit;

pub const HELP: &str = "Examples (the last two after `gtt fly scripts/paper_flight_test.toml`):
  gtt fly scripts/paper_flight_test.toml --plant kinematic --out runs/paper_kinematic
  gtt fly scripts/crosswind_8mps.toml --plant kinematic --out runs/crosswind_kinematic
  gtt compare runs/paper_kinematic runs/crosswind_kinematic
  gtt compare runs/paper_kinematic runs/paper_flight_test --align leg:2 --out runs/compare-leg2
  gtt compare runs/paper_flight_test --golden tests/golden/paper_flight_test --tolerance tests/golden/tolerance.toml

Metrics per channel (aileron, elevator, rudder, bank; throttle): max |d|, RMS, p95 |d|, RMS of the
rate, total variation per minute (a wear proxy), fraction beyond the linear range, time at the
travel limit, and the throttle integral (an energy proxy). They are each run's own, measured at
every plant step and kept in its summary.json (not from the log, whose rate would change them):
the whole flights with --align time, leg N with --align leg:N (the overlays are aligned on its
start). Each run is judged by its own model's limits (its adaptor file, recorded in the
summary) and its script's bank limit. Exit codes: 0 done (and within tolerance), 1 a golden
check failed, 2 bad input.";

// The arguments of `gtt compare` (no doc comment: the subcommand's is its
// help).
#[derive(clap::Args)]
pub struct CompareArgs {
    /// Run folders written by `gtt fly`.
    #[arg(required = true)]
    runs: Vec<PathBuf>,
    /// `time`, or `leg:N` to align on the start of target leg N.
    #[arg(long, default_value = "time")]
    align: String,
    /// Where compare.json, compare.md and the overlays go [default:
    /// runs/compare].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// A golden profile folder (written by `gtt golden`).
    #[arg(long, value_name = "DIR")]
    golden: Option<PathBuf>,
    /// Per-metric tolerances (TOML) for --golden.
    #[arg(long, value_name = "FILE")]
    tolerance: Option<PathBuf>,
}

// The arguments of `gtt golden`.
#[derive(clap::Args)]
pub struct GoldenArgs {
    /// A run folder.
    run_dir: PathBuf,
    /// The golden folder to write.
    #[arg(long, value_name = "DIR")]
    to: PathBuf,
}

/// `gtt compare`: 0 done (and within tolerance), 1 a golden check failed,
/// 2 bad input.
pub fn run(a: CompareArgs) -> u8 {
    let options = parse_align(&a.align).map(|align| Options {
        runs: a.runs,
        align,
        out: a.out,
        golden: a.golden,
        tolerance: a.tolerance,
    });
    match options.and_then(|o| compare_runs(&o, &mut std::io::stdout())) {
        Ok(true) => exit::OK,
        Ok(false) => exit::FAILED,
        Err(e) => exit::lab_error(e),
    }
}

/// `gtt golden RUN_DIR --to DIR`: the only way golden profiles are written.
pub fn golden(a: GoldenArgs) -> u8 {
    match write_golden(&a.run_dir, &a.to) {
        Ok(files) => {
            for p in files {
                outln!("wrote {}", p.display());
            }
            exit::OK
        }
        Err(e) => exit::lab_error(e),
    }
}
