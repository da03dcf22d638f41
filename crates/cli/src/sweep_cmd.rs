//! `gtt sweep`: many flights over a grid or a Latin hypercube of scenario
//! fields, as parallel processes, in shards a batch scheduler can spread;
//! `gtt sweep merge` joins the shards ([`gtt_lab::sweep`]).

use std::path::PathBuf;

use gtt_lab::signals::{self, Stops};
use gtt_lab::sweep::{Keep, MapOptions, Shard, Sweep, merge};
use gtt_lab::{Pool, Result};

use crate::exit;

pub const HELP: &str = "A sweep file (TOML; paths relative to it):

  base = \"../paper_flight_test.toml\"   # the script every run starts from
  plant = \"kinematic\"                   # optional
  duration_s = 400                      # optional
  design = \"grid\"                       # grid (every combination) or lhs
  samples = 20                          # lhs: how many runs
  seed = 1                              # lhs: sampling seed

  [[parameter]]
  # one field, or several set together
  field = [\"target.speed_mps\", \"target.leg[0].speed_mps\"]
  values = [0, 3.6, 7.2, 10.8, 14.4, 18]   # grid values, or:
  # range = [0, 18]     # lhs: uniform in range; grid: with steps
  # steps = 6
  [[parameter]]
  field = \"guidance.law\"
  # values: numbers, names or true/false
  values = [\"moving-path\", \"lgvf\", \"orbit\"]

Each run goes to DIR/runs/rNNNN/ (its script, params.json, log, summary, figures). A run whose
summary is complete is skipped, so an interrupted sweep restarted goes on where it stopped; a
failing run leaves error.txt and does not stop the sweep. --shard K/N runs every N-th run from
the K-th, so GNU parallel can spread shards over machines; --shard slurm takes K and N from the
Slurm job array it runs in (`sbatch --array=0-7 …`, see the README); `gtt sweep
merge DIR...` joins them into DIR/merged.csv and plots each metric against each parameter.
--keep summary removes each run's log.csv, commands.csv, surfaces.csv and replay.json as soon
as it has flown (the script, params.json, summary and report stay: all the merge reads), for a
map of thousands of runs whose logs would take gigabytes; the default, --keep all, keeps them.
When the sweep varies guidance.law, the seed and two numeric fields, the merge also draws the
map of which law wins where over the first two numeric fields in the sweep file's order (the
others, the seed among them, are replicates, paired across laws): DIR/law_map_METRIC.png, a heat
map per law of each metric's mean; law_map_best.png/.csv/.md, the best law per cell by
--best-by (y1 p95 after settling) with the runner-up's paired difference and its 95 % bootstrap
interval, \"tie\" where it holds 0; law_map_versus.*, each form of --versus (moving-path) against
the best other law. A law that could not fly a cell's run is marked there, not dropped.
Every run's script is checked as `gtt fly` checks it before the first flies (a refused value is
located in the sweep file); values are set as written (2 an integer, 2.0 a float). Exit codes:
0 done, 1 a run or a write failed, 2 bad input (the same shard already running in DIR too),
128+N stopped by signal N (passed on to every flight; the same command again goes on).

Examples:
  gtt sweep scripts/sweeps/speed_ratio.toml --out runs/ratio --jobs 2
  gtt sweep scripts/sweeps/speed_ratio.toml --out runs/ratio --shard 3/8
  gtt sweep merge runs/ratio
  gtt sweep scripts/sweeps/speed_ratio.toml --out runs/ratio_lean --jobs 2 --keep summary";

// The arguments of `gtt sweep` (no doc comment: the subcommand's is its
// help).
#[derive(clap::Args)]
pub struct SweepArgs {
    #[command(subcommand)]
    merge: Option<SweepCommand>,
    /// The sweep file (TOML).
    #[arg(required = true)]
    file: Option<PathBuf>,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "runs/sweep")]
    out: PathBuf,
    /// Flights at a time.
    #[arg(long, value_name = "J", default_value_t = 2, value_parser = crate::jobs_arg)]
    jobs: usize,
    /// Run only shard K of N (every N-th run from the K-th); `slurm`
    /// takes K and N from the Slurm job array the command runs in
    /// (SLURM_ARRAY_TASK_ID within SLURM_ARRAY_TASK_MIN..MAX).
    #[arg(long, value_name = "K/N|slurm")]
    shard: Option<String>,
    /// What each run keeps once flown: `all` (the default) or `summary`
    /// (its log, commands, surfaces and replay file removed as soon as it
    /// has succeeded: what `gtt sweep merge` reads stays).
    #[arg(long, value_name = "all|summary", default_value = "all", value_parser = Keep::parse)]
    keep: Keep,
}

