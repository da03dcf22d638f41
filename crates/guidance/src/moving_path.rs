//! The seed's moving-path-following law for ground target tracking
//! (Oliveira & Encarnação, Eq. 24–46), with the damage the paper's OCR did
//! to its equations repaired; docs/design.md, 'The law', lists every
//! equation, guard and option as this file computes them.
//!
//! The UAV follows a circle of radius R centred on the target and moving
//! with it. In the circle's Serret–Frenet frame (planar case: φ_sf = θ_sf =
//! τ = 0) the errors are the cross-track distance y₁ and the course error
//! ψ̃ = ψ̄ − ψ̄_d, where ψ̄ = ψ − ψ_sf and ψ̄_d (Eq. 25) is the course
//! offset that cancels the target's velocity along the path normal. The law
//! (Eq. 43) makes the Lyapunov function V₁ = ½(y₁² + ψ̃²/g₂) (Eq. 39) decay
//! as V̇₁ = −(g₁/g₂) ψ̃² (Eq. 44) along the seed's kinematics.
//!
//! # Gains
//!
//! Linearised about the circle with a still target, ÿ₁ + g₁ ẏ₁ + g₂V_t² y₁
//! = 0: ω_n = V_t √g₂ and ζ = g₁/(2ω_n). The defaults
//! ([`MovingPathParams::DEFAULT_G1`], [`MovingPathParams::DEFAULT_G2`]) are
//! derived there.
//!
//! # The two options: where each wins and loses
//!
//! [`GroundSpeedModel`] and [`TurnConversion`], measured on the paper
//! flight in 6-DOF (`scripts/sweeps/ground_speed_turn.toml`), y₁ RMS after
//! convergence, m (the 15 m/s leg's in brackets; target-outruns guards):
//!
//! | ground speed | turn | noisy 3G target estimate | target known exactly |
//! |---|---|---|---|
//! | seed | seed | 14.79 (15.9; 0) | 9.02 (9.4; 0) |
//! | seed | heading-rate | **12.09** (14.3; 0) | **4.26** (5.6; 0) |
//! | wind-triangle | seed | 16.43 (18.0; 3) | 9.25 (9.4; 0) |
//! | wind-triangle | heading-rate | 14.26 (15.0; 3) | 4.58 (5.7; 0) |
//!
//! - `turn = "heading-rate"` wins everywhere: in the paper's 3 m/s wind the
//!   seed's Eq. 46 mistakes the course rate for the heading rate by up to
//!   17 % around the orbit, a y₁ oscillation of about 12 m (derived in
//!   `tests/cli/paper_flight.rs`); the conversion removes it (9.0 → 4.3 m
//!   with the target known).
//! - `ground_speed = "wind-triangle"` changes V_t by W_n²/(2U₀) at most,
//!   0.25 m/s in a 3 m/s wind at 18 m/s: with the target known the two
//!   models are within 0.3 m. It loses with the noisy estimate, by 0.5–2 m,
//!   all of it where the target's normal speed v_n nears V_t (the 15 m/s
//!   leg and the minute after it): the exact model's V_t is the lower one,
//!   so the estimate's ±1 m/s of noise crosses |v_n| ≥ 0.99 V_t more often
//!   (3 guard actions against none), and there S = √(1 − (v_n/V_t)²) is
//!   small, so P = ρ'/(V_t S) passes the estimate's noisy rates on
//!   amplified. The seed's slightly high V_t is a margin against that
//!   singularity; the exact one is not wrong, but it is closer to it.
//! - Before the airspeed fix (the law was told the 18 m/s calibrated
//!   airspeed for the 18.18 m/s true one) the same sweep gave 16.25,
//!   13.26, 23.61 and 26.78 m, with 36–50 guard actions and 48–60 m of
//!   RMS on the fast leg for the wind triangle: V_t was 1 % low, and the
//!   wind triangle's lower value put the 15 m/s target "faster than the
//!   UAV" most of that leg. That was the unexplained result; it was the
//!   airspeed, not the wind triangle.
//!
//! # References
//!
//! - T. Oliveira, P. Encarnação, "Ground Target Tracking Control System for
//!   Unmanned Aerial Vehicles", J. Intell. Robot. Syst. (the seed).
//! - C. Samson, "Path following and time-varying feedback stabilization of
//!   a wheeled mobile robot", ICARCV 1992 (the path-following origin).

