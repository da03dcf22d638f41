//! A flight's files in its run folder, written one way for every caller
//! (`gtt fly` in crates/cli/src/fly.rs, `gtt.fly` in crates/py/src/flight.rs),
//! so a file added to a run is added once and both callers' folders stay
//! byte for byte the same.
//!
//! A flight writes in two steps. [`stream`] flies it with `log.csv` and
//! `commands.csv` streamed row by row and finished under their final names
//! whatever happened (cut back to whole rows after a failed write), so a
//! failed or interrupted run keeps what it had logged. The caller then
//! completes the summary (a stop reason only it can name, such as the
//! signal) and [`write_outcome`] adds the plant's files, `surfaces.csv` and,
//! last, `summary.json`: a folder with a summary has everything else.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use gtt_sim::aircraft::plant::Plant;
use gtt_sim::files::{RowFile, WriteError, write_atomic};
use gtt_sim::records::envelope::{self, SurfaceEnvelope};
use gtt_sim::records::log::{CsvCommands, CsvLog};
use gtt_sim::runner::{self, FlownLaw, RunOptions, RunReport, SetupError};
use gtt_sim::scenario::Scenario;

use crate::rundir::RunDir;

/// The caller's hooks into a flight: how it is stopped, what it hears at
/// every event, and the law flown in place of the script's.
#[derive(Default)]
pub struct Hooks<'a> {
    /// Raised (by a signal, say) to stop the flight at its next event.
    pub interrupt: Option<&'a AtomicBool>,
    /// Called at every event with the simulation time.
    pub progress: Option<&'a mut dyn FnMut(f64)>,
    /// A law flown in place of the script's (see `RunOptions::law`).
    pub law: Option<Box<dyn FlownLaw + 'a>>,
}

/// A streamed file under its final name.
#[derive(Debug)]
pub struct Streamed {
    /// Where it is.
    pub path: PathBuf,
    /// `Some(n)` if a failed write cut it back to its last whole row: `n`
    /// rows after the header are kept, and a file with not even a whole
    /// header is removed (`n` = 0).
    pub cut: Option<usize>,
}

/// What [`stream`] left.
pub struct Flown {
    /// The runner's report, or why the flight could not be set up.
    pub report: Result<RunReport, SetupError>,
    /// `log.csv`.
    pub log: Streamed,
    /// `commands.csv`.
    pub commands: Streamed,
}

impl Flown {
    /// Whole rows in the log: the runner's count, or what a cut left.
    pub fn rows(&self) -> usize {
        match (&self.report, self.log.cut) {
            (_, Some(whole)) => whole,
            (Ok(r), None) => r.rows,
            (Err(_), None) => 0,
        }
    }
}

/// Flies `s` on `plant` with `log.csv` and `commands.csv` streamed into
/// `dir` (see the module docs). Fails only when a file cannot be made or
/// finished; a write that fails during the flight shows as a cut file.
pub fn stream(
    dir: &RunDir,
    s: &Scenario,
    plant: &mut dyn Plant,
    hooks: Hooks<'_>,
) -> Result<Flown, WriteError> {
    let mut log_file = RowFile::create(&dir.join("log.csv"))?;
    let mut commands_file = RowFile::create(&dir.join("commands.csv"))?;
    let mut log = CsvLog::new(&mut log_file).map_err(|e| WriteError {
        path: dir.join("log.csv"),
        reason: e,
    })?;
    let mut commands = CsvCommands::new(&mut commands_file);
    // Field by field: each hook is narrowed to the streamed files' lifetime.
    let options = RunOptions {
        interrupt: hooks.interrupt,
        progress: hooks.progress.map(|p| p as &mut dyn FnMut(f64)),
        commands: Some(&mut commands),
        law: hooks.law.map(|l| l as Box<dyn FlownLaw + '_>),
        ..RunOptions::default()
    };
    let report = runner::run(s, plant, &mut log, options);
    // The runner flushed both already; a failure here shows as a cut file.
    drop(log.into_inner());
    drop(commands.into_inner());
    Ok(Flown {
        report,
        log: finish(log_file)?,
        commands: finish(commands_file)?,
    })
}

/// Gives a streamed file its final name, cut to whole rows if a write
/// failed.
fn finish(file: RowFile) -> Result<Streamed, WriteError> {
    let (path, cut) = file.finish()?;
    if !cut {
        return Ok(Streamed { path, cut: None });
    }
    let bytes = std::fs::read(&path).map_err(|e| WriteError {
        path: path.clone(),
        reason: std::io::Error::new(e.kind(), format!("reading it back after the cut: {e}")),
    })?;
    if bytes.is_empty() {
        // Not even the header was whole: no file rather than an empty one.
        let _ = std::fs::remove_file(&path);
        return Ok(Streamed { path, cut: Some(0) });
    }
    let lines = bytes.iter().filter(|c| **c == b'\n').count();
    Ok(Streamed {
        path,
        cut: Some(lines.saturating_sub(1)),
    })
}

/// Writes what a flight adds after its streamed files: the plant's own
/// files, the surfaces' envelope (none for a plant without surfaces) and,
/// last, `summary.json` holding `summary_json`.
pub fn write_outcome(
    dir: &RunDir,
    plant: &dyn Plant,
    surfaces: &SurfaceEnvelope,
    summary_json: &str,
) -> Result<(), WriteError> {
    let envelope = surfaces
        .to_csv()
        .map(|text| (envelope::FILE, text.into_bytes()));
    plant
        .files()
        .into_iter()
        .chain(envelope)
        .try_for_each(|(name, bytes)| write_atomic(&dir.join(name), &bytes))?;
    write_atomic(&summary_path(dir.path()), summary_json.as_bytes())
}

/// Where a run folder's summary is.
pub fn summary_path(dir: &Path) -> PathBuf {
    dir.join("summary.json")
}
