//! `[camera]`: an onboard camera on a two-axis gimbal, what the aircraft's
//! navigation tells it, and the pixels it measures. Off unless the section
//! is there.

use serde::Deserialize;

use crate::located::{End, Issues};

/// The camera.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// Frames processed per second (each a detection of the target when it
    /// is in view), Hz, in (0, 120]; default 10. Like `log_rate_hz` it must
    /// divide the plant's step rate.
    #[serde(default = "defaults::frame_rate_hz")]
    pub frame_rate_hz: f64,
    /// Horizontal field of view, deg, in [1, 150]; default 60.
    #[serde(default = "defaults::hfov_deg")]
    pub hfov_deg: f64,
    /// Image width, px, in [16, 16384]; default 1280.
    #[serde(default = "defaults::width_px")]
    pub width_px: u32,
    /// Image height, px, in [16, 16384]; default 720.
    #[serde(default = "defaults::height_px")]
    pub height_px: u32,
    /// The detector's pixel noise, 1σ per axis, px, in [0, 100]; default 1.
    #[serde(default = "defaults::pixel_noise_px")]
    pub pixel_noise_px: f64,
    /// The chance that the detector finds the target in a frame that shows
    /// it, each frame independently, in (0, 1]; default 1. A missed frame
    /// sends no detection (it still counts as in view: the target was in
    /// the image).
    #[serde(default = "defaults::one")]
    pub detection_probability: f64,
    /// The gimbal.
    #[serde(default, deserialize_with = "crate::located::table")]
    pub gimbal: Gimbal,
    /// The navigation errors in the camera pose each detection carries.
    #[serde(default, deserialize_with = "crate::located::table")]
    pub navigation: Navigation,
}

/// `[camera.gimbal]`: pan about the body's z axis (0 forward, positive
/// right), tilt below the airframe's horizon (90° straight down).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gimbal {
    /// Pan travel, ± deg, in (0, 180]; default 180.
    #[serde(default = "defaults::pan_travel_deg")]
    pub pan_travel_deg: f64,
    /// Lowest tilt, deg, in [−90, 90]; default 0 (the airframe's horizon).
    #[serde(default)]
    pub tilt_min_deg: f64,
    /// Highest tilt, deg, in [tilt_min_deg, 90]; default 90 (nadir).
    #[serde(default = "defaults::tilt_max_deg")]
    pub tilt_max_deg: f64,
    /// Slew rate limit of each axis, deg/s, in (0, 1000]; default 60.
    #[serde(default = "defaults::rate_deg_s")]
    pub rate_deg_s: f64,
    /// Servo time constant, s, in [0, 5]; default 0.1.
    #[serde(default = "defaults::time_constant_s")]
    pub time_constant_s: f64,
}

impl Default for Gimbal {
    fn default() -> Self {
        Self {
            pan_travel_deg: defaults::pan_travel_deg(),
            tilt_min_deg: 0.0,
            tilt_max_deg: defaults::tilt_max_deg(),
            rate_deg_s: defaults::rate_deg_s(),
            time_constant_s: defaults::time_constant_s(),
        }
    }
}

/// `[camera.navigation]`: what the aircraft believes of its own pose when
/// it tags a frame. The gimbal is pointed, and the target located, with
/// these; the camera sees with the truth.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Navigation {
    /// Attitude noise, 1σ per axis, independent frame to frame, deg, in
    /// [0, 10]; default 0.5 (a small UAV's AHRS).
    #[serde(default = "defaults::attitude_noise_deg")]
    pub attitude_noise_deg: f64,
    /// Attitude bias (roll, pitch, yaw), deg, each in [−10, 10]; default
    /// none.
    #[serde(default, deserialize_with = "crate::located::exactly")]
    pub attitude_bias_deg: [f64; 3],
    /// GPS position noise, 1σ per axis, independent frame to frame, m, in
    /// [0, 50]; default 1.
    #[serde(default = "defaults::one")]
    pub position_noise_m: f64,
    /// GPS position bias (north, east, down), m, each in [−100, 100];
    /// default none.
    #[serde(default, deserialize_with = "crate::located::exactly")]
    pub position_bias_m: [f64; 3],
}

