//! The numeric CSV files a script may reference (target tracks, latency
//! traces), read with the `csv` crate: a header row naming columns, then
//! numbers. Blank lines and lines starting with `#` are skipped.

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

impl CsvError {
    /// A `csv` crate error of `file` as a located error (the `csv` crate's
    /// own line count, right for files without comments or blank lines).
    pub fn from_csv(file: &Path, e: &csv::Error) -> Self {
        Self::from_csv_at(file, e, |p| p.line() as usize)
    }

    /// As [`from_csv`](Self::from_csv), with the line found from the
    /// error's position by `line_of`.
    pub fn from_csv_at(
        file: &Path,
        e: &csv::Error,
        line_of: impl Fn(&csv::Position) -> usize,
    ) -> Self {
        let line = e.position().map_or(1, line_of);
        match e.kind() {
            csv::ErrorKind::Io(io) => CsvError::Io {
                file: file.to_owned(),
                source: std::io::Error::new(io.kind(), io.to_string()),
            },
            csv::ErrorKind::UnequalLengths {
                expected_len, len, ..
            } => CsvError::Format {
                file: file.to_owned(),
                line,
                message: format!("expected {expected_len} cells, found {len}"),
            },
            csv::ErrorKind::Deserialize { err, .. } => CsvError::Format {
                file: file.to_owned(),
                line,
                message: match err.field() {
                    Some(i) => format!("cell {}: {}", i + 1, err.kind()),
                    None => err.kind().to_string(),
                },
            },
            _ => CsvError::Format {
                file: file.to_owned(),
                line,
                message: e.to_string(),
            },
        }
    }
}

/// The range a CSV column's values must lie in, as the script field of the
/// same quantity has it: a trace's latency as `link.latency_s`, a track's
/// position as `target.north_m`. A value outside is a slip (milliseconds
/// written as seconds, a position in another frame), refused before it
/// flies with a meaning nobody wrote.
#[derive(Debug, Clone, Copy)]
pub struct ColumnRange {
    /// The column.
    pub column: &'static str,
    /// The smallest value allowed.
    pub min: f64,
    /// The largest value allowed.
    pub max: f64,
    /// The unit, as the column's name gives it.
    pub unit: &'static str,
    /// Why these limits (the script field they come from).
    pub why: &'static str,
}

/// Times in a CSV: from the start of the flight to the longest flight a
/// script may ask for (`duration_s` in (0, 86400] s).
pub const TIME_S: ColumnRange = ColumnRange {
    column: "t_s",
    min: 0.0,
    max: 86_400.0,
    unit: "s",
    why: "the flight's time, as duration_s",
};

impl ColumnRange {
    /// `v`, read at `line` of `file`, if within the range; else the error
    /// naming the file, the line, the column and the range.
    pub fn check(&self, file: &Path, line: usize, v: f64) -> Result<f64, CsvError> {
        if (self.min..=self.max).contains(&v) {
            return Ok(v);
        }
        Err(CsvError::Format {
            file: file.to_owned(),
            line,
            message: format!(
                "column `{}`: {v} is outside [{}, {}] {} ({})",
                self.column, self.min, self.max, self.unit, self.why
            ),
        })
    }
}

/// A CSV reader of gtt's dialect: a header, commas, `#` comments, blank
/// lines skipped, cells trimmed.
pub fn reader<R: std::io::Read>(input: R) -> csv::Reader<R> {
    csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(input)
}

/// Reads `path`, keeping the `required` columns (an error if one is
/// missing) and the `optional` ones (NaN if absent), in that order.
pub fn read_numeric(
    path: &Path,
    required: &[&str],
    optional: &[&str],
) -> Result<NumericTable, CsvError> {
    let text = std::fs::read(path).map_err(|source| CsvError::Io {
        file: path.to_owned(),
        source,
    })?;
    let lines = Lines::of(&text);
    let line_of = |p: &csv::Position| lines.of_record(p);
    let fmt = |line: usize, message: String| CsvError::Format {
        file: path.to_owned(),
        line,
        message,
    };
    let mut rdr = reader(text.as_slice());
    let header = rdr
        .headers()
        .map_err(|e| CsvError::from_csv_at(path, &e, line_of))?
        .clone();
    let header_line = header.position().map_or(1, line_of);
    if header.is_empty() {
        return Err(fmt(1, "the file is empty: expected a header row".into()));
    }
    let index =
        column_index(&header, required, optional).map_err(|message| fmt(header_line, message))?;
    let wanted: Vec<&str> = required.iter().chain(optional).copied().collect();
    let mut rows = Vec::new();
    for record in rdr.records() {
        let record = record.map_err(|e| CsvError::from_csv_at(path, &e, line_of))?;
        let line = record.position().map_or(0, line_of);
        let values = row_values(&record, &wanted, &index).map_err(|message| fmt(line, message))?;
        rows.push((line, values));
    }
    if rows.is_empty() {
        return Err(fmt(header_line, "no data rows after the header".into()));
    }
    Ok(NumericTable {
        columns: wanted.iter().map(|s| (*s).to_owned()).collect(),
        rows,
    })
}

