//! Why a figure could not be drawn.

use std::path::PathBuf;

use crate::runlog::RunLogError;

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// No usable font.
    #[error("no font for plot text: {0}")]
    Font(String),
    /// The log could not be read.
    #[error(transparent)]
    Log(#[from] RunLogError),
    /// The surfaces' envelope (`surfaces.csv`) could not be read.
    #[error(transparent)]
    Envelope(#[from] gtt_sim::records::envelope::EnvelopeError),
    /// Drawing or writing a file failed.
    #[error("drawing {}: {message}", file.display())]
    Draw {
        /// The figure file.
        file: PathBuf,
        /// What failed.
        message: String,
    },
}
