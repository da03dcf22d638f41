//! The laws' numeric domain: the magnitudes within which every term of
//! every law is finite in `f64`. Each bound is orders of magnitude past
//! anything a fixed-wing UAV meets, and orders of magnitude short of where
//! a product of two terms overflows (≈ 1e154): a position of 1.7e308 m or
//! gains of 1e300 are refused by name rather than flown to a NaN.

use core::fmt;

/// Positions (UAV, target), m: 1e8 m is 2.5 times round the Earth.
pub const MAX_POSITION_M: f64 = 1e8;
/// Speeds (airspeed, wind, target), m/s.
pub const MAX_SPEED_MPS: f64 = 1e4;
/// The target's speed rate, m/s².
pub const MAX_ACCEL_MPS2: f64 = 1e4;
/// The target's course rate, rad/s.
pub const MAX_RATE_RPS: f64 = 1e4;
/// The UAV's course, rad (any number of turns; wrapped inside the law).
pub const MAX_ANGLE_RAD: f64 = 1e6;
/// A law's gains (g₁, g₂, k, …).
pub const MAX_GAIN: f64 = 1e6;
/// A path's radius, m.
pub const MAX_RADIUS_M: f64 = 1e7;
/// The smallest radius, m (the curvature 1/R enters squared).
pub const MIN_RADIUS_M: f64 = 1e-3;
/// The smallest airspeed, m/s (it divides the bank's turn rate).
pub const MIN_AIRSPEED_MPS: f64 = 1e-3;
/// The smallest gain (1/g₂ weighs the heading error).
pub const MIN_GAIN: f64 = 1e-12;

/// Input and parameter fields, for [`Fields`].
pub const NAMES: [&str; 17] = [
    "x_m",
    "y_m",
    "course_rad",
    "airspeed_mps",
    "wind_n_mps",
    "wind_e_mps",
    "target_n_m",
    "target_e_m",
    "target_vn_mps",
    "target_ve_mps",
    "target_accel_mps2",
    "target_course_rate_rps",
    "radius_m",
    "g1",
    "g2",
    "gravity_mps2",
    "gain",
];

/// A set of the fields of [`NAMES`] (no allocation: `no_std` and a
/// flight computer's heap-free loop).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Fields(u32);

impl Fields {
    /// No field.
    pub const NONE: Self = Self(0);

    /// The fields of either set.
    #[must_use]
    pub fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The names in the set, in [`NAMES`] order.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        NAMES
            .iter()
            .enumerate()
            .filter(move |(i, _)| self.0 & (1 << i) != 0)
            .map(|(_, n)| *n)
    }

    /// Adds `name` if `|value|` is outside its [`range`] (only names of
    /// [`NAMES`] count).
    pub(crate) fn check(&mut self, name: &str, value: f64) {
        let (lo, hi) = range(name);
        if !(lo..=hi).contains(&value.abs())
            && let Some(i) = NAMES.iter().position(|n| *n == name)
        {
            self.0 |= 1 << i;
        }
    }

    /// `Ok` if empty, else the error naming the fields.
    pub(crate) fn into_result(self) -> Result<(), crate::GuidanceError> {
        if self.is_empty() {
            Ok(())
        } else {
            Err(crate::GuidanceError::OutsideDomain { fields: self })
        }
    }
}

impl fmt::Display for Fields {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, name) in self.names().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            match range(name) {
                (0.0, hi) => write!(f, "`{name}` (allowed |·| ≤ {hi:e})")?,
                (lo, hi) => write!(f, "`{name}` (allowed in [{lo:e}, {hi:e}])")?,
            }
        }
        Ok(())
    }
}

/// The range of `|value|` of a field of [`NAMES`]: (smallest, largest).
pub fn range(name: &str) -> (f64, f64) {
    match name {
        "x_m" | "y_m" | "target_n_m" | "target_e_m" => (0.0, MAX_POSITION_M),
        "airspeed_mps" => (MIN_AIRSPEED_MPS, MAX_SPEED_MPS),
        "wind_n_mps" | "wind_e_mps" | "target_vn_mps" | "target_ve_mps" => (0.0, MAX_SPEED_MPS),
        "target_accel_mps2" => (0.0, MAX_ACCEL_MPS2),
        "target_course_rate_rps" => (0.0, MAX_RATE_RPS),
        "course_rad" => (0.0, MAX_ANGLE_RAD),
        "radius_m" => (MIN_RADIUS_M, MAX_RADIUS_M),
        "gravity_mps2" => (1e-3, 1e3),
        _ => (MIN_GAIN, MAX_GAIN),
    }
}
