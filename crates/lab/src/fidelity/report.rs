//! A suite's reports: report.md, report.html and junit.xml.

use std::fmt::Write as _;

use super::suite::{BOUND_KINDS, Flown};
use super::trend::Section;
use crate::check::CheckOutcome;
use crate::error::Error;
use crate::html::{CheckLine, suite_report};

/// Writes report.md, report.html and junit.xml into the suite's folder,
/// each tried whatever became of the others (a full disk may still take
/// the small junit.xml a CI dashboard reads); returns the writes that
/// failed, each naming its file.
pub(super) fn write(f: &Flown<'_>, checks: &[CheckOutcome], history: &Section) -> Vec<Error> {
    let mut md = markdown(f, checks);
    md.push_str(&history.md);
    let lines: Vec<CheckLine<'_>> = checks
        .iter()
        .map(|c| CheckLine {
            case: &c.case,
            name: &c.name,
            passed: c.passed(),
            detail: c.shown(),
        })
        .collect();
    let dirs: Vec<(String, bool)> = std::fs::read_dir(f.out)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().join("report.html").is_file())
        .map(|e| (e.file_name().to_string_lossy().into_owned(), true))
        .collect();
    let html = suite_report(&f.name, &lines, &dirs, &history.html);
    let junit = crate::junit::junit(&f.name, checks, f.started);
    [
        ("report.md", Ok(md)),
        ("report.html", Ok(html)),
        ("junit.xml", junit),
    ]
    .into_iter()
    .filter_map(|(name, text)| {
        text.and_then(|t| {
            Ok(gtt_sim::files::write_atomic(
                &f.out.join(name),
                t.as_bytes(),
            )?)
        })
        .err()
    })
    .collect()
}

/// report.md without its history section: the counts, then a table per
/// case with its figures.
fn markdown(f: &Flown<'_>, checks: &[CheckOutcome]) -> String {
    let failed = checks.iter().filter(|c| !c.passed()).count();
    let mut md = format!(
        "# Fidelity report\n\n{} checks, {} failed.\n",
        checks.len(),
        failed
    );
    let kinds: Vec<String> = BOUND_KINDS
        .iter()
        .map(|kind| {
            let mine = checks
                .iter()
                .filter(|c| c.name.starts_with(&format!("{kind}: ")));
            let n = mine.clone().count();
            let bad = mine.filter(|c| c.failure.is_some()).count();
            format!("{n} {kind} bounds ({bad} failed)")
        })
        .collect();
    let _ = writeln!(
        md,
        "\n{}. Physical bounds state what the aircraft and the law can do (derived in \
         the suite's comments); regression bounds guard against change.",
        kinds.join(", ")
    );
    for case in consecutive_cases(checks) {
        let _ = writeln!(
            md,
            "\n## {case}\n\n| check | result | detail |\n|---|---|---|"
        );
        for c in checks.iter().filter(|c| c.case == case) {
            let _ = writeln!(
                md,
                "| {} | {} | {} |",
                c.name,
                if c.passed() { "pass" } else { "**FAIL**" },
                c.shown().replace('\n', "<br>")
            );
        }
        let dir = if f.suite.case.iter().any(|c| c.name == case) {
            case.to_owned()
        } else {
            format!("{case}-jsbsim")
        };
        for fig in ["fig07_tracks", "fig10_errors", "fig08_surfaces"] {
            if f.out.join(&dir).join(format!("{fig}.png")).exists() {
                let _ = writeln!(md, "\n![{fig}]({dir}/{fig}.png)");
            }
        }
    }
    md
}

/// The cases of `checks` in order, a run of checks of the same case once
/// (as the Markdown report has always grouped them).
fn consecutive_cases(checks: &[CheckOutcome]) -> Vec<&str> {
    let mut cases: Vec<&str> = checks.iter().map(|c| c.case.as_str()).collect();
    cases.dedup();
    cases
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::cases;

    #[test]
    fn cases_are_grouped_as_they_come() {
        let check = |case: &str| CheckOutcome {
            case: case.into(),
            name: "flight".into(),
            failure: None,
            detail: String::new(),
            time: std::time::Duration::ZERO,
        };
        let checks = [check("a"), check("a"), check("b")];
        assert_eq!(consecutive_cases(&checks), ["a", "b"]);
        assert_eq!(cases(&checks), ["a", "b"]);
    }
}
