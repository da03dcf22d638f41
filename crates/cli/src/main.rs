//! `gtt`: a testbed for fixed-wing UAV ground target tracking.

/// Writes a line to stdout, ignoring a closed pipe (`gtt … | head` is not
/// an error of the command).
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

/// Writes to stdout, ignoring a closed pipe.
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($t)*);
    }};
}

mod aircraft_cmd;
mod compare_cmd;
mod env_cmd;
mod fidelity;
mod fly;
mod history;
mod html;
mod jobs;
mod law_cmd;
mod plants;
mod plot_cmd;
mod progress;
mod report;
mod rundir;
mod signals;
mod sweep;
mod tune;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit codes: distinct so scripts and schedulers can tell them apart.
pub mod exit {
    /// The command did what was asked.
    pub const OK: u8 = 0;
    /// The run started but failed (plant diverged, log not writable), or a
    /// `law` input line failed.
    pub const FAILED: u8 = 1;
    /// Bad input: a script, a flag, an output folder.
    pub const USAGE: u8 = 2;
    /// Stopped by Ctrl-C; what was logged is kept.
    pub const INTERRUPTED: u8 = 130;
}

#[derive(Parser)]
#[command(
    name = "gtt",
    version,
    about = "A testbed for fixed-wing UAV ground target tracking: fly the moving-path-following \
             law of Oliveira & Encarnação (and its rivals) through kinematic and 6-DOF plants.",
    after_help = "Examples:\n  \
        gtt fly scripts/paper_flight_test.toml\n  \
        gtt fly scripts/strong_crosswind.toml --plant ideal --out runs/xwind --seed 7\n  \
        echo '{\"x_m\":-500,\"y_m\":0,...}' | gtt law"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Fly a script: writes DIR/log.csv and DIR/summary.json and prints a
    /// summary.
    #[command(after_help = fly::help())]
    Fly {
        /// The flight script (TOML).
        script: PathBuf,
        /// Plant; overrides the script's `plant` (see the list below).
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(plants::names()))]
        plant: Option<String>,
        /// Output folder [default: runs/NAME, NAME the script's `name`].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Seed of every random process; overrides the script's `seed`.
        #[arg(long, value_name = "N")]
        seed: Option<u64>,
        /// Overwrite the outputs in a non-empty DIR.
        #[arg(long)]
        force: bool,
        /// Fly only this many seconds of the script (in (0, 86400]).
        #[arg(long, value_name = "S")]
        duration: Option<f64>,
        /// Write the log and summary only: no figures, no map (`gtt plot`
        /// draws them later).
        #[arg(long)]
        no_figures: bool,
    },
    /// Evaluate the moving-path law on JSON lines from stdin: golden vectors
    /// for ports of the law.
    #[command(after_help = law_cmd::HELP)]
    Law,
    /// Show (provisioning it if needed) the Python environment with the
    /// pinned jsbsim that gtt embeds.
    #[command(after_help = env_cmd::HELP)]
    Env,
    /// Compare surface-deflection profiles of runs, or check a run against
    /// a golden profile.
    #[command(after_help = compare_cmd::HELP)]
    Compare {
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
    },
    /// Write a run's golden profile (its full-rate surface, bank and
    /// throttle figures, whole run and per leg, in surfaces.json, and a
    /// 1 Hz profile.csv for the eye): the only command that writes golden
    /// files.
    Golden {
        /// A run folder.
        run_dir: PathBuf,
        /// The golden folder to write.
        #[arg(long, value_name = "DIR")]
        to: PathBuf,
    },
    /// Run a fidelity suite: 6-DOF flights with bounds, golden profiles and
    /// kinematic-vs-6-DOF agreement; Markdown and JUnit reports.
    #[command(after_help = fidelity::HELP)]
    Fidelity {
        /// The suite (TOML).
        #[arg(long, default_value = "tests/fidelity/smoke.toml")]
        suite: PathBuf,
        /// Output folder.
        #[arg(long, value_name = "DIR", default_value = "runs/fidelity")]
        out: PathBuf,
        /// Flights at a time (processes: JSBSim's Python binding holds the
        /// GIL).
        #[arg(long, value_name = "J", default_value_t = 2)]
        jobs: usize,
        /// Append this run's checks and metrics to a SQLite history and
        /// report each metric's trend, flagging drift.
        #[arg(long, value_name = "FILE.sqlite")]
        history: Option<PathBuf>,
        /// Runs of the history a metric's band is drawn from.
        #[arg(long, value_name = "N", default_value_t = history::DEFAULT_NIGHTS)]
        nights: usize,
    },
    /// Sweep scenario fields over a grid or a Latin hypercube, in parallel
    /// processes and shards; `gtt sweep merge DIR…` joins the shards.
    #[command(after_help = sweep::HELP, args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
    Sweep {
        #[command(subcommand)]
        merge: Option<SweepCommand>,
        /// The sweep file (TOML).
        #[arg(required = true)]
        file: Option<PathBuf>,
        /// Output folder.
        #[arg(long, value_name = "DIR", default_value = "runs/sweep")]
        out: PathBuf,
        /// Flights at a time.
        #[arg(long, value_name = "J", default_value_t = 2)]
        jobs: usize,
        /// Run only shard K of N (every N-th run from the K-th); `slurm`
        /// takes K and N from the Slurm job array the command runs in
        /// (SLURM_ARRAY_TASK_ID within SLURM_ARRAY_TASK_MIN..MAX).
        #[arg(long, value_name = "K/N|slurm")]
        shard: Option<String>,
    },
    /// Choose gains (any numeric script fields) for tracking, surface wear
    /// and energy over several scripts, with the trade-off drawn.
    #[command(after_help = tune::HELP)]
    Tune {
        /// The tune file (TOML).
        file: PathBuf,
        /// Output folder (a tune in it is continued).
        #[arg(long, value_name = "DIR", default_value = "runs/tune")]
        out: PathBuf,
        /// Flights at a time.
        #[arg(long, value_name = "J", default_value_t = 2)]
        jobs: usize,
        /// Start over: remove the evaluations DIR holds.
        #[arg(long)]
        force: bool,
        /// Read and check the tune file and its scripts, say what would be
        /// flown, and fly nothing.
        #[arg(long)]
        check: bool,
    },
    /// Check an aircraft model: its validation flights (trim, stall and
    /// maximum speed, bank step, orbit, airspeed step; calm, in wind and
    /// in turbulence) judged by its adaptor's design figures.
    #[command(subcommand)]
    Aircraft(AircraftCommand),
    /// Redraw a run's figures (the seed's Fig. 7-12, PNG and SVG) and its
    /// KML from RUN_DIR/log.csv and RUN_DIR/summary.json.
    #[command(after_help = "Example:\n  gtt plot runs/paper_flight_test")]
    Plot {
        /// A folder written by `gtt fly`.
        run_dir: PathBuf,
    },
}

