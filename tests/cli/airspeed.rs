//! Airspeed semantics (regression: the law was told the script's 18 m/s
//! calibrated airspeed as if it were true, so on a still target the 6-DOF
//! UAV sat outside its circle by 0.9 m at sea level, 4.0 m at 200 m and
//! 19.7 m at 1000 m ground elevation, and converged late).
//!
//! The script's `airspeed_mps` is the calibrated airspeed the autopilot
//! holds; every plant flies the true airspeed that gives at its altitude
//! (ISA), telemetry carries it, and the law uses it. A still target at
//! three ground elevations: the 6-DOF UAV's mean distance from the circle
//! after convergence stays within 1.5 m, and the kinematic and 6-DOF mean
//! radii agree within 1 m.
//!
//! The test isolates the airspeed: calm air, the target and the wind known
//! exactly. `still_target.toml` as it is would hide the bias under test:
//! its 1 m GPS noise through the estimator makes the UAV chase a wandering
//! estimate (the radius's standard deviation is about 8 m, so a 400 s mean
//! carries about ±2 m), its 3 m/s wind with the seed's bank conversion
//! swings y₁ by ±8–12 m, and the air-data wind estimate reads the turn's
//! α·sin φ + β·cos φ as a wind (`wind_estimate_bias_in_a_calm_turn`
//! below). Regression figures with the old loop, on this case: 4.04 m off
//! the circle at 0 m elevation, 19.72 m at 1000 m, 43.07 m at 2500 m.

use gtt_jsbsim::plant::JsbsimPlant;
use gtt_sim::aircraft::plant::{KinematicPlant, Plant};
use gtt_sim::records::log::LogRow;
use gtt_sim::runner::{RunOptions, Stop, run};
use gtt_sim::scenario::{Scenario, load};

use crate::support::{MemLog, script};

/// The mean radius after convergence, the convergence time, and the mean
/// true airspeed logged.
fn mean_radius(s: &Scenario, plant: &mut dyn Plant) -> (f64, f64, f64) {
    let mut log = MemLog::default();
    let report = run(s, plant, &mut log, RunOptions::default()).unwrap();
    assert!(matches!(report.stop, Stop::Completed), "{:?}", report.stop);
    let t0 = report.summary.convergence.time_s.expect("converges");
    let after: Vec<&LogRow> = log.0.iter().filter(|r| r.t_s >= t0).collect();
    let n = after.len() as f64;
    let rho = after
        .iter()
        .map(|r| (r.uav_n_m - r.target_n_m).hypot(r.uav_e_m - r.target_e_m))
        .sum::<f64>()
        / n;
    let tas = after.iter().map(|r| r.airspeed_tas_mps).sum::<f64>() / n;
    (rho, t0, tas)
}

#[test]
fn every_plant_flies_the_true_airspeed_at_any_elevation() {
    let mut base = load(&script("still_target.toml")).unwrap();
    base.target.estimator.kind = gtt_sim::scenario::EstimatorKind::Truth;
    base.aircraft.wind_estimator = gtt_sim::scenario::WindEstimatorKind::Truth;
    base.wind.speed_mps = 0.0;
    let r = base.guidance.radius_m;
    for elevation in [0.0, 1000.0, 2500.0] {
        let mut s = base.clone();
        s.origin.ground_elevation_m = elevation;
        let (six, t6, tas6) = mean_radius(&s, &mut JsbsimPlant::new(&s).unwrap());
        let (kin, tk, taskin) = mean_radius(&s, &mut KinematicPlant::new(&s));
        let tas = gtt_sim::world::atmosphere::tas_from_cas(
            s.aircraft.airspeed_mps,
            elevation + s.aircraft.altitude_m,
        );
        eprintln!(
            "elevation {elevation} m: 6-DOF radius {six:.2} m (converged {t6:.1} s, TAS {tas6:.2}), \
             kinematic {kin:.2} m ({tk:.1} s, TAS {taskin:.2}); ISA TAS {tas:.2} m/s"
        );
        // Every plant flies the same true airspeed (the 6-DOF autopilot
        // holds its calibrated airspeed within a few cm/s).
        assert!(
            (taskin - tas).abs() < 0.01,
            "kinematic TAS {taskin} vs {tas}"
        );
        assert!((tas6 - tas).abs() < 0.1, "6-DOF TAS {tas6} vs {tas}");
        assert!(
            (six - r).abs() <= 1.5,
            "elevation {elevation} m: the 6-DOF UAV's mean radius {six:.2} m is {:.2} m off the {r} m circle",
            six - r
        );
        assert!(
            (six - kin).abs() <= 1.0,
            "elevation {elevation} m: 6-DOF {six:.2} m and kinematic {kin:.2} m mean radii differ by {:.2} m",
            six - kin
        );
    }
}

