//! The 3-D moving-path error space of the seed (Eq. 1–23).
//!
//! A path of constant curvature and torsion — a straight line, a circle or
//! a helix with a vertical axis — translates with a ground velocity v_r.
//! At the point closest to the UAV (s₁ = 0) the Serret–Frenet frame
//! {T, N, B} (Eq. 1) gives the errors y₁ = (q − p)·N and z₁ = (q − p)·B,
//! the path's roll, pitch and yaw (φ_sf, θ_sf, ψ_sf), its curvature κ and
//! torsion τ, and the error kinematics ṡ, ẏ₁, ż₁ (Eq. 13).
//!
//! # Conventions
//!
//! NED axes, z down. Where Ṫ = 0 (a line) N is horizontal and points to the
//! right of an observer moving along T (the seed's fallback). Elsewhere N is
//! the principal normal with its sign chosen so that B = T × N points down
//! (B·e_z > 0): κ is then *signed*, positive when the path turns right
//! (`cw`), and φ_sf = 0 for every path here. This is the convention that
//! makes the planar law use κ = d/R with y₁ = d(R − ρ).
//!
//! # Eq. 13 in exact form
//!
//! Writing q − p = y₁N + z₁B and differentiating with the Serret–Frenet
//! formulas gives, exactly,
//! ṡ(1 − κy₁) = (q̇ − v_r)·T, ẏ₁ = (q̇ − v_r)·N + τṡz₁,
//! ż₁ = (q̇ − v_r)·B − τṡy₁.
//! The seed writes the projections (q̇·T, q̇·N, q̇·B) with Euler-angle
//! differences θ̄ = θ − θ_sf, ψ̄ = ψ − ψ_sf (Eq. 9–10); that equals the exact
//! form when the path and the flight are level (θ = θ_sf = 0) or ψ̄ = 0, and
//! only approximates it otherwise. [`MovingPath::error_rates`] is exact;
//! [`MovingPath::error_rates_paper`] is Eq. 13 as printed, for comparison.
//!
//! # References
//!
//! - The seed, Eq. 1–23.
//! - M. P. do Carmo, "Differential Geometry of Curves and Surfaces" (the
//!   Serret–Frenet formulas).

use core::f64::consts::TAU;

use nalgebra::Vector3;

use crate::error::{GuidanceError, finite, positive};
use crate::law::Direction;

/// The shape of a path, in its own (moving) frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathShape {
    /// A straight line through the anchor with course χ and climb angle γ
    /// (positive up).
    Line {
        /// Course of the line, rad from North toward East.
        course_rad: f64,
        /// Climb angle, rad, in (−π/2, π/2).
        climb_rad: f64,
    },
    /// A horizontal circle about the anchor.
    Circle {
        /// Radius, m (> 0).
        radius_m: f64,
        /// Direction of travel seen from above.
        direction: Direction,
    },
    /// A helix with a vertical axis through the anchor: the circle's motion
    /// with climb angle γ along the path (γ > 0 climbs). At the anchor's
    /// bearing λ = 0 the helix is at the anchor's height.
    Helix {
        /// Radius of the horizontal projection, m (> 0).
        radius_m: f64,
        /// Direction of travel seen from above.
        direction: Direction,
        /// Climb angle along the path, rad, in (−π/2, π/2).
        climb_rad: f64,
    },
}

/// A path translating with a constant ground velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingPath {
    shape: PathShape,
    anchor0_m: Vector3<f64>,
    velocity_mps: Vector3<f64>,
}

/// The Serret–Frenet frame at the point of the path closest to the UAV.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrenetPoint {
    /// Path parameter (arc length from the anchor's reference point), m.
    /// For circles and helices it is unwrapped to the turn nearest the UAV.
    pub s_m: f64,
    /// The closest point p, NED m.
    pub point_m: Vector3<f64>,
    /// Unit tangent T.
    pub t: Vector3<f64>,
    /// Unit normal N (principal, signed as the module docs say).
    pub n: Vector3<f64>,
    /// Unit binormal B = T × N.
    pub b: Vector3<f64>,
    /// Signed curvature κ, 1/m.
    pub kappa_1pm: f64,
    /// Torsion τ, 1/m.
    pub tau_1pm: f64,
    /// Roll of the frame φ_sf, rad (zero for every shape here).
    pub phi_sf_rad: f64,
    /// Pitch of the frame θ_sf, rad.
    pub theta_sf_rad: f64,
    /// Yaw of the frame ψ_sf, rad.
    pub psi_sf_rad: f64,
}