#[derive(Subcommand)]
enum AircraftCommand {
    /// Fly MODEL's validation flights; print the table, write
    /// DIR/validation.md and DIR/validation.json; exit 1 naming each
    /// bound missed.
    #[command(after_help = aircraft_cmd::HELP)]
    Check {
        /// A model: a folder name in aircraft/, or a model folder's path
        /// (with its gtt.toml).
        model: String,
        /// Output folder (default runs/aircraft-check-MODEL).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum SweepCommand {
    /// Join sweep folders (shards) into DIR₁/merged.csv and plots.
    Merge {
        /// Sweep output folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Fly {
            script,
            plant,
            out,
            seed,
            force,
            duration,
            no_figures,
        } => fly::run(fly::FlyArgs {
            duration,
            figures: !no_figures,
            script,
            plant,
            out,
            seed,
            force,
        }),
        Command::Law => law_cmd::run(),
        Command::Env => env_cmd::run(),
        Command::Plot { run_dir } => plot_cmd::run(&run_dir),
        Command::Compare {
            runs,
            align,
            out,
            golden,
            tolerance,
        } => compare_cmd::run(compare_cmd::CompareArgs {
            runs,
            align,
            out,
            golden,
            tolerance,
        }),
        Command::Golden { run_dir, to } => compare_cmd::write_golden(&run_dir, &to),
        Command::Aircraft(AircraftCommand::Check { model, out }) => {
            aircraft_cmd::check(&model, out.as_deref())
        }
        Command::Fidelity {
            suite,
            out,
            jobs,
            history,
            nights,
        } => fidelity::run(fidelity::FidelityArgs {
            suite,
            out,
            jobs,
            history,
            nights,
        }),
        Command::Tune {
            file,
            out,
            jobs,
            force,
            check,
        } => tune::tune(tune::TuneArgs {
            file,
            out,
            jobs,
            force,
            check,
        }),
        Command::Sweep {
            merge: Some(SweepCommand::Merge { dirs }),
            ..
        } => sweep::merge(&dirs),
        Command::Sweep {
            merge: None,
            file,
            out,
            jobs,
            shard,
        } => match file {
            Some(file) => sweep::run(sweep::SweepArgs {
                file,
                out,
                jobs,
                shard,
            }),
            None => exit::USAGE,
        },
    };
    ExitCode::from(code)
}