/// The air-data wind estimate in a calm, steady 6-DOF turn: the air
/// velocity points `c` = α·sin φ + β·cos φ off the heading (the logged
/// course minus heading), so ground velocity minus true airspeed along the
/// heading is a spurious wind of magnitude 2·V·sin(c/2), at right angles to
/// the flight path, turning with the aircraft at ω = V/ρ. The first-order
/// filter of time constant τ passes a vector turning at ω attenuated to
/// 1/√(1 + (ωτ)²) and late by atan(ωτ), which turns part of it along the
/// path: W_t = |ŵ|·sin(atan(ωτ)), the ground speed the law computes is low
/// by that, and the circle it flies is wider. Checked: the estimate's
/// magnitude and its along-track part within 10 % of the derivation, and
/// the UAV outside the circle by more than with the wind known (so the
/// mechanism is the one measured).
#[test]
fn wind_estimate_bias_in_a_calm_turn() {
    let mut s = load(&script("still_target.toml")).unwrap();
    s.target.estimator.kind = gtt_sim::scenario::EstimatorKind::Truth;
    s.wind.speed_mps = 0.0;
    let tau = s.vehicle().adaptor.onboard.wind_estimate_tau_s;
    let mut log = MemLog::default();
    run(
        &s,
        &mut JsbsimPlant::new(&s).unwrap(),
        &mut log,
        RunOptions::default(),
    )
    .unwrap();
    let steady: Vec<&LogRow> = log.0.iter().filter(|r| r.t_s >= 450.0).collect();
    let n = steady.len() as f64;
    let mean = |f: &dyn Fn(&LogRow) -> f64| steady.iter().map(|r| f(r)).sum::<f64>() / n;
    let crab = mean(&|r| gtt_guidance::angle::wrap_pi(r.course_rad - r.heading_rad));
    let v = mean(&|r| r.airspeed_tas_mps);
    let rho = mean(&|r| (r.uav_n_m - r.target_n_m).hypot(r.uav_e_m - r.target_e_m));
    let x = v / rho * tau;
    let spurious = 2.0 * v * (crab / 2.0).sin().abs();
    let want = spurious / (1.0 + x * x).sqrt();
    let got = mean(&|r| r.wind_est_n_mps.hypot(r.wind_est_e_mps));
    let along =
        mean(&|r| -(r.wind_est_n_mps * r.course_rad.cos() + r.wind_est_e_mps * r.course_rad.sin()));
    let want_along = want * x.atan().sin();
    eprintln!(
        "crab {:.3} deg, TAS {v:.2} m/s, radius {rho:.2} m, ωτ {x:.2}: estimate {got:.3} m/s \
         (derived {want:.3}), along-track {along:.3} m/s (derived {want_along:.3})",
        crab.to_degrees()
    );
    assert!(
        crab.abs() > 0.1f64.to_radians(),
        "no crab in the turn: {crab}"
    );
    assert!(
        (got / want - 1.0).abs() < 0.1,
        "estimate {got} vs derived {want}"
    );
    assert!(
        (along.abs() / want_along - 1.0).abs() < 0.1,
        "along-track {along} vs derived {want_along}"
    );
    // With the wind known the same turn sits closer to the circle.
    let mut known = s.clone();
    known.aircraft.wind_estimator = gtt_sim::scenario::WindEstimatorKind::Truth;
    let mut log2 = MemLog::default();
    run(
        &known,
        &mut JsbsimPlant::new(&known).unwrap(),
        &mut log2,
        RunOptions::default(),
    )
    .unwrap();
    let rho_known = log2
        .0
        .iter()
        .filter(|r| r.t_s >= 450.0)
        .map(|r| (r.uav_n_m - r.target_n_m).hypot(r.uav_e_m - r.target_e_m))
        .sum::<f64>()
        / n;
    eprintln!("radius with the air-data estimate {rho:.2} m, with the wind known {rho_known:.2} m");
    assert!(rho > rho_known + 0.2, "{rho} vs {rho_known}");
}