/// The position errors of the UAV in the frame at the closest point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathErrors {
    /// The frame.
    pub frame: FrenetPoint,
    /// Along-track residual s₁ = (q − p)·T: zero to solver precision.
    pub s1_m: f64,
    /// Cross-track error y₁ = (q − p)·N, m.
    pub y1_m: f64,
    /// Vertical-track error z₁ = (q − p)·B, m.
    pub z1_m: f64,
}

/// Rates of the error space (Eq. 13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorRates {
    /// ṡ, m/s.
    pub s_dot_mps: f64,
    /// ẏ₁, m/s.
    pub y1_dot_mps: f64,
    /// ż₁, m/s.
    pub z1_dot_mps: f64,
    /// ψ̄ = ψ − ψ_sf (wrapped), rad.
    pub psibar_rad: f64,
    /// θ̄ = θ − θ_sf, rad.
    pub thetabar_rad: f64,
}

/// The UAV's ground velocity in the seed's wind-frame form (Eq. 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightVelocity {
    /// Ground speed V_t, m/s.
    pub speed_mps: f64,
    /// Flight-path angle θ (positive up), rad.
    pub gamma_rad: f64,
    /// Course ψ, rad.
    pub course_rad: f64,
}

impl FlightVelocity {
    /// The NED velocity vector of Eq. 4.
    pub fn to_ned(self) -> Vector3<f64> {
        let (sg, cg) = (libm::sin(self.gamma_rad), libm::cos(self.gamma_rad));
        let (sp, cp) = (libm::sin(self.course_rad), libm::cos(self.course_rad));
        Vector3::new(
            self.speed_mps * cg * cp,
            self.speed_mps * cg * sp,
            -self.speed_mps * sg,
        )
    }
}

fn check_climb(value: f64) -> Result<f64, GuidanceError> {
    finite("climb_rad", value)?;
    if value.abs() < core::f64::consts::FRAC_PI_2 {
        Ok(value)
    } else {
        Err(GuidanceError::OutOfRange {
            field: "climb_rad",
            value,
            range: "(−π/2, π/2)",
        })
    }
}

impl MovingPath {
    /// A path whose anchor is at `anchor0_m` (NED) at t = 0 and moves with
    /// `velocity_mps`. Rejects non-finite values, a non-positive radius and
    /// a climb angle outside (−π/2, π/2).
    pub fn new(
        shape: PathShape,
        anchor0_m: Vector3<f64>,
        velocity_mps: Vector3<f64>,
    ) -> Result<Self, GuidanceError> {
        match shape {
            PathShape::Line {
                course_rad,
                climb_rad,
            } => {
                finite("course_rad", course_rad)?;
                check_climb(climb_rad)?;
            }
            PathShape::Circle { radius_m, .. } => {
                positive("radius_m", radius_m)?;
            }
            PathShape::Helix {
                radius_m,
                climb_rad,
                ..
            } => {
                positive("radius_m", radius_m)?;
                check_climb(climb_rad)?;
            }
        }
        for (field, v) in [("anchor_m", anchor0_m), ("velocity_mps", velocity_mps)] {
            for c in v.iter() {
                finite(field, *c)?;
            }
        }
        Ok(Self {
            shape,
            anchor0_m,
            velocity_mps,
        })
    }

    /// The path's shape.
    pub fn shape(&self) -> PathShape {
        self.shape
    }

    /// The path's ground velocity v_r, NED m/s.
    pub fn velocity(&self) -> Vector3<f64> {
        self.velocity_mps
    }

    /// The anchor (a point on a line; the centre of a circle or helix at the
    /// reference height) at time `t_s`.
    pub fn anchor_at(&self, t_s: f64) -> Vector3<f64> {
        self.anchor0_m + self.velocity_mps * t_s
    }

