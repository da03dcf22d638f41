//! PX4's nonlinear path-following guidance (NPFG) on the loiter circle:
//! a rival of the seed's law, in the two forms of [`crate::frame`].
//!
//! # The law
//!
//! Stastny and Siegwart's NPFG ("On flying backwards: preventing run-away
//! of small, low-speed, fixed-wing UAVs in strong winds", IROS 2019, and
//! Stastny's thesis, ETH Zürich 2020, Paper III), as PX4 ships it in
//! `src/lib/npfg/npfg.cpp` (`navigateLoiter` then `guideToPath`). With the
//! path's unit tangent t̂ at the closest point, the signed track error
//! e = t̂ × (p − p_path), the ground speed V_g, the air velocity
//! v_a = v_g − w (airspeed V_a = |v_a|) and the wind w:
//!
//! - period and gains: T (NPFG_PERIOD), ζ (NPFG_DAMPING), time constant
//!   T_c = T ζ, proportional gain k = 4π ζ / T; T adapted between a lower
//!   bound (NPFG_LB_PERIOD: π τ/ζ, or 4π τ ζ on a curved path in wind,
//!   τ = NPFG_ROLL_TC, times NPFG_PERIOD_SF) and an upper bound
//!   (NPFG_UB_PERIOD: 4π ζ/(|κ| V_a f_w λ_t), f_w = 2(1 − √(1 − w/V_a)) the
//!   wind factor, λ_t the bearing feasibility on the track), both blended
//!   in with the track proximity;
//! - track-error bound e_b = V_g T_c (½ T_c (V_g² + 1) below 1 m/s), the
//!   normalised error ē = min(|e|/e_b, 1), the look-ahead angle
//!   θ = π/2 (ē − 1)², the track proximity sin²θ, and the bearing
//!   b̂ = cos θ · (−sign e) n̂ + sin θ · t̂ (n̂ = t̂ turned 90° to the right):
//!   straight at the track far from it, along the tangent on it;
//! - the bearing feasibility λ(w × b̂, w · b̂, V_a, |w|) =
//!   sin²(π/2 · sat((V_a − c)/ΔV)), c = |w × b̂| where w · b̂ ≥ 0 and
//!   c = |w| where the wind opposes the bearing, ΔV = 1.5 m/s
//!   ([`bearing_feasibility`]);
//! - the air-velocity reference v_ref: the wind triangle along b̂ at the
//!   airspeed, (√(V_a² − (w × b̂)²)) b̂ + (w × b̂) n̂_b where the bearing is
//!   feasible, else the run-away mitigation √(|w|² − V_a²) b̂ − w scaled to
//!   V_a, which points into the wind ([`ref_air_velocity`]);
//! - the lateral acceleration a = k (v_a × v_ref)/|v_ref| (k V_a with the
//!   sign of the cross product beyond 90° of heading error) plus the
//!   curvature feed-forward λ λ_t sin²θ · V_a (1 + (w · t̂)/√(V_a² −
//!   (w × t̂)²)) κ_e max(v_g · t̂, 0), with κ_e = κ/max(1 − κe, |κ| 0.5 m)
//!   the curvature of the concentric circle through the UAV;
//! - the roll: φ = atan(a/g), clipped to the bank limit.
//!
//! On the loiter κ = d/R (d = +1 clockwise, PX4's `loiter_direction`) and
//! t̂ = d · (the unit vector from the centre to the UAV, turned right).
//!
//! Names in gtt: `npfg_period` = NPFG_PERIOD (10 s), `npfg_damping` =
//! NPFG_DAMPING (0.7), `npfg_lb_period` = NPFG_LB_PERIOD (on),
//! `npfg_ub_period` = NPFG_UB_PERIOD (on), `npfg_roll_tc` = NPFG_ROLL_TC
//! (0.5 s), `npfg_period_sf` = NPFG_PERIOD_SF (1.5): PX4's defaults
//! (`fw_pos_control` parameters). R = `radius_m`, d = `direction`, the roll
//! limit = `bank_limit_deg`.
//!
//! # What gtt does not fly of it
//!
//! PX4's NPFG also commands an airspeed: it raises the airspeed reference
//! (up to FW_AIRSPD_MAX) to keep a minimum forward ground speed
//! (NPFG_EN_MIN_GSP, FW_GND_SPD_MIN), to regain the track in excess wind
//! (NPFG_TRACK_KEEP) and to regulate excess wind (NPFG_WIND_REG). gtt's
//! plants hold the script's airspeed and take a bank only, so the nominal
//! and the maximum airspeed are both the airspeed flown; with them equal,
//! every branch of PX4's reference (minimum ground speed or not) gives the
//! same direction of v_ref, which is all the bank uses. The roll slew-rate
//! limit is off in PX4 by default and is not modelled.
//!
//! The lateral acceleration is in the air mass (normal to v_a), and
//! tan φ = a/g turns the heading at a/V_a: the course rate this law reports
//! ([`crate::TurnCommand::psidot_cmd_rps`]) is that heading rate's, through
//! the wind triangle.

