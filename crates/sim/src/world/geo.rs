//! Geodetic ↔ local NED, through one crate (`map_3d`: WGS-84, by way of
//! ECEF), valid across the antimeridian and near the poles. The local frame
//! is the tangent plane at the origin (the ground station), on the ground.

use map_3d::{Ellipsoid, geodetic2ned, ned2geodetic};

/// A local NED frame: its origin's geodetic latitude and longitude and its
/// height above the ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    lat0_rad: f64,
    lon0_rad: f64,
    h0_m: f64,
}

impl LocalFrame {
    /// The frame at latitude and longitude (deg) and height (m).
    pub fn new(lat_deg: f64, lon_deg: f64, h_m: f64) -> Self {
        Self {
            lat0_rad: lat_deg.to_radians(),
            lon0_rad: lon_deg.to_radians(),
            h0_m: h_m,
        }
    }

    /// North, east, down (m) of a geodetic point (rad, rad, m).
    pub fn to_ned(&self, lat_rad: f64, lon_rad: f64, h_m: f64) -> [f64; 3] {
        let (n, e, d) = geodetic2ned(
            lat_rad,
            lon_rad,
            h_m,
            self.lat0_rad,
            self.lon0_rad,
            self.h0_m,
            Ellipsoid::WGS84,
        );
        [n, e, d]
    }

    /// Latitude, longitude (rad, longitude in (−π, π]) and height (m) of a
    /// point of the frame.
    pub fn to_geodetic(&self, n_m: f64, e_m: f64, d_m: f64) -> (f64, f64, f64) {
        let (lat, lon, h) = ned2geodetic(
            n_m,
            e_m,
            d_m,
            self.lat0_rad,
            self.lon0_rad,
            self.h0_m,
            Ellipsoid::WGS84,
        );
        (lat, gtt_guidance::angle::wrap_pi(lon), h)
    }

    /// Latitude and longitude (deg) of a point on the ground (down = 0)
    /// or `alt_m` above it.
    pub fn to_degrees(&self, n_m: f64, e_m: f64, alt_m: f64) -> (f64, f64) {
        let (lat, lon, _) = self.to_geodetic(n_m, e_m, -alt_m);
        (lat.to_degrees(), lon.to_degrees())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// GeographicLib's published examples (the CartConvert(1) manual):
    /// 33.3°, 44.4°, 6000 m is at ECEF (3816209.60, 3737108.55,
    /// 3485109.57) m, and at ENU (37288.97, 33374.29, 5783.64) m in the
    /// local frame at 33°, 44°, 20 m; printed to the centimetre (the up
    /// component computed here, and by the ECEF formulas by hand, is
    /// 5783.6466: within 1 cm).
    #[test]
    fn matches_geographiclib_reference_values() {
        let (x, y, z) = map_3d::geodetic2ecef(
            33.3f64.to_radians(),
            44.4f64.to_radians(),
            6000.0,
            Ellipsoid::WGS84,
        );
        for (got, want) in [(x, 3816209.60), (y, 3737108.55), (z, 3485109.57)] {
            assert!((got - want).abs() < 0.01, "{got} vs {want}");
        }
        let f = LocalFrame::new(33.0, 44.0, 20.0);
        let [n, e, d] = f.to_ned(33.3f64.to_radians(), 44.4f64.to_radians(), 6000.0);
        for (got, want) in [(e, 37288.97), (n, 33374.29), (-d, 5783.64)] {
            assert!((got - want).abs() < 0.01, "{got} vs {want}");
        }
    }

    /// Round trips to a micrometre over 10 km, at the equator, at 80°, and
    /// on both sides of the antimeridian (where longitude wraps).
    #[test]
    fn round_trips_anywhere() {
        for (lat, lon) in [
            (0.0, 0.0),
            (38.83, -9.34),
            (80.0, 10.0),
            (-80.0, 179.995),
            (0.0, -179.995),
        ] {
            let f = LocalFrame::new(lat, lon, 100.0);
            for (n, e, d) in [
                (0.0, 0.0, 0.0),
                (1000.0, -2500.0, -200.0),
                (-7000.0, 7000.0, 50.0),
            ] {
                let (la, lo, h) = f.to_geodetic(n, e, d);
                assert!(lo > -std::f64::consts::PI && lo <= std::f64::consts::PI);
                let back = f.to_ned(la, lo, h);
                for (a, b) in back.iter().zip([n, e, d]) {
                    assert!((a - b).abs() < 1e-6, "{lat},{lon}: {back:?} vs {n},{e},{d}");
                }
            }
        }
        // 2 km east of 179.995° E is across the antimeridian, 2 km east still.
        let f = LocalFrame::new(0.0, 179.995, 0.0);
        let (lat, lon, h) = f.to_geodetic(0.0, 2000.0, 0.0);
        assert!(lon < 0.0, "wrapped to the western hemisphere: {lon}");
        let [_, e, _] = f.to_ned(lat, lon, h);
        assert!((e - 2000.0).abs() < 1e-6, "{e}");
    }

    /// One minute of latitude is about a nautical mile (1852 m).
    #[test]
    fn a_minute_of_latitude_is_a_nautical_mile() {
        let f = LocalFrame::new(45.0, 0.0, 0.0);
        let (lat, _) = f.to_degrees(1852.0, 0.0, 0.0);
        assert!(((lat - 45.0) * 60.0 - 1.0).abs() < 0.002);
    }
}
