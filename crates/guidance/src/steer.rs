//! Steering by course: what every law that commands a course rate
//! shares, public so that a law written anywhere can use it — the ground
//! speed a law steers with ([`GroundSpeedModel`], and the wind triangle's
//! with its guard, [`guarded_ground_speed`]), the conversion of a course
//! rate to the heading rate that achieves it in wind and to the bank of a
//! coordinated turn ([`bank_for_course_rate`], [`coordinated_bank`]), and
//! the thresholds at which the guards act ([`guard_limits`]).

use crate::law::{Guard, Guards, TrackingInput};

/// How the law models the UAV's ground speed V_t from airspeed and wind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum GroundSpeedModel {
    /// The seed paper's Eq. 31–32: V_t = U₀ + W_t, with W_t the wind along
    /// the course. Ignores the crosswind's cost in ground speed. Written
    /// `seed` in scripts and files.
    #[default]
    #[cfg_attr(feature = "serde", serde(rename = "seed"))]
    Paper,
    /// The exact wind triangle: V_t = W_t + √(U₀² − W_n²), with W_n the
    /// wind across the course. Infeasible when |W_n| ≥ U₀.
    WindTriangle,
}

impl GroundSpeedModel {
    /// Ground speed V_t and its derivative dV_t/dψ at course ψ.
    ///
    /// Returns `(v_t, dv_t_dpsi, feasible)`; `feasible` is false when the
    /// crosswind reaches the airspeed (wind-triangle model only), in which
    /// case the values are those at the feasibility boundary.
    #[inline]
    pub fn ground_speed(
        self,
        course_rad: f64,
        airspeed_mps: f64,
        wind_n_mps: f64,
        wind_e_mps: f64,
    ) -> (f64, f64, bool) {
        let (s, c) = (libm::sin(course_rad), libm::cos(course_rad));
        let w_t = wind_n_mps * c + wind_e_mps * s; // Eq. 32
        let w_n = -wind_n_mps * s + wind_e_mps * c; // d W_t / dψ
        match self {
            GroundSpeedModel::Paper => (airspeed_mps + w_t, w_n, true),
            GroundSpeedModel::WindTriangle => {
                let a2 = airspeed_mps * airspeed_mps - w_n * w_n;
                if a2 <= 0.0 {
                    (w_t, 0.0, false)
                } else {
                    let a = libm::sqrt(a2);
                    let v_t = w_t + a;
                    // dV_t/dψ = W_n (1 + W_t/A) = W_n V_t / A.
                    (v_t, w_n * v_t / a, true)
                }
            }
        }
    }
}

/// Thresholds at which the guards act. Each keeps the output finite and
/// bounded; none acts in nominal tracking.
pub mod guard_limits {
    /// ρ below this fraction of R counts as "over the target".
    pub const OVER_TARGET_FRACTION: f64 = 1e-3;
    /// |v_n / V_t| is clamped to this value (so S ≥ 0.141).
    pub const MAX_NORMAL_RATIO: f64 = 0.99;
    /// 1 + Γ is floored at this value.
    pub const MIN_ONE_PLUS_GAMMA: f64 = 0.2;
    /// V_t is floored at this value, m/s.
    pub const MIN_GROUND_SPEED_MPS: f64 = 1.0;
}

/// The wind-triangle ground speed along the current course, floored at
/// [`guard_limits::MIN_GROUND_SPEED_MPS`]; inserts [`Guard::GroundSpeed`]
/// where the wind triangle has no solution or the speed is floored. Shared
/// by the laws that steer by course (the orbit follower, the vector field).
pub fn guarded_ground_speed(input: &TrackingInput, guards: &mut Guards) -> f64 {
    let (v_g, _, feasible) = GroundSpeedModel::WindTriangle.ground_speed(
        input.course_rad,
        input.airspeed_mps,
        input.wind_n_mps,
        input.wind_e_mps,
    );
    if !feasible || v_g < guard_limits::MIN_GROUND_SPEED_MPS {
        guards.insert(Guard::GroundSpeed);
    }
    v_g.max(guard_limits::MIN_GROUND_SPEED_MPS)
}

/// The heading rate that turns the course at `course_rate_rps`: with air
/// velocity U₀ along the heading h plus a constant wind w, the course χ of
/// the ground velocity V_g obeys χ̇ = ḣ U₀(U₀ + w_h)/V_g², w_h = w·(cos h,
/// sin h). `None` where the wind triangle has no solution or U₀ + w_h is
/// not positive.
pub fn heading_rate_for_course_rate(
    course_rate_rps: f64,
    course_rad: f64,
    airspeed_mps: f64,
    wind_n_mps: f64,
    wind_e_mps: f64,
) -> Option<f64> {
    let (v_g, _, feasible) = GroundSpeedModel::WindTriangle.ground_speed(
        course_rad,
        airspeed_mps,
        wind_n_mps,
        wind_e_mps,
    );
    if !feasible || v_g <= guard_limits::MIN_GROUND_SPEED_MPS {
        return None;
    }
    // Air velocity = ground velocity − wind; its direction is the heading.
    let an = v_g * libm::cos(course_rad) - wind_n_mps;
    let ae = v_g * libm::sin(course_rad) - wind_e_mps;
    let w_h = (wind_n_mps * an + wind_e_mps * ae) / airspeed_mps;
    let denom = airspeed_mps * (airspeed_mps + w_h);
    if denom <= 0.1 * airspeed_mps * airspeed_mps {
        return None;
    }
    Some(course_rate_rps * v_g * v_g / denom)
}

/// The bank that turns the course at `course_rate_rps` in the input's
/// wind: the heading rate of [`heading_rate_for_course_rate`] through the
/// coordinated turn, tan φ = ḣ U₀/g = χ̇ V_g/(g cos(χ − ψ)), clamped to
/// ±`bank_limit_rad`. Where the wind triangle has no solution the course
/// rate is taken as the heading rate and [`Guard::GroundSpeed`] is
/// inserted. Returns the bank and whether the limit clipped it.
pub fn bank_for_course_rate(
    course_rate_rps: f64,
    input: &TrackingInput,
    gravity_mps2: f64,
    bank_limit_rad: f64,
    guards: &mut Guards,
) -> (f64, bool) {
    let heading_rate = heading_rate_for_course_rate(
        course_rate_rps,
        input.course_rad,
        input.airspeed_mps,
        input.wind_n_mps,
        input.wind_e_mps,
    )
    .unwrap_or_else(|| {
        guards.insert(Guard::GroundSpeed);
        course_rate_rps
    });
    coordinated_bank(
        heading_rate,
        input.airspeed_mps,
        gravity_mps2,
        bank_limit_rad,
    )
}

/// Coordinated-turn bank for a course rate (the paper's Eq. 46), clamped to
/// ±`bank_limit_rad`. Returns the bank and whether it was clamped.
#[inline]
pub fn coordinated_bank(
    psidot_rps: f64,
    airspeed_mps: f64,
    gravity_mps2: f64,
    bank_limit_rad: f64,
) -> (f64, bool) {
    let bank = libm::atan(psidot_rps * airspeed_mps / gravity_mps2);
    if bank > bank_limit_rad {
        (bank_limit_rad, true)
    } else if bank < -bank_limit_rad {
        (-bank_limit_rad, true)
    } else {
        (bank, false)
    }
}
