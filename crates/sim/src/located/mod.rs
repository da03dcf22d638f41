//! TOML files read with every problem located: the file, line, column,
//! the dotted field path and what is allowed. Scripts, model adaptors,
//! fidelity suites and tolerance files are all read through
//! [`parse_located`]; checks after parsing collect [`Issues`] and
//! [`locate_issues`] places them.

mod exact;
mod fields;
mod issues;
mod locator;
pub mod suggest;

use std::fmt;
use std::path::{Path, PathBuf};

pub use exact::{exactly, exactly_map, exactly_opt, table, table_opt};
pub use fields::fields_of;
pub use issues::{End, Issues};
use locator::Locator;
pub use suggest::{Quote, did_you_mean};

/// One problem in a script, at a place in it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScriptError {
    /// The script.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// Dotted field path (`target.leg[1].speed_mps`), or `""` for the file
    /// as a whole.
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for ScriptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: ", self.file.display(), self.line, self.column)?;
        if !self.field.is_empty() {
            write!(f, "field `{}`: ", self.field)?;
        }
        f.write_str(&self.message)
    }
}

/// Why a script could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("cannot read script {}: {source}", file.display())]
    Io {
        /// The script.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file was read but is not a valid script.
    #[error("{} has {} error{}:\n{}", file.display(), errors.len(),
        if errors.len() == 1 { "" } else { "s" },
        errors.iter().map(|e| format!("  {e}")).collect::<Vec<_>>().join("\n"))]
    Invalid {
        /// The script.
        file: PathBuf,
        /// Every problem found, in file order.
        errors: Vec<ScriptError>,
    },
}

impl LoadError {
    /// The individual problems (empty for an I/O error).
    pub fn errors(&self) -> &[ScriptError] {
        match self {
            LoadError::Io { .. } => &[],
            LoadError::Invalid { errors, .. } => errors,
        }
    }
}

/// Deserializes TOML text into any serde type, every error located: file,
/// line, column and the dotted field path. For scripts and for the other
/// TOML files gtt reads (fidelity suites, tolerance files, adaptors).
pub fn parse_located<T: serde::de::DeserializeOwned>(
    text: &str,
    file: &Path,
) -> Result<T, LoadError> {
    let locator = Locator::new(text);
    toml::from_str(text).map_err(|e| {
        let mut offset = e.span().map_or(0, |s| s.start);
        let mut message = e.message().trim().to_owned();
        // A field missing from the file's top level has an empty span at
        // the file's start (or the whole file): the first key there is no
        // enclosing table.
        let whole_file = message.starts_with("missing field")
            && e.span()
                .is_some_and(|s| s.start == 0 && (s.end == 0 || s.end >= text.trim_end().len()));
        let mut field = if whole_file {
            String::new()
        } else {
            locator.path_at(offset).unwrap_or_default()
        };
        let join = |field: &str, name: &str| {
            if field.is_empty() {
                name.to_owned()
            } else {
                format!("{field}.{name}")
            }
        };
        // TOML's own "duplicate key" names no key, and the document does
        // not parse, so the locator knows no path: read the key at the
        // error's span and the table header above it.
        if message == "duplicate key"
            && let Some(span) = e.span()
        {
            let key = text.get(span.clone()).unwrap_or_default().trim();
            let table = text[..span.start]
                .lines()
                .rev()
                .map(str::trim)
                .find(|l| l.starts_with('['))
                .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_owned());
            field = match table {
                Some(t) if !t.is_empty() => join(&t, key),
                _ => key.to_owned(),
            };
            message = format!("duplicate key `{key}`: a key may be given once in its table");
        }
        // A custom deserializer reports a nested field as "at `a.b`: …"
        // (its span is the enclosing table's).
        if let Some((inner, rest)) = message
            .strip_prefix("at `")
            .and_then(|r| r.split_once("`: "))
        {
            field = join(&field, inner);
            message = rest.to_owned();
            if let Some(span) = locator.span_of(&field) {
                offset = span.start;
            }
        }
        // "missing field `x`" points at the enclosing table, and so may
        // "unknown field `x`" from a buffered table: name the field itself.
        for prefix in ["missing field `", "unknown field `"] {
            if let Some(name) = message
                .strip_prefix(prefix)
                .and_then(|r| r.split('`').next())
                && !field.ends_with(name)
            {
                field = join(&field, name);
                if prefix.starts_with("unknown")
                    && let Some(span) = locator.span_of(&field)
                {
                    offset = span.start;
                }
            }
        }
        let (line, column) = locator.line_col(offset);
        LoadError::Invalid {
            file: file.to_owned(),
            errors: vec![ScriptError {
                file: file.to_owned(),
                line,
                column,
                field,
                message,
            }],
        }
    })
}

