//! `[guidance] placement = "onboard"`: the law on the aircraft, at the
//! onboard computer's rate on its own state, flying the target estimate
//! the ground sends up (dead-reckoned to each instant); the watchdog then
//! judges the age of the target data.

use crate::support::{TempDir, fly_6dof as fly, gtt, script, stderr};

/// The paper's flight with the target known exactly and the heading-rate
/// conversion, so that the link is what is left: onboard, the law acts on
/// the aircraft's state ten times a second instead of on 1 Hz telemetry
/// 0.4 s old, and tracks closer.
#[test]
fn the_law_onboard_runs_at_the_onboard_rate_and_tracks_closer() {
    let dir = TempDir::new("placement");
    let base = std::fs::read_to_string(script("paper_flight_test.toml"))
        .unwrap()
        .replace("kind = \"imm\"", "kind = \"truth\"")
        .replace(
            "ground_speed = \"seed\"",
            "ground_speed = \"seed\"\nturn = \"heading-rate\"",
        );
    let ground = fly(dir.path(), "ground", &base);
    let onboard = fly(
        dir.path(),
        "onboard",
        &base.replace(
            "bank_limit_deg = 25.0",
            "placement = \"onboard\"\nbank_limit_deg = 25.0",
        ),
    );
    let y1 = |s: &serde_json::Value| s["after_convergence"]["y1_rms_m"].as_f64().unwrap();
    assert!(
        y1(&onboard) < y1(&ground),
        "onboard {:.2} m, ground {:.2} m",
        y1(&onboard),
        y1(&ground)
    );
    // antex_x02's onboard computer runs at 10 Hz (its gtt.toml); the
    // ground answers each 1 Hz telemetry packet that arrives.
    let evals = |s: &serde_json::Value| s["law_evaluations"].as_f64().unwrap();
    assert!(evals(&onboard) > 0.95 * 820.0 * 10.0, "{}", evals(&onboard));
    assert!(evals(&ground) < 1.05 * 820.0, "{}", evals(&ground));
}

/// The link outage script's 10 s outage, with the law onboard: the
/// watchdog sees no target data and goes through hold to one lost-comm
/// episode and back, as it does for commands with the law on the ground.
#[test]
fn onboard_the_watchdog_judges_the_target_data_s_age() {
    let dir = TempDir::new("placement-outage");
    let text = std::fs::read_to_string(script("link_outage.toml"))
        .unwrap()
        .replace("[guidance]\n", "[guidance]\nplacement = \"onboard\"\n");
    assert!(text.contains("placement = \"onboard\""));
    let s = fly(dir.path(), "outage", &text);
    assert_eq!(
        s["link"]["lost_comm_entries"].as_u64(),
        Some(1),
        "{}",
        s["link"]
    );
    let hold = s["link"]["hold_s"].as_f64().unwrap();
    assert!((3.0..=6.0).contains(&hold), "hold {hold} s");
}

/// Compensating the link's latency means nothing with the law onboard:
/// asking for both is refused, located.
#[test]
fn latency_compensation_onboard_is_refused() {
    let dir = TempDir::new("placement-refused");
    let f = dir.path().join("both.toml");
    std::fs::write(
        &f,
        std::fs::read_to_string(script("paper_flight_test.toml"))
            .unwrap()
            .replace(
                "bank_limit_deg = 25.0",
                "placement = \"onboard\"\nlatency_compensation = true\nbank_limit_deg = 25.0",
            ),
    )
    .unwrap();
    let o = gtt()
        .args(["fly", &f.display().to_string(), "--out"])
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains(
            "field `guidance.latency_compensation`: applies to placement = \"ground\" only"
        ),
        "{err}"
    );
    assert!(err.contains("both.toml:"), "{err}");
}
