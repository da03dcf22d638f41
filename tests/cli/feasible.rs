//! Settings the aircraft cannot fly are refused before the flight, with
//! the arithmetic (`crates/sim/src/scenario/feasible.rs`); flown on
//! purpose with `allow_infeasible = true`, the summary and the printed
//! table say so; hard regimes the law meets by design fly and are reported.

use std::path::Path;

use gtt_sim::scenario::{LoadError, parse_str};
use gtt_sim::world::atmosphere::{G0, tas_from_cas};

use crate::support::{TempDir, gtt, script, stderr, stdout};

/// The paper script's text with `from` replaced by `to` (once, and it must
/// be there).
fn paper_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(script("paper_flight_test.toml")).unwrap();
    assert!(text.contains(from), "the paper script has no {from:?}");
    text.replacen(from, to, 1)
}

/// The refusals of a script text, as (field, line, message).
fn refusals(text: &str) -> Vec<(String, usize, String)> {
    let file = script("paper_flight_test.toml");
    match parse_str(text, &file) {
        Ok(_) => Vec::new(),
        Err(LoadError::Invalid { errors, .. }) => errors
            .into_iter()
            .map(|e| (e.field, e.line, e.message))
            .collect(),
        Err(other) => panic!("expected located errors, got {other}"),
    }
}

/// The tightest still-air turn at the paper's 18 m/s calibrated at 200 m,
/// with its 25° limit: V²/(g·tan φ), V the true airspeed.
fn paper_tightest_m() -> f64 {
    let v = tas_from_cas(18.0, 200.0);
    v * v / (G0 * 25f64.to_radians().tan())
}

#[test]
fn a_circle_tighter_than_the_bank_limit_allows_is_refused_with_the_arithmetic() {
    let tightest = paper_tightest_m();
    // 18.2 m/s true: 72.4 m (the 71 m of 18 m/s, a little wider at 200 m).
    assert!((72.0..73.0).contains(&tightest), "{tightest}");
    let text = paper_with("radius_m = 200.0", "radius_m = 20.0");
    let errs = refusals(&text);
    assert_eq!(errs.len(), 1, "{errs:?}");
    let (field, line, msg) = &errs[0];
    assert_eq!(field, "guidance.radius_m");
    let want_line = text
        .lines()
        .position(|l| l.starts_with("radius_m = 20.0"))
        .unwrap()
        + 1;
    assert_eq!(*line, want_line, "{msg}");
    assert!(
        msg.contains(&format!("{tightest:.1} m")) && msg.contains("allow_infeasible"),
        "{msg}"
    );
    // The boundary is the formula's: just inside refused, just outside not.
    let inside = paper_with(
        "radius_m = 200.0",
        &format!("radius_m = {:.2}", tightest - 0.05),
    );
    assert_eq!(refusals(&inside).len(), 1);
    let outside = paper_with(
        "radius_m = 200.0",
        &format!("radius_m = {:.2}", tightest + 0.05),
    );
    assert!(refusals(&outside).is_empty(), "{:?}", refusals(&outside));
}

#[test]
fn a_lost_comm_loiter_tighter_than_the_bank_limit_allows_is_refused() {
    let text = paper_with("radius_m = 150.0", "radius_m = 40.0");
    let errs = refusals(&text);
    assert_eq!(errs.len(), 1, "{errs:?}");
    assert_eq!(errs[0].0, "link.lost_comm.radius_m", "{errs:?}");
}

#[test]
fn an_airspeed_outside_the_models_flyable_range_is_refused_with_its_figures() {
    // 65 (km/h meant): above antex_x02's 27.8 m/s maximum level speed.
    let errs = refusals(&paper_with("airspeed_mps = 18.0", "airspeed_mps = 65.0"));
    let fast: Vec<_> = errs
        .iter()
        .filter(|e| e.0 == "aircraft.airspeed_mps")
        .collect();
    assert_eq!(fast.len(), 1, "{errs:?}");
    assert!(
        fast[0].2.contains("27.8") && fast[0].2.contains("km/h"),
        "{}",
        fast[0].2
    );
    // The stall at the 25° limit: 12 m/s / √cos 25° = 12.6 m/s.
    let stall = 12.0 / 25f64.to_radians().cos().sqrt();
    let below = paper_with(
        "airspeed_mps = 18.0",
        &format!("airspeed_mps = {:.2}", stall - 0.05),
    );
    let errs = refusals(&below);
    assert!(
        errs.iter()
            .any(|e| e.0 == "aircraft.airspeed_mps" && e.2.contains(&format!("{stall:.1} m/s"))),
        "{errs:?}"
    );
    // Just above the banked stall, the airspeed flies (its circle, 200 m,
    // is wide enough at that speed).
    let above = paper_with(
        "airspeed_mps = 18.0",
        &format!("airspeed_mps = {:.2}", stall + 0.05),
    );
    assert!(refusals(&above).is_empty(), "{:?}", refusals(&above));
}

/// Writes `text` as a script in `dir` and flies it on the kinematic plant
/// for `seconds`; returns the run's output and folder.
fn fly(dir: &Path, text: &str, seconds: &str) -> (std::process::Output, std::path::PathBuf) {
    let file = dir.join("script.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("run");
    let o = gtt()
        .args(["fly", file.to_str().unwrap(), "--plant", "kinematic"])
        .args(["--duration", seconds, "--no-figures", "--force", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    (o, out)
}

#[test]
fn an_infeasible_script_is_refused_by_fly_and_flown_on_purpose_with_allow_infeasible() {
    let dir = TempDir::new("feasible");
    let tight = paper_with("radius_m = 200.0", "radius_m = 20.0");
    let (o, out) = fly(dir.path(), &tight, "20");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("guidance.radius_m"), "{}", stderr(&o));
    assert!(!out.join("log.csv").exists());

    let on_purpose = format!("allow_infeasible = true\n{tight}");
    let (o, out) = fly(dir.path(), &on_purpose, "20");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("INFEASIBLE"), "{}", stdout(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let listed = summary["regime"]["infeasible"].as_array().unwrap();
    assert_eq!(listed.len(), 1, "{listed:?}");
    assert!(
        listed[0].as_str().unwrap().starts_with("guidance.radius_m"),
        "{listed:?}"
    );
}

#[test]
fn a_target_as_fast_as_the_uav_flies_and_its_regime_is_reported() {
    let dir = TempDir::new("regime");
    let fast = std::fs::read_to_string(script("target_at_ground_speed.toml")).unwrap();
    let (o, out) = fly(dir.path(), &fast, "5");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let notes = summary["regime"]["notes"].as_array().unwrap();
    assert!(
        notes
            .iter()
            .any(|n| n.as_str().unwrap().starts_with("fast target")),
        "{notes:?}"
    );
    assert!(summary["regime"].get("infeasible").is_none());
    // The paper flight is in no hard regime: its summary has no `regime`.
    let (o, out) = fly(
        dir.path(),
        &std::fs::read_to_string(script("paper_flight_test.toml")).unwrap(),
        "5",
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary.get("regime").is_none(), "{}", summary["regime"]);
}
