//! `gtt fly`: one flight, its log and its summary.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use gtt_sim::aircraft::plant::{Plant, PlantEntry, PlantError};
use gtt_sim::files::write_atomic;
use gtt_sim::runner::{self, SetupError, Stop};
use gtt_sim::scenario::{self, locate_field};

use gtt_lab::{flight, plants};
// The files `fly` writes; `--force` replaces exactly these.
use gtt_lab::rundir::{FLY_OUTPUTS as OUTPUTS, RunDir};
use gtt_lab::signals::{self, Stops};

use crate::exit;

/// `gtt fly --help`'s epilogue: the plants and examples.
pub fn help() -> String {
    format!(
        "Plants:\n{}\n\nExamples:\n  \
         gtt fly scripts/paper_flight_test.toml\n  \
         gtt fly scripts/still_target.toml --plant ideal --out runs/still --force\n  \
         gtt fly scripts/link_outage.toml --seed 3\n\n\
         Exit codes: 0 done, 1 the run or a write failed (log kept), 2 bad input,\n  130/143/129 stopped by SIGINT/SIGTERM/SIGHUP (log and summary kept).",
        plants::help()
    )
}

// The arguments of `gtt fly` (no doc comment: the subcommand's is its help).
#[derive(clap::Args)]
pub struct FlyArgs {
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
}

/// A setup error, located in the file that holds the field at fault.
fn located_setup_error(script: &Path, s: &scenario::Scenario, e: SetupError) -> anyhow::Error {
    match &e {
        SetupError::Rate {
            field,
            rate_hz,
            message,
        } => {
            let message = format!("= {rate_hz} Hz: {message}");
            if field.starts_with("onboard.") {
                in_adaptor(s, field, message).into()
            } else {
                locate_field(script, field, message).into()
            }
        }
        _ => anyhow::Error::new(e).context(format!("setting up {}", script.display())),
    }
}

/// An error of the model's adaptor file at `field` (the text built into gtt
/// for a bundled model).
fn in_adaptor(s: &scenario::Scenario, field: &str, message: String) -> scenario::LoadError {
    let v = s.vehicle();
    gtt_sim::located::locate_issues(
        &v.adaptor_text().unwrap_or_default(),
        &v.adaptor_path,
        vec![(field.to_owned(), message)],
    )
}

/// Why `fly` stopped short, with its exit code: 2 when an input is at fault
/// (the message names the file and field), 1 when the run or a write
/// failed (the message names the file).
struct Fail {
    code: u8,
    error: anyhow::Error,
}

fn bad(error: impl Into<anyhow::Error>) -> Fail {
    Fail {
        code: exit::USAGE,
        error: error.into(),
    }
}

fn failed(error: impl Into<anyhow::Error>) -> Fail {
    Fail {
        code: exit::FAILED,
        error: error.into(),
    }
}

pub fn run(args: FlyArgs) -> u8 {
    match fly(args) {
        Ok(code) => code,
        Err(Fail { code, error }) => {
            eprintln!("error: {}", gtt_sim::located::chain(error.as_ref()));
            code
        }
    }
}

/// The script with its overrides, checked, and the plant to fly it on.
fn prepare(args: &FlyArgs) -> Result<(scenario::Scenario, &'static PlantEntry), Fail> {
    let mut s = scenario::load(&args.script).map_err(bad)?;
    if let Some(seed) = args.seed {
        s.seed = seed;
    }
    if let Some(d) = args.duration {
        if !d.is_finite() || d <= 0.0 || d > 86_400.0 {
            return Err(bad(anyhow!("--duration {d}: must be in (0, 86400] s")));
        }
        let text = std::fs::read_to_string(&args.script)
            .map_err(|e| bad(anyhow!("reading {}: {e}", args.script.display())))?;
        s = scenario::with_duration(s, &text, &args.script, d).map_err(bad)?;
    }
    let entry = plants::chosen(args.plant.as_deref(), s.plant.as_deref())
        // A name from the script is located in it; one from --plant was
        // checked by clap already.
        .map_err(|msg| bad(locate_field(&args.script, "plant", msg)))?;
    // Track and latency files, law parameters: refused before a plant
    // starts or a file is written.
    runner::preflight(&s).map_err(|e| bad(located_setup_error(&args.script, &s, e)))?;
    Ok((s, entry))
}

