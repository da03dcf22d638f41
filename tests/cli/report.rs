//! `report.html` of a run and of a fidelity suite, opened in a real
//! browser: headless Chromium (Debian's `chromium`, installed by
//! `scripts/provision-test-tools.sh`) loads each from disk with no console
//! messages, and its screenshot is not blank (several times the size of a
//! blank page's at the same window). Without Chromium the checks skip with
//! a message, except under CI.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{TempDir, one_case_suite, run, stderr};

fn chromium() -> Option<PathBuf> {
    for c in ["chromium", "chromium-browser", "google-chrome"] {
        if let Ok(o) = Command::new(c).arg("--version").output()
            && o.status.success()
        {
            return Some(PathBuf::from(c));
        }
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI must run scripts/provision-test-tools.sh first (chromium)"
    );
    eprintln!("skipped the browser check: no chromium (scripts/provision-test-tools.sh)");
    None
}

/// Loads `page` in headless Chromium; returns the screenshot's size in
/// bytes and the browser's console lines.
fn open(browser: &Path, page: &str, shot: &Path) -> (u64, Vec<String>) {
    let o = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1300,2400",
        ])
        .arg(format!("--screenshot={}", shot.display()))
        .arg(page)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let console = stderr(&o)
        .lines()
        .filter(|l| l.contains(":CONSOLE(") || l.contains("Uncaught"))
        .map(str::to_owned)
        .collect();
    (
        std::fs::metadata(shot).map(|m| m.len()).unwrap_or(0),
        console,
    )
}

#[test]
fn run_and_suite_reports_render_in_a_browser() {
    let dir = TempDir::new("html");
    // A suite of one kinematic case: its run's report and the suite's.
    let suite = one_case_suite(
        dir.path(),
        240.0,
        "\"convergence.time_s\" = [0, 400]\n\"after_convergence.y1_rms_m\" = [0, 0.001]",
    );
    let out = dir.path().join("out");
    let o = run(&[
        "fidelity",
        "--suite",
        suite.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    // One bound is set to fail, so the report has both verdicts.
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let run_html = std::fs::read_to_string(out.join("still/report.html")).unwrap();
    for part in [
        "<!DOCTYPE html>",
        "<h2>Tracking</h2>",
        "<h2>Surfaces (every plant step)</h2>",
        "<svg",
        "<h2>The script</h2>",
        "name = &quot;still_target&quot;",
        "jsbsim</th>",
        "commit",
    ] {
        assert!(run_html.contains(part), "run report lacks {part}");
    }
    assert!(!run_html.contains("<script"), "no scripts in the report");
    let suite_html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        suite_html.contains("href=\"still/report.html\"")
            && suite_html.contains(">FAIL<")
            && suite_html.contains(">pass<")
            && suite_html.contains("outside [0, 0.001]"),
        "{suite_html}"
    );
    let Some(browser) = chromium() else { return };
    let blank = dir.path().join("blank.html");
    std::fs::write(&blank, "<!DOCTYPE html><html><body></body></html>").unwrap();
    let (blank_size, _) = open(
        &browser,
        &format!("file://{}", blank.display()),
        &dir.path().join("blank.png"),
    );
    for page in [out.join("still/report.html"), out.join("report.html")] {
        let shot = page.with_extension("png");
        let (size, console) = open(&browser, &format!("file://{}", page.display()), &shot);
        assert!(
            console.is_empty(),
            "{}: console: {console:?}",
            page.display()
        );
        assert!(
            size > 3 * blank_size.max(1),
            "{}: a {size}-byte screenshot against a blank page's {blank_size}",
            page.display()
        );
    }
}
