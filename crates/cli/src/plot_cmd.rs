//! `gtt plot RUN_DIR`: the figures and the KML of a run, from its files.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gtt_analysis::RunLog;
use gtt_sim::summary::Frame;

use crate::exit;

/// Draws the figures and the KML of the run in `dir` (its `log.csv` and
/// `summary.json`); returns the files written.
pub fn draw(dir: &Path) -> Result<Vec<PathBuf>> {
    let log = RunLog::read(&dir.join("log.csv"))?;
    let summary_path = dir.join("summary.json");
    let text = std::fs::read_to_string(&summary_path)
        .with_context(|| format!("reading {}", summary_path.display()))?;
    let summary: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not JSON", summary_path.display()))?;
    let frame: Frame = serde_json::from_value(summary["frame"].clone()).with_context(|| {
        format!(
            "{}: field `frame` missing or malformed (written by gtt fly)",
            summary_path.display()
        )
    })?;
    let name = summary["scenario"].as_str().unwrap_or("run").to_owned();
    let mut files = gtt_analysis::plots::write_all(&log, &frame, &name, dir)?;
    let kml = dir.join("tracks.kml");
    gtt_analysis::kml::write(&log, &frame, &name, &kml)
        .with_context(|| format!("writing {}", kml.display()))?;
    files.push(kml);
    Ok(files)
}

pub fn run(dir: &Path) -> u8 {
    match draw(dir) {
        Ok(files) => {
            outln!("wrote {} files in {}", files.len(), dir.display());
            exit::OK
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            exit::FAILED
        }
    }
}
