//! The run's frame: where the origin is, the circle and bank limit, and
//! the aircraft's surface limits — what the plots, the KML map and
//! `gtt compare` need to know of a run besides its log.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::scenario::Scenario;

/// A surface's limits, from the model's adaptor file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceLimits {
    /// Travel limit, deg.
    pub travel_deg: f64,
    /// End of the linear range, deg.
    pub linear_deg: f64,
    /// The servo's slew-rate limit, deg/s, if the model states one.
    #[serde(default)]
    pub rate_deg_s: Option<f64>,
}

/// What the plots, the KML and `gtt compare` need to know of the run's
/// frame and aircraft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Origin latitude, deg.
    pub origin_lat_deg: f64,
    /// Origin longitude, deg.
    pub origin_lon_deg: f64,
    /// Ground elevation at the origin, m.
    pub ground_elevation_m: f64,
    /// Circle radius, m.
    pub radius_m: f64,
    /// Bank limit, deg.
    pub bank_limit_deg: f64,
    /// The aircraft model.
    pub model: String,
    /// Aileron, elevator and rudder limits, by name.
    pub surfaces: BTreeMap<String, SurfaceLimits>,
    /// Where the autopilot loiters when the link is lost: north and east
    /// of the origin (the ground station), m, and the loiter radius, m.
    #[serde(default)]
    pub lost_comm: [f64; 3],
}

impl Frame {
    /// The frame of a flight of `s`.
    pub fn of(s: &Scenario) -> Self {
        let v = s.vehicle();
        Self {
            origin_lat_deg: s.origin.lat_deg,
            origin_lon_deg: s.origin.lon_deg,
            ground_elevation_m: s.origin.ground_elevation_m,
            radius_m: s.guidance.radius_m,
            bank_limit_deg: s.guidance.bank_limit_deg,
            model: v.model.clone(),
            surfaces: v
                .adaptor
                .surfaces
                .named()
                .iter()
                .map(|(name, sp)| {
                    (
                        (*name).to_owned(),
                        SurfaceLimits {
                            travel_deg: sp.travel_deg,
                            linear_deg: sp.linear_deg,
                            rate_deg_s: sp.rate_deg_s,
                        },
                    )
                })
                .collect(),
            lost_comm: [
                s.link.lost_comm.north_m,
                s.link.lost_comm.east_m,
                s.link.lost_comm.radius_m,
            ],
        }
    }
}