    /// Radius, direction sign and climb angle of a circle or helix.
    fn helix_params(&self) -> Option<(f64, f64, f64)> {
        match self.shape {
            PathShape::Line { .. } => None,
            PathShape::Circle {
                radius_m,
                direction,
            } => Some((radius_m, direction.sign(), 0.0)),
            PathShape::Helix {
                radius_m,
                direction,
                climb_rad,
            } => Some((radius_m, direction.sign(), climb_rad)),
        }
    }

    /// The frame at path parameter λ (bearing from the axis) of a helix.
    fn helix_frame(anchor: Vector3<f64>, r: f64, d: f64, gamma: f64, lambda: f64) -> FrenetPoint {
        let (sl, cl) = (libm::sin(lambda), libm::cos(lambda));
        let (sg, cg) = (libm::sin(gamma), libm::cos(gamma));
        // s = d R λ / cos γ; height drops by s sin γ in z (NED).
        let s = d * r * lambda / cg;
        let point = anchor + Vector3::new(r * cl, r * sl, -s * sg);
        let t = Vector3::new(-d * cg * sl, d * cg * cl, -sg);
        let n = Vector3::new(-d * cl, -d * sl, 0.0);
        let b = t.cross(&n);
        FrenetPoint {
            s_m: s,
            point_m: point,
            t,
            n,
            b,
            kappa_1pm: d * cg * cg / r,
            tau_1pm: -d * sg * cg / r,
            phi_sf_rad: libm::atan2(n.z, b.z),
            theta_sf_rad: libm::asin(-t.z),
            psi_sf_rad: libm::atan2(t.y, t.x),
        }
    }

    /// The frame at the point closest to `q_m` (NED) at time `t_s`, and the
    /// errors s₁, y₁, z₁.
    ///
    /// Fails where the closest point is undefined: on a circle's or helix's
    /// axis, or where the helix's normal plane folds (1 − κy₁ ≤ 0).
    pub fn errors(&self, q_m: Vector3<f64>, t_s: f64) -> Result<PathErrors, GuidanceError> {
        for c in q_m.iter() {
            finite("q_m", *c)?;
        }
        finite("t_s", t_s)?;
        let anchor = self.anchor_at(t_s);
        let frame = match self.shape {
            PathShape::Line {
                course_rad,
                climb_rad,
            } => Self::line_frame(anchor, q_m, course_rad, climb_rad),
            _ => self.closest_on_helix(anchor, q_m)?,
        };
        let off = q_m - frame.point_m;
        Ok(PathErrors {
            frame,
            s1_m: off.dot(&frame.t),
            y1_m: off.dot(&frame.n),
            z1_m: off.dot(&frame.b),
        })
    }

    /// The frame of a straight line through `anchor` at the point closest
    /// to `q_m`.
    fn line_frame(
        anchor: Vector3<f64>,
        q_m: Vector3<f64>,
        course_rad: f64,
        climb_rad: f64,
    ) -> FrenetPoint {
        let (sc, cc) = (libm::sin(course_rad), libm::cos(course_rad));
        let (sg, cg) = (libm::sin(climb_rad), libm::cos(climb_rad));
        let t = Vector3::new(cg * cc, cg * sc, -sg);
        // Ṫ = 0: N horizontal, to the right of the direction of travel.
        let n = Vector3::new(-sc, cc, 0.0);
        let b = t.cross(&n);
        let s = (q_m - anchor).dot(&t);
        FrenetPoint {
            s_m: s,
            point_m: anchor + t * s,
            t,
            n,
            b,
            kappa_1pm: 0.0,
            tau_1pm: 0.0,
            phi_sf_rad: libm::atan2(n.z, b.z),
            theta_sf_rad: libm::asin(-t.z),
            psi_sf_rad: libm::atan2(t.y, t.x),
        }
    }

