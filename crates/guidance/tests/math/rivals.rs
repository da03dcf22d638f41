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
