//! `gtt`: a testbed for fixed-wing UAV ground target tracking.

mod env_cmd;
mod fly;
mod law_cmd;
mod plot_cmd;
mod progress;
mod report;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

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

/// Which plant flies the script.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum PlantArg {
    /// The seed's kinematics (instant bank, seed ground-speed model).
    Ideal,
    /// Wind triangle, coordinated turn, first-order bank and airspeed.
    Kinematic,
    /// The 6-DOF JSBSim model with its FCS autopilot.
    Jsbsim,
}

#[derive(Subcommand)]
enum Command {
    /// Fly a script: writes DIR/log.csv and DIR/summary.json and prints a
    /// summary.
    #[command(after_help = "Examples:\n  \
        gtt fly scripts/paper_flight_test.toml\n  \
        gtt fly scripts/still_target.toml --plant ideal --out runs/still --force\n  \
        gtt fly scripts/link_outage.toml --seed 3\n\n\
        Exit codes: 0 done, 1 the run failed (log kept), 2 bad input, 130 interrupted (log kept).")]
    Fly {
        /// The flight script (TOML).
        script: PathBuf,
        /// Plant; overrides the script's `plant`.
        #[arg(long, value_enum)]
        plant: Option<PlantArg>,
        /// Output folder [default: runs/NAME, NAME the script's `name`].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Seed of every random process; overrides the script's `seed`.
        #[arg(long, value_name = "N")]
        seed: Option<u64>,
        /// Overwrite the outputs in a non-empty DIR.
        #[arg(long)]
        force: bool,
    },
    /// Evaluate the moving-path law on JSON lines from stdin: golden vectors
    /// for ports of the law.
    #[command(after_help = law_cmd::HELP)]
    Law,
    /// Show (provisioning it if needed) the Python environment with the
    /// pinned jsbsim that gtt embeds.
    #[command(after_help = env_cmd::HELP)]
    Env,
    /// Redraw a run's figures (the seed's Fig. 7-12, PNG and SVG) and its
    /// KML from RUN_DIR/log.csv and RUN_DIR/summary.json.
    #[command(after_help = "Example:\n  gtt plot runs/paper_flight_test")]
    Plot {
        /// A folder written by `gtt fly`.
        run_dir: PathBuf,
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
        } => fly::run(fly::FlyArgs {
            script,
            plant: plant.map(|p| match p {
                PlantArg::Ideal => gtt_sim::scenario::PlantKind::Ideal,
                PlantArg::Kinematic => gtt_sim::scenario::PlantKind::Kinematic,
                PlantArg::Jsbsim => gtt_sim::scenario::PlantKind::Jsbsim,
            }),
            out,
            seed,
            force,
        }),
        Command::Law => law_cmd::run(),
        Command::Env => env_cmd::run(),
        Command::Plot { run_dir } => plot_cmd::run(&run_dir),
    };
    ExitCode::from(code)
}
