//! An onboard camera on a two-axis gimbal: its frames and pinhole
//! ([`geometry`]) and the gimbal's servo ([`gimbal`]). The camera stage of
//! the loop (`runner::stages::camera`) puts them together; the ground
//! station locates the target from its pixels
//! ([`crate::ground::geolocation`]); the summary's figures of what it saw
//! are in [`crate::records::camera`].

pub mod geometry;
pub mod gimbal;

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
