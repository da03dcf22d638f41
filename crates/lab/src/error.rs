//! The library's error: what failed, each layer of context on top of the
//! cause (so `{:#}` through `anyhow`, or a walk of [`std::error::Error::source`],
//! reads "reading suite x.toml: No such file or directory").

use std::fmt::Display;

/// What went wrong in an experiment.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// What was being done when `source` happened.
    #[error("{context}")]
    Context {
        /// What was being done.
        context: String,
        /// What went wrong.
        #[source]
        source: Box<Error>,
    },
    /// A message of the library's own (an input refused, a run missing).
    #[error("{0}")]
    Message(String),
    /// A file could not be read, written or listed.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// An output (a file, a folder) could not be made or written: what was
    /// being done, the path and the system's reason, said once (the reason
    /// is part of the message, not a second cause).
    #[error("{doing} {}: {reason}", path.display())]
    Output {
        /// What was being done: `writing`, `creating`.
        doing: &'static str,
        /// The file or folder.
        path: std::path::PathBuf,
        /// The system's reason.
        reason: std::io::Error,
    },
    /// JSON could not be read or written.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A CSV table could not be written.
    #[error(transparent)]
    Csv(#[from] csv::Error),
    /// The history database failed.
    #[error(transparent)]
    Sqlite(#[from] rusqlite::Error),
    /// A TOML document could not be parsed.
    #[error(transparent)]
    Toml(#[from] toml_edit::TomlError),
    /// A number could not be read.
    #[error(transparent)]
    ParseInt(#[from] std::num::ParseIntError),
    /// Text was not UTF-8.
    #[error(transparent)]
    Utf8(#[from] std::string::FromUtf8Error),
    /// A script, suite, sweep or tune file was refused (located in it).
    #[error(transparent)]
    Load(#[from] gtt_sim::scenario::LoadError),
    /// A summary path was malformed.
    #[error(transparent)]
    FieldPath(#[from] gtt_sim::field_path::FieldPathError),
    /// A script field could not be set.
    #[error(transparent)]
    Edit(#[from] gtt_sim::field_path::EditError),
    /// A file could not be written in place.
    #[error(transparent)]
    Write(#[from] gtt_sim::files::WriteError),
    /// A run's summary could not be read.
    #[error(transparent)]
    Summary(#[from] gtt_sim::records::summary::SummaryError),
    /// A run's log could not be read.
    #[error(transparent)]
    RunLog(#[from] gtt_analysis::runlog::RunLogError),
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] gtt_analysis::plots::PlotError),
    /// Runs could not be compared.
    #[error(transparent)]
    Compare(#[from] gtt_analysis::compare::CompareError),
    /// A golden profile could not be read, written or checked.
    #[error(transparent)]
    Golden(#[from] gtt_analysis::golden::GoldenError),
}

/// A result with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An error of the library's own, with `message`.
    pub fn msg(message: impl Display) -> Self {
        Self::Message(message.to_string())
    }

    /// The error and its causes on one line, `context: cause: cause`.
    pub fn chain(&self) -> String {
        gtt_sim::located::chain(self)
    }

    /// Whether a run or a write failed (exit 1), rather than an input being
    /// refused (exit 2): the innermost cause decides.
    pub fn is_failure(&self) -> bool {
        match self {
            Error::Context { source, .. } => source.is_failure(),
            Error::Output { .. }
            | Error::Write(_)
            | Error::Csv(_)
            | Error::Plot(_)
            | Error::Sqlite(_) => true,
            _ => false,
        }
    }

    /// This error with `context` on top.
    pub fn context(self, context: impl Display) -> Self {
        Self::Context {
            context: context.to_string(),
            source: Box::new(self),
        }
    }
}

/// Context for a failure, as it is added where it happens.
pub trait Context<T> {
    /// The error with `context` on top.
    fn context<C: Display>(self, context: C) -> Result<T>;
    /// The error with the context `f` makes on top (made only on failure).
    fn with_context<C: Display, F: FnOnce() -> C>(self, f: F) -> Result<T>;
}

impl<T, E: Into<Error>> Context<T> for std::result::Result<T, E> {
    fn context<C: Display>(self, context: C) -> Result<T> {
        self.map_err(|e| e.into().context(context))
    }
    fn with_context<C: Display, F: FnOnce() -> C>(self, f: F) -> Result<T> {
        self.map_err(|e| e.into().context(f()))
    }
}

impl<T> Context<T> for Option<T> {
    fn context<C: Display>(self, context: C) -> Result<T> {
        self.ok_or_else(|| Error::msg(context))
    }
    fn with_context<C: Display, F: FnOnce() -> C>(self, f: F) -> Result<T> {
        self.ok_or_else(|| Error::msg(f()))
    }
}

/// The error of a failed `doing` (`writing`, `creating`) of `path`, for
/// `map_err`.
pub fn output(doing: &'static str, path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Error {
    let path = path.to_owned();
    move |reason| Error::Output {
        doing,
        path,
        reason,
    }
}

/// Returns early with an [`Error::Message`] formatted from the arguments.
macro_rules! bail {
    ($($t:tt)*) => {
        return Err($crate::error::Error::msg(format!($($t)*)))
    };
}
pub(crate) use bail;

#[cfg(test)]
mod tests {
    use super::*;

    /// The chain reads as anyhow's `{:#}` did: each context, then the cause.
    #[test]
    fn context_is_layered_over_the_cause() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        let e = Err::<(), _>(io)
            .context("reading x")
            .context("loading y")
            .unwrap_err();
        assert_eq!(e.to_string(), "loading y");
        let mut chain = vec![e.to_string()];
        let mut cur: &dyn std::error::Error = &e;
        while let Some(s) = cur.source() {
            chain.push(s.to_string());
            cur = s;
        }
        assert_eq!(chain, ["loading y", "reading x", "gone"]);
        assert_eq!(e.chain(), "loading y: reading x: gone");
        let none: Option<u8> = None;
        assert_eq!(
            none.context("no value").unwrap_err().to_string(),
            "no value"
        );
    }
}