/// The adaptor field naming the property a model does not have, if that is
/// why the start failed.
fn adaptor_field(
    s: &scenario::Scenario,
    e: &(dyn std::error::Error + Send + Sync + 'static),
) -> Option<String> {
    let gtt_jsbsim::BridgeError::UnknownProperty { name, .. } = e.downcast_ref()? else {
        return None;
    };
    let text = s.vehicle().adaptor_text()?;
    gtt_sim::located::field_with_value(&text, name)
}

/// Starts the plant; a start that fails because of an input field is that
/// field's error (exit 2), any other is the installation's (exit 1).
fn start(
    args: &FlyArgs,
    s: &scenario::Scenario,
    entry: &PlantEntry,
) -> Result<Box<dyn Plant>, Fail> {
    (entry.build)(s).map_err(|e| match &e {
        PlantError::Start {
            field: Some(field),
            source,
            ..
        } => match adaptor_field(s, source.as_ref()) {
            // A property the adaptor names: its line, not the script's.
            Some(at) => bad(in_adaptor(s, &at, e.to_string())),
            None => bad(locate_field(&args.script, field, e.to_string())),
        },
        _ => failed(anyhow::Error::new(e).context(format!(
            "{} ({} in {})",
            args.script.display(),
            s.aircraft.model,
            s.vehicle().dir.display()
        ))),
    })
}

/// The run folder, locked, with the script as flown copied into it.
fn open_dir(args: &FlyArgs, out: &Path) -> Result<RunDir, Fail> {
    // Held until the figures are drawn: no other run writes here meanwhile.
    // A folder in use or not empty is the caller's to change (2); one that
    // cannot be made or written (a read-only or full disk) is a failed
    // write (1).
    let dir = RunDir::open(out, args.force, &OUTPUTS)
        .map_err(|e| if e.is_failure() { failed(e) } else { bad(e) })?;
    // The script as flown, for the report and for whoever reads the run
    // later (a copy: the script itself may change).
    let script_copy = dir.join("script-as-flown.toml");
    std::fs::read(&args.script)
        .map_err(|e| anyhow!("reading {}: {e}", args.script.display()))
        .and_then(|b| Ok(write_atomic(&script_copy, &b)?))
        .map_err(failed)?;
    Ok(dir)
}

fn fly(args: FlyArgs) -> Result<u8, Fail> {
    let (s, entry) = prepare(&args)?;
    if !entry.turbulence && s.wind.turbulence.is_some() {
        eprintln!(
            "note: wind.turbulence applies to the jsbsim plant only; the {} plant ignores it",
            entry.name
        );
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(s.display_name()));
    // From here a stop signal is the run's to handle: before the first
    // output file exists, so no signal finds files without a handler.
    let stops = Stops::install();
    let dir = open_dir(&args, &out)?;
    let mut plant = start(&args, &s, entry)?;

    let mut bar = crate::progress::Progress::new(s.duration_s);
    let mut on_tick = |t: f64| bar.update(t);
    let hooks = flight::Hooks {
        interrupt: Some(&stops.flag),
        progress: Some(&mut on_tick),
        law: None,
    };
    let flown = flight::stream(&dir, &s, plant.as_mut(), hooks).map_err(failed)?;
    for file in [&flown.log, &flown.commands] {
        warn_cut(file);
    }
    let written = Written {
        log: flown.log.path.clone(),
        commands: flown.commands.path.clone(),
        summary: flight::summary_path(dir.path()),
        rows: flown.rows(),
    };
    let cut = flown.log.cut.is_some() || flown.commands.cut.is_some();
    let report = flown
        .report
        .map_err(|e| bad(located_setup_error(&args.script, &s, e)))?;
    bar.finish();

    let (mut summary, stop) = (report.summary, report.stop);
    if let (Stop::Interrupted { t_s }, Some(sig)) = (&stop, stops.signal()) {
        summary.stop_reason = Some(format!(
            "interrupted by {} at t = {t_s:.2} s",
            signals::name(sig)
        ));
    }
    flight::write_outcome(&dir, plant.as_ref(), &report.envelope, &summary.to_json())
        .map_err(|e| failed(anyhow!("{e}\nthe log is kept: {}", written.log.display())))?;
    if cut {
        return Err(failed(anyhow!(
            "a write failed during the run (see above); {}",
            written.kept()
        )));
    }
    out!("{}", gtt_lab::report::table(&summary));
    conclude(&args, &dir, &stop, stops.signal(), &written)
}

/// What a run left, under final names.
struct Written {
    log: PathBuf,
    commands: PathBuf,
    summary: PathBuf,
    /// Whole rows in the log.
    rows: usize,
}

impl Written {
    fn kept(&self) -> String {
        format!(
            "the log is kept: {} ({} whole rows), commands: {}, summary of what ran: {}",
            self.log.display(),
            self.rows,
            self.commands.display(),
            self.summary.display()
        )
    }
}

/// Draws the figures of a completed run (unless not asked to), says how
/// the run ended and where its files are, and gives the exit code.
fn conclude(
    args: &FlyArgs,
    dir: &RunDir,
    stop: &Stop,
    signal: Option<i32>,
    w: &Written,
) -> Result<u8, Fail> {
    match stop {
        Stop::Completed if args.no_figures => {
            crate::plot_cmd::write_report(dir.path()).map_err(failed)?;
            outln!(
                "wrote {} ({} rows) and {} (no figures: draw them with `gtt plot {}`)",
                w.log.display(),
                w.rows,
                w.summary.display(),
                dir.path().display()
            );
            Ok(exit::OK)
        }
        Stop::Completed => {
            // Figures and the map are part of a completed run: one that
            // cannot be drawn fails it, naming the figure.
            let drawn = crate::plot_cmd::draw(dir.path()).map_err(|e| {
                failed(e.context(format!(
                    "drawing the figures in {} (the log and summary are written; retry with `gtt plot {}`)",
                    dir.path().display(),
                    dir.path().display()
                )))
            })?;
            outln!(
                "wrote {} ({} rows), {} and {} figure and map files",
                w.log.display(),
                w.rows,
                w.summary.display(),
                drawn.len()
            );
            Ok(exit::OK)
        }
        Stop::Interrupted { t_s } => {
            eprintln!(
                "interrupted by {} at t = {t_s:.1} s; {}",
                signal.map_or("a stop request", signals::name),
                w.kept()
            );
            Ok(exit::stopped(signal))
        }
        Stop::Failed { t_s, error } => {
            eprintln!(
                "error: the run failed at t = {t_s:.2} s: {error}\n{}",
                w.kept()
            );
            Ok(exit::FAILED)
        }
    }
}

/// Says on stderr that a failed write cut a streamed file back, and how
/// much of it is kept.
fn warn_cut(file: &flight::Streamed) {
    match file.cut {
        None => {}
        Some(0) => eprintln!(
            "warning: nothing whole reached {} before a write failed; it is not kept",
            file.path.display()
        ),
        Some(whole) => eprintln!(
            "warning: {} was cut back to its last whole row ({whole}) after a failed write",
            file.path.display()
        ),
    }
}
