//! Closed-loop behaviour of the seed's law on the seed's own kinematics.

use std::f64::consts::PI;

use gtt_guidance::angle::wrap_pi;
use gtt_guidance::{Direction, GroundSpeedModel, MovingPathLaw, MovingPathParams};

use crate::support::{Cases, LoopEnv, LoopState, Turn, rk4_step};

fn law(direction: Direction, model: GroundSpeedModel, bank_limit_deg: f64) -> MovingPathLaw {
    MovingPathLaw::new(MovingPathParams {
        ground_speed: model,
        bank_limit_rad: bank_limit_deg.to_radians(),
        ..MovingPathParams::paper(direction)
    })
    .unwrap()
}

/// Eq. 44: along the seed's kinematics (ẋ = V_t cos ψ, ẏ = V_t sin ψ,
/// ψ̇ = ψ̇_cmd, constant airspeed and wind) V₁ obeys V̇₁ = −(g₁/g₂)ψ̃².
/// Integrated: V₁(t) − V₁(0) = −I(t) with I = ∫(g₁/g₂)ψ̃² dt, which RK4
/// integrates alongside the state. Any error in ṡ, P (every term of ρ',
/// Eq. 34), Γ (Eq. 35/38) or the two y₁ terms of Eq. 43 breaks the
/// identity by far more than 1e-3; RK4 at 5 ms keeps its own error below
/// 1e-6 relative.
#[test]
fn lyapunov_identity_holds_on_closed_loop_trajectories() {
    let mut cases = Cases::new(0x5EED_0044);
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    for case in 0..48 {
        let direction = if case % 2 == 0 {
            Direction::Cw
        } else {
            Direction::Ccw
        };
        let model = if case % 4 < 2 {
            GroundSpeedModel::Paper
        } else {
            GroundSpeedModel::WindTriangle
        };
        // Bank limit just below 90°: the identity concerns the unlimited ψ̇.
        let l = law(direction, model, 89.9);
        let range = cases.uniform(60.0, 2000.0);
        let bearing = cases.uniform(-PI, PI);
        let wind_speed = cases.uniform(0.0, 5.0);
        let wind_dir = cases.uniform(-PI, PI);
        let env = LoopEnv {
            airspeed: 18.0,
            wind_n: wind_speed * wind_dir.cos(),
            wind_e: wind_speed * wind_dir.sin(),
            target_accel: cases.uniform(-0.005, 0.01),
            target_turn: cases.uniform(-0.03, 0.03),
        };
        let mut s = LoopState {
            x: range * bearing.cos(),
            y: range * bearing.sin(),
            psi: cases.uniform(-PI, PI),
            xr: 0.0,
            yr: 0.0,
            vr: cases.uniform(1.0, 7.0),
            psir: cases.uniform(-PI, PI),
            integral: 0.0,
        };
        let dt = 0.005;
        let (_, t0) = rk4_step(&l, &s, &env, dt, Turn::Raw);
        let v0 = l.lyapunov(&t0);
        for step in 1..=(240.0 / dt) as usize {
            let (next, terms) = rk4_step(&l, &s, &env, dt, Turn::Raw);
            assert!(
                terms.guards.is_empty(),
                "case {case}: guard {} acted",
                terms.guards
            );
            s = next;
            if step % 2000 == 0 {
                let (_, now) = rk4_step(&l, &s, &env, dt, Turn::Raw);
                let dv = l.lyapunov(&now) - v0;
                if s.integral > 1e-6 * v0 {
                    let rel = (dv + s.integral).abs() / s.integral;
                    worst = worst.max(rel);
                    assert!(
                        rel <= 1e-3,
                        "case {case} t={:.0}s: ΔV₁={dv:.6e}, −∫(g₁/g₂)ψ̃²={:.6e}, rel {rel:.2e}",
                        step as f64 * dt,
                        -s.integral
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(
        checked > 400,
        "only {checked} checkpoints had a non-trivial integral"
    );
    eprintln!("Lyapunov identity: worst relative error {worst:.2e} over {checked} checkpoints");
}

/// A control check for the test above: a law with one term of P dropped
/// (the target's course-rate term of Eq. 34) must violate the identity on
/// a turning target, or the identity test could not catch such a bug.
#[test]
fn lyapunov_identity_detects_a_missing_feedforward_term() {
    let l = law(Direction::Cw, GroundSpeedModel::Paper, 89.9);
    let env = LoopEnv {
        airspeed: 18.0,
        wind_n: 2.0,
        wind_e: -1.0,
        target_accel: 0.0,
        target_turn: 0.03,
    };
    // Run the loop while telling the law the target does not turn: the law
    // is then wrong about ρ' and the identity fails.
    let blind = LoopEnv {
        target_turn: 0.0,
        ..env
    };
    let mut s = LoopState {
        x: 600.0,
        y: -300.0,
        psi: 1.0,
        xr: 0.0,
        yr: 0.0,
        vr: 6.0,
        psir: 0.3,
        integral: 0.0,
    };
    let (_, t0) = rk4_step(&l, &s, &env, 0.01, Turn::Raw);
    let v0 = l.lyapunov(&t0);
    let mut worst: f64 = 0.0;
    for step in 1..=30_000 {
        // Target integrates with the true turn rate; the law sees none.
        let (mut next, _) = rk4_step(&l, &s, &blind, 0.01, Turn::Raw);
        let (truth, _) = rk4_step(&l, &s, &env, 0.01, Turn::Raw);
        next.psir = truth.psir;
        next.xr = truth.xr;
        next.yr = truth.yr;
        s = next;
        if step % 1000 == 0 {
            let (_, now) = rk4_step(&l, &s, &blind, 0.01, Turn::Raw);
            worst = worst.max((l.lyapunov(&now) - v0 + s.integral).abs() / s.integral.max(1.0));
        }
    }
    assert!(
        worst > 1e-2,
        "the identity check did not notice a missing term: {worst:.2e}"
    );
}

fn settle(
    direction: Direction,
    start: (f64, f64, f64),
    target_speed: f64,
    target_course: f64,
    wind: (f64, f64),
    seconds: f64,
) -> (LoopState, gtt_guidance::MovingPathTerms) {
    let l = law(direction, GroundSpeedModel::Paper, 25.0);
    let env = LoopEnv {
        airspeed: 18.0,
        wind_n: wind.0,
        wind_e: wind.1,
        target_accel: 0.0,
        target_turn: 0.0,
    };
    let mut s = LoopState {
        x: start.0,
        y: start.1,
        psi: start.2,
        xr: 0.0,
        yr: 0.0,
        vr: target_speed,
        psir: target_course,
        integral: 0.0,
    };
    let dt = 0.01;
    for _ in 0..(seconds / dt) as usize {
        s = rk4_step(&l, &s, &env, dt, Turn::BankLimited).0;
    }
    let terms = rk4_step(&l, &s, &env, dt, Turn::BankLimited).1;
    (s, terms)
}

/// y₁ and ψ̃ go to zero with the 25° bank limit active, from 2 km away and
/// from inside the circle, for still and moving targets, in wind, both
/// directions. 900 s is ~10 time constants of the slow cross-track pole
/// (ω_n²/g₁ ≈ 0.04 s⁻¹) after the ~2 km / 18 m/s ≈ 110 s approach.
#[test]
fn converges_from_far_away_and_from_inside_the_circle() {
    for direction in [Direction::Cw, Direction::Ccw] {
        for (start, what) in [
            ((-2000.0, 300.0, 0.0), "2 km south, heading north"),
            ((1400.0, 1400.0, 2.5), "2 km north-east, heading away"),
            ((20.0, 10.0, 1.0), "inside the circle, near the centre"),
            ((0.0, 120.0, -2.0), "inside the circle"),
        ] {
            for (speed, course, wind) in [
                (0.0, 0.0, (0.0, 0.0)),
                (6.0, 0.7, (2.5, -1.5)),
                (10.0, -2.0, (-3.0, 0.0)),
            ] {
                let (s, t) = settle(direction, start, speed, course, wind, 900.0);
                assert!(
                    t.y1_m.abs() < 0.5 && t.psi_tilde_rad.abs() < 1e-3,
                    "{direction:?} from {what}, target {speed} m/s: y₁ = {:.3} m, ψ̃ = {:.2e} rad \
                     at ({:.0}, {:.0})",
                    t.y1_m,
                    t.psi_tilde_rad,
                    s.x,
                    s.y
                );
            }
        }
    }
}

/// The paper's Eq. 28: with the target at the UAV's ground speed, the UAV settles
/// on the circle flying parallel to the target (ψ = ψ_r), on the half where
/// ψ_r − ψ_sf ∈ [−π/2, π/2]. For `cw` (ψ_sf = λ + π/2) that is the half
/// with the target on the UAV's right; `ccw` mirrors it. (The seed's text
/// says the UAV ends "on the right hand side of the target": in NED that
/// is the `ccw` case; the direction of its flight is not stated.)
///
/// At exactly v_r = V_t the UAV cannot gain on the target, so the test
/// starts it in that half, abeam and ahead of the target: a UAV that falls
/// directly behind stays there (cos ψ̄_d = 0, the `target-outruns` guard),
/// which the seed's analysis does not cover.
#[test]
fn target_at_ground_speed_gives_parallel_flight_eq28() {
    for direction in [Direction::Cw, Direction::Ccw] {
        let d = direction.sign();
        for course in [0.0, 1.2, -2.5] {
            // Start 300 m ahead of the target and 600 m abeam on the Eq. 28
            // side, flying 0.3 rad off the target's course toward it.
            let (ahead, abeam) = (300.0, -d * 600.0);
            let (sc, cc) = (f64::sin(course), f64::cos(course));
            let start = (
                ahead * cc - abeam * sc,
                ahead * sc + abeam * cc,
                course + d * 0.3,
            );
            let (s, t) = settle(direction, start, 18.0, course, (0.0, 0.0), 1500.0);
            let heading_err = wrap_pi(s.psi - course);
            assert!(
                heading_err.abs() < 5e-3,
                "{direction:?}: course error {heading_err:.2e} rad"
            );
            assert!(
                t.y1_m.abs() < 1.0,
                "{direction:?}, course {course}: y₁ = {:.3} m, λ = {:.3}, guards {}",
                t.y1_m,
                t.lambda_rad,
                t.guards
            );
            // Which side: the target relative to the UAV, crossed with the
            // UAV's direction of flight (positive = target on the right).
            let (rx, ry) = (s.xr - s.x, s.yr - s.y);
            let side = s.psi.cos() * ry - s.psi.sin() * rx;
            assert!(
                side * d > 0.0,
                "{direction:?}: target should be on the UAV's {} (cross = {side:.1})",
                if direction == Direction::Cw {
                    "right"
                } else {
                    "left"
                }
            );
            assert!(t.guards.is_empty(), "guards {}", t.guards);
        }
    }
}

/// With a still target the desired course is the circle's tangent:
/// ψ̄_d = 0 and the UAV flies ψ = ψ_sf.
#[test]
fn still_target_gives_tangent_course() {
    for direction in [Direction::Cw, Direction::Ccw] {
        let (s, t) = settle(
            direction,
            (-700.0, -400.0, 2.0),
            0.0,
            0.0,
            (0.0, 0.0),
            600.0,
        );
        assert!(t.psibar_d_rad.abs() < 1e-12);
        let tangent = wrap_pi(s.psi - t.psi_sf_rad);
        assert!(
            tangent.abs() < 1e-3,
            "{direction:?}: ψ − ψ_sf = {tangent:.2e}"
        );
        let expected_rate = direction.sign() * 18.0 / 200.0;
        assert!((t.psidot_cmd_rps - expected_rate).abs() < 1e-3);
    }
}
