//! `gtt fly`: one flight, its log and its summary.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, bail};
use gtt_sim::log::{CsvCommands, CsvLog};
use gtt_sim::runner::{self, RunOptions, SetupError, Stop};
use gtt_sim::scenario::{self, locate_field};

use crate::exit;

/// `gtt fly --help`'s epilogue: the plants and examples.
pub fn help() -> String {
    format!(
        "Plants:\n{}\n\nExamples:\n  \
         gtt fly scripts/paper_flight_test.toml\n  \
         gtt fly scripts/still_target.toml --plant ideal --out runs/still --force\n  \
         gtt fly scripts/link_outage.toml --seed 3\n\n\
         Exit codes: 0 done, 1 the run failed (log kept), 2 bad input, 130 interrupted (log kept).",
        crate::plants::help()
    )
}

pub struct FlyArgs {
    pub script: PathBuf,
    pub plant: Option<String>,
    pub out: Option<PathBuf>,
    pub seed: Option<u64>,
    pub force: bool,
    pub duration: Option<f64>,
}

/// Files `fly` writes; `--force` replaces exactly these.
const OUTPUTS: [&str; 17] = [
    "log.csv",
    "summary.json",
    "commands.csv",
    "replay.json",
    "tracks.kml",
    "fig07_tracks.png",
    "fig07_tracks.svg",
    "fig08_surfaces.png",
    "fig08_surfaces.svg",
    "fig09_target_wind.png",
    "fig09_target_wind.svg",
    "fig10_errors.png",
    "fig10_errors.svg",
    "fig11_link.png",
    "fig11_link.svg",
    "fig12_airspeed_bank.png",
    "fig12_airspeed_bank.svg",
];

fn prepare_out_dir(dir: &Path, force: bool) -> Result<()> {
    if dir.exists() {
        let non_empty = std::fs::read_dir(dir)
            .with_context(|| format!("reading output folder {}", dir.display()))?
            .next()
            .is_some();
        if non_empty && !force {
            bail!(
                "output folder {} is not empty; pass --force to overwrite its log, summary, figures and map, or choose another --out",
                dir.display()
            );
        }
        for f in OUTPUTS {
            let p = dir.join(f);
            if p.exists() {
                std::fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
            }
        }
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("creating output folder {}", dir.display()))
}

/// A setup error, located in the file that holds the field at fault.
fn located_setup_error(script: &Path, s: &scenario::Scenario, e: SetupError) -> anyhow::Error {
    match &e {
        SetupError::Rate {
            field,
            rate_hz,
            message,
        } => {
            let file = if field.starts_with("onboard.") {
                s.vehicle().adaptor_path.as_path()
            } else {
                script
            };
            locate_field(file, field, format!("= {rate_hz} Hz: {message}")).into()
        }
        _ => anyhow::Error::new(e).context(format!("setting up {}", script.display())),
    }
}

pub fn run(args: FlyArgs) -> u8 {
    match fly(args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            exit::USAGE
        }
    }
}

fn fly(args: FlyArgs) -> Result<u8> {
    let mut s = scenario::load(&args.script).map_err(anyhow::Error::from)?;
    if let Some(seed) = args.seed {
        s.seed = seed;
    }
    if let Some(d) = args.duration {
        if !d.is_finite() || d <= 0.0 || d > 86_400.0 {
            bail!("--duration {d}: must be in (0, 86400] s");
        }
        s.duration_s = d;
    }
    let entry = match crate::plants::chosen(args.plant.as_deref(), s.plant.as_deref()) {
        Ok(e) => e,
        // A name from the script is located in it; one from --plant was
        // checked by clap already.
        Err(msg) => return Err(locate_field(&args.script, "plant", msg).into()),
    };
    if !entry.turbulence && s.wind.turbulence.is_some() {
        eprintln!(
            "note: wind.turbulence applies to the jsbsim plant only; the {} plant ignores it",
            entry.name
        );
    }
    let mut plant = (entry.build)(&s).with_context(|| {
        format!(
            "{} ({} in {})",
            args.script.display(),
            s.aircraft.model,
            s.vehicle().dir.display()
        )
    })?;
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from("runs").join(s.display_name()));
    prepare_out_dir(&out, args.force)?;
    let log_path = out.join("log.csv");
    let file =
        File::create(&log_path).with_context(|| format!("creating {}", log_path.display()))?;
    let mut log = CsvLog::new(BufWriter::with_capacity(1 << 16, file))
        .with_context(|| format!("writing {}", log_path.display()))?;

    let commands_path = out.join("commands.csv");
    let commands_file = File::create(&commands_path)
        .with_context(|| format!("creating {}", commands_path.display()))?;
    let mut commands = CsvCommands::new(BufWriter::new(commands_file));

    let interrupt = Arc::new(AtomicBool::new(false));
    {
        let flag = Arc::clone(&interrupt);
        // Failing to install the handler only loses graceful Ctrl-C.
        if let Err(e) = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed)) {
            eprintln!("warning: Ctrl-C will not stop the run gracefully: {e}");
        }
    }
    let mut bar = crate::progress::Progress::new(s.duration_s);
    let mut on_tick = |t: f64| bar.update(t);
    let report = match runner::run(
        &s,
        plant.as_mut(),
        &mut log,
        RunOptions {
            interrupt: Some(&interrupt),
            progress: Some(&mut on_tick),
            commands: Some(&mut commands),
        },
    ) {
        Ok(r) => r,
        Err(e) => return Err(located_setup_error(&args.script, &s, e)),
    };
    bar.finish();

    for (name, bytes) in plant.files() {
        let p = out.join(name);
        std::fs::write(&p, bytes).with_context(|| format!("writing {}", p.display()))?;
    }

    let summary_path = out.join("summary.json");
    let mut f = File::create(&summary_path)
        .with_context(|| format!("creating {}", summary_path.display()))?;
    f.write_all(report.summary.to_json().as_bytes())?;

    // Figures and the map beside the log; a failure here is not the run's.
    let plotted = crate::plot_cmd::draw(&out);
    if let Err(e) = &plotted {
        eprintln!(
            "warning: figures not drawn: {e:#}; redraw them with `gtt plot {}`",
            out.display()
        );
    }
    out!("{}", crate::report::table(&report.summary));
    Ok(match report.stop {
        Stop::Completed => {
            outln!(
                "wrote {} ({} rows), {}{}",
                log_path.display(),
                report.rows,
                summary_path.display(),
                plotted
                    .map(|f| format!(" and {} figure and map files", f.len()))
                    .unwrap_or_default()
            );
            exit::OK
        }
        Stop::Interrupted { t_s } => {
            eprintln!(
                "interrupted at t = {t_s:.1} s; the log is kept: {} ({} rows), summary of what ran: {}",
                log_path.display(),
                report.rows,
                summary_path.display()
            );
            exit::INTERRUPTED
        }
        Stop::Failed { t_s, error } => {
            eprintln!(
                "error: the run failed at t = {t_s:.2} s: {error}\nthe log is kept: {} ({} rows), summary of what ran: {}",
                log_path.display(),
                report.rows,
                summary_path.display()
            );
            exit::FAILED
        }
    })
}
