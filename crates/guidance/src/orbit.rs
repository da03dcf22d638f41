//! Orbit following about a centre that may move (Beard & McLain's orbit
//! law, re-centred every evaluation).
//!
//! The commanded course is χ_c = λ + d(π/2 + atan(k_orbit (ρ − R)/R)), with
//! λ the bearing of the UAV from the centre; the course rate is
//! χ̇ = k_χ wrap(χ_c − χ) + d V_g/R (the circle's turn rate as
//! feed-forward), turned into a bank as the wind requires.
//!
//! # The feed-forward bank in wind
//!
//! With air velocity V_a along the heading ψ plus a constant wind, the
//! ground velocity V_g (cos χ, sin χ) turns at χ̇ = ψ̇ V_a cos(χ − ψ)/V_g,
//! and the coordinated turn gives ψ̇ = g tan φ / V_a: so
//! χ̇ = g tan φ cos(χ − ψ)/V_g. A ground track of radius R needs
//! χ̇ = d V_g/R, hence the book's feed-forward
//!
//! φ_ff = d · atan(V_g² / (g R cos(χ − ψ))),
//!
//! which this law commands on the circle (χ = χ_c) exactly: its course-rate
//! command goes through the same relation. In calm air it is the familiar
//! atan(V²/(gR)). (rosplane's `path_follower_example.cpp` writes V_a² in
//! place of V_g²: right in calm air only.)
//!
//! It serves two roles: the onboard lost-comm loiter of the simulated
//! autopilot, and a rival law for comparisons.
//!
//! # References
//!
//! - R. W. Beard, T. W. McLain, "Small Unmanned Aircraft: Theory and
//!   Practice", Princeton University Press, 2012, §10.2 (orbit following).

use core::f64::consts::{FRAC_PI_2, TAU};

use crate::angle::wrap_pi;
use crate::error::{GuidanceError, positive};
use crate::law::{
    Direction, Guard, Guards, STANDARD_GRAVITY_MPS2, TrackingInput, TrackingLaw, TurnCommand,
    check_bank_limit,
};
use crate::steer::{bank_for_course_rate, guard_limits, guarded_ground_speed};

/// Parameters of [`OrbitFollower`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OrbitParams {
    /// Orbit radius R, m (> 0).
    pub radius_m: f64,
    /// Orbit direction.
    pub direction: Direction,
    /// Transition gain k_orbit (> 0, dimensionless): how sharply the
    /// commanded course turns from radial (far away) to tangent (on the
    /// circle). Beard & McLain use values of order 1–4.
    pub k_orbit: f64,
    /// Course-error gain k_χ, 1/s (> 0). Keep well below the inverse of the
    /// loop delay.
    pub k_course_rps: f64,
    /// Bank limit, rad, in (0, π/2).
    pub bank_limit_rad: f64,
    /// Gravitational acceleration, m/s² (> 0).
    pub gravity_mps2: f64,
    /// Whether a course error beyond 90° (the commanded course behind the
    /// aircraft) is turned through in the orbit's direction rather than
    /// the shorter way. A loiter entered from afar then joins its circle
    /// already turning the way it goes, whichever way the aircraft happened
    /// to be heading, instead of reversing the turn when the shorter way is
    /// the other one; the detour is at most 180° of turn. The onboard
    /// lost-comm loiter sets it (crates/sim/src/runner/stages/onboard.rs);
    /// the rival law `orbit` keeps Beard and McLain's shorter turn.
    pub join_in_direction: bool,
}

impl OrbitParams {
    /// Default transition gain k_orbit = 2.
    pub const DEFAULT_K_ORBIT: f64 = 2.0;
    /// Default course-error gain k_χ = 0.3 s⁻¹.
    pub const DEFAULT_K_COURSE_RPS: f64 = 0.3;

    /// Defaults for an 18 m/s UAV: k_orbit = 2, k_χ = 0.3 s⁻¹, 25° bank.
    pub fn new(radius_m: f64, direction: Direction) -> Self {
        Self {
            radius_m,
            direction,
            k_orbit: Self::DEFAULT_K_ORBIT,
            k_course_rps: Self::DEFAULT_K_COURSE_RPS,
            bank_limit_rad: 25.0_f64.to_radians(),
            gravity_mps2: STANDARD_GRAVITY_MPS2,
            join_in_direction: false,
        }
    }
}

/// An orbit follower about [`TrackingInput::target`]'s position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitFollower {
    params: OrbitParams,
}

impl OrbitFollower {
    /// Validates the parameters.
    pub fn new(params: OrbitParams) -> Result<Self, GuidanceError> {
        positive("radius_m", params.radius_m)?;
        positive("k_orbit", params.k_orbit)?;
        positive("k_course_rps", params.k_course_rps)?;
        positive("gravity_mps2", params.gravity_mps2)?;
        check_bank_limit(params.bank_limit_rad)?;
        Ok(Self { params })
    }

    /// The validated parameters.
    pub fn params(&self) -> &OrbitParams {
        &self.params
    }
}

impl TrackingLaw for OrbitFollower {
    fn name(&self) -> &'static str {
        "orbit"
    }

    fn command(&self, input: &TrackingInput) -> Result<TurnCommand, GuidanceError> {
        input.validate()?;
        let p = &self.params;
        let d = p.direction.sign();
        let mut guards = Guards::NONE;
        let dx = input.uav_n_m - input.target.n_m;
        let dy = input.uav_e_m - input.target.e_m;
        let rho = libm::hypot(dx, dy);
        let lambda = if rho < guard_limits::OVER_TARGET_FRACTION * p.radius_m {
            guards.insert(Guard::OverTarget);
            input.course_rad - d * FRAC_PI_2
        } else {
            libm::atan2(dy, dx)
        };
        let chi_c =
            lambda + d * (FRAC_PI_2 + libm::atan(p.k_orbit * (rho - p.radius_m) / p.radius_m));
        let v_g = guarded_ground_speed(input, &mut guards);
        let mut course_error = wrap_pi(chi_c - input.course_rad);
        if p.join_in_direction && d * course_error < -FRAC_PI_2 {
            course_error += d * TAU;
        }
        let psidot = p.k_course_rps * course_error + d * v_g / p.radius_m;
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

    /// 1.2 km east of a cw loiter's point, heading north: the commanded
    /// course is about 262° (toward the point, offset to join cw), 98° to
    /// the left of the course, and 262° to the right.
    fn heading_away(course_deg: f64, join: bool) -> f64 {
        let law = OrbitFollower::new(OrbitParams {
            join_in_direction: join,
            ..OrbitParams::new(150.0, Direction::Cw)
        })
        .unwrap();
        let input = TrackingInput {
            uav_e_m: 1200.0,
            course_rad: course_deg.to_radians(),
            airspeed_mps: 18.0,
            ..Default::default()
        };
        law.command(&input).unwrap().bank_cmd_rad
    }

    #[test]
    fn the_shorter_turn_is_kept_unless_the_loiter_joins_in_its_direction() {
        let limit = 25.0_f64.to_radians();
        // Heading north, the point behind and to the left: Beard and
        // McLain's law turns left (ccw), against the orbit; joining turns
        // right, the orbit's way, at the limit either way.
        assert!((heading_away(0.0, false) + limit).abs() < 1e-12);
        assert!((heading_away(0.0, true) - limit).abs() < 1e-12);
        // Within 90° of the commanded course the shorter turn stands.
        let near = -30.0;
        assert_eq!(
            heading_away(near, true).to_bits(),
            heading_away(near, false).to_bits()
        );
        assert!(heading_away(near, true) < 0.0);
    }
}