#[derive(clap::Subcommand)]
enum SweepCommand {
    /// Join sweep folders (shards) into DIR₁/merged.csv and plots.
    Merge {
        /// Sweep output folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The metric the best-law map ranks the laws by (a column of
        /// merged.csv: lower is better).
        #[arg(long, value_name = "METRIC", default_value = "after_settling.y1_p95_m")]
        best_by: String,
        /// The law the map sets against the best of the others in each
        /// cell (every law whose label starts with it: its forms with
        /// options too).
        #[arg(long, value_name = "LAW", default_value = "moving-path")]
        versus: String,
    },
}

/// `gtt sweep` and `gtt sweep merge`: 0 done, 1 a run or a write failed,
/// 2 bad input, 128+N stopped by signal N.
pub fn run(a: SweepArgs) -> u8 {
    let result = match (&a.merge, &a.file) {
        (
            Some(SweepCommand::Merge {
                dirs,
                best_by,
                versus,
            }),
            _,
        ) => merged(
            dirs,
            &MapOptions {
                best_by: best_by.clone(),
                versus: versus.clone(),
            },
        ),
        (None, Some(file)) => sweep(&a, file),
        (None, None) => Ok(exit::USAGE),
    };
    result.unwrap_or_else(exit::lab_error)
}

/// The sweep file's runs of this shard flown.
fn sweep(a: &SweepArgs, file: &std::path::Path) -> Result<u8> {
    let s = Sweep::load(file)?;
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
    let Shard { k, n } = shard.unwrap_or(Shard::WHOLE);
    // Handlers before the first child: a signal from here on stops the
    // sweep, passed on to every flight.
    let stops = Stops::install();
    let mut batch = s.prepare(&a.out, Shard { k, n })?;
    batch.keep(a.keep);
    eprintln!(
        "gtt sweep: {} runs in all; shard {k}/{n}: {} to fly, {} already done; {} at a time",
        batch.total,
        batch.flights(),
        batch.skipped,
        a.jobs
    );
    let skipped = batch.skipped;
    let flown = batch.run(&Pool::this_binary(a.jobs), &stops)?;
    for (dir, e) in &flown.failed {
        eprintln!(
            "  failed {}: {}",
            dir.display(),
            e.lines().next().unwrap_or("")
        );
    }
    outln!(
        "{} flown, {skipped} skipped (done before), {} failed{}; merge with `gtt sweep merge {}`",
        flown.flown,
        flown.failed.len(),
        if flown.stopped > 0 {
            format!(", {} stopped", flown.stopped)
        } else {
            String::new()
        },
        a.out.display()
    );
    if let Some(sig) = flown.signal {
        eprintln!(
            "gtt sweep: interrupted by {}; {} flights stopped (every one ended); the finished runs are kept in {}; run the same command again to go on",
            signals::name(sig),
            flown.stopped,
            a.out.join("runs").display()
        );
        return Ok(exit::signal(sig));
    }
    Ok(if flown.failed.is_empty() {
        exit::OK
    } else {
        exit::FAILED
    })
}

/// `gtt sweep merge DIR…`.
fn merged(dirs: &[PathBuf], map: &MapOptions) -> Result<u8> {
    let m = merge(dirs, map)?;
    outln!(
        "merged {} runs ({} failed) into {} and {} plot files{}",
        m.runs,
        m.failed,
        m.table.display(),
        m.plot_files,
        if m.map_files > 0 {
            format!("; the law map: {} files (law_map_*)", m.map_files)
        } else {
            String::new()
        }
    );
    Ok(exit::OK)
}
