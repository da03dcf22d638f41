//! ArduPlane's L1 loiter (Park, Deyst and How's nonlinear guidance with
//! ArduPilot's circle mode) on the loiter circle: a rival of the seed's
//! law, in the two forms of [`crate::frame`].
//!
//! # The law
//!
//! S. Park, J. Deyst, J. P. How, "A new nonlinear guidance logic for
//! trajectory tracking", AIAA GNC 2004 (AIAA 2004-4900): steering toward a
//! reference point a distance L₁ ahead, the lateral acceleration
//!
//! a = 2 V²/L₁ · sin η,
//!
//! η the angle from the velocity to the line to the reference point. As
//! ArduPilot writes it (`libraries/AP_L1_Control/AP_L1_Control.cpp`,
//! `update_loiter`), with period T (NAVL1_PERIOD) and damping ζ
//! (NAVL1_DAMPING), ground speed V = max(|v_g|, 1 m/s):
//!
//! - L₁ = ζ T V/π and the gain K_L1 = 4ζ² (2 at ζ = 1/√2: Park's law);
//! - capture, toward the centre: with û the unit vector from the centre
//!   to the UAV, η = atan2(û × v_g, −v_g · û) clamped to ±π/2 and
//!   a_cap = K_L1 V²/L₁ sin η;
//! - circle: a PD on the radial error ρ − R and the radial velocity ρ̇ =
//!   v_g · û with ω = 2π/T, K_x = ω², K_v = 2ζω, held non-negative when
//!   flying the wrong way inward, plus the centripetal term
//!   v_t²/max(R/2, ρ) with v_t = d (û × v_g) the tangential speed:
//!   a_circ = d (K_x (ρ − R) + K_v ρ̇ + v_t²/max(R/2, ρ));
//! - capture while outside the circle and d a_cap < d a_circ, else circle;
//! - the roll φ = atan(a/g) (`nav_roll_cd` in level flight), clipped.
//!
//! d = +1 clockwise (ArduPlane's `loiter_direction`), R = `radius_m`.
//! Names in gtt: `navl1_period` = NAVL1_PERIOD (17 s), `navl1_damping` =
//! NAVL1_DAMPING (0.75): ArduPilot's defaults. NAVL1_XTRACK_I acts on
//! straight legs only; NAVL1_LIM_BANK and the EAS-to-TAS radius scaling
//! leave the radius as it is at the sea-level density gtt's law is given.
//!
//! # What is left out
//!
//! ArduPilot's `_prevent_indecision` holds the previous η when it flips
//! sign while flying away from the centre: it needs the last evaluation,
//! and gtt's laws are pure (the same input, the same command). At the
//! centre it takes û along the ground velocity, as ArduPilot does.
//!
//! The acceleration is meant normal to the ground velocity (it is the
//! ground track's curvature times V²), so this law reports the course rate
//! a/V_g; ArduPlane banks atan(a/g) for it whatever the wind, and so does
//! this law.

use core::f64::consts::{FRAC_PI_2, PI};

use crate::error::{GuidanceError, positive};
use crate::frame::{CircleFrame, FrameKinematics};
use crate::law::{
    Direction, Guard, Guards, STANDARD_GRAVITY_MPS2, TrackingInput, TrackingLaw, TurnCommand,
    check_bank_limit,
};
use crate::npfg::{AccelFrame, lateral_accel_command};
use crate::vec2::V2;

/// Distance from the centre below which ArduPilot takes û along the
/// ground velocity, m.
const CENTRE_M: f64 = 0.1;

/// Parameters of [`L1Law`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct L1Params {
    /// Loiter radius R, m (> 0).
    pub radius_m: f64,
    /// Loiter direction d.
    pub direction: Direction,
    /// The frame the law sees the motion in.
    pub frame: CircleFrame,
    /// NAVL1_PERIOD T, s (> 0).
    pub period_s: f64,
    /// NAVL1_DAMPING ζ (> 0).
    pub damping: f64,
    /// Bank limit, rad, in (0, π/2).
    pub bank_limit_rad: f64,
    /// Gravity, m/s² (> 0).
    pub gravity_mps2: f64,
}

impl L1Params {
    /// ArduPilot's NAVL1_PERIOD default, s.
    pub const DEFAULT_PERIOD_S: f64 = 17.0;
    /// ArduPilot's NAVL1_DAMPING default.
    pub const DEFAULT_DAMPING: f64 = 0.75;

    /// ArduPilot's defaults with a 25° bank limit.
    pub fn new(radius_m: f64, direction: Direction, frame: CircleFrame) -> Self {
        Self {
            radius_m,
            direction,
            frame,
            period_s: Self::DEFAULT_PERIOD_S,
            damping: Self::DEFAULT_DAMPING,
            bank_limit_rad: 25f64.to_radians(),
            gravity_mps2: STANDARD_GRAVITY_MPS2,
        }
    }
}

