//! A small reader for the numeric CSV files a script may reference (target
//! tracks, latency traces): a header row naming columns, then numbers.
//! Blank lines and lines starting with `#` are skipped.

use std::path::{Path, PathBuf};

/// A numeric table read from CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericTable {
    /// Column names, in the order of `wanted`.
    pub columns: Vec<String>,
    /// Rows of values in the order of `columns` (NaN where an optional
    /// column is absent), each with its 1-based file line.
    pub rows: Vec<(usize, Vec<f64>)>,
}

/// Why a CSV file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum CsvError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file's content is malformed.
    #[error("{}:{line}: {message}", file.display())]
    Format {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong and what is expected.
        message: String,
    },
}

/// Reads `path`, keeping the `required` columns (an error if one is
/// missing) and the `optional` ones (NaN if absent), in that order.
pub fn read_numeric(
    path: &Path,
    required: &[&str],
    optional: &[&str],
) -> Result<NumericTable, CsvError> {
    let text = std::fs::read_to_string(path).map_err(|source| CsvError::Io {
        file: path.to_owned(),
        source,
    })?;
    let fmt = |line: usize, message: String| CsvError::Format {
        file: path.to_owned(),
        line,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines
        .next()
        .ok_or_else(|| fmt(1, "the file is empty: expected a header row".into()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut index = Vec::new();
    for want in required {
        let i = names.iter().position(|n| n == want).ok_or_else(|| {
            fmt(
                header_line,
                format!("missing column `{want}` (header has: {})", names.join(", ")),
            )
        })?;
        index.push(Some(i));
    }
    for want in optional {
        index.push(names.iter().position(|n| n == want));
    }
    let mut rows = Vec::new();
    for (line, l) in lines {
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(fmt(
                line,
                format!("expected {} cells, found {}", names.len(), cells.len()),
            ));
        }
        let mut values = Vec::with_capacity(index.len());
        for (k, idx) in index.iter().enumerate() {
            let col = required
                .iter()
                .chain(optional)
                .nth(k)
                .copied()
                .unwrap_or("?");
            let v = match idx {
                Some(i) => cells[*i]
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        fmt(
                            line,
                            format!("column `{col}`: {:?} is not a finite number", cells[*i]),
                        )
                    })?,
                None => f64::NAN,
            };
            values.push(v);
        }
        rows.push((line, values));
    }
    if rows.is_empty() {
        return Err(fmt(header_line, "no data rows after the header".into()));
    }
    Ok(NumericTable {
        columns: required
            .iter()
            .chain(optional)
            .map(|s| (*s).to_owned())
            .collect(),
        rows,
    })
}
