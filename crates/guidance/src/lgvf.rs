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
//! `cw` field and d = −1 gives `ccw` (the published field's sense of
//! rotation is easy to get wrong, so it is derived here rather than taken
//! on trust; `tests/math` flies both).
//!
//! The desired ground velocity is g = V_g f̂ + v_r (the target's velocity
//! as feed-forward), its direction χ_d; the commanded course rate turns the
//! course toward it and follows it as it turns,
//! χ̇ = k_χ wrap(χ_d − χ) + χ̇_d, and goes into a bank as the wind requires
//! (as the orbit follower's does). The wind enters through the course: χ
//! and V_g are ground-relative.
//!
//! # The field's turn rate
//!
//! In polar form about the target, f̂ = a e_r + b e_θ with
//! a = −(r² − r_d²)/(r² + r_d²) and b = 2 d r r_d/(r² + r_d²) (a² + b² = 1),
//! so its direction is θ + β(r) with β′ = a b′ − b a′ = 2 d r_d/(r² + r_d²).
//! Flown at speed V along the field of a still target, ṙ = V a and
//! θ̇ = V b/r, so the desired course turns at
//!
//! χ̇_d = V b/r + β′ V a = 4 d V r_d³/(r² + r_d²)²,
//!
//! V/r_d on the circle, 4V/r_d at the target, 4V r_d³/r⁴ far away. (The
//! first version of this law used d V/r_d · 2 r r_d/(r² + r_d²), right on
//! the circle only: 0.08 of the field's rate at r_d/4, 4× it at 2r_d.) For
//! a moving target this law differentiates g itself along the UAV's motion:
//! ġ = V_g (∇f̂) ṗ + v̇_r with ṗ the UAV's velocity relative to the target
//! and v̇_r the target's acceleration (from its speed rate and course
//! rate), and χ̇_d = (g × ġ)/|g|² (V_g is held constant over the
//! derivative).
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
    check_bank_limit,
};
use crate::steer::{bank_for_course_rate, guard_limits, guarded_ground_speed};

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

impl LgvfLaw {
    /// The rate of the desired course χ_d = direction of V_g f̂(p) + v_r
    /// along the UAV's motion (see the module docs), rad/s; `None` where
    /// the desired velocity vanishes (the target's velocity cancels the
    /// field's).
    pub fn desired_course_rate(&self, input: &TrackingInput, v_g: f64) -> Option<f64> {
        let rd = self.params.radius_m;
        let d = self.params.direction.sign();
        let t = &input.target;
        let (x, y) = (input.uav_n_m - t.n_m, input.uav_e_m - t.e_m);
        let r = libm::hypot(x, y).max(guard_limits::OVER_TARGET_FRACTION * rd);
        let (fx, fy) = self.field(x, y);
        let (gx, gy) = (v_g * fx + t.vn_mps, v_g * fy + t.ve_mps);
        let g2 = gx * gx + gy * gy;
        if g2 < 1e-6 {
            return None;
        }
        // The UAV's velocity relative to the target, in polar components.
        let (sc, cc) = (libm::sin(input.course_rad), libm::cos(input.course_rad));
        let (pn, pe) = (v_g * cc - t.vn_mps, v_g * sc - t.ve_mps);
        let (ern, ere) = (x / r, y / r);
        let (etn, ete) = (-ere, ern);
        let (ur, ut) = (ern * pn + ere * pe, etn * pn + ete * pe);
        let dd = r * r + rd * rd;
        let a = -(r * r - rd * rd) / dd;
        let b = 2.0 * d * r * rd / dd;
        let da = -4.0 * r * rd * rd / (dd * dd);
        let db = 2.0 * d * rd * (rd * rd - r * r) / (dd * dd);
        // (∇f̂)ṗ = (a′ u_r − b u_θ/r) e_r + (b′ u_r + a u_θ/r) e_θ.
        let cr = da * ur - b * ut / r;
        let ct = db * ur + a * ut / r;
        let (dfn, dfe) = (cr * ern + ct * etn, cr * ere + ct * ete);
        // The target's acceleration from its speed and course rates.
        let vr = libm::hypot(t.vn_mps, t.ve_mps);
        let (an, ae) = if vr > 1e-9 {
            let (cn, ce) = (t.vn_mps / vr, t.ve_mps / vr);
            (
                t.speed_rate_mps2 * cn - vr * t.course_rate_rps * ce,
                t.speed_rate_mps2 * ce + vr * t.course_rate_rps * cn,
            )
        } else {
            (0.0, 0.0)
        };
        let (gdn, gde) = (v_g * dfn + an, v_g * dfe + ae);
        Some((gx * gde - gy * gdn) / g2)
    }
}

impl TrackingLaw for LgvfLaw {
    fn name(&self) -> &'static str {
        "lgvf"
    }

    fn command(&self, input: &TrackingInput) -> Result<TurnCommand, GuidanceError> {
        input.validate()?;
        let p = &self.params;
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
        let turn = self.desired_course_rate(input, v_g).unwrap_or_else(|| {
            guards.insert(Guard::TargetOutruns);
            0.0
        });
        let psidot = p.k_course_rps * wrap_pi(chi_d - input.course_rad) + turn;
        let (bank, saturated) =
            bank_for_course_rate(psidot, input, p.gravity_mps2, p.bank_limit_rad, &mut guards);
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
