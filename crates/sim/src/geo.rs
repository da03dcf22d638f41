//! The local NED frame about a geodetic origin (WGS-84), flat-Earth: good
//! to centimetres over the few kilometres of a tracking flight.

/// WGS-84 semi-major axis, m.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS-84 first eccentricity squared.
pub const WGS84_E2: f64 = 6.694_379_990_14e-3;

/// Metres per radian of latitude and of longitude at a geodetic latitude.
pub fn metres_per_radian(lat_rad: f64) -> (f64, f64) {
    let s2 = lat_rad.sin().powi(2);
    let w = (1.0 - WGS84_E2 * s2).sqrt();
    let meridian = WGS84_A * (1.0 - WGS84_E2) / (w * w * w);
    let normal = WGS84_A / w;
    (meridian, normal * lat_rad.cos())
}

/// Latitude and longitude (deg) of a point `north_m`, `east_m` from the
/// origin (deg).
pub fn ne_to_geodetic(
    origin_lat_deg: f64,
    origin_lon_deg: f64,
    north_m: f64,
    east_m: f64,
) -> (f64, f64) {
    let (m, n) = metres_per_radian(origin_lat_deg.to_radians());
    (
        origin_lat_deg + (north_m / m).to_degrees(),
        origin_lon_deg + (east_m / n).to_degrees(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radii_at_known_latitudes() {
        // Meridian radius a(1 − e²) = 6 335 439 m at the equator, 6 367 382 m
        // at 45°; the normal radius is a at the equator.
        let (m0, n0) = metres_per_radian(0.0);
        assert!((m0 - 6_335_439.3).abs() < 1.0, "{m0}");
        assert!((n0 - WGS84_A).abs() < 1e-6);
        let (m45, _) = metres_per_radian(45f64.to_radians());
        assert!((m45 - 6_367_381.8).abs() < 1.0, "{m45}");
        // One minute of latitude is about a nautical mile (1852 m).
        let (lat, _) = ne_to_geodetic(45.0, 0.0, 1852.0, 0.0);
        assert!(((lat - 45.0) * 60.0 - 1.0).abs() < 0.002);
    }
}
