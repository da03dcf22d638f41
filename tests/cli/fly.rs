//! `gtt fly`: outputs, a non-empty output folder, the not-yet-built jsbsim
//! plant, and an interrupted run that keeps its log.

use crate::support::{TempDir, run, script, stderr, stdout};

#[test]
fn fly_writes_a_full_rate_log_and_a_self_consistent_summary() {
    let dir = TempDir::new("fly");
    let s = script("still_target.toml");
    let o = run(&[
        "fly",
        s.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
        "--plant",
        "ideal",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("still_target (ideal plant, seed 2)") && out.contains("converged  at"),
        "{out}"
    );
    let log = std::fs::read_to_string(dir.path().join("log.csv")).unwrap();
    let header = log.lines().next().unwrap();
    for col in [
        "t_s",
        "uav_n_m",
        "uav_e_m",
        "alt_m",
        "course_rad",
        "heading_rad",
        "airspeed_cas_mps",
        "airspeed_tas_mps",
        "ground_speed_mps",
        "bank_rad",
        "bank_cmd_rad",
        "airspeed_cmd_mps",
        "target_n_m",
        "target_e_m",
        "target_speed_mps",
        "target_course_rad",
        "wind_n_mps",
        "wind_e_mps",
        "y1_m",
        "psi_tilde_rad",
        "link_latency_s",
        "link_up",
        "watchdog_state",
        "guard",
        "aileron_rad",
        "elevator_rad",
        "rudder_rad",
        "throttle",
    ] {
        assert!(header.split(',').any(|c| c == col), "missing column {col}");
    }
    // One row per 1/log_rate_hz over duration_s (the script's), both ends
    // included, under the header.
    let sc = gtt_sim::scenario::load(&s).unwrap();
    let rows = (sc.duration_s * sc.log_rate_hz).round() as u64 + 1;
    assert_eq!(log.lines().count() as u64, 1 + rows);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["complete"], true);
    assert_eq!(summary["plant"], "ideal");
    // The summary agrees with itself: converged means the errors after
    // convergence are within the whole run's, and the criterion's bound
    // held at convergence.
    let t_conv = summary["convergence"]["time_s"].as_f64().unwrap();
    assert!(t_conv > 0.0 && t_conv < sc.duration_s);
    let after = &summary["after_convergence"];
    let whole = &summary["whole_run"];
    assert_eq!(whole["samples"], rows);
    assert!(after["samples"].as_u64().unwrap() < rows);
    assert!(after["y1_max_m"].as_f64().unwrap() <= whole["y1_max_m"].as_f64().unwrap());
    assert!(after["y1_p95_m"].as_f64().unwrap() <= after["y1_max_m"].as_f64().unwrap());
    // The ideal plant's law answers each telemetry packet: one per
    // 1/link.rate_hz over the flight (no loss on this script's link).
    assert_eq!(
        summary["law_evaluations"],
        (sc.duration_s * sc.link.rate_hz).round() as u64
    );
}

#[test]
fn fly_refuses_a_non_empty_output_folder_without_force() {
    let dir = TempDir::new("force");
    std::fs::write(dir.path().join("notes.txt"), "keep me").unwrap();
    let s = script("still_target.toml");
    let args = [
        "fly",
        s.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ];
    let o = run(&args);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("is not empty; pass --force"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("log.csv").exists());
    let mut forced = args.to_vec();
    forced.push("--force");
    let o = run(&forced);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("log.csv").exists());
    assert_eq!(
        std::fs::read_to_string(dir.path().join("notes.txt")).unwrap(),
        "keep me"
    );
}

/// A flight shortened by `--duration` to end before the script's own
/// `[metrics] settle_s` is refused at that field (its `after_settling`
/// statistics would have nothing to measure), as the script with that
/// `duration_s` written in it is; one that ends after it flies.
#[test]
fn a_duration_that_ends_before_the_scripts_settling_time_is_refused() {
    let dir = TempDir::new("shortened");
    let s = script("poor_link.toml");
    let text = std::fs::read_to_string(&s).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("settle_s = 200"))
        .expect("poor_link.toml judges after 200 s")
        + 1;
    let fly = |seconds: &str| {
        run(&[
            "fly",
            s.to_str().unwrap(),
            "--plant",
            "kinematic",
            "--no-figures",
            "--force",
            "--duration",
            seconds,
            "--out",
            dir.path().to_str().unwrap(),
        ])
    };
    let o = fly("20");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&format!("poor_link.toml:{line}:"))
            && e.contains("metrics.settle_s")
            && e.contains("shortened to 20 s"),
        "{e}"
    );
    assert!(!dir.path().join("log.csv").exists());
    let o = fly("210");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}
