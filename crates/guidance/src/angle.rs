//! Angle helpers shared by the laws: wrapping and the removable
//! singularities of the seed's Eq. 43.

use core::f64::consts::{PI, TAU};

/// Wraps an angle to (−π, π].
///
/// Finite input gives finite output; the result differs from the input by a
/// multiple of 2π.
#[inline]
pub fn wrap_pi(angle_rad: f64) -> f64 {
    let mut a = libm::remainder(angle_rad, TAU);
    if a <= -PI {
        a += TAU;
    }
    a
}

/// sin(x)/x, exact to f64 rounding everywhere including x = 0.
#[inline]
pub fn sin_over_x(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        // Taylor: 1 − x²/6 + x⁴/120; the x⁴ term is below 1e-18 here.
        1.0 - x * x / 6.0
    } else {
        libm::sin(x) / x
    }
}

/// (1 − cos x)/x, written as 2 sin²(x/2)/x so that it keeps full precision
/// for small x; equal to x/2 − x³/24 + … near 0.
#[inline]
pub fn one_minus_cos_over_x(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        0.5 * x
    } else {
        let h = libm::sin(0.5 * x);
        2.0 * h * h / x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_range_and_class() {
        for k in -40..=40 {
            let a = f64::from(k) * 0.37;
            let w = wrap_pi(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            let turns = (a - w) / TAU;
            assert!((turns - turns.round()).abs() < 1e-9, "{a} -> {w}");
        }
        assert!((wrap_pi(PI) - PI).abs() < 1e-15);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-15);
    }

    #[test]
    fn removable_singularities_match_direct_formula() {
        for &x in &[1e-9, 1e-6, 1e-4, 1e-3, 0.1, 1.0, 3.0, PI, -2.0, -1e-5] {
            let direct_sin = libm::sin(x) / x;
            let direct_cos = (1.0 - libm::cos(x)) / x;
            assert!((sin_over_x(x) - direct_sin).abs() < 1e-12, "sin/x at {x}");
            // The direct (1 − cos)/x loses digits for small x: compare to the
            // series there.
            let reference = if x.abs() < 1e-3 {
                x / 2.0 - x * x * x / 24.0
            } else {
                direct_cos
            };
            assert!(
                (one_minus_cos_over_x(x) - reference).abs() < 1e-12,
                "(1-cos)/x at {x}"
            );
        }
        assert!((sin_over_x(0.0) - 1.0).abs() < f64::EPSILON);
        assert!(one_minus_cos_over_x(0.0).abs() < f64::EPSILON);
    }
}
