//! Every Markdown file gtt writes read by a real GitHub-flavoured Markdown
//! parser ([`crate::support::markdown_tables`]): each table keeps its
//! columns in every row and its numbers in its cells.

use crate::support::{TempDir, markdown_tables, run, script, stderr, stdout};

fn fly_kinematic(dir: &std::path::Path, duration: &str) -> serde_json::Value {
    let o = run(&[
        "fly",
        script("still_target.toml").to_str().unwrap(),
        "--plant",
        "kinematic",
        "--duration",
        duration,
        "--no-figures",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// `compare.md` of two runs is one table whose every row has the head's
/// columns: each run's figure, the second's difference from the first and
/// that in percent; the bank's `max |d|` row (its label has pipes) keeps
/// its numbers, and the tracking figures are there, with the same
/// columns printed to the terminal.
#[test]
fn compare_md_is_a_github_table_with_differences() {
    let dir = TempDir::new("cmpmd");
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let (sa, sb) = (fly_kinematic(&a, "300"), fly_kinematic(&b, "240"));
    let out = dir.path().join("cmp");
    let o = run(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let md = std::fs::read_to_string(out.join("compare.md")).unwrap();
    let tables = markdown_tables(&md);
    assert_eq!(tables.len(), 1, "{md}");
    let t = &tables[0];
    assert_eq!(
        t[0],
        ["channel", "metric", "a", "b", "b - a", "b vs a (%)"],
        "{md}"
    );
    let row = |group: &str, metric: &str| {
        t.iter()
            .find(|r| r[0] == group && r[1] == metric)
            .unwrap_or_else(|| panic!("{group} {metric} in\n{md}"))
    };
    let bank = |s: &serde_json::Value| {
        s["surfaces"]["whole_run"]["bank"]["max_abs"]
            .as_f64()
            .unwrap()
    };
    let (x, y) = (bank(&sa), bank(&sb));
    let r = row("bank", "max |d| (deg)");
    assert_eq!(
        r[2..],
        [
            format!("{x:.3}"),
            format!("{y:.3}"),
            format!("{:.3}", y - x),
            format!("{:+.1} %", 100.0 * (y - x) / x.abs())
        ],
        "{md}"
    );
    let rms = |s: &serde_json::Value| s["after_convergence"]["y1_rms_m"].as_f64().unwrap();
    let r = row("tracking", "y1 RMS (m), after convergence");
    assert_eq!(
        r[2..4],
        [format!("{:.3}", rms(&sa)), format!("{:.3}", rms(&sb))],
        "{md}"
    );
    let printed = stdout(&o);
    assert!(
        printed.contains("b - a") && printed.contains("b vs a (%)"),
        "{printed}"
    );
}

/// A fidelity suite's report.md (one kinematic case, a bound that fails):
/// each table keeps its columns, and the failed check's value is in a cell.
#[test]
fn a_fidelity_report_md_is_made_of_github_tables() {
    let dir = TempDir::new("fidmd");
    let suite = dir.path().join("suite.toml");
    std::fs::write(
        &suite,
        format!(
            "[[case]]\nname = \"still\"\nscript = \"{}\"\nplant = \"kinematic\"\nduration_s = 240\n\
             [case.physical]\n\"after_convergence.y1_max_m\" = [0, 100]\n\
             [case.regression]\n\"convergence.time_s\" = [0, 10]\n",
            script("still_target.toml").display()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = run(&[
        "fidelity",
        "--suite",
        suite.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let tables = markdown_tables(&md);
    assert!(!tables.is_empty(), "{md}");
    let cells: Vec<&String> = tables.iter().flatten().flatten().collect();
    assert!(
        cells.iter().any(|c| c.contains("convergence.time_s")),
        "the failed check is in a cell: {md}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("still/summary.json")).unwrap())
            .unwrap();
    let t = summary["convergence"]["time_s"].as_f64().unwrap();
    assert!(
        cells.iter().any(|c| c.contains(&format!("{t:.4}"))),
        "the measured {t:.4} in a cell: {md}"
    );
}
