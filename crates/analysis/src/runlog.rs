//! A run's `log.csv`, read back by column.

use std::collections::HashMap;
use std::path::Path;

/// Why a log could not be read: the same errors as the other CSV files gtt
/// reads, naming the file and line.
pub use gtt_sim::csvin::CsvError as RunLogError;

/// A run log by column: numbers (NaN where a cell is empty) and text.
#[derive(Debug, Clone, Default)]
pub struct RunLog {
    columns: HashMap<String, usize>,
    numbers: Vec<Vec<f64>>,
    text: Vec<Vec<String>>,
    rows: usize,
}

/// Columns kept as text.
const TEXT: [&str; 2] = ["watchdog_state", "guard"];

impl RunLog {
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, RunLogError> {
        let text = std::fs::read_to_string(path).map_err(|source| RunLogError::Io {
            file: path.to_owned(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses log text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Self, RunLogError> {
        let mut lines = text.lines();
        let header = lines.next().ok_or_else(|| RunLogError::Format {
            file: file.to_owned(),
            line: 1,
            message: "empty file: expected a gtt log header".into(),
        })?;
        let names: Vec<&str> = header.split(',').collect();
        if !names.contains(&"t_s") {
            return Err(RunLogError::Format {
                file: file.to_owned(),
                line: 1,
                message: "no `t_s` column: not a gtt log".into(),
            });
        }
        let mut log = RunLog {
            columns: names
                .iter()
                .enumerate()
                .map(|(i, n)| ((*n).to_owned(), i))
                .collect(),
            numbers: vec![Vec::new(); names.len()],
            text: vec![Vec::new(); names.len()],
            rows: 0,
        };
        for (k, line) in lines.enumerate() {
            if line.is_empty() {
                continue;
            }
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != names.len() {
                // A run killed mid-write can leave one partial last line.
                if k + 2 == text.lines().count() {
                    break;
                }
                return Err(RunLogError::Format {
                    file: file.to_owned(),
                    line: k + 2,
                    message: format!("{} cells, the header has {}", cells.len(), names.len()),
                });
            }
            for (i, c) in cells.iter().enumerate() {
                if TEXT.contains(&names[i]) {
                    log.text[i].push((*c).to_owned());
                } else {
                    log.numbers[i].push(c.parse().unwrap_or(f64::NAN));
                }
            }
            log.rows += 1;
        }
        Ok(log)
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// A numeric column, if the log has it.
    pub fn col(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .get(name)
            .map(|&i| self.numbers[i].as_slice())
            .filter(|c| c.len() == self.rows)
    }

    /// A text column, if the log has it.
    pub fn text(&self, name: &str) -> Option<&[String]> {
        self.columns
            .get(name)
            .map(|&i| self.text[i].as_slice())
            .filter(|c| c.len() == self.rows)
    }

    /// Whether a numeric column has at least one value.
    pub fn has_values(&self, name: &str) -> bool {
        self.col(name)
            .is_some_and(|c| c.iter().any(|v| v.is_finite()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_numbers_text_and_empty_cells() {
        let log = RunLog::parse(
            "t_s,y1_m,guard\n0,1.5,none\n0.1,,target-outruns\n",
            Path::new("x.csv"),
        )
        .unwrap();
        assert_eq!(log.len(), 2);
        assert!((log.col("y1_m").unwrap()[0] - 1.5).abs() < 1e-12);
        assert!(log.col("y1_m").unwrap()[1].is_nan());
        assert_eq!(log.text("guard").unwrap()[1], "target-outruns");
        assert!(log.col("nope").is_none());
        let err = RunLog::parse("a,b\n1,2\n", Path::new("x.csv"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("x.csv:1") && err.contains("t_s"), "{err}");
        let err = RunLog::parse("t_s,a\n1,2\n3\n4,5\n", Path::new("x.csv"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("x.csv:3"), "{err}");
        // A partial last line (an interrupted run) is dropped, not an error.
        assert_eq!(
            RunLog::parse("t_s,a\n1,2\n3", Path::new("x.csv"))
                .unwrap()
                .len(),
            1
        );
    }
}