use core::f64::consts::{FRAC_PI_2, PI};

use crate::error::{GuidanceError, finite, positive};
use crate::frame::{CircleFrame, FrameKinematics};
use crate::law::{
    Direction, Guard, Guards, STANDARD_GRAVITY_MPS2, TrackingInput, TrackingLaw, TurnCommand,
    check_bank_limit,
};
use crate::steer::{coordinated_bank, heading_rate_for_course_rate};
use crate::vec2::V2;

/// PX4's feasibility transition width ΔV (`AIRSPEED_BUFFER`), m/s.
pub const AIRSPEED_BUFFER_MPS: f64 = 1.5;
/// PX4's small number (`NPFG_EPSILON`).
const EPSILON: f64 = 1e-6;
/// PX4's minimum effective radius of the concentric circle (`MIN_RADIUS`), m.
const MIN_RADIUS_M: f64 = 0.5;
/// Distance from the centre below which PX4's loiter takes the closest
/// point along the ground velocity, m.
const CENTRE_M: f64 = 0.1;

/// Parameters of [`NpfgLaw`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NpfgParams {
    /// Loiter radius R, m (> 0).
    pub radius_m: f64,
    /// Loiter direction d.
    pub direction: Direction,
    /// The frame the law sees the motion in.
    pub frame: CircleFrame,
    /// NPFG_PERIOD T, s (> 0).
    pub period_s: f64,
    /// NPFG_DAMPING ζ, in (0, 1].
    pub damping: f64,
    /// NPFG_LB_PERIOD: lower-bound the period for stability.
    pub period_lb: bool,
    /// NPFG_UB_PERIOD: upper-bound it for track keeping (only with the
    /// lower bound, as in PX4).
    pub period_ub: bool,
    /// NPFG_ROLL_TC τ, s (≥ 0; 0 disables the bounds).
    pub roll_time_const_s: f64,
    /// NPFG_PERIOD_SF (≥ 1).
    pub period_safety_factor: f64,
    /// Bank (roll) limit, rad, in (0, π/2).
    pub bank_limit_rad: f64,
    /// Gravity, m/s² (> 0).
    pub gravity_mps2: f64,
}

impl NpfgParams {
    /// PX4's NPFG_PERIOD default, s.
    pub const DEFAULT_PERIOD_S: f64 = 10.0;
    /// PX4's NPFG_DAMPING default.
    pub const DEFAULT_DAMPING: f64 = 0.7;
    /// PX4's NPFG_ROLL_TC default, s.
    pub const DEFAULT_ROLL_TIME_CONST_S: f64 = 0.5;
    /// PX4's NPFG_PERIOD_SF default.
    pub const DEFAULT_PERIOD_SAFETY_FACTOR: f64 = 1.5;

    /// PX4's defaults (both period bounds on) with a 25° bank limit.
    pub fn new(radius_m: f64, direction: Direction, frame: CircleFrame) -> Self {
        Self {
            radius_m,
            direction,
            frame,
            period_s: Self::DEFAULT_PERIOD_S,
            damping: Self::DEFAULT_DAMPING,
            period_lb: true,
            period_ub: true,
            roll_time_const_s: Self::DEFAULT_ROLL_TIME_CONST_S,
            period_safety_factor: Self::DEFAULT_PERIOD_SAFETY_FACTOR,
            bank_limit_rad: 25f64.to_radians(),
            gravity_mps2: STANDARD_GRAVITY_MPS2,
        }
    }
}

