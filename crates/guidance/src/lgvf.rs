//! The Lyapunov guidance vector field for standoff tracking (Frew,
//! Lawrence and Morris, JGCD 2008), with target-velocity feed-forward: a
//! rival of the seed's law.
//!
//! With the UAV at (x, y) = q − p_r from the target (north, east), r = |q −
//! p_r| and standoff r_d, the field
//!
//! f = −v₀ / (r (r² + r_d²)) · [x (r² − r_d²) + 2 d r r_d y,
//!                               y (r² − r_d²) − 2 d r r_d x]
//!
//! has magnitude v₀ everywhere, points at the target far away (r ≫ r_d)
//! and is tangent to the circle r = r_d. Its signs, checked here rather than
//! assumed: at (r_d, 0), north of the target, f = (0, d v₀) — east for
//! d = +1, clockwise seen from above in NED, so the paper's form is the
//! `cw` field and d = −1 gives `ccw` (DESIGN §10 warned the signs were
//! unchecked; `tests/math` flies both).
//!
//! The desired ground velocity is f + v_r (the target's velocity as
//! feed-forward); the commanded course rate turns the course toward it,
//! ψ̇ = k_χ wrap(χ_d − χ) + d V_g/r_d · 2 r r_d/(r² + r_d²), the second term
//! the field's own turn rate on the circle (fading away from it). The wind
//! enters through the course: χ and V_g are ground-relative.
//!
//! # References
//!
//! - E. W. Frew, D. A. Lawrence, S. Morris, "Coordinated standoff tracking
//!   of moving targets using Lyapunov guidance vector fields", J. Guidance,
//!   Control, and Dynamics 31(2), 2008.

use crate::angle::wrap_pi;
use crate::error::{GuidanceError, positive};
use crate::law::{
    Direction, Guard, Guards, STANDARD_GRAVITY_MPS2, TrackingInput, TrackingLaw, TurnCommand,
    check_bank_limit, coordinated_bank,
};
use crate::moving_path::{guard_limits, guarded_ground_speed};

/// Parameters of [`LgvfLaw`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LgvfParams {
    /// Standoff radius r_d, m (> 0).
    pub radius_m: f64,
    /// Circulation.
    pub direction: Direction,
    /// Course-error gain k_χ, 1/s (> 0); like the seed law's g₁, keep
    /// k_χ·(loop delay) well under 1 rad. Default 0.25.
    pub k_course_rps: f64,
    /// Bank limit, rad, in (0, π/2).
    pub bank_limit_rad: f64,
    /// Gravity, m/s² (> 0).
    pub gravity_mps2: f64,
}

impl LgvfParams {
    /// Default course-error gain k_χ = 0.25 s⁻¹: the seed law's g₁, so both
    /// laws have the same heading bandwidth.
    pub const DEFAULT_K_COURSE_RPS: f64 = 0.25;

    /// Defaults for an 18 m/s UAV: k_χ = 0.25 s⁻¹, 25° bank.
    pub fn new(radius_m: f64, direction: Direction) -> Self {
        Self {
            radius_m,
            direction,
            k_course_rps: Self::DEFAULT_K_COURSE_RPS,
            bank_limit_rad: 25f64.to_radians(),
            gravity_mps2: STANDARD_GRAVITY_MPS2,
        }
    }
}

/// The Lyapunov guidance vector field law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LgvfLaw {
    params: LgvfParams,
}

impl LgvfLaw {
    /// Validates the parameters.
    pub fn new(params: LgvfParams) -> Result<Self, GuidanceError> {
        positive("radius_m", params.radius_m)?;
        positive("k_course_rps", params.k_course_rps)?;
        positive("gravity_mps2", params.gravity_mps2)?;
        check_bank_limit(params.bank_limit_rad)?;
        Ok(Self { params })
    }

    /// The field's unit-speed direction at relative position (x, y) (north,
    /// east), as (north, east) components of magnitude 1.
    pub fn field(&self, x: f64, y: f64) -> (f64, f64) {
        let rd = self.params.radius_m;
        let d = self.params.direction.sign();
        let r = libm::hypot(x, y).max(guard_limits::OVER_TARGET_FRACTION * rd);
        let k = -1.0 / (r * (r * r + rd * rd));
        let a = r * r - rd * rd;
        (
            k * (x * a + 2.0 * d * r * rd * y),
            k * (y * a - 2.0 * d * r * rd * x),
        )
    }
}

impl TrackingLaw for LgvfLaw {
    fn name(&self) -> &'static str {
        "lgvf"
    }

    fn command(&self, input: &TrackingInput) -> Result<TurnCommand, GuidanceError> {
        input.validate()?;
        let p = &self.params;
        let d = p.direction.sign();
        let mut guards = Guards::NONE;
        let (x, y) = (
            input.uav_n_m - input.target.n_m,
            input.uav_e_m - input.target.e_m,
        );
        let r = libm::hypot(x, y);
        if r < guard_limits::OVER_TARGET_FRACTION * p.radius_m {
            guards.insert(Guard::OverTarget);
        }
        let v_g = guarded_ground_speed(input, &mut guards);
        // Desired ground velocity: the field at the UAV's own speed, plus the
        // target's velocity.
        let (fx, fy) = self.field(x, y);
        let (dn, de) = (
            v_g * fx + input.target.vn_mps,
            v_g * fy + input.target.ve_mps,
        );
        let chi_d = libm::atan2(de, dn);
        let rd = p.radius_m;
        let circulation = d * v_g / rd * (2.0 * r * rd / (r * r + rd * rd));
        let psidot = p.k_course_rps * wrap_pi(chi_d - input.course_rad) + circulation;
        let (bank, saturated) =
            coordinated_bank(psidot, input.airspeed_mps, p.gravity_mps2, p.bank_limit_rad);
        Ok(TurnCommand {
            psidot_cmd_rps: psidot,
            bank_cmd_rad: bank,
            bank_saturated: saturated,
            guards,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_signs_and_magnitude() {
        let cw = LgvfLaw::new(LgvfParams::new(200.0, Direction::Cw)).unwrap();
        // North of the target on the circle: east for cw.
        let (n, e) = cw.field(200.0, 0.0);
        assert!(n.abs() < 1e-12 && (e - 1.0).abs() < 1e-12, "({n}, {e})");
        // Far away: toward the target.
        let (n, e) = cw.field(50_000.0, 0.0);
        assert!(n < -0.99 && e.abs() < 0.02, "({n}, {e})");
        // Unit magnitude everywhere.
        for (x, y) in [(30.0, -7.0), (400.0, 900.0), (-150.0, 20.0)] {
            let (n, e) = cw.field(x, y);
            assert!((n.hypot(e) - 1.0).abs() < 1e-12);
        }
        let ccw = LgvfLaw::new(LgvfParams::new(200.0, Direction::Ccw)).unwrap();
        let (_, e) = ccw.field(200.0, 0.0);
        assert!((e + 1.0).abs() < 1e-12);
    }
}