use core::f64::consts::FRAC_PI_2;

use crate::angle::{one_minus_cos_over_x, sin_over_x, wrap_pi};
use crate::error::{GuidanceError, finite, positive};
use crate::law::{
    Direction, Guard, Guards, STANDARD_GRAVITY_MPS2, TrackingInput, TrackingLaw, TurnCommand,
    check_bank_limit,
};
use crate::steer::coordinated_bank;
pub use crate::steer::heading_rate_for_course_rate;
pub use crate::steer::{GroundSpeedModel, guard_limits};

/// How the commanded course rate becomes a bank reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum TurnConversion {
    /// The paper's Eq. 46 applied to the course rate: φ = atan(χ̇ U₀/g).
    /// In wind the bank turns the heading, not the course, so the achieved
    /// course rate is off by the factor U₀(U₀ + w_h)/V_g². Named `seed`
    /// in scripts and files.
    #[default]
    #[cfg_attr(feature = "serde", serde(rename = "seed"))]
    Paper,
    /// Converts the course rate to the heading rate that produces it,
    /// ḣ = χ̇ V_g²/(U₀(U₀ + w_h)) (w_h: wind along the heading, V_g: the
    /// wind-triangle ground speed), then φ = atan(ḣ U₀/g).
    HeadingRate,
}

/// Parameters of the moving-path law. Build a law with
/// [`MovingPathLaw::new`], which validates them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MovingPathParams {
    /// Circle radius R, m (> 0). Typical 100–500 m for a 10 kg UAV at
    /// 18 m/s (the seed flew 200 m); below V²/(g tan φ_max) ≈ 70 m the
    /// circle cannot be flown within the bank limit.
    pub radius_m: f64,
    /// Orbit direction d.
    pub direction: Direction,
    /// Course-error gain g₁, 1/s (> 0): the rate at which ψ̃ decays. Sets
    /// the inner (heading) bandwidth; keep g₁·τ_loop ≲ 0.5 rad for the
    /// total loop delay τ_loop (link period, latency, bank lag).
    pub g1: f64,
    /// Cross-track gain g₂, 1/m² (> 0): weight of y₁ against ψ̃ in V₁.
    /// ω_n = V_t √g₂ is the cross-track natural frequency.
    pub g2: f64,
    /// Bank limit φ_max, rad, in (0, π/2). The seed flew 25°.
    pub bank_limit_rad: f64,
    /// Ground-speed model (the seed's, or the exact wind triangle).
    pub ground_speed: GroundSpeedModel,
    /// Course-rate to bank conversion (the seed's, or via the heading rate).
    pub turn: TurnConversion,
    /// Gravitational acceleration g, m/s² (> 0).
    pub gravity_mps2: f64,
}

impl MovingPathParams {
    /// Default g₁ = 0.25 s⁻¹. With a 1 Hz link the command is held for 1 s
    /// (a 0.5 s average delay), plus ~0.5 s latency and a ~1 s bank lag:
    /// τ_loop ≈ 2 s, so the first-order ψ̃ loop keeps a phase margin of
    /// 90° − g₁τ_loop = 61°.
    pub const DEFAULT_G1: f64 = 0.25;
    /// Default g₂ = 3·10⁻⁵ m⁻². At V_t = 18 m/s, ω_n = 0.099 rad/s and
    /// ζ = 1.27; over the ground speeds of 18 m/s in 3 m/s wind (15–21 m/s)
    /// ζ stays in 1.09–1.52, so y₁ converges without overshoot in any
    /// direction of flight.
    pub const DEFAULT_G2: f64 = 3.0e-5;

    /// The seed's flight-test settings: R = 200 m, 25° bank limit, default
    /// gains, seed ground-speed model.
    pub fn paper(direction: Direction) -> Self {
        Self {
            radius_m: 200.0,
            direction,
            g1: Self::DEFAULT_G1,
            g2: Self::DEFAULT_G2,
            bank_limit_rad: 25.0_f64.to_radians(),
            ground_speed: GroundSpeedModel::Paper,
            turn: TurnConversion::Paper,
            gravity_mps2: STANDARD_GRAVITY_MPS2,
        }
    }
}

