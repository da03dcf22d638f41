//! The rival laws converge on a still target: the Lyapunov guidance vector
//! field and Beard & McLain's orbit follower, both directions, from far
//! and from inside the circle, with the 25° bank limit.

use std::f64::consts::FRAC_PI_2;

use gtt_guidance::angle::wrap_pi;
use gtt_guidance::{
    Direction, LgvfLaw, LgvfParams, OrbitFollower, OrbitParams, TrackingInput, TrackingLaw,
};

/// Flies `law` for `seconds` at 18 m/s in still air around a still target
/// at the origin (course rate = the bank-limited command, RK2 at 20 ms);
/// returns (range, course − tangent course) at the end.
fn fly(law: &dyn TrackingLaw, start: (f64, f64, f64), d: f64, seconds: f64) -> (f64, f64) {
    let (mut x, mut y, mut psi) = start;
    let v = 18.0;
    let dt = 0.02;
    let rate = |x: f64, y: f64, psi: f64| {
        let c = law
            .command(&TrackingInput {
                uav_n_m: x,
                uav_e_m: y,
                course_rad: psi,
                airspeed_mps: v,
                ..Default::default()
            })
            .unwrap();
        9.80665 * c.bank_cmd_rad.tan() / v
    };
    for _ in 0..(seconds / dt) as usize {
        let r1 = rate(x, y, psi);
        let (xm, ym, pm) = (
            x + 0.5 * dt * v * psi.cos(),
            y + 0.5 * dt * v * psi.sin(),
            psi + 0.5 * dt * r1,
        );
        let r2 = rate(xm, ym, pm);
        x += dt * v * pm.cos();
        y += dt * v * pm.sin();
        psi += dt * r2;
    }
    let tangent = y.atan2(x) + d * FRAC_PI_2;
    (x.hypot(y), wrap_pi(psi - tangent))
}

#[test]
fn lgvf_and_orbit_converge_on_a_still_target() {
    for direction in [Direction::Cw, Direction::Ccw] {
        let d = direction.sign();
        let laws: [(&str, Box<dyn TrackingLaw>); 2] = [
            (
                "lgvf",
                Box::new(LgvfLaw::new(LgvfParams::new(200.0, direction)).unwrap()),
            ),
            (
                "orbit",
                Box::new(OrbitFollower::new(OrbitParams::new(200.0, direction)).unwrap()),
            ),
        ];
        for (name, law) in &laws {
            for start in [
                (-2000.0, 300.0, 0.0),
                (30.0, -20.0, 1.0),
                (800.0, 900.0, 2.5),
            ] {
                let (r, err) = fly(law.as_ref(), start, d, 900.0);
                // Converged: on the circle to 2 m and flying its tangent, in
                // the commanded direction, to 0.05 rad.
                assert!(
                    (r - 200.0).abs() < 2.0,
                    "{name} {direction:?} from {start:?}: range {r:.2} m"
                );
                assert!(
                    err.abs() < 0.05,
                    "{name} {direction:?} from {start:?}: course off the tangent by {err:.3} rad"
                );
            }
        }
    }
}

/// The orbit follower on its commanded course (χ = χ_c) commands Beard &
/// McLain's wind-corrected feed-forward bank φ_ff = d·atan(V_g²/(g R
/// cos(χ − ψ))), V_g and ψ from the wind triangle, on 1000 random states:
/// positions, courses, airspeeds, winds up to half the airspeed.
#[test]
fn orbit_feed_forward_is_the_books_wind_corrected_bank() {
    let mut rng = crate::support::Cases::new(101);
    let g = 9.80665;
    let mut checked = 0;
    for k in 0..1000 {
        let direction = if k % 2 == 0 {
            Direction::Cw
        } else {
            Direction::Ccw
        };
        let d = direction.sign();
        let r = rng.uniform(100.0, 600.0);
        let mut p = OrbitParams::new(r, direction);
        p.bank_limit_rad = 1.5; // no clipping: compare the formula itself
        let law = OrbitFollower::new(p).unwrap();
        let rho = rng.uniform(0.3 * r, 3.0 * r);
        let lam = rng.uniform(-3.1, 3.1);
        let (x, y) = (rho * lam.cos(), rho * lam.sin());
        let va = rng.uniform(12.0, 30.0);
        let (ws, wd) = (rng.uniform(0.0, 0.5 * va), rng.uniform(-3.1, 3.1));
        let (wn, we) = (ws * wd.cos(), ws * wd.sin());
        let chi = lam + d * (FRAC_PI_2 + (p.k_orbit * (rho - r) / r).atan());
        // The wind triangle along χ: V_g and the heading.
        let (s, c) = chi.sin_cos();
        let w_t = wn * c + we * s;
        let w_n = -wn * s + we * c;
        let vg = w_t + (va * va - w_n * w_n).sqrt();
        let psi = (vg * s - we).atan2(vg * c - wn);
        let want = d * (vg * vg / (g * r * (chi - psi).cos())).atan();
        let cmd = law
            .command(&TrackingInput {
                uav_n_m: x,
                uav_e_m: y,
                course_rad: chi,
                airspeed_mps: va,
                wind_n_mps: wn,
                wind_e_mps: we,
                ..Default::default()
            })
            .unwrap();
        assert!(
            (cmd.bank_cmd_rad - want).abs() < 1e-9,
            "state {k}: bank {} against the book's {want}",
            cmd.bank_cmd_rad
        );
        checked += 1;
    }
    assert_eq!(checked, 1000);
}

