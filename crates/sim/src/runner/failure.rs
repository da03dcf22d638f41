//! How a run can fail to start, and how it ends.

use crate::aircraft::plant::PlantError;
use crate::world::target::TargetError;
use gtt_guidance::GuidanceError;

/// Why a run could not start.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The law's parameters are invalid.
    #[error("guidance: {0}")]
    Law(#[from] GuidanceError),
    /// The target could not be built.
    #[error(transparent)]
    Target(#[from] TargetError),
    /// A latency trace could not be read.
    #[error("link.latency_csv: {0}")]
    LatencyTrace(#[from] crate::csvin::CsvError),
    /// The command file could not be written at the start.
    #[error("writing the commands: {0}")]
    Commands(String),
    /// A rate does not fit the plant's step.
    #[error("{field} = {rate_hz} Hz: {message}")]
    Rate {
        /// The field (`log_rate_hz`, `metrics.rate_hz`, or the adaptor's
        /// `onboard.rate_hz`).
        field: &'static str,
        /// Its value.
        rate_hz: f64,
        /// What is allowed.
        message: String,
    },
}

/// How a run ended.
#[derive(Debug)]
pub enum Stop {
    /// It reached its duration.
    Completed,
    /// The interrupt flag was raised.
    Interrupted {
        /// Simulation time when it stopped, s.
        t_s: f64,
    },
    /// The plant failed, the log could not be written, or a law that is
    /// not built in failed.
    Failed {
        /// Simulation time when it stopped, s.
        t_s: f64,
        /// What failed.
        error: RunFailure,
    },
}

impl Stop {
    /// Whether the run was complete, and if not, why it stopped (the
    /// summary's `complete` and `stop_reason`).
    pub fn verdict(&self) -> (bool, Option<String>) {
        match self {
            Stop::Completed => (true, None),
            Stop::Interrupted { t_s } => (false, Some(format!("interrupted at t = {t_s:.2} s"))),
            Stop::Failed { t_s, error } => {
                (false, Some(format!("failed at t = {t_s:.2} s: {error}")))
            }
        }
    }
}

/// A failure during a run.
#[derive(Debug, thiserror::Error)]
pub enum RunFailure {
    /// The plant diverged or crashed.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// The log could not be written.
    #[error("writing the log: {0}")]
    Log(#[from] std::io::Error),
    /// The plant's state left what an aircraft can do.
    #[error("{0}")]
    Envelope(String),
    /// A law that is not built in failed, or commanded what cannot be
    /// flown.
    #[error(transparent)]
    Law(#[from] super::law::LawFailure),
}
