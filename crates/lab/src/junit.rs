//! A suite's checks as JUnit XML, for CI dashboards.

use std::time::{Duration, SystemTime};

use chrono::{DateTime, Utc};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesText, Event};

use crate::check::{CheckOutcome, cases};
use crate::error::{Context, Result};
use crate::provenance::hostname;

/// The checks as JUnit XML, written with quick-xml: one `testsuite` per
/// case (its checks as test cases, with their wall times; an unmet
/// condition a `failure`, a check that could not be evaluated an `error`,
/// each with its kind as `type`). The document is valid against both
/// schemas dashboards go by: the Ant/Jenkins one (every `testsuite` with
/// `timestamp` (UTC, no zone, as it requires), `hostname`, `time`,
/// `errors`, `package` and `id`; `properties`, `system-out`, `system-err`;
/// a bare `testsuites`) and pytest's `junit-10.xsd`. (quick-junit 0.8
/// cannot be: it writes `skipped` and `timestamp` on `testsuites` and a
/// zoned timestamp with milliseconds, which both refuse.)
pub fn junit(suite_name: &str, checks: &[CheckOutcome], started: SystemTime) -> Result<String> {
    let stamp = DateTime::<Utc>::from(started)
        .format("%Y-%m-%dT%H:%M:%S")
        .to_string();
    let host = hostname();
    let cases = cases(checks);
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    w.create_element("testsuites").write_inner_content(|w| {
        for (id, case) in cases.iter().enumerate() {
            let mine: Vec<&CheckOutcome> = checks.iter().filter(|c| c.case == *case).collect();
            let count = |error: bool| {
                mine.iter()
                    .filter(|c| c.failure.as_ref().is_some_and(|f| f.error == error))
                    .count()
                    .to_string()
            };
            let time: Duration = mine.iter().map(|c| c.time).sum();
            w.create_element("testsuite")
                .with_attributes([
                    ("name", *case),
                    ("package", &format!("gtt.fidelity.{suite_name}")),
                    ("id", &id.to_string()),
                    ("timestamp", &stamp),
                    ("hostname", &host),
                    ("tests", &mine.len().to_string()),
                    ("failures", &count(false)),
                    ("errors", &count(true)),
                    ("time", &seconds(time)),
                ])
                .write_inner_content(|w| {
                    w.create_element("properties").write_inner_content(|w| {
                        w.create_element("property")
                            .with_attributes([("name", "suite"), ("value", suite_name)])
                            .write_empty()?;
                        Ok(())
                    })?;
                    for c in &mine {
                        test_case(w, suite_name, c)?;
                    }
                    w.create_element("system-out").write_empty()?;
                    w.create_element("system-err").write_empty()?;
                    Ok(())
                })?;
        }
        Ok(())
    })?;
    String::from_utf8(w.into_inner()).context("junit.xml is not UTF-8")
}

/// One check as a `testcase`; what it measured goes in the message of a
/// failure, or nowhere (Ant's schema allows no output in a test case).
fn test_case(w: &mut Writer<Vec<u8>>, suite_name: &str, c: &CheckOutcome) -> std::io::Result<()> {
    let el = w.create_element("testcase").with_attributes([
        ("name", c.name.as_str()),
        (
            "classname",
            &format!("gtt.fidelity.{suite_name}.{}", c.case),
        ),
        ("time", &seconds(c.time)),
    ]);
    match &c.failure {
        None => {
            el.write_empty()?;
        }
        Some(f) => {
            el.write_inner_content(|w| {
                w.create_element(if f.error { "error" } else { "failure" })
                    .with_attributes([
                        ("message", f.message.lines().next().unwrap_or_default()),
                        ("type", f.kind),
                    ])
                    .write_text_content(BytesText::new(&f.message))?;
                Ok(())
            })?;
        }
    }
    Ok(())
}

/// A duration as JUnit's decimal seconds.
fn seconds(d: Duration) -> String {
    format!("{:.3}", d.as_secs_f64())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::Failure;

    /// A failure and an error are told apart, with their kinds; the
    /// counts, ids and timestamp are what the schemas ask for.
    #[test]
    fn failures_and_errors_are_counted_per_case() {
        let check = |case: &str, name: &str, failure| CheckOutcome {
            case: case.into(),
            name: name.into(),
            failure,
            detail: String::new(),
            time: Duration::from_millis(1500),
        };
        let checks = [
            check("a", "flight", None),
            check(
                "a",
                "physical: x",
                Failure::failed("physical", "x = 3\nmore".into()),
            ),
            check(
                "b",
                "golden g",
                Failure::error("golden", "no <file>".into()),
            ),
        ];
        let xml = junit("smoke", &checks, SystemTime::UNIX_EPOCH).unwrap();
        assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"));
        assert!(xml.contains(
            "name=\"a\" package=\"gtt.fidelity.smoke\" id=\"0\" timestamp=\"1970-01-01T00:00:00\""
        ));
        assert!(xml.contains("tests=\"2\" failures=\"1\" errors=\"0\" time=\"3.000\""));
        assert!(xml.contains("tests=\"1\" failures=\"0\" errors=\"1\""));
        assert!(xml.contains("<failure message=\"x = 3\" type=\"physical\">x = 3\nmore</failure>"));
        assert!(xml.contains("<error message=\"no &lt;file&gt;\" type=\"golden\">"));
        assert!(xml.contains("classname=\"gtt.fidelity.smoke.a\""));
    }
}