/// Every intermediate term of one NPFG evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NpfgTerms {
    /// Signed track error e, m (positive right of the path).
    pub track_error_m: f64,
    /// Track-error bound e_b, m.
    pub track_error_bound_m: f64,
    /// The adapted period, s.
    pub period_s: f64,
    /// Proportional gain k = 4π ζ/T, 1/s.
    pub p_gain_rps: f64,
    /// Track proximity sin²θ.
    pub track_proximity: f64,
    /// Unit bearing b̂.
    pub bearing: V2,
    /// Bearing feasibility λ along b̂.
    pub feas: f64,
    /// Bearing feasibility λ_t along the tangent at the closest point.
    pub feas_on_track: f64,
    /// Air-velocity reference v_ref, m/s.
    pub air_vel_ref: V2,
    /// Rate of the path's tangent at the UAV's tangential ground speed,
    /// κ_e max(v_g · t̂, 0), rad/s.
    pub path_frame_rate_rps: f64,
    /// Heading-error part of the lateral acceleration, m/s².
    pub lateral_accel_fb_mps2: f64,
    /// Curvature feed-forward before its feasibility and proximity
    /// weights, m/s².
    pub lateral_accel_ff_mps2: f64,
    /// The lateral acceleration commanded, m/s² (positive right).
    pub lateral_accel_mps2: f64,
    /// The UAV was within 0.1 m of the centre (the closest point was taken
    /// along the ground velocity).
    pub over_centre: bool,
}

/// PX4's continuous bearing feasibility in [0, 1] (1 feasible, 0 not).
#[inline]
pub fn bearing_feasibility(
    wind_cross_bearing: f64,
    wind_dot_bearing: f64,
    airspeed_mps: f64,
    wind_speed_mps: f64,
) -> f64 {
    let c = if wind_dot_bearing < 0.0 {
        wind_speed_mps
    } else {
        libm::fabs(wind_cross_bearing)
    };
    let s = libm::sin(FRAC_PI_2 * ((airspeed_mps - c) / AIRSPEED_BUFFER_MPS).clamp(0.0, 1.0));
    s * s
}

/// Whether the bearing is flyable at all at this airspeed (PX4's
/// `bearingIsFeasible`).
#[inline]
pub fn bearing_is_feasible(
    wind_cross_bearing: f64,
    wind_dot_bearing: f64,
    airspeed_mps: f64,
    wind_speed_mps: f64,
) -> bool {
    libm::fabs(wind_cross_bearing) < airspeed_mps
        && (wind_dot_bearing > 0.0 || wind_speed_mps < airspeed_mps)
}

/// The air-velocity reference for ground bearing `bearing` at the given
/// airspeed: the wind triangle where the bearing is feasible, else PX4's
/// run-away mitigation (a heading into the wind, so the ground velocity
/// opposes the wind as little as the airspeed allows).
pub fn ref_air_velocity(wind: V2, bearing: V2, airspeed_mps: f64) -> V2 {
    let wcb = wind.cross(bearing);
    let wdb = wind.dot(bearing);
    let ws = wind.norm();
    if bearing_is_feasible(wcb, wdb, airspeed_mps, ws) {
        let along = libm::sqrt((airspeed_mps * airspeed_mps - wcb * wcb).max(0.0));
        bearing.scale(along) + bearing.right().scale(wcb)
    } else {
        let v = bearing.scale(libm::sqrt((ws * ws - airspeed_mps * airspeed_mps).max(0.0))) - wind;
        v.scale(airspeed_mps / v.norm().max(EPSILON))
    }
}

/// PX4's wind factor f_w = 2(1 − √(1 − w/V_a)), 2 where the wind exceeds
/// the airspeed.
#[inline]
pub fn wind_factor(airspeed_mps: f64, wind_speed_mps: f64) -> f64 {
    if wind_speed_mps > airspeed_mps || airspeed_mps < EPSILON {
        2.0
    } else {
        2.0 * (1.0 - libm::sqrt(1.0 - (wind_speed_mps / airspeed_mps).min(1.0)))
    }
}

/// The ground-speed dependent track-error bound e_b, m.
#[inline]
fn track_error_bound(ground_speed_mps: f64, time_const_s: f64) -> f64 {
    if ground_speed_mps > 1.0 {
        ground_speed_mps * time_const_s
    } else {
        0.5 * time_const_s * (ground_speed_mps * ground_speed_mps + 1.0)
    }
}