/// Every intermediate term of one L1 loiter evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct L1Terms {
    /// L₁ = ζ T V/π, m.
    pub l1_dist_m: f64,
    /// The ground speed V the law used (floored at 1 m/s), m/s.
    pub ground_speed_mps: f64,
    /// η, rad, clamped to ±π/2.
    pub nu_rad: f64,
    /// Radial error ρ − R, m.
    pub radial_error_m: f64,
    /// Radial velocity ρ̇ = v_g · û, m/s.
    pub radial_rate_mps: f64,
    /// Capture demand a_cap, m/s².
    pub lat_acc_capture_mps2: f64,
    /// Circle demand a_circ, m/s².
    pub lat_acc_circle_mps2: f64,
    /// The demand flown, m/s² (positive right).
    pub lat_acc_mps2: f64,
    /// Whether the circle demand was chosen (ArduPilot's `_WPcircle`).
    pub circling: bool,
    /// The UAV was within 0.1 m of the centre.
    pub over_centre: bool,
}

/// ArduPlane's L1 loiter about the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct L1Law {
    params: L1Params,
}

impl L1Law {
    /// Validates the parameters.
    pub fn new(params: L1Params) -> Result<Self, GuidanceError> {
        positive("radius_m", params.radius_m)?;
        positive("navl1_period", params.period_s)?;
        positive("navl1_damping", params.damping)?;
        positive("gravity_mps2", params.gravity_mps2)?;
        check_bank_limit(params.bank_limit_rad)?;
        Ok(Self { params })
    }

    /// The validated parameters.
    pub fn params(&self) -> &L1Params {
        &self.params
    }

    /// One evaluation of the loiter about the frame's origin, every term
    /// returned.
    pub fn loiter(&self, k: &FrameKinematics) -> L1Terms {
        let p = &self.params;
        let d = p.direction.sign();
        let (t, z, r) = (p.period_s, p.damping, p.radius_m);
        let omega = 2.0 * PI / t;
        let (kx, kv, k_l1) = (omega * omega, 2.0 * z * omega, 4.0 * z * z);
        let v = k.ground_vel;
        let gs = v.norm().max(1.0);
        let l1 = z * t * gs / PI;
        let dist = k.pos.norm();
        let over_centre = dist <= CENTRE_M;
        let u = if !over_centre {
            k.pos.scale(1.0 / dist)
        } else if v.norm() < CENTRE_M {
            // ArduPilot falls back on the heading: the air velocity's.
            let air = v - k.wind;
            V2::from_angle(air.angle())
        } else {
            v.scale(1.0 / v.norm())
        };
        let x_cap = u.cross(v);
        let l_cap = -v.dot(u);
        let nu = libm::atan2(x_cap, l_cap).clamp(-FRAC_PI_2, FRAC_PI_2);
        let cap = k_l1 * gs * gs / l1 * libm::sin(nu);
        let (err, rate) = (dist - r, -l_cap);
        let mut pd = err * kx + rate * kv;
        let v_tan = x_cap * d;
        if l_cap < 0.0 && v_tan < 0.0 {
            pd = pd.max(0.0);
        }
        let ctr = v_tan * v_tan / (0.5 * r).max(r + err);
        let circ = d * (pd + ctr);
        let capture = err > 0.0 && d * cap < d * circ;
        L1Terms {
            l1_dist_m: l1,
            ground_speed_mps: gs,
            nu_rad: nu,
            radial_error_m: err,
            radial_rate_mps: rate,
            lat_acc_capture_mps2: cap,
            lat_acc_circle_mps2: circ,
            lat_acc_mps2: if capture { cap } else { circ },
            circling: !capture,
            over_centre,
        }
    }
}

impl TrackingLaw for L1Law {
    fn name(&self) -> &'static str {
        match self.params.frame {
            CircleFrame::Loiter => "l1",
            CircleFrame::Moving => "l1-moving",
        }
    }

    fn command(&self, input: &TrackingInput) -> Result<TurnCommand, GuidanceError> {
        input.validate()?;
        let p = &self.params;
        let mut guards = Guards::NONE;
        let k = FrameKinematics::of(input, p.frame, &mut guards);
        let t = self.loiter(&k);
        if t.over_centre {
            guards.insert(Guard::OverTarget);
        }
        if k.ground_vel.norm() < 1.0 {
            guards.insert(p.frame.slow_guard());
        }
        Ok(lateral_accel_command(
            t.lat_acc_mps2,
            input,
            AccelFrame::Ground,
            p.gravity_mps2,
            p.bank_limit_rad,
            guards,
        ))
    }
}