impl Default for Navigation {
    fn default() -> Self {
        Self {
            attitude_noise_deg: defaults::attitude_noise_deg(),
            attitude_bias_deg: [0.0; 3],
            position_noise_m: 1.0,
            position_bias_m: [0.0; 3],
        }
    }
}

impl Camera {
    /// Range checks, with paths relative to `camera`.
    pub(crate) fn check(&self, v: &mut Issues) {
        use End::{Closed, Open};
        v.range(
            "frame_rate_hz",
            self.frame_rate_hz,
            Open(0.0),
            Closed(120.0),
            "Hz (and dividing the plant's step rate)",
        );
        v.range("hfov_deg", self.hfov_deg, Closed(1.0), Closed(150.0), "deg");
        for (name, px) in [("width_px", self.width_px), ("height_px", self.height_px)] {
            if !(16..=16384).contains(&px) {
                v.push(name, format!("= {px}: must be in [16, 16384] px"));
            }
        }
        v.range(
            "pixel_noise_px",
            self.pixel_noise_px,
            Closed(0.0),
            Closed(100.0),
            "px",
        );
        v.range(
            "detection_probability",
            self.detection_probability,
            Open(0.0),
            Closed(1.0),
            "",
        );
        v.within("gimbal", |v| self.gimbal.check(v));
        v.within("navigation", |v| self.navigation.check(v));
    }
}

impl Gimbal {
    /// Range checks, with paths relative to `camera.gimbal`.
    fn check(&self, v: &mut Issues) {
        use End::{Closed, Open};
        v.range(
            "pan_travel_deg",
            self.pan_travel_deg,
            Open(0.0),
            Closed(180.0),
            "deg",
        );
        v.range(
            "tilt_min_deg",
            self.tilt_min_deg,
            Closed(-90.0),
            Closed(90.0),
            "deg",
        );
        v.range(
            "tilt_max_deg",
            self.tilt_max_deg,
            Closed(self.tilt_min_deg.clamp(-90.0, 90.0)),
            Closed(90.0),
            "deg (at least tilt_min_deg)",
        );
        v.range(
            "rate_deg_s",
            self.rate_deg_s,
            Open(0.0),
            Closed(1000.0),
            "deg/s",
        );
        v.range(
            "time_constant_s",
            self.time_constant_s,
            Closed(0.0),
            Closed(5.0),
            "s",
        );
    }
}

impl Navigation {
    /// Range checks, with paths relative to `camera.navigation`.
    fn check(&self, v: &mut Issues) {
        use End::Closed;
        v.range(
            "attitude_noise_deg",
            self.attitude_noise_deg,
            Closed(0.0),
            Closed(10.0),
            "deg",
        );
        for (k, b) in self.attitude_bias_deg.iter().enumerate() {
            v.range(
                format!("attitude_bias_deg[{k}]"),
                *b,
                Closed(-10.0),
                Closed(10.0),
                "deg",
            );
        }
        v.range(
            "position_noise_m",
            self.position_noise_m,
            Closed(0.0),
            Closed(50.0),
            "m",
        );
        for (k, b) in self.position_bias_m.iter().enumerate() {
            v.range(
                format!("position_bias_m[{k}]"),
                *b,
                Closed(-100.0),
                Closed(100.0),
                "m",
            );
        }
    }
}

mod defaults {
    pub fn frame_rate_hz() -> f64 {
        10.0
    }
    pub fn hfov_deg() -> f64 {
        60.0
    }
    pub fn width_px() -> u32 {
        1280
    }
    pub fn height_px() -> u32 {
        720
    }
    pub fn pixel_noise_px() -> f64 {
        1.0
    }
    pub fn pan_travel_deg() -> f64 {
        180.0
    }
    pub fn tilt_max_deg() -> f64 {
        90.0
    }
    pub fn rate_deg_s() -> f64 {
        60.0
    }
    pub fn time_constant_s() -> f64 {
        0.1
    }
    pub fn attitude_noise_deg() -> f64 {
        0.5
    }
    pub fn one() -> f64 {
        1.0
    }
}