/// Every intermediate term of one evaluation (named as in docs/design.md,
/// 'The law'), so that a port to a flight computer can be checked term by
/// term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingPathTerms {
    /// Distance from the target ρ, m.
    pub rho_m: f64,
    /// Bearing of the UAV from the target λ, rad.
    pub lambda_rad: f64,
    /// Course of the circle's tangent at the closest point ψ_sf, rad.
    pub psi_sf_rad: f64,
    /// Signed curvature κ = d/R, 1/m.
    pub kappa_1pm: f64,
    /// Cross-track error y₁ = d(R − ρ), m (positive to the right of travel:
    /// toward the centre of a `cw` circle, away from that of a `ccw` one).
    pub y1_m: f64,
    /// Ground speed V_t (Eq. 31 or the wind triangle), m/s.
    pub ground_speed_mps: f64,
    /// dV_t/dψ, m/s per rad.
    pub dground_speed_dcourse: f64,
    /// ψ̄ = wrap(ψ − ψ_sf), rad.
    pub psibar_rad: f64,
    /// Target speed along the path normal v_n, m/s.
    pub v_n_mps: f64,
    /// ψ̄_d = asin(v_n/V_t) (Eq. 25), rad.
    pub psibar_d_rad: f64,
    /// ψ̃ = wrap(ψ̄ − ψ̄_d), rad.
    pub psi_tilde_rad: f64,
    /// Speed of the closest circle point along the path ṡ (Eq. 24), m/s.
    pub sdot_mps: f64,
    /// ρ' of Eq. 34 (the rate of v_n), m/s².
    pub rho_prime: f64,
    /// P of Eq. 37, rad/s.
    pub p: f64,
    /// Γ of Eq. 38 (with Eq. 35), dimensionless.
    pub gamma: f64,
    /// Commanded course rate ψ̇ (Eq. 43), rad/s.
    pub psidot_cmd_rps: f64,
    /// The turn rate the bank is computed from: ψ̇ itself (seed) or the
    /// heading rate that achieves it, rad/s.
    pub bank_turn_rate_rps: f64,
    /// Bank reference (Eq. 46, clamped), rad.
    pub bank_cmd_rad: f64,
    /// Whether the bank limit clipped the bank reference.
    pub bank_saturated: bool,
    /// Guards that acted.
    pub guards: Guards,
}

/// The seed's moving-path-following law, validated and ready to evaluate.
///
/// ```
/// use gtt_guidance::{Direction, MovingPathLaw, MovingPathParams, TrackingInput};
/// let law = MovingPathLaw::new(MovingPathParams::paper(Direction::Cw))?;
/// let input = TrackingInput { uav_n_m: -500.0, airspeed_mps: 18.0, ..Default::default() };
/// let terms = law.evaluate(&input)?;
/// assert!(terms.bank_cmd_rad.abs() <= 25f64.to_radians());
/// assert!((terms.y1_m - (200.0 - 500.0)).abs() < 1e-9);
/// # Ok::<(), gtt_guidance::GuidanceError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingPathLaw {
    params: MovingPathParams,
}

impl MovingPathLaw {
    /// Validates the parameters: R, g₁, g₂, g finite and > 0; the bank limit
    /// in (0, π/2).
    pub fn new(params: MovingPathParams) -> Result<Self, GuidanceError> {
        positive("radius_m", params.radius_m)?;
        positive("g1", params.g1)?;
        positive("g2", params.g2)?;
        positive("gravity_mps2", params.gravity_mps2)?;
        check_bank_limit(params.bank_limit_rad)?;
        let mut out = crate::domain::Fields::NONE;
        out.check("radius_m", params.radius_m);
        out.check("g1", params.g1);
        out.check("g2", params.g2);
        out.check("gravity_mps2", params.gravity_mps2);
        out.into_result()?;
        Ok(Self { params })
    }

    /// The validated parameters.
    pub fn params(&self) -> &MovingPathParams {
        &self.params
    }

