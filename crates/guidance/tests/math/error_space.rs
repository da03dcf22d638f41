//! The error space's rates (Eq. 13, exact form) against central differences
//! of the geometric errors, for moving lines, circles and helices.

use std::f64::consts::{PI, TAU};

use gtt_guidance::Direction;
use gtt_guidance::path::{FlightVelocity, MovingPath, PathErrors, PathShape};
use nalgebra::Vector3;
use proptest::prelude::*;

fn shape_strategy() -> impl Strategy<Value = PathShape> {
    prop_oneof![
        (-PI..PI, -0.6..0.6f64).prop_map(|(course_rad, climb_rad)| PathShape::Line {
            course_rad,
            climb_rad
        }),
        (50.0..800.0f64, any::<bool>()).prop_map(|(radius_m, cw)| PathShape::Circle {
            radius_m,
            direction: if cw { Direction::Cw } else { Direction::Ccw },
        }),
        (50.0..800.0f64, any::<bool>(), -0.5..0.5f64).prop_map(|(radius_m, cw, climb_rad)| {
            PathShape::Helix {
                radius_m,
                direction: if cw { Direction::Cw } else { Direction::Ccw },
                climb_rad,
            }
        }),
    ]
}

fn vec3(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// The UAV placed by path coordinates: a point of the path at parameter
/// `u`, offset by (y₁, z₁) along N and B, scaled to stay inside the tube
/// where the closest point is unique.
fn place(path: &MovingPath, u: f64, y_frac: f64, z_frac: f64) -> Vector3<f64> {
    let (scale, probe) = match path.shape() {
        PathShape::Line {
            course_rad,
            climb_rad,
        } => {
            let t = Vector3::new(
                climb_rad.cos() * course_rad.cos(),
                climb_rad.cos() * course_rad.sin(),
                -climb_rad.sin(),
            );
            (300.0, path.anchor_at(0.0) + t * (u * 500.0))
        }
        PathShape::Circle { radius_m, .. } | PathShape::Helix { radius_m, .. } => {
            let lambda = u * PI;
            (
                0.5 * radius_m,
                path.anchor_at(0.0)
                    + Vector3::new(radius_m * lambda.cos(), radius_m * lambda.sin(), 0.0),
            )
        }
    };
    // Snap the probe onto the path, then offset in the normal plane.
    let e = path.errors(probe, 0.0).expect("probe off the axis");
    let z_scale = match path.shape() {
        // Keep within a fraction of the helix's pitch, so the nearest turn is
        // the one we offset from.
        PathShape::Helix {
            radius_m,
            climb_rad,
            ..
        } => (0.15 * TAU * radius_m * climb_rad.tan().abs()).min(scale),
        _ => scale,
    };
    e.frame.point_m + e.frame.n * (y_frac * scale) + e.frame.b * (z_frac * z_scale)
}

fn unwrap_diff(path: &MovingPath, a: f64, b: f64) -> f64 {
    let d = b - a;
    match path.shape() {
        PathShape::Circle { radius_m, .. } => {
            let c = TAU * radius_m;
            d - c * (d / c).round()
        }
        _ => d,
    }
}

fn errors_at(path: &MovingPath, q0: Vector3<f64>, v: Vector3<f64>, t: f64) -> PathErrors {
    path.errors(q0 + v * t, t).expect("inside the tube")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn rates_match_numerical_derivatives(
        shape in shape_strategy(),
        anchor in vec3(1000.0),
        path_v in (-15.0..15.0f64, -15.0..15.0f64, -2.0..2.0f64),
        u in -1.0..1.0f64,
        y_frac in -0.9..0.9f64,
        z_frac in -0.9..0.9f64,
        speed in 5.0..30.0f64,
        gamma in -0.4..0.4f64,
        course in -PI..PI,
    ) {
        let path_velocity = Vector3::new(path_v.0, path_v.1, path_v.2);
        let path = MovingPath::new(shape, anchor, path_velocity).unwrap();
        let q0 = place(&path, u, y_frac, z_frac);
        let fv = FlightVelocity { speed_mps: speed, gamma_rad: gamma, course_rad: course };
        let v = fv.to_ned();
        let e0 = errors_at(&path, q0, v, 0.0);
        prop_assert!(e0.s1_m.abs() < 1e-6, "closest point not found: s₁ = {}", e0.s1_m);
        let rates = path.error_rates(&e0, fv);
        let h = 1e-3;
        let ep = errors_at(&path, q0, v, h);
        let em = errors_at(&path, q0, v, -h);
        let s_dot = unwrap_diff(&path, em.frame.s_m, ep.frame.s_m) / (2.0 * h);
        let y_dot = (ep.y1_m - em.y1_m) / (2.0 * h);
        let z_dot = (ep.z1_m - em.z1_m) / (2.0 * h);
        // Central differences at h = 1 ms: truncation ~h²·(third derivative)
        // ≪ 1e-5 m/s at these speeds and radii; rounding ~1e-16·1e3/1e-3.
        let tol = 1e-5 * (1.0 + speed);
        prop_assert!((rates.s_dot_mps - s_dot).abs() < tol, "ṡ {} vs {}", rates.s_dot_mps, s_dot);
        prop_assert!((rates.y1_dot_mps - y_dot).abs() < tol, "ẏ₁ {} vs {}", rates.y1_dot_mps, y_dot);
        prop_assert!((rates.z1_dot_mps - z_dot).abs() < tol, "ż₁ {} vs {}", rates.z1_dot_mps, z_dot);
        // Every path here has φ_sf = 0 (N horizontal, B down-ish).
        prop_assert!(e0.frame.phi_sf_rad.abs() < 1e-12);
        prop_assert!(e0.frame.b.z > 0.0);
    }

    /// For level paths and level flight the seed's Eq. 13, as printed,
    /// equals the exact form (the seed's own application).
    #[test]
    fn paper_eq13_equals_exact_form_when_level(
        radius in 50.0..800.0f64,
        cw in any::<bool>(),
        line in any::<bool>(),
        path_v in (-15.0..15.0f64, -15.0..15.0f64),
        u in -1.0..1.0f64,
        y_frac in -0.9..0.9f64,
        z_frac in -0.9..0.9f64,
        speed in 5.0..30.0f64,
        course in -PI..PI,
    ) {
        let direction = if cw { Direction::Cw } else { Direction::Ccw };
        let shape = if line {
            PathShape::Line { course_rad: radius / 100.0, climb_rad: 0.0 }
        } else {
            PathShape::Circle { radius_m: radius, direction }
        };
        let path = MovingPath::new(shape, Vector3::zeros(), Vector3::new(path_v.0, path_v.1, 0.0)).unwrap();
        let q = place(&path, u, y_frac, z_frac);
        let fv = FlightVelocity { speed_mps: speed, gamma_rad: 0.0, course_rad: course };
        let e = path.errors(q, 0.0).unwrap();
        let exact = path.error_rates(&e, fv);
        let seed = path.error_rates_paper(&e, fv);
        prop_assert!((exact.s_dot_mps - seed.s_dot_mps).abs() < 1e-9);
        prop_assert!((exact.y1_dot_mps - seed.y1_dot_mps).abs() < 1e-9);
        prop_assert!((exact.z1_dot_mps - seed.z1_dot_mps).abs() < 1e-9);
    }
}

/// Where the path climbs and the UAV crosses it at an angle, the printed
/// Eq. 13 (Euler-angle differences) departs from the exact projection: the
/// reason the crate computes the exact form.
#[test]
fn paper_eq13_is_approximate_for_climbing_paths() {
    let path = MovingPath::new(
        PathShape::Line {
            course_rad: 0.0,
            climb_rad: 0.4,
        },
        Vector3::zeros(),
        Vector3::zeros(),
    )
    .unwrap();
    let e = path.errors(Vector3::new(0.0, 10.0, 0.0), 0.0).unwrap();
    let fv = FlightVelocity {
        speed_mps: 20.0,
        gamma_rad: -0.3,
        course_rad: 1.0,
    };
    let exact = path.error_rates(&e, fv);
    let seed = path.error_rates_paper(&e, fv);
    assert!(
        (exact.s_dot_mps - seed.s_dot_mps).abs() > 0.5,
        "{exact:?} {seed:?}"
    );
}

#[test]
fn frame_values_for_known_paths() {
    // A cw circle: N points at the centre, κ = +1/R; ccw: N outward, κ < 0.
    for (direction, sign) in [(Direction::Cw, 1.0), (Direction::Ccw, -1.0)] {
        let path = MovingPath::new(
            PathShape::Circle {
                radius_m: 200.0,
                direction,
            },
            Vector3::zeros(),
            Vector3::new(5.0, 0.0, 0.0),
        )
        .unwrap();
        // At t = 10 s the centre is at (50, 0); the UAV 250 m east of it.
        let e = path.errors(Vector3::new(50.0, 250.0, -3.0), 10.0).unwrap();
        assert!((e.frame.kappa_1pm - sign / 200.0).abs() < 1e-15);
        assert!((e.y1_m - sign * -50.0).abs() < 1e-9, "y₁ = {}", e.y1_m);
        assert!((e.z1_m - -3.0).abs() < 1e-9);
        let expected_psi = if sign > 0.0 { PI } else { 0.0 };
        assert!(gtt_guidance::angle::wrap_pi(e.frame.psi_sf_rad - expected_psi).abs() < 1e-12);
    }
    // A helix: torsion −d sinγ cosγ / R.
    let path = MovingPath::new(
        PathShape::Helix {
            radius_m: 100.0,
            direction: Direction::Cw,
            climb_rad: 0.2,
        },
        Vector3::zeros(),
        Vector3::zeros(),
    )
    .unwrap();
    let e = path.errors(Vector3::new(90.0, 0.0, 0.0), 0.0).unwrap();
    assert!((e.frame.tau_1pm + 0.2f64.sin() * 0.2f64.cos() / 100.0).abs() < 1e-15);
    assert!((e.frame.theta_sf_rad - 0.2).abs() < 1e-12);
    // Bad geometry is an error, not a NaN.
    assert!(path.errors(Vector3::new(0.0, 0.0, 5.0), 0.0).is_err());
    assert!(
        MovingPath::new(
            PathShape::Circle {
                radius_m: -1.0,
                direction: Direction::Cw
            },
            Vector3::zeros(),
            Vector3::zeros()
        )
        .is_err()
    );
}
