//! JSBSim's units, converted here and nowhere else: a property's suffix
//! says its unit, and handles read and write SI.

use std::f64::consts::PI;

/// The unit of a JSBSim property, from its name's suffix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// `-ft`: feet (SI: m).
    Feet,
    /// `-fps`: feet per second (SI: m/s).
    FeetPerSecond,
    /// `-kts`: knots (SI: m/s).
    Knots,
    /// `-deg`: degrees (SI: rad).
    Degrees,
    /// `-deg_sec` or `-deg-sec`: degrees per second (SI: rad/s).
    DegreesPerSecond,
    /// Anything else (`-rad`, `-norm`, `-mps`, `-sec`, unitless): as is.
    AsIs,
}

impl Unit {
    /// The unit of `property`.
    pub fn of(property: &str) -> Self {
        let suffix = property.rsplit('-').next().unwrap_or("");
        match suffix {
            "ft" => Unit::Feet,
            "fps" => Unit::FeetPerSecond,
            "kts" => Unit::Knots,
            "deg" => Unit::Degrees,
            "deg_sec" | "degps" => Unit::DegreesPerSecond,
            _ if property.ends_with("-deg-sec") => Unit::DegreesPerSecond,
            _ => Unit::AsIs,
        }
    }

    /// SI value per JSBSim value.
    pub fn to_si(self) -> f64 {
        match self {
            Unit::Feet | Unit::FeetPerSecond => 0.3048,
            Unit::Knots => 1852.0 / 3600.0,
            Unit::Degrees | Unit::DegreesPerSecond => PI / 180.0,
            Unit::AsIs => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes() {
        assert_eq!(Unit::of("position/h-sl-ft"), Unit::Feet);
        assert_eq!(Unit::of("atmosphere/wind-north-fps"), Unit::FeetPerSecond);
        assert_eq!(Unit::of("velocities/vc-kts"), Unit::Knots);
        assert_eq!(Unit::of("ic/psi-true-deg"), Unit::Degrees);
        assert_eq!(Unit::of("attitude/phi-rad"), Unit::AsIs);
        assert_eq!(Unit::of("metrics/Sw-sqft"), Unit::AsIs);
        assert!((Unit::Knots.to_si() * 100.0 - 51.444).abs() < 1e-3);
    }
}
