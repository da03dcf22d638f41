//! Latency compensation (`[guidance] latency_compensation`) on the paper's
//! flight in 6-DOF with the target known exactly, so that the link's delay
//! is the error left to remove: evaluating the law where the aircraft will
//! be when the command takes effect tracks closer than evaluating it where
//! the telemetry says it was. (With the estimated target it does not help:
//! the estimate's own error dominates the link's delay.)

use crate::support::{TempDir, fly_6dof, script};

fn y1_rms(dir: &std::path::Path, compensate: bool) -> (f64, f64) {
    let text = std::fs::read_to_string(script("paper_flight_test.toml"))
        .unwrap()
        .replace("kind = \"imm\"", "kind = \"truth\"")
        .replace(
            "bank_limit_deg = 25.0",
            &format!("latency_compensation = {compensate}\nbank_limit_deg = 25.0"),
        )
        .replace(
            "ground_speed = \"seed\"",
            "ground_speed = \"seed\"\nturn = \"heading-rate\"",
        );
    assert!(text.contains("kind = \"truth\"") && text.contains("turn = \"heading-rate\""));
    let s = fly_6dof(dir, &format!("lc-{compensate}"), &text);
    let a = &s["after_convergence"];
    (
        a["y1_rms_m"].as_f64().unwrap(),
        a["psi_tilde_rms_rad"].as_f64().unwrap(),
    )
}

#[test]
fn latency_compensation_tracks_closer_on_the_true_target() {
    let dir = TempDir::new("latency");
    let (plain, plain_psi) = y1_rms(dir.path(), false);
    let (compensated, compensated_psi) = y1_rms(dir.path(), true);
    assert!(
        compensated < plain && compensated_psi < plain_psi,
        "y1 RMS {compensated:.2} m, psi~ RMS {compensated_psi:.4} rad compensated; {plain:.2} m, {plain_psi:.4} rad not"
    );
}
