//! One check's outcome, as every report of a suite shows it (Markdown,
//! HTML, JUnit, the history).

use std::time::Duration;

/// One check's outcome.
#[derive(Debug, Clone)]
pub struct CheckOutcome {
    /// The case (or agreement) it belongs to.
    pub case: String,
    /// What it checks.
    pub name: String,
    /// What went wrong, if anything: its kind (`bound`, `golden`, …) and
    /// message.
    pub failure: Option<Failure>,
    /// What it measured.
    pub detail: String,
    /// The wall time it took (a flight's, for the flight check).
    pub time: Duration,
}

impl CheckOutcome {
    /// Whether it passed.
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }

    /// What a report says of it: the failure's message, or what it
    /// measured.
    pub fn shown(&self) -> &str {
        self.failure.as_ref().map_or(&self.detail, |f| &f.message)
    }
}

/// A check that did not pass.
#[derive(Debug, Clone)]
pub struct Failure {
    /// `failure`: the check ran and its condition is not met; `error`: it
    /// could not be evaluated (a file missing or unreadable).
    pub error: bool,
    /// The kind of check, as JUnit's failure `type`.
    pub kind: &'static str,
    /// What went wrong.
    pub message: String,
}

impl Failure {
    /// A condition not met.
    pub fn failed(kind: &'static str, message: String) -> Option<Self> {
        Some(Self {
            error: false,
            kind,
            message,
        })
    }

    /// A check that could not be evaluated.
    pub fn error(kind: &'static str, message: String) -> Option<Self> {
        Some(Self {
            error: true,
            kind,
            message,
        })
    }
}

/// The cases of `checks`, each once, in their first check's order.
pub fn cases(checks: &[CheckOutcome]) -> Vec<&str> {
    let mut cases: Vec<&str> = Vec::new();
    for c in checks {
        if !cases.contains(&c.case.as_str()) {
            cases.push(&c.case);
        }
    }
    cases
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_check_shows_its_failure_or_its_measure() {
        let mut c = CheckOutcome {
            case: "a".into(),
            name: "x".into(),
            failure: None,
            detail: "1.0 in [0, 2]".into(),
            time: Duration::ZERO,
        };
        assert!(c.passed());
        assert_eq!(c.shown(), "1.0 in [0, 2]");
        c.failure = Failure::failed("bound", "x = 3, outside".into());
        assert!(!c.passed() && c.shown() == "x = 3, outside");
        let b = CheckOutcome {
            case: "b".into(),
            ..c.clone()
        };
        assert_eq!(cases(&[c.clone(), b, c]), ["a", "b"]);
    }
}
