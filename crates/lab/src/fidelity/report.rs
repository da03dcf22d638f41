//! A suite's reports: report.md, report.html and junit.xml.

use std::fmt::Write as _;

use super::suite::{BOUND_KINDS, Flown};
use super::trend::Section;
use crate::check::CheckOutcome;
use crate::error::Error;
use crate::escape::{markdown, url};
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
            "\n## {}\n\n| check | result | detail |\n|---|---|---|",
            markdown::text(case)
        );
        for c in checks.iter().filter(|c| c.case == case) {
            let _ = writeln!(
                md,
                "| {} | {} | {} |",
                markdown::cell(&c.name),
                if c.passed() { "pass" } else { "**FAIL**" },
                markdown::cell(c.shown())
            );
        }
        let dir = if f.suite.case.iter().any(|c| c.name == case) {
            case.to_owned()
        } else {
            format!("{case}-jsbsim")
        };
        for fig in ["fig07_tracks", "fig10_errors", "fig08_surfaces"] {
            let png = format!("{fig}.png");
            if let Some(link) = url::relative(&[&dir, &png])
                && f.out.join(&dir).join(&png).exists()
            {
                let _ = writeln!(md, "\n![{fig}]({link})");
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

    /// report.md with hostile case names, check names and messages, read
    /// by a real Markdown parser: no HTML, link, image or code from them,
    /// and every row of each case's table keeps its three cells.
    #[test]
    fn hostile_strings_in_report_md_stay_text_in_their_cells() {
        use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};
        let hostile = [
            "<script>alert(1)</script>",
            "<img src=x onerror=alert(1)>",
            "a | b",
            "`x` [l](javascript:alert(1))",
        ];
        let checks: Vec<CheckOutcome> = hostile
            .iter()
            .map(|h| CheckOutcome {
                case: (*h).into(),
                name: format!("physical: {h}"),
                failure: Some(crate::check::Failure {
                    error: false,
                    kind: "physical",
                    message: format!("{h}\nmore | {h}"),
                }),
                detail: String::new(),
                time: std::time::Duration::ZERO,
            })
            .collect();
        let suite: super::super::suite::Suite = toml::from_str("").unwrap();
        let out = std::env::temp_dir().join(format!("gtt-lab-md-{}", std::process::id()));
        let flown = Flown {
            name: "s".into(),
            out: &out,
            suite: &suite,
            jobs: &[],
            results: &[],
            started: std::time::SystemTime::UNIX_EPOCH,
        };
        let md = markdown(&flown, &checks);
        let mut row_cells = Vec::new();
        for e in Parser::new_ext(&md, Options::ENABLE_TABLES) {
            match e {
                Event::Start(Tag::TableRow | Tag::TableHead) => row_cells.push(0),
                Event::End(TagEnd::TableCell) => *row_cells.last_mut().unwrap() += 1,
                Event::Html(h) | Event::InlineHtml(h) => {
                    assert!(h.as_ref() == "<br>", "HTML {h:?} in\n{md}")
                }
                Event::Code(c) => panic!("code {c:?} in\n{md}"),
                Event::Start(t @ (Tag::Link { .. } | Tag::Image { .. })) => {
                    panic!("{t:?} in\n{md}")
                }
                _ => {}
            }
        }
        assert_eq!(row_cells, vec![3; 2 * hostile.len()], "{md}");
    }
}
