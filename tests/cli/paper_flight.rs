//! The paper's flight on the kinematic plant: y₁ and ψ̃ bounded after
//! convergence, with bounds derived here.
//!
//! # Where the errors come from
//!
//! Linearised about the circle, the law gives ÿ₁ + g₁ẏ₁ + ω_n²y₁ = V_t δ,
//! with ω_n = V_t√g₂ and δ the error between the course rate the law
//! commands and the one flown. Three sources matter:
//!
//! 1. **The seed's Eq. 46 in wind.** The bank turns the heading; the course
//!    then turns at ḣU₀(U₀ + w_h)/V_g², a relative error ≈ w_h/U₀ that
//!    swings with amplitude W/U₀ = 3/18 = 0.17 around the orbit. On a
//!    200 m circle the commanded rate is ≈ V/R = 0.09 rad/s, so
//!    |δ| ≈ 0.015 rad/s at the orbit frequency ω ≈ 0.09 rad/s. The loop's
//!    gain there is V_t/|ω_n² − ω² + j g₁ω| = 18/0.0226 ≈ 800 m per rad/s:
//!    a y₁ oscillation of ≈ 12 m amplitude. The `heading-rate` conversion
//!    removes it.
//! 2. **The target estimate.** A constant error Δ in the target's normal
//!    speed shifts y₁ by g₁Δ/(g₂V_t²) ≈ 37 m per m/s (V_t = 15 m/s). The
//!    Kalman filter's velocity error is ≈ 1 m/s (1σ, per axis) with a
//!    correlation time of ≈ 5 s; the loop's slow pole ω_n²/g₁ ≈ 0.04 s⁻¹
//!    (25 s) passes ≈ √(5/25) ≈ 0.45 of it: ≈ 17 m (1σ) of y₁.
//! 3. **The link**: a 1 Hz zero-order hold plus 0.4 s latency delays the
//!    command by ≈ 0.9 s; against a course rate varying by ±0.015 rad/s at
//!    0.09 rad/s that is a δ of ≈ 0.001 rad/s: ≈ 1 m. Negligible.
//!
//! Bounds on the loiter legs as scripted: max |y₁| ≤ 12 + 3·17 ≈ 63 m, RMS
//! ≤ √(8.5² + 17²) ≈ 19 m (8.5 m is the RMS of a 12 m sinusoid). ψ̃ is
//! ẏ₁/V_t in the loop: the 12 m term gives 12·0.09/18 = 0.06 rad, the
//! estimator term its own ψ̄_d error ≈ Δ/V_t = 1/15 rad (1σ): RMS
//! ≤ √(0.042² + 0.067²) ≈ 0.08 rad = 4.5°, bounded at 3× for the turns
//! between legs: 14°.

use gtt_sim::aircraft::plant::KinematicPlant;
use gtt_sim::ground::laws::LawSpec;
use gtt_sim::records::summary::{ErrorStats, Summary};
use gtt_sim::runner::{RunOptions, Stop, run};
use gtt_sim::scenario::{EstimatorKind, Scenario, load};

use crate::support::{MemLog, script};

fn fly(s: &Scenario) -> (Summary, MemLog) {
    let mut plant = KinematicPlant::new(s);
    let mut log = MemLog::default();
    let report = run(s, &mut plant, &mut log, RunOptions::default()).unwrap();
    assert!(matches!(report.stop, Stop::Completed));
    (report.summary, log)
}

fn leg(summary: &Summary, k: usize) -> ErrorStats {
    summary
        .legs
        .iter()
        .find(|l| l.leg == k)
        .and_then(|l| l.after_convergence)
        .unwrap()
}

