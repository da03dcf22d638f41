//! `gtt fidelity`: a suite of 6-DOF flights with pass/fail bounds, golden
//! profiles and kinematic-vs-6-DOF agreement, run as parallel processes,
//! reported as Markdown and JUnit XML.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gtt_analysis::RunLog;
use gtt_analysis::compare::Limits;
use gtt_analysis::golden;
use gtt_sim::field_path::FieldPath;
use gtt_sim::summary::Summary;
use serde::Deserialize;

use crate::exit;
use crate::jobs::{Job, run_jobs};

pub const HELP: &str = "A suite file (TOML) lists cases and agreements; paths are relative to it:

  [[case]]
  name = \"paper_flight\"
  script = \"../../scripts/paper_flight_test.toml\"
  plant = \"jsbsim\"            # optional: the script's plant otherwise
  duration_s = 300            # optional: fly only this long
  [case.bounds]               # summary.json paths, [min, max]
  \"convergence.time_s\" = [0, 150]
  \"legs[0].after_convergence.y1_rms_m\" = [0, 19]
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
    #[serde(default)]
    bounds: BTreeMap<String, [f64; 2]>,
    #[serde(default)]
    golden: Option<GoldenRef>,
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
    failure: Option<String>,
    detail: String,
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
        for (k, [lo, hi]) in &c.bounds {
            if !lo.is_finite() || !hi.is_finite() || lo > hi {
                issues.push((
                    format!("case[{i}].bounds"),
                    format!("{k:?} = [{lo}, {hi}]: both finite, min not above max"),
                ));
            }
            if let Err(e) = FieldPath::parse(k) {
                issues.push((format!("case[{i}].bounds"), e.to_string()));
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
    let suite = load_suite(&a.suite)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let mut jobs = Vec::new();
    for c in &suite.case {
        jobs.push(Job::fly(
            &c.script,
            a.out.join(&c.name),
            c.plant.as_deref(),
            c.duration_s,
        ));
    }
    for g in &suite.agreement {
        for plant in ["kinematic", "jsbsim"] {
            jobs.push(Job::fly(
                &g.script,
                a.out.join(format!("{}-{plant}", g.name)),
                Some(plant),
                Some(g.horizon_s),
            ));
        }
    }
    eprintln!("gtt fidelity: {} flights, {} at a time", jobs.len(), a.jobs);
    let results = run_jobs(&jobs, a.jobs);
    let mut checks = Vec::new();
    for (c, (job, r)) in suite.case.iter().zip(jobs.iter().zip(&results)) {
        if let Err(e) = r {
            checks.push(Check {
                case: c.name.clone(),
                name: "flight".into(),
                failure: Some(e.clone()),
                detail: String::new(),
            });
            continue;
        }
        let summary = match Summary::read(&job.out.join("summary.json")) {
            Ok(s) => s,
            Err(e) => {
                checks.push(Check {
                    case: c.name.clone(),
                    name: "summary".into(),
                    failure: Some(e.to_string()),
                    detail: String::new(),
                });
                continue;
            }
        };
        let value = summary.to_value();
        for (path, [lo, hi]) in &c.bounds {
            let v = FieldPath::parse(path)
                .ok()
                .and_then(|p| p.get_json(&value).and_then(|v| v.as_f64()));
            let (failure, detail) = match v {
                Some(x) if (*lo..=*hi).contains(&x) => (None, format!("{x:.4} in [{lo}, {hi}]")),
                Some(x) => (
                    Some(format!("{path} = {x:.4}, outside [{lo}, {hi}]")),
                    format!("{x:.4} not in [{lo}, {hi}]"),
                ),
                None => (
                    Some(format!("{path}: no number in summary.json")),
                    "missing".into(),
                ),
            };
            checks.push(Check {
                case: c.name.clone(),
                name: path.clone(),
                failure,
                detail,
            });
        }
        if let Some(g) = &c.golden {
            let outcome = RunLog::read(&job.out.join("log.csv"))
                .map_err(|e| e.to_string())
                .and_then(|log| {
                    let tol = golden::read_tolerance(&g.tolerance).map_err(|e| e.to_string())?;
                    golden::check(&log, &g.dir, &tol, Limits::from_frame(&summary.frame))
                        .map_err(|e| e.to_string())
                });
            let (failure, detail) = match outcome {
                Ok(ch) if ch.drifts.is_empty() => {
                    (None, format!("{} metrics within tolerance", ch.compared))
                }
                Ok(ch) => (
                    Some(ch.describe()),
                    format!("{} of {} metrics drifted", ch.drifts.len(), ch.compared),
                ),
                Err(e) => (Some(e.clone()), e),
            };
            checks.push(Check {
                case: c.name.clone(),
                name: format!("golden {}", g.dir.display()),
                failure,
                detail,
            });
        }
    }
    let offset = suite.case.len();
    for (k, g) in suite.agreement.iter().enumerate() {
        let (kin, six) = (&jobs[offset + 2 * k], &jobs[offset + 2 * k + 1]);
        let outcome = (|| -> Result<(f64, f64), String> {
            results[offset + 2 * k].clone()?;
            results[offset + 2 * k + 1].clone()?;
            let a = RunLog::read(&kin.out.join("log.csv")).map_err(|e| e.to_string())?;
            let b = RunLog::read(&six.out.join("log.csv")).map_err(|e| e.to_string())?;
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
                Some(format!(
                    "tracks {d:.1} m apart at {t:.1} s > {} m",
                    g.max_distance_m
                )),
                format!("max distance {d:.1} m"),
            ),
            Err(e) => (Some(e.clone()), e),
        };
        checks.push(Check {
            case: g.name.clone(),
            name: format!("kinematic vs 6-DOF over {} s", g.horizon_s),
            failure,
            detail,
        });
    }
    let failed = checks.iter().filter(|c| c.failure.is_some()).count();
    write_reports(&a.out, &suite, &checks)?;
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
            c.failure.as_deref().unwrap_or(&c.detail)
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

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn write_reports(out: &Path, suite: &Suite, checks: &[Check]) -> Result<()> {
    let failed = checks.iter().filter(|c| c.failure.is_some()).count();
    let mut md = format!(
        "# Fidelity report\n\n{} checks, {} failed.\n",
        checks.len(),
        failed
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
                    .as_deref()
                    .unwrap_or(&c.detail)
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
    std::fs::write(out.join("report.md"), md)?;
    let mut j = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"{}\" failures=\"{failed}\">\n  <testsuite name=\"gtt-fidelity\" tests=\"{}\" failures=\"{failed}\">\n",
        checks.len(),
        checks.len()
    );
    for c in checks {
        let _ = write!(
            j,
            "    <testcase classname=\"{}\" name=\"{}\"",
            xml(&c.case),
            xml(&c.name)
        );
        match &c.failure {
            None => j.push_str("/>\n"),
            Some(f) => {
                let _ = writeln!(
                    j,
                    "><failure message=\"{}\">{}</failure></testcase>",
                    xml(f.lines().next().unwrap_or("")),
                    xml(f)
                );
            }
        }
    }
    j.push_str("  </testsuite>\n</testsuites>\n");
    std::fs::write(out.join("junit.xml"), j)?;
    Ok(())
}
