//! `gtt tune`: gains (or any numeric script fields) chosen for tracking,
//! surface wear and energy over several scripts and seeds, by argmin's
//! particle swarm or Nelder–Mead, flights as parallel processes; every
//! evaluation kept, the trade-off fronts drawn, a restart reusing what a
//! folder already holds.

mod front;
mod judge;
mod optim;
mod report;
mod run;
mod spec;
mod store;

use std::path::PathBuf;

pub use run::tune;

pub const HELP: &str = "A tune file (TOML; paths relative to it):

  plant = \"jsbsim\"              # optional: overrides each script's plant
  duration_s = 500              # optional: shortens every flight
  budget = 48                   # evaluations (each flies every script x seed), defaults not counted
  solver = \"particle-swarm\"     # or \"nelder-mead\" (refines from the scripts' own values)
  particles = 8                 # swarm size (default max(8, 4 + 2 x parameters))
  seed = 1                      # the swarm's seed: the same search every time

  [[script]]                    # several, so the gains are not fitted to one case
  path = \"../paper_flight_test.toml\"
  seeds = [1, 2]                # default: the script's own seed

  [[parameter]]
  field = \"guidance.g1\"         # any numeric script field, or a list set together
  range = [0.05, 0.6]
  scale = \"log\"                 # or \"linear\" (default)

  [[objective]]                 # cost = sum of weight x (mean over flights) / scale
  metric = \"after_settling.y1_rms_m\"   # any number in summary.json, by path
  weight = 1.0
  # scale = 15.0                # default: the defaults' mean (the defaults then cost the sum of weights)

  [[constraint]]                # met by every flight, or the candidate is infeasible
  metric = \"after_settling.y1_p95_m\"
  max = 40.0                    # or min = ...

  [front]                       # the trade-offs drawn (defaults shown)
  tracking = \"after_settling.y1_rms_m\"
  wear = \"surfaces.whole_run.aileron.tv_per_min\"     # bank's on a plant without surfaces
  energy = \"surfaces.whole_run.throttle.integral\"    # left out where the plant has no throttle

The scripts as they are (the defaults) are flown first. DIR gets evaluations.csv (every
evaluation: parameters, cost, feasibility, metrics), best.json, front_wear.csv and
front_energy.csv with front.png and front.svg (the defaults and the chosen point marked),
chosen/SCRIPT.toml (each script with the chosen values), and compare/ (the first script flown
with the defaults and with the chosen values, and `gtt compare` of the two). Each evaluation's
flights are in DIR/evals/eNNNN/. Run the same command again to continue an interrupted or
extended tune: finished evaluations are read back, not flown; --force starts over. Exit codes:
0 done, 1 no candidate met the constraints or a flight of the defaults failed, 2 bad input,
128+N stopped by signal N (what was finished is kept).

Examples:
  gtt tune scripts/tune/paper_gains.toml --check
  gtt tune scripts/tune/paper_gains.toml --out runs/tune --jobs 2";

/// The command line of `gtt tune`.
pub struct TuneArgs {
    pub file: PathBuf,
    pub out: PathBuf,
    pub jobs: usize,
    pub force: bool,
    /// Check the file and fly nothing.
    pub check: bool,
}
