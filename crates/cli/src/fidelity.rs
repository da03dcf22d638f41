//! `gtt fidelity`: a suite of 6-DOF flights with pass/fail bounds, golden
//! profiles and kinematic-vs-6-DOF agreement, run as parallel processes,
//! reported as Markdown and JUnit XML.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

use chrono::{DateTime, Utc};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesText, Event};

use anyhow::{Context, Result};
use gtt_analysis::RunLog;
use gtt_analysis::golden;
use gtt_sim::field_path::FieldPath;
use gtt_sim::summary::Summary;
use serde::Deserialize;

use crate::exit;
use crate::jobs::{Job, Outcome, run_jobs};

pub const HELP: &str = "A suite file (TOML) lists cases and agreements; paths are relative to it:

  [[case]]
  name = \"paper_flight\"
  script = \"../../scripts/paper_flight_test.toml\"
  plant = \"jsbsim\"            # optional: the script's plant otherwise
  duration_s = 300            # optional: fly only this long
  [case.physical]             # summary.json paths, [min, max]: what the aircraft and
  \"legs[0].after_convergence.y1_rms_m\" = [0, 19]              # the law can do, derived
  \"surfaces.whole_run.aileron.beyond_linear_fraction\" = [0, 0.01]
  [case.regression]           # the same, guarding against change (measured + margin)
  \"convergence.time_s\" = [0, 150]
  [case.golden]               # optional
  dir = \"../golden/paper_flight_300s\"
  tolerance = \"../golden/tolerance.toml\"

  [[agreement]]               # the kinematic plant's UAV track within a distance
  name = \"paper_kinematic_vs_6dof\"   # of the 6-DOF one over a horizon
  script = \"../../scripts/paper_flight_test.toml\"
  horizon_s = 60
  max_distance_m = 100

Writes DIR/report.md, DIR/junit.xml and one run folder per flight. Exit codes: 0 all checks
passed, 1 a check failed, 2 bad input.

Examples:
  gtt fidelity --suite tests/fidelity/nightly.toml --out runs/nightly --jobs 2
  gtt fidelity --suite tests/fidelity/smoke.toml";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Suite {
    #[serde(default)]
    case: Vec<Case>,
    #[serde(default)]
    agreement: Vec<Agreement>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    script: PathBuf,
    #[serde(default)]
    plant: Option<String>,
    #[serde(default)]
    duration_s: Option<f64>,
    /// Bounds that state what the aircraft and the law can do (derived,
    /// with their derivation in the suite's comments).
    #[serde(default)]
    physical: BTreeMap<String, [f64; 2]>,
    /// Bounds that guard against change (a measured figure plus a margin).
    /// `bounds` is the older name.
    #[serde(default, alias = "bounds")]
    regression: BTreeMap<String, [f64; 2]>,
    #[serde(default)]
    golden: Option<GoldenRef>,
}

/// The two kinds of bound, as suites, reports and JUnit name them.
const BOUND_KINDS: [&str; 2] = ["physical", "regression"];

