//! The target estimate on the paper's flight in 6-DOF: the default IMM
//! meets the goal the project set when it became the default (y₁ RMS after
//! convergence ≤ 12 m, a requirement), beats the
//! constant-acceleration filter it replaced on tracking and on aileron
//! wear, and the true target remains the reference below both.

use crate::support::{TempDir, fly_6dof, script};

/// Flies the paper script with `kind` as its estimator; returns y₁ RMS
/// after convergence (m) and the aileron's total variation (°/min).
fn fly(dir: &std::path::Path, kind: &str) -> (f64, f64) {
    let text = std::fs::read_to_string(script("paper_flight_test.toml"))
        .unwrap()
        .replace("kind = \"imm\"", &format!("kind = \"{kind}\""));
    assert!(text.contains(&format!("kind = \"{kind}\"")));
    let s = fly_6dof(dir, kind, &text);
    (
        s["after_convergence"]["y1_rms_m"].as_f64().unwrap(),
        s["surfaces"]["whole_run"]["aileron"]["tv_per_min"]
            .as_f64()
            .unwrap(),
    )
}

#[test]
fn imm_estimator_meets_its_y1_goal_and_beats_constant_acceleration() {
    let dir = TempDir::new("estimator");
    let (imm, imm_wear) = fly(dir.path(), "imm");
    let (kalman, kalman_wear) = fly(dir.path(), "kalman");
    let (truth, _) = fly(dir.path(), "truth");
    // 12 m: the goal as set (a requirement, not a measurement).
    assert!(imm <= 12.0, "the IMM's y1 RMS {imm:.2} m, the goal 12 m");
    assert!(
        imm < kalman,
        "IMM {imm:.2} m, constant acceleration {kalman:.2} m"
    );
    assert!(truth < imm, "the true target {truth:.2} m, IMM {imm:.2} m");
    assert!(
        imm_wear < kalman_wear,
        "aileron TV: IMM {imm_wear:.1}, constant acceleration {kalman_wear:.1} deg/min"
    );
}
