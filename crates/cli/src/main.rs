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
mod fidelity_cmd;
mod fly;
mod law_cmd;
mod plot_cmd;
mod progress;
mod sweep_cmd;
mod tune_cmd;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit codes: distinct so scripts and schedulers can tell them apart.
pub mod exit {
    /// The command did what was asked.
    pub const OK: u8 = 0;
    /// The run started but failed (plant diverged), a write failed (a
    /// read-only or full disk: the message names the path), or a `law`
    /// input line failed.
    pub const FAILED: u8 = 1;
    /// Bad input: a script, a flag, an output folder.
    pub const USAGE: u8 = 2;
    /// Stopped by Ctrl-C; what was logged is kept.
    pub const INTERRUPTED: u8 = 130;

    /// The exit code of a run stopped by `sig`: 128 + its number.
    pub fn signal(sig: i32) -> u8 {
        u8::try_from(128 + sig).unwrap_or(INTERRUPTED)
    }

    /// The exit code of a run stopped by `sig`, if known, else by Ctrl-C.
    pub fn stopped(sig: Option<i32>) -> u8 {
        sig.map_or(INTERRUPTED, signal)
    }

    /// Says a library error on stderr and gives its code: 1 if a run or
    /// a write failed (a read-only or full disk), 2 if an input was refused.
    pub fn lab_error(e: gtt_lab::Error) -> u8 {
        let code = if e.is_failure() { FAILED } else { USAGE };
        error(e, code)
    }

    /// Says `e` on stderr (its causes after it) and gives `code`.
    pub fn error(e: impl Into<anyhow::Error>, code: u8) -> u8 {
        let e: anyhow::Error = e.into();
        eprintln!("error: {}", gtt_sim::located::chain(e.as_ref()));
        code
    }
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
        gtt aircraft list\n  \
        gtt law --help"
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
    Fly(fly::FlyArgs),
    /// Evaluate the moving-path law (or, with --law, any registered law) on
    /// JSON lines from stdin: golden vectors for ports of the law.
    // Not wrapped: its examples are single lines longer than any terminal,
    // which wrapped would no longer paste as one command.
    #[command(after_help = law_cmd::HELP, term_width = 0)]
    Law(law_cmd::LawArgs),
    /// Show (provisioning it if needed) the Python environment with the
    /// pinned jsbsim that gtt embeds.
    #[command(after_help = env_cmd::HELP)]
    Env,
    /// Compare surface-deflection profiles of runs, or check a run against
    /// a golden profile.
    #[command(after_help = compare_cmd::HELP)]
    Compare(compare_cmd::CompareArgs),
    /// Write a run's golden profile (its full-rate surface, bank and
    /// throttle figures, whole run and per leg, in surfaces.json, and a
    /// 1 Hz profile.csv for the eye): the only command that writes golden
    /// files.
    Golden(compare_cmd::GoldenArgs),
    /// Run a fidelity suite: 6-DOF flights with bounds, golden profiles and
    /// kinematic-vs-6-DOF agreement; Markdown and JUnit reports.
    #[command(after_help = fidelity_cmd::HELP)]
    Fidelity(fidelity_cmd::FidelityArgs),
    /// Sweep scenario fields over a grid or a Latin hypercube, in parallel
    /// processes and shards; `gtt sweep merge DIR…` joins the shards.
    #[command(after_help = sweep_cmd::HELP, args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
    Sweep(sweep_cmd::SweepArgs),
    /// Choose gains (any numeric script fields) for tracking, surface wear
    /// and energy over several scripts, with the trade-off drawn.
    #[command(after_help = tune_cmd::HELP)]
    Tune(tune_cmd::TuneArgs),
    /// Aircraft models: list those found by name and where (`list`), or
    /// check one (`check`): its validation flights (trim, stall and maximum
    /// speed, bank step, orbit, airspeed step; calm, in wind and in
    /// turbulence) judged by its adaptor's design figures.
    #[command(subcommand)]
    Aircraft(aircraft_cmd::AircraftCommand),
    /// Redraw a run's figures (the seed's Fig. 7-12, PNG and SVG) and its
    /// KML from RUN_DIR/log.csv and RUN_DIR/summary.json.
    #[command(after_help = "Example:\n  gtt plot runs/paper_flight_test")]
    Plot(plot_cmd::PlotArgs),
}

/// `--jobs J` of the batch commands: at least one flight at a time (none
/// would start nothing and wait for ever).
pub(crate) fn jobs_arg(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(0) => Err("must be at least 1 (flights at a time)".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!(
            "{e}: a whole number of flights at a time, at least 1"
        )),
    }
}

fn main() -> ExitCode {
    ExitCode::from(match Cli::parse().command {
        Command::Fly(a) => fly::run(a),
        Command::Law(a) => law_cmd::run(a),
        Command::Env => env_cmd::run(),
        Command::Compare(a) => compare_cmd::run(a),
        Command::Golden(a) => compare_cmd::golden(a),
        Command::Fidelity(a) => fidelity_cmd::run(a),
        Command::Sweep(a) => sweep_cmd::run(a),
        Command::Tune(a) => tune_cmd::run(a),
        Command::Aircraft(c) => aircraft_cmd::run(c),
        Command::Plot(a) => plot_cmd::run(a),
    })
}
