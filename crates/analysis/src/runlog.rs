//! A run's `log.csv` read back as typed rows ([`gtt_sim::records::log::LogRow`]),
//! and the run folder's other file, `summary.json`.

use std::path::Path;

use gtt_sim::records::log::{LogRow, read_rows};

/// Why a log could not be read: the same errors as the other CSV files gtt
/// reads, naming the file and line.
pub use gtt_sim::csvin::CsvError as RunLogError;

/// A run log, every row in memory (for comparisons of a few runs; figures
/// and maps stream the file instead).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunLog {
    rows: Vec<LogRow>,
}

impl RunLog {
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, RunLogError> {
        Ok(Self {
            rows: read_rows(path)?.collect::<Result<_, _>>()?,
        })
    }

    /// A log of these rows.
    pub fn from_rows(rows: Vec<LogRow>) -> Self {
        Self { rows }
    }

    /// The rows.
    pub fn rows(&self) -> &[LogRow] {
        &self.rows
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The (t, value) points of a column, where it has a value.
    pub fn series(&self, value: impl Fn(&LogRow) -> Option<f64>) -> Vec<(f64, f64)> {
        self.rows
            .iter()
            .filter_map(|r| value(r).filter(|v| v.is_finite()).map(|v| (r.t_s, v)))
            .collect()
    }
}