/// Look-ahead angle θ and track proximity sin²θ at track error |e|.
#[inline]
fn look_ahead(track_error_m: f64, bound_m: f64) -> (f64, f64) {
    let nte = (track_error_m / bound_m).clamp(0.0, 1.0);
    let theta = FRAC_PI_2 * (nte - 1.0) * (nte - 1.0);
    let s = libm::sin(theta);
    (theta, s * s)
}

/// PX4's NPFG flying the loiter circle about the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NpfgLaw {
    params: NpfgParams,
}

impl NpfgLaw {
    /// Validates the parameters.
    pub fn new(params: NpfgParams) -> Result<Self, GuidanceError> {
        positive("radius_m", params.radius_m)?;
        positive("npfg_period", params.period_s)?;
        positive("gravity_mps2", params.gravity_mps2)?;
        finite("npfg_damping", params.damping)?;
        finite("npfg_roll_tc", params.roll_time_const_s)?;
        finite("npfg_period_sf", params.period_safety_factor)?;
        let out = |field, value, range| GuidanceError::OutOfRange {
            field,
            value,
            range,
        };
        if !(params.damping > 0.0 && params.damping <= 1.0) {
            return Err(out("npfg_damping", params.damping, "(0, 1]"));
        }
        if params.roll_time_const_s < 0.0 {
            return Err(out("npfg_roll_tc", params.roll_time_const_s, "[0, ∞)"));
        }
        if params.period_safety_factor < 1.0 {
            return Err(out("npfg_period_sf", params.period_safety_factor, "[1, ∞)"));
        }
        check_bank_limit(params.bank_limit_rad)?;
        Ok(Self { params })
    }

    /// The validated parameters.
    pub fn params(&self) -> &NpfgParams {
        &self.params
    }

    /// The period lower bound (before the safety factor).
    fn period_lower_bound(&self, air_turn_rate: f64, wind_factor: f64, feas_on_track: f64) -> f64 {
        let (tau, z) = (self.params.roll_time_const_s, self.params.damping);
        let lb = PI * tau / z;
        if air_turn_rate * wind_factor < EPSILON || z < 0.5 {
            lb
        } else {
            4.0 * PI * tau * z * feas_on_track + (1.0 - feas_on_track) * lb
        }
    }

    /// The adapted period: PX4's `adaptPeriod`.
    fn adapt_period(&self, gs: f64, airspeed: f64, ws: f64, err: f64, kappa: f64, lt: f64) -> f64 {
        let p = &self.params;
        let mut period = p.period_s;
        if !p.period_lb || p.roll_time_const_s <= EPSILON {
            return period;
        }
        let turn = libm::fabs(kappa * airspeed);
        let wf = wind_factor(airspeed, ws);
        let lb0 = self.period_lower_bound(0.0, wf, lt) * p.period_safety_factor;
        let lb_curved = self.period_lower_bound(turn, wf, lt) * p.period_safety_factor;
        let (_, proximity) = look_ahead(err, track_error_bound(gs, lb0 * p.damping));
        let lb = lb_curved * proximity + (1.0 - proximity) * lb0;
        period = period.max(lb);
        if p.period_ub && turn * wf > EPSILON {
            let ub = 4.0 * PI * p.damping / (turn * wf * lt);
            if ub.is_finite() && period > ub {
                period = lb.max(ub) * proximity + (1.0 - proximity) * period;
            }
        }
        period
    }

