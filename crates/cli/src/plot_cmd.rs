//! `gtt plot RUN_DIR`: the figures and the KML of a run, from its files.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gtt_sim::records::summary::Summary;

use crate::exit;

/// Draws the figures and the KML of the run in `dir` (its `log.csv` and
/// `summary.json`); returns the files written.
pub fn draw(dir: &Path) -> Result<Vec<PathBuf>> {
    let log = dir.join("log.csv");
    // The log first: a folder without a run is named by its missing log.
    gtt_sim::records::log::read_rows(&log)?;
    let summary = Summary::read(&dir.join("summary.json"))?;
    let mut files = gtt_analysis::plots::write_all(&log, &summary, dir)?;
    let kml = dir.join("tracks.kml");
    gtt_analysis::kml::write(&log, &summary, &kml)
        .with_context(|| format!("writing {}", kml.display()))?;
    files.push(kml);
    files.push(write_report(dir)?);
    Ok(files)
}

/// Writes the run's self-contained `report.html` (its figures inline, if
/// drawn); returns its path.
pub fn write_report(dir: &Path) -> Result<PathBuf> {
    let summary = Summary::read(&dir.join("summary.json"))?;
    let path = dir.join("report.html");
    let html = gtt_lab::html::run_report(dir, &summary);
    gtt_sim::files::write_atomic(&path, html.as_bytes())?;
    Ok(path)
}

// The arguments of `gtt plot` (no doc comment: the subcommand's is its help).
#[derive(clap::Args)]
pub struct PlotArgs {
    /// A folder written by `gtt fly`.
    run_dir: PathBuf,
}

pub fn run(a: PlotArgs) -> u8 {
    let dir = a.run_dir.as_path();
    // A log that is there but cannot be drawn (no rows, time out of order)
    // is bad input, named by its line; one that cannot be read is left to
    // `draw`, which says so.
    if let Err(e @ gtt_analysis::runlog::RunLogError::Format { .. }) =
        gtt_analysis::runlog::check_drawable(&dir.join("log.csv"))
    {
        return exit::error(e, exit::USAGE);
    }
    match draw(dir) {
        Ok(files) => {
            outln!("wrote {} files in {}", files.len(), dir.display());
            exit::OK
        }
        Err(e) => exit::error(e, exit::FAILED),
    }
}