    /// The frame of a circle or helix about `anchor` at the point closest
    /// to `q_m`: the turn whose height is nearest, then Newton along it.
    fn closest_on_helix(
        &self,
        anchor: Vector3<f64>,
        q_m: Vector3<f64>,
    ) -> Result<FrenetPoint, GuidanceError> {
        let (r, d, gamma) = self.helix_params().ok_or(GuidanceError::Singular {
            reason: "not a curved path",
        })?;
        let rel = q_m - anchor;
        let horiz = libm::hypot(rel.x, rel.y);
        if horiz < 1e-9 * r {
            return Err(GuidanceError::Singular {
                reason: "the UAV is on the path's axis",
            });
        }
        let mut lambda = libm::atan2(rel.y, rel.x);
        let cg = libm::cos(gamma);
        let dz_dlambda = -d * r * libm::tan(gamma);
        if dz_dlambda.abs() > 0.0 {
            // Pick the turn whose height is nearest the UAV's.
            let pitch = dz_dlambda * TAU;
            let z_at = rel.z - dz_dlambda * lambda;
            lambda += TAU * libm::round(z_at / pitch);
            // Newton on f(λ) = (q − p(λ))·T(λ) = 0, whose slope is
            // −(ds/dλ)(1 − κ y₁).
            for _ in 0..20 {
                let f = Self::helix_frame(anchor, r, d, gamma, lambda);
                let off = q_m - f.point_m;
                let res = off.dot(&f.t);
                let one_minus = 1.0 - f.kappa_1pm * off.dot(&f.n);
                if one_minus <= 1e-9 {
                    return Err(GuidanceError::Singular {
                        reason: "1 − κ y₁ ≤ 0: beyond the helix's centre of curvature",
                    });
                }
                let ds_dlambda = d * r / cg;
                let step = res / (ds_dlambda * one_minus);
                lambda += step;
                if step.abs() < 1e-14 {
                    break;
                }
            }
        }
        Ok(Self::helix_frame(anchor, r, d, gamma, lambda))
    }

    /// Exact error rates (the module docs' form of Eq. 13) for a UAV with
    /// ground velocity `qdot_mps` (NED) at the errors `e`.
    pub fn error_rates(&self, e: &PathErrors, velocity: FlightVelocity) -> ErrorRates {
        let f = &e.frame;
        let rel = velocity.to_ned() - self.velocity_mps;
        let s_dot = rel.dot(&f.t) / (1.0 - f.kappa_1pm * e.y1_m);
        ErrorRates {
            s_dot_mps: s_dot,
            y1_dot_mps: rel.dot(&f.n) + f.tau_1pm * s_dot * e.z1_m,
            z1_dot_mps: rel.dot(&f.b) - f.tau_1pm * s_dot * e.y1_m,
            psibar_rad: crate::angle::wrap_pi(velocity.course_rad - f.psi_sf_rad),
            thetabar_rad: velocity.gamma_rad - f.theta_sf_rad,
        }
    }

    /// Eq. 13 exactly as the seed prints it (relative attitude as Euler-angle
    /// differences). Equal to [`error_rates`](Self::error_rates) for level
    /// paths and level flight; an approximation otherwise.
    pub fn error_rates_paper(&self, e: &PathErrors, velocity: FlightVelocity) -> ErrorRates {
        let f = &e.frame;
        let v_t = velocity.speed_mps;
        let (vx, vy) = (self.velocity_mps.x, self.velocity_mps.y);
        let thetabar = velocity.gamma_rad - f.theta_sf_rad;
        let psibar = velocity.course_rad - f.psi_sf_rad;
        let (sps, cps) = (libm::sin(f.psi_sf_rad), libm::cos(f.psi_sf_rad));
        let (sts, cts) = (libm::sin(f.theta_sf_rad), libm::cos(f.theta_sf_rad));
        let (sph, cph) = (libm::sin(f.phi_sf_rad), libm::cos(f.phi_sf_rad));
        let s_dot =
            (v_t * libm::cos(thetabar) * libm::cos(psibar) - vx * cps * cts - vy * sps * cts)
                / (1.0 - f.kappa_1pm * e.y1_m);
        let y1_dot = v_t * libm::cos(thetabar) * libm::sin(psibar)
            + f.tau_1pm * s_dot * e.z1_m
            + vx * (sps * cph - cps * sts * sph)
            - vy * (cps * cph + sps * sts * sph);
        let z1_dot = -v_t * libm::sin(thetabar)
            - f.tau_1pm * s_dot * e.y1_m
            - vx * (sps * sph + cps * sts * cph)
            + vy * (cps * sph - sps * sts * cph);
        ErrorRates {
            s_dot_mps: s_dot,
            y1_dot_mps: y1_dot,
            z1_dot_mps: z1_dot,
            psibar_rad: crate::angle::wrap_pi(psibar),
            thetabar_rad: thetabar,
        }
    }
}
