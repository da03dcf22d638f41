//! A suite's checks: each case's flight, bounds and golden profile, and
//! each agreement's two tracks.

use std::time::Instant;

use gtt_analysis::RunLog;
use gtt_analysis::golden;
use gtt_sim::records::summary::Summary;

use super::suite::{Agreement, BOUND_KINDS, Case, Flown};
use crate::check::{CheckOutcome, Failure};
use crate::pool::{Job, Outcome};

/// Every check of a flown suite: the cases', then the agreements'.
pub(super) fn all(f: &Flown<'_>) -> Vec<CheckOutcome> {
    let mut checks = Vec::new();
    for (c, (job, r)) in f.suite.case.iter().zip(f.jobs.iter().zip(f.results)) {
        case_checks(c, job, r, &mut checks);
    }
    let offset = f.suite.case.len();
    for (k, g) in f.suite.agreement.iter().enumerate() {
        let pair = [offset + 2 * k, offset + 2 * k + 1];
        checks.push(agreement_check(
            g,
            [&f.jobs[pair[0]], &f.jobs[pair[1]]],
            [&f.results[pair[0]], &f.results[pair[1]]],
        ));
    }
    checks
}

/// A case's checks: its flight, then each bound, then its golden profile.
fn case_checks(c: &Case, job: &Job, flown: &Outcome, checks: &mut Vec<CheckOutcome>) {
    let check = |name: String, failure, detail, time| CheckOutcome {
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
    match crate::verdict::figure(value, path) {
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
fn agreement_check(g: &Agreement, jobs: [&Job; 2], flown: [&Outcome; 2]) -> CheckOutcome {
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
    CheckOutcome {
        case: g.name.clone(),
        name: format!("kinematic vs 6-DOF over {} s", g.horizon_s),
        failure,
        detail,
        time: flown[0].wall + flown[1].wall + started.elapsed(),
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

/// The kind a stored check has: its bound's kind, or what it checks.
pub(super) fn check_kind(c: &CheckOutcome) -> &'static str {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A bound is met inside its limits (both included), not met outside,
    /// and not met where the summary has no number.
    #[test]
    fn a_bound_is_met_missed_or_missing() {
        let v = serde_json::json!({ "convergence": { "time_s": 40.0 }, "legs": [] });
        let (f, detail) = bound_check("physical", &v, "convergence.time_s", 0.0, 40.0);
        assert!(f.is_none(), "{detail}");
        let (f, detail) = bound_check("regression", &v, "convergence.time_s", 0.0, 39.0);
        let f = f.unwrap();
        assert_eq!((f.kind, f.error), ("regression", false));
        assert_eq!(f.message, "convergence.time_s = 40.0000, outside [0, 39]");
        assert_eq!(detail, "40.0000 not in [0, 39]");
        let (f, detail) = bound_check("physical", &v, "legs[0].end_s", 0.0, 1.0);
        assert!(f.unwrap().message.contains("no number there"));
        assert_eq!(detail, "missing");
    }

    #[test]
    fn a_stored_check_is_kinded_by_its_name() {
        let check = |name: &str| CheckOutcome {
            case: "c".into(),
            name: name.into(),
            failure: None,
            detail: String::new(),
            time: std::time::Duration::ZERO,
        };
        assert_eq!(check_kind(&check("physical: a.b")), "physical");
        assert_eq!(check_kind(&check("regression: a.b")), "regression");
        assert_eq!(check_kind(&check("golden tests/golden/x")), "golden");
        assert_eq!(check_kind(&check("flight")), "flight");
        assert_eq!(
            check_kind(&check("kinematic vs 6-DOF over 60 s")),
            "agreement"
        );
    }
}