/// The file's line numbers (the `csv` crate's own line count skips
/// comment lines).
struct Lines<'a> {
    text: &'a [u8],
    /// The byte offsets of the newlines.
    newlines: Vec<usize>,
}

impl<'a> Lines<'a> {
    fn of(text: &'a [u8]) -> Self {
        let newlines = text
            .iter()
            .enumerate()
            .filter_map(|(i, b)| (*b == b'\n').then_some(i))
            .collect();
        Self { text, newlines }
    }

    /// The line of a byte offset.
    fn at(&self, byte: usize) -> usize {
        self.newlines.partition_point(|&i| i < byte) + 1
    }

    /// The line of a record: its position is where the reader started,
    /// before the blank and comment lines it skipped.
    fn of_record(&self, p: &csv::Position) -> usize {
        let mut b = usize::try_from(p.byte()).unwrap_or(usize::MAX);
        while let Some(c) = self.text.get(b) {
            match c {
                b'\n' | b'\r' | b' ' | b'\t' => b += 1,
                b'#' => {
                    b = self
                        .newlines
                        .iter()
                        .find(|&&i| i > b)
                        .map_or(self.text.len(), |i| i + 1)
                }
                _ => break,
            }
        }
        self.at(b)
    }
}

/// Where each wanted column is in the header: every `required` one (the
/// message if one is missing), then each `optional` one if present.
fn column_index(
    header: &csv::StringRecord,
    required: &[&str],
    optional: &[&str],
) -> Result<Vec<Option<usize>>, String> {
    let names: Vec<&str> = header.iter().collect();
    let mut index = Vec::new();
    for want in required {
        let i = names
            .iter()
            .position(|n| n == want)
            .ok_or_else(|| format!("missing column `{want}` (header has: {})", names.join(", ")))?;
        index.push(Some(i));
    }
    for want in optional {
        index.push(names.iter().position(|n| n == want));
    }
    let known = || required.iter().chain(optional).copied();
    // As a script's unknown field: a misspelt optional column (`legs` for
    // `leg`) would otherwise be skipped and its values never read, and a
    // column given twice would have one of its values ignored.
    for (i, n) in names.iter().enumerate() {
        if !known().any(|k| k == *n) {
            return Err(format!(
                "unknown column `{n}`{} (the columns: {})",
                crate::located::did_you_mean(n, known(), crate::located::Quote::Key),
                known().collect::<Vec<_>>().join(", ")
            ));
        }
        if names[..i].contains(n) {
            return Err(format!("column `{n}` is given twice"));
        }
    }
    Ok(index)
}

/// A record's wanted cells as numbers (NaN for an absent optional column),
/// or the message of the first that is not a finite number.
fn row_values(
    record: &csv::StringRecord,
    wanted: &[&str],
    index: &[Option<usize>],
) -> Result<Vec<f64>, String> {
    let mut values = Vec::with_capacity(index.len());
    for (col, idx) in wanted.iter().zip(index) {
        let v = match idx {
            Some(i) => {
                let cell = record.get(*i).unwrap_or_default();
                cell.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| format!("column `{col}`: {cell:?} is not a finite number"))?
            }
            None => f64::NAN,
        };
        values.push(v);
    }
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Result<NumericTable, CsvError> {
        let dir = std::env::temp_dir().join(format!("gtt-csvin-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(format!("t{}.csv", text.len()));
        std::fs::write(&p, text).unwrap();
        let t = read_numeric(&p, &["t_s", "x"], &["leg"]);
        let _ = std::fs::remove_file(&p);
        t
    }

    #[test]
    fn reads_columns_comments_and_lines() {
        let t = table("# a track\nt_s, x\n\n0, 1.5\n# note\n2,3\n").unwrap();
        assert_eq!(t.columns, ["t_s", "x", "leg"]);
        assert_eq!(t.rows.len(), 2);
        assert_eq!(t.rows[0].0, 4);
        assert_eq!(t.rows[1].0, 6);
        assert!((t.rows[1].1[1] - 3.0).abs() < 1e-12 && t.rows[1].1[2].is_nan());
    }

    #[test]
    fn errors_name_the_line_and_column() {
        let e = table("t_s,x\n0,1\n1,abc\n").unwrap_err().to_string();
        assert!(e.contains(":3:") && e.contains("column `x`"), "{e}");
        let e = table("t_s,x\n0,1\n1\n").unwrap_err().to_string();
        assert!(e.contains(":3:") && e.contains("expected 2 cells"), "{e}");
        let e = table("t_s,y\n0,1\n").unwrap_err().to_string();
        assert!(e.contains("missing column `x`"), "{e}");
        let e = table("t_s,x\n").unwrap_err().to_string();
        assert!(e.contains("no data rows"), "{e}");
        let e = table("t_s,x,legs\n0,1,0\n").unwrap_err().to_string();
        assert!(
            e.contains(":1:") && e.contains("did you mean `leg`?"),
            "{e}"
        );
        let e = table("t_s,x,x\n0,1,2\n").unwrap_err().to_string();
        assert!(e.contains(":1:") && e.contains("given twice"), "{e}");
    }
}