    /// Evaluates the law (Eq. 24–46) and returns every intermediate term.
    ///
    /// Never panics; returns an error only for non-finite inputs or a
    /// non-positive airspeed. Degenerate geometry is handled by the guards of
    /// [`guard_limits`], reported in [`MovingPathTerms::guards`].
    pub fn evaluate(&self, input: &TrackingInput) -> Result<MovingPathTerms, GuidanceError> {
        input.validate()?;
        let p = &self.params;
        let d = p.direction.sign();
        let r = p.radius_m;
        let mut guards = Guards::NONE;

        let (vx, vy) = (input.target.vn_mps, input.target.ve_mps);
        let u0 = input.airspeed_mps;
        let psi = input.course_rad;

        // Geometry: bearing from the target and the tangent course.
        let dx = input.uav_n_m - input.target.n_m;
        let dy = input.uav_e_m - input.target.e_m;
        let rho_raw = libm::hypot(dx, dy);
        let rho_min = guard_limits::OVER_TARGET_FRACTION * r;
        let (lambda, rho) = if rho_raw < rho_min {
            // Over the target: λ is undefined. Take the bearing along the
            // current course, so ψ̄ = −dπ/2 and the law turns the UAV out of
            // the circle; ρ is floored so 1 − κy₁ stays positive.
            guards.insert(Guard::OverTarget);
            (psi, rho_min)
        } else {
            (libm::atan2(dy, dx), rho_raw)
        };
        let psi_sf = wrap_pi(lambda + d * FRAC_PI_2);
        let kappa = d / r;
        let y1 = d * (r - rho_raw);
        let one_minus_kappa_y1 = rho / r;
        let (s_sf, c_sf) = (libm::sin(psi_sf), libm::cos(psi_sf));

        // Ground speed (Eq. 31–32, or the wind triangle) and its slope in ψ.
        let (mut v_t, mut dvt_dpsi, feasible) =
            p.ground_speed
                .ground_speed(psi, u0, input.wind_n_mps, input.wind_e_mps);
        if !feasible || v_t < guard_limits::MIN_GROUND_SPEED_MPS {
            guards.insert(Guard::GroundSpeed);
            v_t = v_t.max(guard_limits::MIN_GROUND_SPEED_MPS);
            dvt_dpsi = 0.0;
        }

        let psibar = wrap_pi(psi - psi_sf);

        // Eq. 25: the course offset that cancels the target's normal speed.
        let v_n = -vx * s_sf + vy * c_sf;
        let mut ratio = v_n / v_t;
        if ratio.abs() > guard_limits::MAX_NORMAL_RATIO {
            guards.insert(Guard::TargetOutruns);
            ratio = guard_limits::MAX_NORMAL_RATIO.copysign(ratio);
        }
        let psibar_d = libm::asin(ratio);
        let s_root = libm::sqrt(1.0 - ratio * ratio);

        // Eq. 24: progress of the closest point along the moving circle.
        let v_along = vx * c_sf + vy * s_sf;
        let sdot = (v_t * libm::cos(psibar) - v_along) / one_minus_kappa_y1;
        let psidot_sf = kappa * sdot;

        // Eq. 34: ρ', the rate of v_n, from the target's speed and course
        // rates.
        let speed = libm::hypot(vx, vy);
        let psi_r = libm::atan2(vy, vx);
        let rel = psi_r - psi_sf;
        let rho_prime = -psidot_sf * v_along
            + speed * input.target.course_rate_rps * libm::cos(rel)
            + input.target.speed_rate_mps2 * libm::sin(rel);

        // Eq. 37 and Eq. 35/38 (Γ = v_n · dV_t/dψ / (V_t² S)).
        let p_term = rho_prime / (v_t * s_root);
        let gamma = ratio * dvt_dpsi / (v_t * s_root);

        let psi_tilde = wrap_pi(psibar - psibar_d);
        let c = vx * s_sf - vy * c_sf;

        let mut denom = 1.0 + gamma;
        if denom < guard_limits::MIN_ONE_PLUS_GAMMA {
            guards.insert(Guard::GammaSingular);
            denom = guard_limits::MIN_ONE_PLUS_GAMMA;
        }

        // Eq. 43.
        let numer = -p.g1 * psi_tilde + psidot_sf + p_term
            - p.g2 * y1 * c * one_minus_cos_over_x(psi_tilde)
            - p.g2 * v_t * y1 * libm::cos(psibar_d) * sin_over_x(psi_tilde);
        let psidot_cmd = numer / denom;

        // Eq. 46, on the course rate or the heading rate that achieves it.
        let bank_turn_rate = match p.turn {
            TurnConversion::Paper => psidot_cmd,
            TurnConversion::HeadingRate => heading_rate_for_course_rate(
                psidot_cmd,
                psi,
                u0,
                input.wind_n_mps,
                input.wind_e_mps,
            )
            .unwrap_or_else(|| {
                guards.insert(Guard::GroundSpeed);
                psidot_cmd
            }),
        };
        let (bank_cmd, bank_saturated) =
            coordinated_bank(bank_turn_rate, u0, p.gravity_mps2, p.bank_limit_rad);
        // Inside the numeric domain every term is finite (tested on the
        // domain's corners); should one not be, it is an error, never a
        // NaN command.
        for (field, value) in [
            ("y1_m", y1),
            ("ground_speed_mps", v_t),
            ("psibar_d_rad", psibar_d),
            ("psi_tilde_rad", psi_tilde),
            ("sdot_mps", sdot),
            ("p", p_term),
            ("gamma", gamma),
            ("psidot_cmd_rps", psidot_cmd),
            ("bank_cmd_rad", bank_cmd),
        ] {
            finite(field, value)?;
        }

        Ok(MovingPathTerms {
            rho_m: rho_raw,
            lambda_rad: lambda,
            psi_sf_rad: psi_sf,
            kappa_1pm: kappa,
            y1_m: y1,
            ground_speed_mps: v_t,
            dground_speed_dcourse: dvt_dpsi,
            psibar_rad: psibar,
            v_n_mps: v_n,
            psibar_d_rad: psibar_d,
            psi_tilde_rad: psi_tilde,
            sdot_mps: sdot,
            rho_prime,
            p: p_term,
            gamma,
            psidot_cmd_rps: psidot_cmd,
            bank_turn_rate_rps: bank_turn_rate,
            bank_cmd_rad: bank_cmd,
            bank_saturated,
            guards,
        })
    }

