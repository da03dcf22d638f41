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

/// Checks that the log at `path` can be drawn: at least one row, and its
/// times finite and increasing (a log gtt wrote always is; an edited,
/// truncated or concatenated one may not be, and would draw an empty or
/// scrambled figure). Returns the number of rows; an error names the file
/// and the line.
pub fn check_drawable(path: &Path) -> Result<usize, RunLogError> {
    let mut rows = 0;
    let mut last: Option<f64> = None;
    for row in read_rows(path)? {
        let t = row?.t_s;
        rows += 1;
        // A log has no comment or blank lines: row k is on line k + 1.
        let line = rows + 1;
        let bad = |message: String| RunLogError::Format {
            file: path.to_owned(),
            line,
            message,
        };
        if !t.is_finite() {
            return Err(bad(format!("column `t_s`: {t} is not a finite time")));
        }
        if let Some(prev) = last
            && t <= prev
        {
            return Err(bad(format!(
                "column `t_s`: {t} does not increase (previous row {prev}): not one run's log in \
                 time order"
            )));
        }
        last = Some(t);
    }
    if rows == 0 {
        return Err(RunLogError::Format {
            file: path.to_owned(),
            line: 1,
            message: "no rows after the header: nothing to draw".into(),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gtt_sim::records::log::{CsvLog, LogSink};

    /// A log of rows at times `ts`, in a file named `name`.
    fn log_at(name: &str, ts: &[f64]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("gtt-runlog-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        let mut log = CsvLog::new(std::fs::File::create(&path).unwrap()).unwrap();
        for &t_s in ts {
            log.record(&LogRow {
                t_s,
                ..LogRow::default()
            })
            .unwrap();
        }
        log.flush().unwrap();
        path
    }

    #[test]
    fn a_drawable_log_has_rows_in_time_order() {
        assert_eq!(
            check_drawable(&log_at("ok.csv", &[0.0, 0.1, 0.2])).unwrap(),
            3
        );
        let e = check_drawable(&log_at("back.csv", &[0.2, 0.1, 0.0]))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("back.csv:3:") && e.contains("does not increase"),
            "{e}"
        );
        // A header alone (the header goes with the first row: write it by hand).
        let path = log_at("empty.csv", &[]);
        let header = gtt_sim::records::log::columns().join(",");
        std::fs::write(&path, format!("{header}\n")).unwrap();
        let e = check_drawable(&path).unwrap_err().to_string();
        assert!(e.contains("empty.csv:1:") && e.contains("no rows"), "{e}");
    }
}