impl Case {
    /// The bounds of each kind, physical first.
    fn bounds(&self) -> [(&'static str, &BTreeMap<String, [f64; 2]>); 2] {
        [
            (BOUND_KINDS[0], &self.physical),
            (BOUND_KINDS[1], &self.regression),
        ]
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GoldenRef {
    dir: PathBuf,
    tolerance: PathBuf,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Agreement {
    name: String,
    script: PathBuf,
    horizon_s: f64,
    max_distance_m: f64,
}

/// One check's outcome.
struct Check {
    case: String,
    name: String,
    /// What went wrong, if anything: its kind (`bound`, `golden`, …) and
    /// message.
    failure: Option<Failure>,
    detail: String,
    /// The wall time it took (a flight's, for the flight check).
    time: Duration,
}

/// A check that did not pass.
struct Failure {
    /// `failure`: the check ran and its condition is not met; `error`: it
    /// could not be evaluated (a file missing or unreadable).
    error: bool,
    /// The kind of check, as JUnit's failure `type`.
    kind: &'static str,
    message: String,
}

impl Failure {
    fn failed(kind: &'static str, message: String) -> Option<Self> {
        Some(Self {
            error: false,
            kind,
            message,
        })
    }
    fn error(kind: &'static str, message: String) -> Option<Self> {
        Some(Self {
            error: true,
            kind,
            message,
        })
    }
}

/// A case's checks: its flight, then each bound, then its golden profile.
fn case_checks(c: &Case, job: &Job, flown: &Outcome, checks: &mut Vec<Check>) {
    let check = |name: String, failure, detail, time| Check {
        case: c.name.clone(),
        name,
        failure,
        detail,
        time,
    };
    if let Err(e) = &flown.result {
        checks.push(check(
            "flight".into(),
            Failure::failed("flight", e.clone()),
            String::new(),
            flown.wall,
        ));
        return;
    }
    let started = Instant::now();
    let summary = match Summary::read(&job.out.join("summary.json")) {
        Ok(s) => s,
        Err(e) => {
            checks.push(check(
                "flight".into(),
                Failure::error("summary", e.to_string()),
                String::new(),
                flown.wall + started.elapsed(),
            ));
            return;
        }
    };
    checks.push(check(
        "flight".into(),
        None,
        format!("flown in {:.1} s", flown.wall.as_secs_f64()),
        flown.wall + started.elapsed(),
    ));
    let value = summary.to_value();
    for (kind, bounds) in c.bounds() {
        for (path, [lo, hi]) in bounds {
            let started = Instant::now();
            let (failure, detail) = bound_check(kind, &value, path, *lo, *hi);
            checks.push(check(
                format!("{kind}: {path}"),
                failure,
                detail,
                started.elapsed(),
            ));
        }
    }
    if let Some(g) = &c.golden {
        let started = Instant::now();
        let outcome = golden::read_tolerance(&g.tolerance)
            .and_then(|tol| golden::check(&summary, &g.dir, &tol))
            .map_err(|e| e.to_string());
        let (failure, detail) = match outcome {
            Ok(ch) if ch.drifts.is_empty() => {
                (None, format!("{} metrics within tolerance", ch.compared))
            }
            Ok(ch) => (
                Failure::failed("golden", ch.describe()),
                format!("{} of {} metrics drifted", ch.drifts.len(), ch.compared),
            ),
            Err(e) => (Failure::error("golden", e.clone()), e),
        };
        checks.push(check(
            format!("golden {}", g.dir.display()),
            failure,
            detail,
            started.elapsed(),
        ));
    }
}

/// One bound of `kind` on the summary `value`: met, not met, or not
/// evaluable because this run has no number there (never converged, no
/// such leg): a bound on a missing figure is not met.
fn bound_check(
    kind: &'static str,
    value: &serde_json::Value,
    path: &str,
    lo: f64,
    hi: f64,
) -> (Option<Failure>, String) {
    let v = FieldPath::parse(path)
        .ok()
        .and_then(|p| p.get_json(value).and_then(|v| v.as_f64()));
    match v {
        Some(x) if (lo..=hi).contains(&x) => (None, format!("{x:.4} in [{lo}, {hi}]")),
        Some(x) => (
            Failure::failed(kind, format!("{path} = {x:.4}, outside [{lo}, {hi}]")),
            format!("{x:.4} not in [{lo}, {hi}]"),
        ),
        None => (
            Failure::failed(
                kind,
                format!("{path}: this run's summary.json has no number there"),
            ),
            "missing".into(),
        ),
    }
}

/// The kinematic and 6-DOF tracks of an agreement, within its distance.
fn agreement_check(g: &Agreement, jobs: [&Job; 2], flown: [&Outcome; 2]) -> Check {
    let started = Instant::now();
    let outcome = (|| -> Result<(f64, f64), String> {
        flown[0].result.clone()?;
        flown[1].result.clone()?;
        let a = RunLog::read(&jobs[0].out.join("log.csv")).map_err(|e| e.to_string())?;
        let b = RunLog::read(&jobs[1].out.join("log.csv")).map_err(|e| e.to_string())?;
        max_track_distance(&a, &b, g.horizon_s)
            .ok_or_else(|| "the logs have no common samples".to_owned())
    })();
    let (failure, detail) = match outcome {
        Ok((t, d)) if d <= g.max_distance_m => (
            None,
            format!(
                "max distance {d:.1} m (at {t:.1} s) ≤ {} m",
                g.max_distance_m
            ),
        ),
        Ok((t, d)) => (
            Failure::failed(
                "agreement",
                format!("tracks {d:.1} m apart at {t:.1} s > {} m", g.max_distance_m),
            ),
            format!("max distance {d:.1} m"),
        ),
        Err(e) => (Failure::failed("agreement", e.clone()), e),
    };
    Check {
        case: g.name.clone(),
        name: format!("kinematic vs 6-DOF over {} s", g.horizon_s),
        failure,
        detail,
        time: flown[0].wall + flown[1].wall + started.elapsed(),
    }
}

fn load_suite(path: &Path) -> Result<Suite> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading suite {}", path.display()))?;
    let mut suite: Suite = gtt_sim::scenario::parse_located(&text, path)?;
    let base = path.parent().unwrap_or(Path::new("")).to_owned();
    let mut issues = Vec::new();
    let mut names = std::collections::BTreeSet::new();
    for (i, c) in suite.case.iter_mut().enumerate() {
        c.script = base.join(&c.script);
        if !c.script.is_file() {
            issues.push((
                format!("case[{i}].script"),
                format!("file not found: {}", c.script.display()),
            ));
        }
        if !names.insert(c.name.clone()) {
            issues.push((
                format!("case[{i}].name"),
                format!("{:?} is used twice; names must be unique", c.name),
            ));
        }
        if let Some(p) = &c.plant
            && let Err(msg) = crate::plants::find(p)
        {
            issues.push((format!("case[{i}].plant"), msg));
        }
        if let Some(d) = c.duration_s
            && (!d.is_finite() || d <= 0.0 || d > 86_400.0)
        {
            issues.push((
                format!("case[{i}].duration_s"),
                format!("= {d}: must be in (0, 86400] s"),
            ));
        }
        for (kind, bounds) in c.bounds() {
            for (k, [lo, hi]) in bounds {
                if let Some(msg) = bound_issue(k, *lo, *hi) {
                    issues.push((format!("case[{i}].{kind}"), msg));
                }
            }
        }
        if let Some(g) = &mut c.golden {
            g.dir = base.join(&g.dir);
            g.tolerance = base.join(&g.tolerance);
        }
    }
    for (i, a) in suite.agreement.iter_mut().enumerate() {
        a.script = base.join(&a.script);
        if !a.script.is_file() {
            issues.push((
                format!("agreement[{i}].script"),
                format!("file not found: {}", a.script.display()),
            ));
        }
        if !names.insert(a.name.clone()) {
            issues.push((
                format!("agreement[{i}].name"),
                format!("{:?} is used twice; names must be unique", a.name),
            ));
        }
        if !a.horizon_s.is_finite() || a.horizon_s <= 0.0 {
            issues.push((
                format!("agreement[{i}].horizon_s"),
                format!("= {}: must be > 0 s", a.horizon_s),
            ));
        }
        if !a.max_distance_m.is_finite() || a.max_distance_m <= 0.0 {
            issues.push((
                format!("agreement[{i}].max_distance_m"),
                format!("= {}: must be > 0 m", a.max_distance_m),
            ));
        }
    }
    if suite.case.is_empty() && suite.agreement.is_empty() {
        issues.push((
            "case".into(),
            "the suite has no [[case]] and no [[agreement]]".into(),
        ));
    }
    if issues.is_empty() {
        Ok(suite)
    } else {
        Err(gtt_sim::scenario::locate_issues(&text, path, issues).into())
    }
}

/// What is wrong with the bound `key = [lo, hi]`, if anything: limits
/// not finite or crossed, or a key no summary has (with the nearest one).
fn bound_issue(k: &str, lo: f64, hi: f64) -> Option<String> {
    if !lo.is_finite() || !hi.is_finite() || lo > hi {
        return Some(format!(
            "{k:?} = [{lo}, {hi}]: both finite, min not above max"
        ));
    }
    match FieldPath::parse(k) {
        Err(e) => Some(e.to_string()),
        Ok(p) if !Summary::has_numeric_key(&p) => {
            let keys = Summary::numeric_keys();
            let nearest = keys
                .iter()
                .map(|n| (strsim::jaro_winkler(k, n), n))
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .filter(|(score, _)| *score > 0.8)
                .map(|(_, n)| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            Some(format!(
                "`{k}` is not a number in any summary.json{nearest}; \
                 the keys are the numeric ones of a run's summary.json"
            ))
        }
        Ok(_) => None,
    }
}

fn max_track_distance(a: &RunLog, b: &RunLog, horizon_s: f64) -> Option<(f64, f64)> {
    let (ra, rb) = (a.rows(), b.rows());
    let mut worst: Option<(f64, f64)> = None;
    let mut j = 0;
    for x in ra {
        if x.t_s > horizon_s {
            break;
        }
        while j + 1 < rb.len() && rb[j].t_s < x.t_s - 1e-6 {
            j += 1;
        }
        let Some(y) = rb.get(j).filter(|y| (y.t_s - x.t_s).abs() <= 1e-6) else {
            continue;
        };
        let d = (x.uav_n_m - y.uav_n_m).hypot(x.uav_e_m - y.uav_e_m);
        if worst.is_none_or(|w| d > w.1) {
            worst = Some((x.t_s, d));
        }
    }
    worst
}

pub struct FidelityArgs {
    pub suite: PathBuf,
    pub out: PathBuf,
    pub jobs: usize,
    pub history: Option<PathBuf>,
    pub nights: usize,
}

pub fn run(a: FidelityArgs) -> u8 {
    match fidelity(a) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            exit::USAGE
        }
    }
}

fn fidelity(a: FidelityArgs) -> Result<u8> {
    let started = SystemTime::now();
    let suite = load_suite(&a.suite)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let mut jobs = Vec::new();
    for c in &suite.case {
        jobs.push(Job::fly(
            &c.script,
            a.out.join(&c.name),
            c.plant.as_deref(),
            c.duration_s,
            true,
        ));
    }
    for g in &suite.agreement {
        for plant in ["kinematic", "jsbsim"] {
            jobs.push(Job::fly(
                &g.script,
                a.out.join(format!("{}-{plant}", g.name)),
                Some(plant),
                Some(g.horizon_s),
                true,
            ));
        }
    }
    eprintln!("gtt fidelity: {} flights, {} at a time", jobs.len(), a.jobs);
    let results = run_jobs(&jobs, a.jobs);
    let mut checks = Vec::new();
    for (c, (job, r)) in suite.case.iter().zip(jobs.iter().zip(&results)) {
        case_checks(c, job, r, &mut checks);
    }
    let offset = suite.case.len();
    for (k, g) in suite.agreement.iter().enumerate() {
        let pair = [offset + 2 * k, offset + 2 * k + 1];
        checks.push(agreement_check(
            g,
            [&jobs[pair[0]], &jobs[pair[1]]],
            [&results[pair[0]], &results[pair[1]]],
        ));
    }
    let failed = checks.iter().filter(|c| c.failure.is_some()).count();
    let suite_name = a
        .suite
        .file_stem()
        .map_or_else(|| "suite".into(), |n| n.to_string_lossy().into_owned());
    let history = match &a.history {
        Some(db) => record_history(
            db,
            a.nights,
            &a.out,
            &suite_name,
            &suite,
            &jobs,
            &results,
            &checks,
            started,
        )?,
        None => HistoryReport::default(),
    };
    write_reports(&a.out, &suite_name, &suite, &checks, started, &history)?;
    for c in &checks {
        eprintln!(
            "{} {} / {}: {}",
            if c.failure.is_none() {
                "  pass"
            } else {
                "  FAIL"
            },
            c.case,
            c.name,
            c.failure.as_ref().map_or(&c.detail, |f| &f.message)
        );
    }
    outln!(
        "{} checks, {} failed; report: {}, {}",
        checks.len(),
        failed,
        a.out.join("report.md").display(),
        a.out.join("junit.xml").display()
    );
    Ok(if failed == 0 { exit::OK } else { exit::FAILED })
}

/// The kind a stored check has: its bound's kind, or what it checks.
fn check_kind(c: &Check) -> &'static str {
    let name = c.name.as_str();
    BOUND_KINDS
        .into_iter()
        .find(|k| name.starts_with(&format!("{k}: ")))
        .unwrap_or(if name.starts_with("golden") {
            "golden"
        } else if name == "flight" {
            "flight"
        } else {
            "agreement"
        })
}

/// The history section of a suite's reports, in both formats.
#[derive(Default)]
struct HistoryReport {
    md: String,
    html: String,
}

/// Appends this run to the history `db` and returns the report's history
/// section: each case's metrics against their trailing median and band
/// over the last `nights` runs, drifts flagged, with a trend figure per
/// case (`history_CASE.png` and `.svg`).
#[allow(clippy::too_many_arguments)]
fn record_history(
    db: &Path,
    nights: usize,
    out: &Path,
    suite_name: &str,
    suite: &Suite,
    jobs: &[Job],
    results: &[Outcome],
    checks: &[Check],
    started: SystemTime,
) -> Result<HistoryReport> {
    use crate::history::{CheckRow, History, case_metrics};
    let mut h = History::open(db)?;
    let rows: Vec<CheckRow<'_>> = checks
        .iter()
        .map(|c| CheckRow {
            case: &c.case,
            name: &c.name,
            kind: check_kind(c),
            passed: c.failure.is_none(),
        })
        .collect();
    let metrics: Vec<(String, Vec<(&'static str, f64)>)> = suite
        .case
        .iter()
        .zip(jobs.iter().zip(results))
        .filter_map(|(c, (job, r))| {
            let s = Summary::read(&job.out.join("summary.json")).ok()?;
            Some((c.name.clone(), case_metrics(&s, r.wall.as_secs_f64())))
        })
        .collect();
    let stamp = DateTime::<Utc>::from(started).to_rfc3339();
    let id = h.append(&stamp, suite_name, &rows, &metrics)?;
    let intro = format!(
        "Run {id} appended to {}. Each metric against the trailing median of its previous \
         {nights} runs; its band is the larger of 3 scaled MADs and 1 % of the median (50 % for \
         the wall time); DRIFT is two runs in a row outside the band on the same side, even while \
         every bound passes.",
        db.display()
    );
    let mut report = HistoryReport {
        md: format!("\n## History\n\n{intro}\n"),
        html: format!("<h2>History</h2><p>{}</p>\n", crate::html::esc(&intro)),
    };
    let mut drifts = 0;
    for (case, _) in &metrics {
        drifts += case_history(&h, case, nights, out, &mut report)?;
    }
    let _ = writeln!(report.md, "\n{drifts} metric(s) drifting.");
    let _ = writeln!(report.html, "<p>{drifts} metric(s) drifting.</p>");
    Ok(report)
}

/// Appends `case`'s part of the history section to `report`: a row per
/// metric (this run, its trailing median and band, the verdict) and the
/// case's trend figure; returns how many of its metrics drift.
fn case_history(
    h: &crate::history::History,
    case: &str,
    nights: usize,
    out: &Path,
    report: &mut HistoryReport,
) -> Result<usize> {
    use crate::history::{METRICS, Night, floor, trend};
    let esc = crate::html::esc;
    let _ = writeln!(
        report.md,
        "\n### {case}\n\n| metric | this run | median | band | verdict |\n|---|---|---|---|---|"
    );
    let _ = write!(
        report.html,
        "<h3>{}</h3><table><tr><th>metric</th><th>this run</th><th>median</th><th>band</th>\
         <th>verdict</th></tr>",
        esc(case)
    );
    let mut drifts = 0;
    let mut panels = Vec::new();
    for m in METRICS {
        let t = trend(&h.series(case, m, nights + 2)?, nights, floor(m));
        let Some(&Night { value: v, band, .. }) = t.nights.last() else {
            continue;
        };
        let (median, range, verdict) = match band {
            None => ("–".into(), "–".into(), "too few runs"),
            Some((med, lo, hi)) => (
                format!("{med:.4}"),
                format!("{lo:.4} – {hi:.4}"),
                if t.drifting {
                    drifts += 1;
                    eprintln!("  drift {case} / {m}: {v:.4}, band {lo:.4} – {hi:.4}");
                    "DRIFT"
                } else if !(lo..=hi).contains(&v) {
                    "outside once"
                } else {
                    "ok"
                },
            ),
        };
        let shown = if t.drifting { "**DRIFT**" } else { verdict };
        let _ = writeln!(report.md, "| {m} | {v:.4} | {median} | {range} | {shown} |");
        let _ = write!(
            report.html,
            "<tr><td>{m}</td><td>{v:.4}</td><td>{median}</td><td>{range}</td><td class=\"{}\">{verdict}</td></tr>",
            if t.drifting { "fail" } else { "pass" },
        );
        let pts = |f: fn(&Night) -> Option<f64>| {
            t.nights
                .iter()
                .filter_map(|n| f(n).map(|y| (n.run as f64, y)))
                .collect::<Vec<_>>()
        };
        panels.push((
            m.to_owned(),
            vec![
                ("value".to_owned(), pts(|n| Some(n.value))),
                ("trailing median".to_owned(), pts(|n| n.band.map(|b| b.0))),
                ("band, low".to_owned(), pts(|n| n.band.map(|b| b.1))),
                ("band, high".to_owned(), pts(|n| n.band.map(|b| b.2))),
            ],
        ));
    }
    report.html.push_str("</table>\n");
    let stem = out.join(format!("history_{case}"));
    match gtt_analysis::plots::write_xy(&stem, &format!("{case}: the last runs"), "run", panels) {
        Ok(_) => {
            let _ = writeln!(report.md, "\n![history of {case}](history_{case}.png)");
            if let Some(svg) = crate::html::inline_svg(&stem.with_extension("svg")) {
                let _ = writeln!(report.html, "<figure>{svg}</figure>");
            }
        }
        Err(e) => eprintln!("warning: history figure of {case} not drawn: {e}"),
    }
    Ok(drifts)
}

fn write_reports(
    out: &Path,
    suite_name: &str,
    suite: &Suite,
    checks: &[Check],
    started: SystemTime,
    history: &HistoryReport,
) -> Result<()> {
    let failed = checks.iter().filter(|c| c.failure.is_some()).count();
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
    let mut cases: Vec<&str> = checks.iter().map(|c| c.case.as_str()).collect();
    cases.dedup();
    for case in cases {
        let _ = writeln!(
            md,
            "\n## {case}\n\n| check | result | detail |\n|---|---|---|"
        );
        for c in checks.iter().filter(|c| c.case == case) {
            let _ = writeln!(
                md,
                "| {} | {} | {} |",
                c.name,
                if c.failure.is_none() {
                    "pass"
                } else {
                    "**FAIL**"
                },
                c.failure
                    .as_ref()
                    .map_or(&c.detail, |f| &f.message)
                    .replace('\n', "<br>")
            );
        }
        let dir = if suite.case.iter().any(|c| c.name == case) {
            case.to_owned()
        } else {
            format!("{case}-jsbsim")
        };
        for fig in ["fig07_tracks", "fig10_errors", "fig08_surfaces"] {
            if out.join(&dir).join(format!("{fig}.png")).exists() {
                let _ = writeln!(md, "\n![{fig}]({dir}/{fig}.png)");
            }
        }
    }
    md.push_str(&history.md);
    gtt_sim::files::write_atomic(&out.join("report.md"), md.as_bytes())?;
    let lines: Vec<crate::html::CheckLine<'_>> = checks
        .iter()
        .map(|c| crate::html::CheckLine {
            case: &c.case,
            name: &c.name,
            passed: c.failure.is_none(),
            detail: c.failure.as_ref().map_or(&c.detail, |f| &f.message),
        })
        .collect();
    let dirs: Vec<(String, bool)> = std::fs::read_dir(out)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().join("report.html").is_file())
        .map(|e| (e.file_name().to_string_lossy().into_owned(), true))
        .collect();
    let html = crate::html::suite_report(suite_name, &lines, &dirs, &history.html);
    gtt_sim::files::write_atomic(&out.join("report.html"), html.as_bytes())?;
    let junit = junit(suite_name, checks, started)?;
    gtt_sim::files::write_atomic(&out.join("junit.xml"), junit.as_bytes())?;
    Ok(())
}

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
fn junit(suite_name: &str, checks: &[Check], started: SystemTime) -> Result<String> {
    let stamp = DateTime::<Utc>::from(started)
        .format("%Y-%m-%dT%H:%M:%S")
        .to_string();
    let host = hostname();
    let mut cases: Vec<&str> = Vec::new();
    for c in checks {
        if !cases.contains(&c.case.as_str()) {
            cases.push(&c.case);
        }
    }
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    w.create_element("testsuites").write_inner_content(|w| {
        for (id, case) in cases.iter().enumerate() {
            let mine: Vec<&Check> = checks.iter().filter(|c| c.case == *case).collect();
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
fn test_case(w: &mut Writer<Vec<u8>>, suite_name: &str, c: &Check) -> std::io::Result<()> {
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

/// This machine's name, for JUnit's `hostname`.
pub(crate) fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_owned())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "localhost".into())
}
