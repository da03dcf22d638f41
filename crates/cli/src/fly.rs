//! `gtt fly`: one flight, its log and its summary.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, bail};
use gtt_sim::log::CsvLog;
use gtt_sim::plant::build_kinematic;
use gtt_sim::runner::{self, RunOptions, Stop};
use gtt_sim::scenario::{self, PlantKind};

use crate::exit;

pub struct FlyArgs {
    pub script: PathBuf,
    pub plant: Option<PlantKind>,
    pub out: Option<PathBuf>,
    pub seed: Option<u64>,
    pub force: bool,
}

/// Files `fly` writes; `--force` replaces exactly these.
const OUTPUTS: [&str; 2] = ["log.csv", "summary.json"];

fn prepare_out_dir(dir: &Path, force: bool) -> Result<()> {
    if dir.exists() {
        let non_empty = std::fs::read_dir(dir)
            .with_context(|| format!("reading output folder {}", dir.display()))?
            .next()
            .is_some();
        if non_empty && !force {
            bail!(
                "output folder {} is not empty; pass --force to overwrite its {} or choose another --out",
                dir.display(),
                OUTPUTS.join(" and ")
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
    let kind = args.plant.unwrap_or(s.plant);
    let mut plant = match kind {
        PlantKind::Jsbsim => bail!(
            "--plant jsbsim: the 6-DOF JSBSim plant is not part of this build yet; \
             use --plant kinematic or --plant ideal"
        ),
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
    let report = runner::run(
        &s,
        plant.as_mut(),
        &mut log,
        RunOptions {
            interrupt: Some(&interrupt),
            progress: None,
        },
    )
    .with_context(|| format!("setting up {}", args.script.display()))?;

    let summary_path = out.join("summary.json");
    let json = serde_json::to_string_pretty(&report.summary)?;
    let mut f = File::create(&summary_path)
        .with_context(|| format!("creating {}", summary_path.display()))?;
    f.write_all(json.as_bytes())?;
    f.write_all(b"\n")?;

    print!("{}", crate::report::table(&report.summary));
    Ok(match report.stop {
        Stop::Completed => {
            println!(
                "wrote {} ({} rows) and {}",
                log_path.display(),
                report.rows,
                summary_path.display()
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
