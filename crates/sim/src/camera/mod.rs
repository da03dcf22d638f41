//! An onboard camera on a two-axis gimbal: its frames and pinhole
//! ([`geometry`]), the gimbal's servo ([`gimbal`]), and the target located
//! from its pixels ([`geolocation`]). The camera stage of the loop
//! (`runner::stages::camera`) puts them together; the summary's figures of
//! what it saw are in [`stats`].

pub mod geolocation;
pub mod geometry;
pub mod gimbal;
pub mod stats;

use crate::scenario::Camera as CameraSpec;
use geometry::Pinhole;

/// The script's camera as a pinhole.
pub fn pinhole(spec: &CameraSpec) -> Pinhole {
    Pinhole::new(
        f64::from(spec.width_px),
        f64::from(spec.height_px),
        spec.hfov_deg.to_radians(),
    )
}