/// An error and its causes as one line, `what: why: cause`, each cause
/// said once: many errors already print their cause in their own message
/// (`cannot read x.toml: No such file or directory`) and also give it as
/// their `source()`, which a plain walk of the chain (anyhow's `{:#}`)
/// would print a second time.
pub fn chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut cur = e.source();
    while let Some(s) = cur {
        let said = s.to_string();
        if !text.contains(&said) {
            text.push_str(": ");
            text.push_str(&said);
        }
        cur = s.source();
    }
    text
}

/// The dotted path of the first field of `text` (TOML) whose value is the
/// string `value`: where a file gave a name that turned out wrong later
/// (a JSBSim property an adaptor names, refused when the model loads).
pub fn field_with_value(text: &str, value: &str) -> Option<String> {
    fn find(t: &toml::Table, prefix: &str, value: &str) -> Option<String> {
        t.iter().find_map(|(k, v)| {
            let path = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::String(s) if s == value => Some(path),
                toml::Value::Table(t) => find(t, &path, value),
                _ => None,
            }
        })
    }
    find(&toml::from_str(text).ok()?, "", value)
}

/// A located error for one field of a file already read (for checks made
/// after loading, such as a log rate against the plant's step): reads the
/// file again to find the field.
pub fn locate_field(file: &Path, field: &str, message: impl Into<String>) -> LoadError {
    let text = std::fs::read_to_string(file).unwrap_or_default();
    locate_issues(&text, file, vec![(field.to_owned(), message.into())])
}

/// Locates validation issues (field path, message) in `text`.
pub fn locate_issues(text: &str, file: &Path, issues: Vec<(String, String)>) -> LoadError {
    let locator = Locator::new(text);
    let mut errors: Vec<ScriptError> = issues
        .into_iter()
        .map(|(field, message)| {
            let offset = locator.span_of(&field).map_or(0, |s| s.start);
            let (line, column) = locator.line_col(offset);
            ScriptError {
                file: file.to_owned(),
                line,
                column,
                field,
                message,
            }
        })
        .collect();
    errors.sort_by_key(|e| (e.line, e.column));
    LoadError::Invalid {
        file: file.to_owned(),
        errors,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cause_its_error_already_says_is_said_once() {
        let e = LoadError::Io {
            file: PathBuf::from("x.toml"),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "gone (os error 2)"),
        };
        // A plain walk of the chain says the OS error twice.
        let walked = format!("{:#}", anyhow_like(&e));
        assert_eq!(walked.matches("os error 2").count(), 2, "{walked}");
        let said = chain(&e);
        assert_eq!(said, "cannot read script x.toml: gone (os error 2)");
    }

    /// What anyhow's `{:#}` prints: each error of the chain after `: `.
    fn anyhow_like(e: &(dyn std::error::Error + 'static)) -> String {
        let mut text = e.to_string();
        let mut cur = e.source();
        while let Some(s) = cur {
            text.push_str(&format!(": {s}"));
            cur = s.source();
        }
        text
    }
}
