//! `gtt tune`: gains (or any numeric script fields) chosen for tracking,
//! surface wear and energy over several scripts and seeds
//! ([`gtt_lab::tune`]).

use std::path::PathBuf;

use gtt_lab::Pool;
use gtt_lab::signals::Stops;
use gtt_lab::tune::{Status, load};

use crate::exit;

pub const HELP: &str = "A tune file (TOML; paths relative to it):

  plant = \"jsbsim\"         # optional: overrides each script's plant
  duration_s = 500         # optional: shortens every flight
  # evaluations, each flying every script x seed (defaults not counted)
  budget = 48
  # or \"nelder-mead\" (refines from the scripts' own values)
  solver = \"particle-swarm\"
  particles = 8            # swarm size (default max(8, 4 + 2 x parameters))
  seed = 1                 # the swarm's seed: the same search every time

  [[script]]               # several, so the gains are not fitted to one case
  path = \"../paper_flight_test.toml\"
  seeds = [1, 2]           # default: the script's own seed
  # optional: fields every flight of it sets, kept in chosen/ (a law the
  # script does not name, so that its own gains can be tuned)
  set = { \"guidance.law\" = \"npfg\" }

  [[cell]]                 # optional: training cells, every combination
  field = \"wind.speed_mps\" #   of the values, each flown on every script
  values = [1.8, 6.3]      #   and seed (never kept in chosen/)

  [[parameter]]
  field = \"guidance.g1\"    # any numeric script field, or a list set together
  range = [0.05, 0.6]
  scale = \"log\"            # or \"linear\" (default)

  # cost = sum of weight x (mean over flights) / scale
  [[objective]]
  metric = \"after_settling.y1_rms_m\"   # any number in summary.json, by path
  weight = 1.0
  # scale = 15.0
  # (default: the defaults' mean; the defaults then cost the sum of weights)

  [[constraint]]           # every flight must meet it (else infeasible)
  metric = \"after_settling.y1_p95_m\"
  max = 40.0               # or min = ...

  [front]                  # the trade-offs drawn (defaults shown)
  tracking = \"after_settling.y1_rms_m\"
  # the bank's on a plant without surfaces
  wear = \"surfaces.whole_run.aileron.tv_per_min\"
  # left out where the plant has no throttle
  energy = \"surfaces.whole_run.throttle.integral\"

The scripts as they are (the defaults) are flown first. DIR gets evaluations.csv (every
evaluation: parameters, cost, feasibility, metrics), best.json, front_wear.csv and
front_energy.csv with front.png and front.svg (the defaults and the chosen point marked),
chosen/SCRIPT.toml (each script with the chosen values), and compare/ (the first script flown
with the defaults and with the chosen values, and `gtt compare` of the two). Each evaluation's
flights are in DIR/evals/eNNNN/ (SCRIPT-sSEED, or SCRIPT-cNN-sSEED for cell NN; tune-setup.json
lists the cells' fields). Run the same command again to continue an interrupted or
extended tune: finished evaluations are read back, not flown; --force starts over. Exit codes:
0 done, 1 no candidate met the constraints or a flight of the defaults failed, 2 bad input,
128+N stopped by signal N (what was finished is kept).

Examples:
  gtt tune scripts/tune/paper_gains.toml --check
  gtt tune scripts/tune/paper_gains.toml --out runs/tune --jobs 2";

// The arguments of `gtt tune` (no doc comment: the subcommand's is its
// help).
#[derive(clap::Args)]
pub struct TuneArgs {
    /// The tune file (TOML).
    file: PathBuf,
    /// Output folder (a tune in it is continued).
    #[arg(long, value_name = "DIR", default_value = "runs/tune")]
    out: PathBuf,
    /// Flights at a time.
    #[arg(long, value_name = "J", default_value_t = 2, value_parser = crate::jobs_arg)]
    jobs: usize,
    /// Start over: remove the evaluations DIR holds.
    #[arg(long)]
    force: bool,
    /// Read and check the tune file and its scripts, say what would be
    /// flown, and fly nothing.
    #[arg(long)]
    check: bool,
}

/// `gtt tune`: exit code as documented in its help.
pub fn run(a: TuneArgs) -> u8 {
    let t = match load(&a.file) {
        Ok(t) => t,
        Err(e) => return exit::lab_error(e),
    };
    if a.check {
        outln!("{}", t.check_line());
        return exit::OK;
    }
    // Handlers first: a signal from here on ends the tune keeping what
    // finished.
    let stops = Stops::install();
    let pool = Pool::this_binary(a.jobs);
    match gtt_lab::tune::run(&t, &a.out, a.force, &pool, &stops, &mut std::io::stdout()) {
        Ok(Status::Done) => exit::OK,
        Ok(Status::Failed) => exit::FAILED,
        Ok(Status::Interrupted(sig)) => exit::stopped(sig),
        Err(e) => exit::lab_error(e),
    }
}
