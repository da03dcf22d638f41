//! The ISA troposphere (ICAO Doc 7488), for the airspeeds of the kinematic
//! plants: the script's `airspeed_mps` is the calibrated airspeed the
//! autopilot holds; the aircraft flies the true airspeed that gives at its
//! altitude.
//!
//! TAS = CAS·√(ρ₀/ρ): exact for equivalent airspeed; CAS and EAS differ
//! by a compressibility term of order (1 − p/p₀)·M²/8, under 10⁻⁴ of the
//! speed below Mach 0.1 and 3000 m (2 mm/s at 20 m/s).

/// Sea-level temperature, K.
pub const T0_K: f64 = 288.15;
/// Sea-level pressure, Pa.
pub const P0_PA: f64 = 101_325.0;
/// Temperature lapse rate in the troposphere, K/m.
pub const LAPSE_K_PER_M: f64 = 0.0065;
/// Specific gas constant of dry air, J/(kg·K).
pub const R_AIR: f64 = 287.052_87;
/// Standard gravity, m/s².
pub const G0: f64 = 9.806_65;

/// Air density at geopotential altitude `h_m` above mean sea level (below
/// 11 km), kg/m³.
pub fn density(h_m: f64) -> f64 {
    let t = T0_K - LAPSE_K_PER_M * h_m;
    let p = P0_PA * (t / T0_K).powf(G0 / (R_AIR * LAPSE_K_PER_M));
    p / (R_AIR * t)
}

/// Sea-level density, kg/m³ (1.2250).
pub fn density_sea_level() -> f64 {
    density(0.0)
}

/// True airspeed of calibrated airspeed `cas_mps` at `h_m` above mean sea
/// level, m/s.
pub fn tas_from_cas(cas_mps: f64, h_m: f64) -> f64 {
    cas_mps * (density_sea_level() / density(h_m)).sqrt()
}

/// Calibrated airspeed of true airspeed `tas_mps` at `h_m`, m/s.
pub fn cas_from_tas(tas_mps: f64, h_m: f64) -> f64 {
    tas_mps * (density(h_m) / density_sea_level()).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ICAO standard atmosphere table values: ρ = 1.2250 kg/m³ at sea
    /// level, 1.1117 at 1000 m, 0.9569 at 2500 m, 0.9091 at 3000 m.
    #[test]
    fn densities_match_the_isa_table() {
        for (h, rho) in [
            (0.0, 1.2250),
            (1000.0, 1.1117),
            (2500.0, 0.9569),
            (3000.0, 0.9091),
        ] {
            assert!((density(h) - rho).abs() < 5e-4, "{h} m: {}", density(h));
        }
        let tas = tas_from_cas(18.0, 2700.0);
        assert!((cas_from_tas(tas, 2700.0) - 18.0).abs() < 1e-12);
        assert!(tas > 20.5 && tas < 20.7, "{tas}");
    }
}
