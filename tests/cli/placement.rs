//! `[guidance] placement = "onboard"`: the law on the aircraft, at the
//! onboard computer's rate on its own state, flying the target estimate
//! the ground sends up (dead-reckoned to each instant); the watchdog then
//! judges the age of the target data.

use gtt_sim::scenario::parse_str;

use crate::support::{TempDir, fly_6dof as fly, gtt, repo, script, stderr};

/// The paper's flight with the target known exactly and the heading-rate
/// conversion, so that the link is what is left: onboard, the law acts on
/// the aircraft's state ten times a second instead of on 1 Hz telemetry
/// 0.4 s old, and tracks closer.
#[test]
fn onboard_placement_runs_the_law_at_the_onboard_rate_and_tracks_closer() {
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
    // Onboard, the law runs once per onboard step: the flight's duration
    // (the script's duration_s) times the onboard computer's rate (the
    // aircraft's gtt.toml, [onboard] rate_hz), less the few steps before
    // the first target data arrives: 5 % margin. On the ground it runs
    // once per telemetry packet that arrives (the script's link rate_hz
    // times duration_s), at most: the 5 % margin only allows for rounding
    // at the ends, since lost packets can only lower the count.
    let scenario = parse_str(&base, &script("paper_flight_test.toml")).unwrap();
    let gtt_toml = std::fs::read_to_string(repo().join("aircraft/antex_x02/gtt.toml"))
        .unwrap()
        .parse::<toml_edit::DocumentMut>()
        .unwrap();
    let onboard_hz = gtt_toml["onboard"]["rate_hz"]
        .as_integer()
        .map(|r| r as f64)
        .or_else(|| gtt_toml["onboard"]["rate_hz"].as_float())
        .unwrap();
    let onboard_steps = scenario.duration_s * onboard_hz;
    let packets = scenario.duration_s * scenario.link.rate_hz;
    assert!(
        onboard_hz > 2.0 * scenario.link.rate_hz,
        "the rates to tell apart"
    );
    let evals = |s: &serde_json::Value| s["law_evaluations"].as_f64().unwrap();
    assert!(
        evals(&onboard) > 0.95 * onboard_steps,
        "{} of {onboard_steps}",
        evals(&onboard)
    );
    assert!(
        evals(&ground) < 1.05 * packets,
        "{} of {packets}",
        evals(&ground)
    );
}

/// The link outage script's 10 s outage, with the law onboard: the
/// watchdog sees no target data and goes through hold to one lost-comm
/// episode and back, as it does for commands with the law on the ground.
#[test]
fn onboard_placement_watchdog_judges_the_target_data_s_age() {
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
    // Time in hold: from overdue (1.5 link periods after the last data,
    // 1.5 s at the script's 1 Hz) to lost-comm (hold_s = 5 s after it),
    // 5 − 1.5 = 3.5 s here, plus the brief holds a jitter-delayed packet can
    // make at any time; the range allows ±0.5 s of jitter and timing on the
    // outage's episode and up to 2.5 s of such brief holds.
    let sc = parse_str(&text, &script("link_outage.toml")).unwrap();
    let expected = sc.link.hold_s - 1.5 / sc.link.rate_hz;
    let hold = s["link"]["hold_s"].as_f64().unwrap();
    assert!(
        (expected - 0.5..=expected + 2.5).contains(&hold),
        "hold {hold} s, the outage's episode {expected} s"
    );
}

/// Compensating the link's latency means nothing with the law onboard:
/// asking for both is refused, located.
#[test]
fn onboard_placement_refuses_latency_compensation() {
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