    /// One evaluation on the loiter about the frame's origin: PX4's
    /// `navigateLoiter` and `guideToPath`, every term returned.
    pub fn guide(&self, k: &FrameKinematics) -> NpfgTerms {
        let p = &self.params;
        let d = p.direction.sign();
        let dist = k.pos.norm();
        let gs = k.ground_vel.norm();
        let over_centre = dist < CENTRE_M;
        let u = if !over_centre {
            k.pos.scale(1.0 / dist)
        } else if gs < CENTRE_M {
            V2::new(1.0, 0.0)
        } else {
            k.ground_vel.scale(1.0 / gs)
        };
        let tangent = u.right().scale(d);
        let kappa = d / p.radius_m;
        let air = k.ground_vel - k.wind;
        let airspeed = air.norm().max(EPSILON);
        let ws = k.wind.norm();
        let e = tangent.cross(k.pos - u.scale(p.radius_m));
        let (wcu, wdu) = (k.wind.cross(tangent), k.wind.dot(tangent));
        let feas_on_track = bearing_feasibility(wcu, wdu, airspeed, ws);
        let period = self.adapt_period(gs, airspeed, ws, libm::fabs(e), kappa, feas_on_track);
        let p_gain = 4.0 * PI * p.damping / period;
        let bound = track_error_bound(gs, period * p.damping);
        let (theta, proximity) = look_ahead(libm::fabs(e), bound);
        let toward = tangent.right().scale(if e < 0.0 { 1.0 } else { -1.0 });
        let bearing = toward.scale(libm::cos(theta)) + tangent.scale(libm::sin(theta));
        let feas = bearing_feasibility(k.wind.cross(bearing), k.wind.dot(bearing), airspeed, ws);
        let air_vel_ref = ref_air_velocity(k.wind, bearing, airspeed);
        let (dot, cross) = (air.dot(air_vel_ref), air.cross(air_vel_ref));
        let fb = if dot < 0.0 {
            p_gain * if cross < 0.0 { -airspeed } else { airspeed }
        } else {
            p_gain * cross / air_vel_ref.norm().max(EPSILON)
        };
        let kappa_e = kappa / (1.0 - kappa * e).max(libm::fabs(kappa) * MIN_RADIUS_M);
        let path_frame_rate = kappa_e * k.ground_vel.dot(tangent).max(0.0);
        let along = libm::sqrt((airspeed * airspeed - wcu * wcu).max(0.0)).max(EPSILON);
        let ff = airspeed * (1.0 + wdu / along) * path_frame_rate;
        NpfgTerms {
            track_error_m: e,
            track_error_bound_m: bound,
            period_s: period,
            p_gain_rps: p_gain,
            track_proximity: proximity,
            bearing,
            feas,
            feas_on_track,
            air_vel_ref,
            path_frame_rate_rps: path_frame_rate,
            lateral_accel_fb_mps2: fb,
            lateral_accel_ff_mps2: ff,
            lateral_accel_mps2: fb + feas * feas_on_track * proximity * ff,
            over_centre,
        }
    }
}

impl TrackingLaw for NpfgLaw {
    fn name(&self) -> &'static str {
        match self.params.frame {
            CircleFrame::Loiter => "npfg",
            CircleFrame::Moving => "npfg-moving",
        }
    }

    fn command(&self, input: &TrackingInput) -> Result<TurnCommand, GuidanceError> {
        input.validate()?;
        let p = &self.params;
        let mut guards = Guards::NONE;
        let k = FrameKinematics::of(input, p.frame, &mut guards);
        let t = self.guide(&k);
        if t.over_centre {
            guards.insert(Guard::OverTarget);
        }
        if t.feas * t.feas_on_track < 1.0 {
            guards.insert(p.frame.slow_guard());
        }
        Ok(lateral_accel_command(
            t.lateral_accel_mps2,
            input,
            AccelFrame::Air,
            p.gravity_mps2,
            p.bank_limit_rad,
            guards,
        ))
    }
}

/// Which velocity a lateral acceleration is normal to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum AccelFrame {
    /// The air velocity (NPFG): it turns the heading at a/V_a.
    Air,
    /// The ground velocity (L1): it turns the course at a/V_g.
    Ground,
}

/// The bank of a lateral acceleration, tan φ = a/g (PX4's and ArduPlane's
/// roll setpoint), clipped, and the course rate the law asks for.
pub(crate) fn lateral_accel_command(
    accel_mps2: f64,
    input: &TrackingInput,
    frame: AccelFrame,
    gravity_mps2: f64,
    bank_limit_rad: f64,
    guards: Guards,
) -> TurnCommand {
    let va = input.airspeed_mps;
    let (bank, saturated) = coordinated_bank(accel_mps2 / va, va, gravity_mps2, bank_limit_rad);
    let course_rate = match frame {
        AccelFrame::Air => {
            // The heading rate per unit course rate, from the wind triangle.
            let per_course = heading_rate_for_course_rate(
                1.0,
                input.course_rad,
                va,
                input.wind_n_mps,
                input.wind_e_mps,
            );
            per_course.map_or(accel_mps2 / va, |h| accel_mps2 / va / h)
        }
        AccelFrame::Ground => {
            let mut scratch = Guards::NONE;
            accel_mps2 / crate::steer::guarded_ground_speed(input, &mut scratch)
        }
    };
    TurnCommand {
        psidot_cmd_rps: course_rate,
        bank_cmd_rad: bank,
        bank_saturated: saturated,
        guards,
    }
}