/// The vector field, flown along itself around a still target in calm
/// air, commands the field's own turn rate 4 d V r_d³/(r² + r_d²)² (derived
/// in the module docs), on 1000 random states from r_d/20 to 10 r_d.
#[test]
fn lgvf_feed_forward_is_the_fields_own_turn_rate() {
    let mut rng = crate::support::Cases::new(202);
    for k in 0..1000 {
        let direction = if k % 2 == 0 {
            Direction::Cw
        } else {
            Direction::Ccw
        };
        let d = direction.sign();
        let rd = rng.uniform(100.0, 600.0);
        let law = LgvfLaw::new(LgvfParams::new(rd, direction)).unwrap();
        let r = rd * rng.uniform(0.05, 10.0);
        let th = rng.uniform(-3.1, 3.1);
        let (x, y) = (r * th.cos(), r * th.sin());
        let v = rng.uniform(12.0, 30.0);
        let (fx, fy) = law.field(x, y);
        let input = TrackingInput {
            uav_n_m: x,
            uav_e_m: y,
            course_rad: fy.atan2(fx),
            airspeed_mps: v,
            ..Default::default()
        };
        let want = d * 4.0 * v * rd.powi(3) / (r * r + rd * rd).powi(2);
        let got = law.desired_course_rate(&input, v).unwrap();
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1e-6),
            "state {k} at r = {:.2} r_d: {got} against {want}",
            r / rd
        );
        let cmd = law.command(&input).unwrap();
        assert!((cmd.psidot_cmd_rps - want).abs() <= 1e-9 * want.abs().max(1e-6));
    }
}

/// For a moving, accelerating, turning target and a UAV off the field, the
/// analytic rate of the desired course matches its finite difference along
/// the motion (target and UAV moved by their velocities over ±1 ms).
#[test]
fn lgvf_desired_course_rate_matches_finite_differences() {
    use gtt_guidance::TargetKinematics;
    let mut rng = crate::support::Cases::new(303);
    for k in 0..1000 {
        let direction = if k % 2 == 0 {
            Direction::Cw
        } else {
            Direction::Ccw
        };
        let rd = rng.uniform(100.0, 600.0);
        let law = LgvfLaw::new(LgvfParams::new(rd, direction)).unwrap();
        let r = rd * rng.uniform(0.1, 5.0);
        let th = rng.uniform(-3.1, 3.1);
        let v = rng.uniform(14.0, 30.0);
        let (vr, cr) = (rng.uniform(0.0, 0.6 * v), rng.uniform(-3.1, 3.1));
        let (sr, wr) = (rng.uniform(-0.5, 0.5), rng.uniform(-0.05, 0.05));
        let course = rng.uniform(-3.1, 3.1);
        let at = |h: f64| {
            // Target: speed and course changing at their rates.
            let (s, c) = (vr + sr * h, cr + wr * h);
            let (tn, te) = (vr * cr.cos() * h, vr * cr.sin() * h);
            TrackingInput {
                uav_n_m: r * th.cos() + v * course.cos() * h,
                uav_e_m: r * th.sin() + v * course.sin() * h,
                course_rad: course,
                airspeed_mps: v,
                target: TargetKinematics {
                    n_m: tn,
                    e_m: te,
                    vn_mps: s * c.cos(),
                    ve_mps: s * c.sin(),
                    speed_rate_mps2: sr,
                    course_rate_rps: wr,
                },
                ..Default::default()
            }
        };
        let chi_d = |i: &TrackingInput| {
            let (fx, fy) = law.field(i.uav_n_m - i.target.n_m, i.uav_e_m - i.target.e_m);
            (v * fy + i.target.ve_mps).atan2(v * fx + i.target.vn_mps)
        };
        let h = 1e-3;
        let numeric = wrap_pi(chi_d(&at(h)) - chi_d(&at(-h))) / (2.0 * h);
        let Some(analytic) = law.desired_course_rate(&at(0.0), v) else {
            continue;
        };
        assert!(
            (analytic - numeric).abs() < 1e-5 * (1.0 + numeric.abs()),
            "state {k}: analytic {analytic}, finite difference {numeric}"
        );
    }
}