#[test]
fn kinematic_paper_flight_keeps_y1_and_course_error_within_derived_bounds() {
    let s = load(&script("paper_flight_test.toml")).unwrap();
    let (summary, log) = fly(&s);
    let t_conv = summary.convergence.time_s.expect("converges");
    // ~2 km of approach at 18 m/s plus the ~25 s slow pole: well inside
    // the first leg (150 s), so that every leg is judged after convergence.
    let first_leg = s.target.leg[0].duration_s;
    assert!(t_conv < first_leg, "converged at {t_conv} s");
    for k in [0, 1, 3] {
        let st = leg(&summary, k);
        assert!(
            st.y1_max_m <= 63.0,
            "leg {k}: max |y1| {:.1} m > 63 m",
            st.y1_max_m
        );
        assert!(
            st.y1_rms_m <= 19.0,
            "leg {k}: y1 RMS {:.1} m > 19 m",
            st.y1_rms_m
        );
        assert!(
            st.psi_tilde_rms_rad <= 14f64.to_radians(),
            "leg {k}: ψ̃ RMS {:.1}°",
            st.psi_tilde_rms_rad.to_degrees()
        );
    }
    // The fast leg: the target at 15 m/s against the UAV's ≈ 15.2 m/s ground
    // speed into the wind. The estimate's ±1 m/s noise makes the target
    // outrun the UAV at times (the guard), and the UAV falls behind on the
    // circle; it must stay within half a radius (the script's 200 m) of it.
    let fast = leg(&summary, 2);
    let half_radius = s.guidance.radius_m / 2.0;
    assert!(
        fast.y1_max_m <= half_radius,
        "fast leg: max |y1| {:.1} m",
        fast.y1_max_m
    );
    // The guard acts only where the target nears the UAV's ground speed:
    // on the fast leg or within the 30 s after it (the estimate lags: the
    // filter's ≈ 5 s correlation time and the loop's ≈ 25 s slow pole).
    let fast_leg_end: f64 = s.target.leg[..3].iter().map(|l| l.duration_s).sum();
    for row in &log.0 {
        if !row.guard.is_empty() {
            assert!(
                row.target_leg == 2 || (row.target_leg == 3 && row.t_s < fast_leg_end + 30.0),
                "unexpected guard {} at t = {:.1} s (leg {})",
                row.guard,
                row.t_s,
                row.target_leg
            );
        }
    }
    // The seed's Fig. 12 shows brief bank saturation; here it must stay
    // brief: under 5 % of the time after convergence (a choice, not a
    // derivation: the target's three turns, 90°, 90° and 120° at 6°/s, last
    // 50 s, ≈ 7 % of the ≈ 750 s after convergence, so a bank saturated
    // through every turn fails it).
    let after = summary.after_convergence.unwrap();
    assert!(
        after.bank_saturation_fraction < 0.05,
        "bank saturated {:.1} %",
        100.0 * after.bank_saturation_fraction
    );
}

/// With the target known exactly and a fast link, only source 1 is left:
/// the ≈ 12 m oscillation (bound 18 m: 1.5× for the harmonics the
/// first-order expansion drops). Legs 1 and 3 start long after convergence.
///
/// The heading-rate conversion removes source 1. What remains on the long
/// loiter of leg 3 is the bank lag: τ = 0.8 s against a course rate varying
/// by ±0.015 rad/s at 0.09 rad/s gives δ ≈ 0.001 rad/s, ≈ 1 m of y₁; bound
/// 5 m. Leg 1 also holds the target's two 90° turns, whose transients the
/// conversion does not touch: there it must only do better.
#[test]
fn seed_turn_conversion_leaves_its_derived_oscillation_and_heading_rate_removes_it() {
    let mut s = load(&script("paper_flight_test.toml")).unwrap();
    s.target.estimator.kind = EstimatorKind::Truth;
    s.link.rate_hz = 20.0;
    s.link.latency_s = 0.0;
    s.link.jitter_s = 0.0;
    s.link.loss = Default::default();
    let (seed_summary, _) = fly(&s);
    let LawSpec::MovingPath(law) = &mut s.guidance.law else {
        panic!("the paper script flies the moving-path law")
    };
    law.turn = gtt_guidance::TurnConversion::HeadingRate;
    let (fixed_summary, _) = fly(&s);
    for k in [1, 3] {
        let a = leg(&seed_summary, k);
        assert!(
            a.y1_max_m <= 18.0,
            "leg {k}, seed conversion: max |y1| {:.1} m > 18 m",
            a.y1_max_m
        );
        // The derived oscillation is there (so the test fails if the plant
        // stopped modelling heading vs course): at least 5 m, under half
        // the derived 12 m, far above the ≈ 1 m the bank lag alone leaves.
        assert!(
            a.y1_max_m >= 5.0,
            "leg {k}: max |y1| {:.1} m: the wind effect vanished?",
            a.y1_max_m
        );
    }
    let (seed1, fixed1) = (leg(&seed_summary, 1), leg(&fixed_summary, 1));
    assert!(
        fixed1.y1_rms_m < seed1.y1_rms_m,
        "leg 1: {:.2} m vs {:.2} m",
        fixed1.y1_rms_m,
        seed1.y1_rms_m
    );
    let (seed3, fixed3) = (leg(&seed_summary, 3), leg(&fixed_summary, 3));
    assert!(
        fixed3.y1_max_m <= 5.0,
        "leg 3, heading-rate conversion: max |y1| {:.2} m > 5 m",
        fixed3.y1_max_m
    );
    // Derived above: ≈ 1 m of amplitude (0.7 m RMS) left against the
    // seed's 12 m sinusoid (8.5 m RMS), a ratio ≈ 0.08; 0.4 leaves 5× for
    // the harmonics and the bank lag's own shape.
    assert!(
        fixed3.y1_rms_m <= 0.4 * seed3.y1_rms_m,
        "leg 3: heading-rate conversion RMS {:.2} m vs seed {:.2} m",
        fixed3.y1_rms_m,
        seed3.y1_rms_m
    );
    // README.md quotes both ('Options the seed's law gets here').
    let loiter = "it cuts y₁ RMS on the long loiter from";
    crate::readme_figures::assert_quoted(loiter, 0, seed3.y1_rms_m);
    crate::readme_figures::assert_quoted(loiter, 1, fixed3.y1_rms_m);
}