    /// The Lyapunov function V₁ = ½(y₁² + ψ̃²/g₂) of Eq. 39 for a set of
    /// terms, m².
    pub fn lyapunov(&self, terms: &MovingPathTerms) -> f64 {
        0.5 * (terms.y1_m * terms.y1_m + terms.psi_tilde_rad * terms.psi_tilde_rad / self.params.g2)
    }
}

impl TrackingLaw for MovingPathLaw {
    fn name(&self) -> &'static str {
        "moving-path"
    }

    fn command(&self, input: &TrackingInput) -> Result<TurnCommand, GuidanceError> {
        let t = self.evaluate(input)?;
        Ok(TurnCommand {
            psidot_cmd_rps: t.psidot_cmd_rps,
            bank_cmd_rad: t.bank_cmd_rad,
            bank_saturated: t.bank_saturated,
            guards: t.guards,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::TargetKinematics;

    fn law(direction: Direction) -> MovingPathLaw {
        MovingPathLaw::new(MovingPathParams::paper(direction)).unwrap()
    }

    #[test]
    fn rejects_bad_parameters() {
        let good = MovingPathParams::paper(Direction::Cw);
        for (name, p) in [
            (
                "radius_m",
                MovingPathParams {
                    radius_m: 0.0,
                    ..good
                },
            ),
            ("g1", MovingPathParams { g1: -1.0, ..good }),
            (
                "g2",
                MovingPathParams {
                    g2: f64::NAN,
                    ..good
                },
            ),
            (
                "bank_limit_rad",
                MovingPathParams {
                    bank_limit_rad: 2.0,
                    ..good
                },
            ),
            (
                "gravity_mps2",
                MovingPathParams {
                    gravity_mps2: 0.0,
                    ..good
                },
            ),
        ] {
            let err = MovingPathLaw::new(p).unwrap_err();
            let msg = err.to_string();
            assert!(msg.contains(name), "{msg} should name {name}");
        }
    }

    #[test]
    fn rejects_bad_inputs() {
        let l = law(Direction::Cw);
        let base = TrackingInput {
            uav_n_m: 300.0,
            airspeed_mps: 18.0,
            ..Default::default()
        };
        let bad = [
            (
                "airspeed_mps",
                TrackingInput {
                    airspeed_mps: 0.0,
                    ..base
                },
            ),
            (
                "course_rad",
                TrackingInput {
                    course_rad: f64::INFINITY,
                    ..base
                },
            ),
            (
                "target_vn_mps",
                TrackingInput {
                    target: TargetKinematics {
                        vn_mps: f64::NAN,
                        ..base.target
                    },
                    ..base
                },
            ),
        ];
        for (name, input) in bad {
            let msg = l.evaluate(&input).unwrap_err().to_string();
            assert!(msg.contains(name), "{msg} should name {name}");
        }
    }

    #[test]
    fn on_circle_still_target_commands_the_circle_turn_rate() {
        // UAV due North of the target at R, flying East (cw tangent), no
        // wind: ψ̃ = 0, y₁ = 0, ψ̇ = V/R.
        for dir in [Direction::Cw, Direction::Ccw] {
            let l = law(dir);
            let course = if dir == Direction::Cw {
                FRAC_PI_2
            } else {
                -FRAC_PI_2
            };
            let t = l
                .evaluate(&TrackingInput {
                    uav_n_m: 200.0,
                    course_rad: course,
                    airspeed_mps: 18.0,
                    ..Default::default()
                })
                .unwrap();
            assert!(t.y1_m.abs() < 1e-12);
            assert!(t.psi_tilde_rad.abs() < 1e-12);
            let expected = dir.sign() * 18.0 / 200.0;
            assert!(
                (t.psidot_cmd_rps - expected).abs() < 1e-12,
                "{}",
                t.psidot_cmd_rps
            );
            assert!(t.guards.is_empty());
        }
    }

    #[test]
    fn guards_report_degenerate_geometry() {
        let l = law(Direction::Cw);
        let over = l
            .evaluate(&TrackingInput {
                airspeed_mps: 18.0,
                ..Default::default()
            })
            .unwrap();
        assert!(over.guards.contains(Guard::OverTarget));
        assert!(over.bank_cmd_rad.is_finite());

        let outrun = l
            .evaluate(&TrackingInput {
                uav_n_m: 200.0,
                course_rad: FRAC_PI_2,
                airspeed_mps: 18.0,
                // Target moving North at 30 m/s: v_n = 30 > V_t = 18.
                target: TargetKinematics {
                    vn_mps: -30.0,
                    ..Default::default()
                },
                ..Default::default()
            })
            .unwrap();
        assert!(
            outrun.guards.contains(Guard::TargetOutruns),
            "{:?}",
            outrun.guards
        );
        assert!(outrun.bank_cmd_rad.abs() <= l.params().bank_limit_rad);

        let storm = MovingPathLaw::new(MovingPathParams {
            ground_speed: GroundSpeedModel::WindTriangle,
            ..MovingPathParams::paper(Direction::Cw)
        })
        .unwrap()
        .evaluate(&TrackingInput {
            uav_n_m: 500.0,
            airspeed_mps: 18.0,
            wind_e_mps: 25.0,
            ..Default::default()
        })
        .unwrap();
        assert!(storm.guards.contains(Guard::GroundSpeed));
        assert_eq!(storm.guards.to_string(), "ground-speed");
    }

    #[test]
    fn heading_rate_conversion_matches_kinematics() {
        // Turn the heading at ḣ in wind and measure the course rate by a
        // finite difference: the conversion must invert it.
        let (u, wn, we) = (18.0, 2.5, -4.0);
        for k in 0..12 {
            let h = f64::from(k) * 0.5 - 3.0;
            let course = |h: f64| {
                let (vn, ve) = (u * libm::cos(h) + wn, u * libm::sin(h) + we);
                libm::atan2(ve, vn)
            };
            let hdot = 0.1;
            let dt = 1e-6;
            let chidot =
                crate::angle::wrap_pi(course(h + hdot * dt) - course(h - hdot * dt)) / (2.0 * dt);
            let got = heading_rate_for_course_rate(chidot, course(h), u, wn, we).unwrap();
            assert!((got - hdot).abs() < 1e-6, "h = {h}: {got} vs {hdot}");
        }
    }

    #[test]
    fn wind_triangle_slope_matches_finite_difference() {
        let m = GroundSpeedModel::WindTriangle;
        for k in 0..24 {
            let psi = f64::from(k) * 0.27 - 3.0;
            let (_, slope, ok) = m.ground_speed(psi, 18.0, 4.0, -7.0);
            assert!(ok);
            let h = 1e-6;
            let fd = (m.ground_speed(psi + h, 18.0, 4.0, -7.0).0
                - m.ground_speed(psi - h, 18.0, 4.0, -7.0).0)
                / (2.0 * h);
            assert!((slope - fd).abs() < 1e-6, "ψ={psi}: {slope} vs {fd}");
        }
    }
}
