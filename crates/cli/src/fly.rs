//! `gtt fly`: one flight, its log and its summary.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, bail};
use gtt_jsbsim::plant::JsbsimPlant;
use gtt_sim::log::CsvLog;
use gtt_sim::plant::{Plant, build_kinematic};
use gtt_sim::runner::{self, RunOptions, Stop};
use gtt_sim::scenario::{self, PlantKind};
use gtt_sim::wind::WindField;

use crate::exit;

pub struct FlyArgs {
    pub script: PathBuf,
    pub plant: Option<PlantKind>,
    pub out: Option<PathBuf>,
    pub seed: Option<u64>,
    pub force: bool,
    pub duration: Option<f64>,
}

/// Files `fly` writes; `--force` replaces exactly these.
const OUTPUTS: [&str; 15] = [
    "log.csv",
    "summary.json",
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
    let kind = args.plant.unwrap_or(s.plant);
    if kind != PlantKind::Jsbsim && s.wind.turbulence.is_some() {
        eprintln!(
            "note: wind.turbulence applies to the jsbsim plant only; the {} plant ignores it",
            kind.as_str()
        );
    }
    let mut plant: Box<dyn Plant> = match kind {
        PlantKind::Jsbsim => {
            let wind_at_0 = WindField::new(&s.wind).at(0.0);
            let root = gtt_jsbsim::env::default_project_dir();
            Box::new(JsbsimPlant::new(&s, &root, wind_at_0).with_context(|| {
                format!(
                    "starting the jsbsim plant ({} in {})",
                    s.aircraft.model,
                    root.join("aircraft").display()
                )
            })?)
        }
        k => build_kinematic(k, &s)?,
    };
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from("runs").join(s.display_name()));
    prepare_out_dir(&out, args.force)?;
    let log_path = out.join("log.csv");
    let file =
        File::create(&log_path).with_context(|| format!("creating {}", log_path.display()))?;
    let mut log = CsvLog::new(BufWriter::with_capacity(1 << 16, file))
        .with_context(|| format!("writing {}", log_path.display()))?;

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
    let report = runner::run(
        &s,
        plant.as_mut(),
        &mut log,
        RunOptions {
            interrupt: Some(&interrupt),
            progress: Some(&mut on_tick),
        },
    )
    .with_context(|| format!("setting up {}", args.script.display()))?;
    bar.finish();

    let summary_path = out.join("summary.json");
    let json = serde_json::to_string_pretty(&report.summary)?;
    let mut f = File::create(&summary_path)
        .with_context(|| format!("creating {}", summary_path.display()))?;
    f.write_all(json.as_bytes())?;
    f.write_all(b"\n")?;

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
