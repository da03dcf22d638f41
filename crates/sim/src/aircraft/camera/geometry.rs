//! Frames of an onboard camera, each written once: NED ← body (the
//! airframe's attitude), body ← gimbal (pan, then tilt), gimbal ← camera
//! (a fixed axis swap), and the pinhole that maps the camera frame to
//! pixels.
//!
//! Conventions:
//!
//! - NED is the local frame of the origin, down from the origin's ground
//!   (a point on the ground has d = 0, the aircraft d = −altitude).
//! - Body: x forward, y right wing, z down; attitude as aerospace ZYX
//!   Euler angles (yaw ψ, pitch θ, roll φ).
//! - Gimbal: its x axis is the optical axis. Pan turns it about body z
//!   (positive right, 0 forward); tilt lowers it from the body's x–y plane
//!   (0 at the horizon of the airframe, 90° straight down through the
//!   belly). So the optical axis in body axes is
//!   (cos t cos p, cos t sin p, sin t).
//! - Camera: the computer-vision frame, x right in the image, y down in
//!   the image, z along the optical axis; pixel (0, 0) is the top-left
//!   corner, the principal point the image centre.

use nalgebra::{Matrix2x3, Matrix3, Rotation3, Vector3};

/// An airframe attitude, rad.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Attitude {
    /// Roll φ (right wing down positive).
    pub roll_rad: f64,
    /// Pitch θ (nose up positive).
    pub pitch_rad: f64,
    /// Yaw ψ (heading of the nose, from north toward east).
    pub yaw_rad: f64,
}

impl Attitude {
    /// The rotation taking body axes to NED (R·v_body = v_ned).
    pub fn ned_from_body(&self) -> Rotation3<f64> {
        // nalgebra applies roll, then pitch, then yaw: Rz(ψ)·Ry(θ)·Rx(φ).
        Rotation3::from_euler_angles(self.roll_rad, self.pitch_rad, self.yaw_rad)
    }
}

/// Gimbal angles, rad.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GimbalAngles {
    /// Pan about body z, positive right, 0 forward.
    pub pan_rad: f64,
    /// Tilt below the body's x–y plane, 90° straight down.
    pub tilt_rad: f64,
}

impl GimbalAngles {
    /// The rotation taking gimbal axes (x the optical axis) to body axes.
    pub fn body_from_gimbal(&self) -> Rotation3<f64> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), self.pan_rad)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), -self.tilt_rad)
    }

    /// The angles that put the optical axis along `los_body` (any length,
    /// not zero): pan in (−π, π], tilt in [−π/2, π/2].
    pub fn pointing_along(los_body: &Vector3<f64>) -> Self {
        Self {
            pan_rad: los_body.y.atan2(los_body.x),
            tilt_rad: los_body.z.atan2(los_body.x.hypot(los_body.y)),
        }
    }
}

/// The rotation taking camera axes (x right, y down, z optical) to gimbal
/// axes (x optical, y right, z down).
pub fn gimbal_from_camera() -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(Matrix3::new(
        0.0, 0.0, 1.0, //
        1.0, 0.0, 0.0, //
        0.0, 1.0, 0.0,
    ))
}

/// Where the camera is and how it is turned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// The camera's centre in NED, m.
    pub position_ned: Vector3<f64>,
    /// The rotation taking camera axes to NED.
    pub ned_from_camera: Rotation3<f64>,
}

impl CameraPose {
    /// A camera at `position_ned` on an airframe of `attitude` with its
    /// gimbal at `gimbal`.
    pub fn new(position_ned: Vector3<f64>, attitude: &Attitude, gimbal: &GimbalAngles) -> Self {
        Self::on_airframe(position_ned, attitude.ned_from_body(), gimbal)
    }

    /// A camera at `position_ned` on an airframe turned by `ned_from_body`
    /// (an attitude as a rotation: the navigation's, errors included) with
    /// its gimbal at `gimbal`.
    pub fn on_airframe(
        position_ned: Vector3<f64>,
        ned_from_body: Rotation3<f64>,
        gimbal: &GimbalAngles,
    ) -> Self {
        Self {
            position_ned,
            ned_from_camera: ned_from_body * gimbal.body_from_gimbal() * gimbal_from_camera(),
        }
    }

    /// A point in NED expressed in camera axes, m.
    pub fn to_camera(&self, point_ned: &Vector3<f64>) -> Vector3<f64> {
        self.ned_from_camera.inverse() * (point_ned - self.position_ned)
    }

    /// Where the ray through `pixel` meets the ground plane (d = 0), north
    /// and east, m; `None` if it points at or above the horizon.
    pub fn ground_point(&self, camera: &Pinhole, pixel: [f64; 2]) -> Option<[f64; 2]> {
        let ray_cam = camera.ray(pixel);
        let ray = self.ned_from_camera * ray_cam;
        if ray.z <= 1e-9 {
            return None;
        }
        let s = -self.position_ned.z / ray.z;
        if s <= 0.0 {
            return None;
        }
        let p = self.position_ned + ray * s;
        Some([p.x, p.y])
    }
}

/// A pinhole camera: square pixels, the principal point at the image
/// centre, no distortion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pinhole {
    /// Image width, px.
    pub width_px: f64,
    /// Image height, px.
    pub height_px: f64,
    /// Focal length, px.
    pub focal_px: f64,
}

impl Pinhole {
    /// A camera of `width_px` × `height_px` whose horizontal field of view
    /// is `hfov_rad`.
    pub fn new(width_px: f64, height_px: f64, hfov_rad: f64) -> Self {
        Self {
            width_px,
            height_px,
            focal_px: 0.5 * width_px / (0.5 * hfov_rad).tan(),
        }
    }

    /// The principal point, px.
    pub fn centre(&self) -> [f64; 2] {
        [0.5 * self.width_px, 0.5 * self.height_px]
    }

    /// The pixel of a point in camera axes, if it is in front of the
    /// camera (anywhere on the image plane, inside the image or not).
    pub fn project(&self, p_cam: &Vector3<f64>) -> Option<[f64; 2]> {
        if p_cam.z <= 1e-9 {
            return None;
        }
        let [cx, cy] = self.centre();
        Some([
            cx + self.focal_px * p_cam.x / p_cam.z,
            cy + self.focal_px * p_cam.y / p_cam.z,
        ])
    }

    /// ∂pixel/∂p_cam at `p_cam` (in front of the camera).
    pub fn jacobian(&self, p_cam: &Vector3<f64>) -> Matrix2x3<f64> {
        let f = self.focal_px / p_cam.z;
        Matrix2x3::new(
            f,
            0.0,
            -f * p_cam.x / p_cam.z,
            0.0,
            f,
            -f * p_cam.y / p_cam.z,
        )
    }

    /// Whether `pixel` falls inside the image.
    pub fn contains(&self, pixel: [f64; 2]) -> bool {
        (0.0..=self.width_px).contains(&pixel[0]) && (0.0..=self.height_px).contains(&pixel[1])
    }

    /// The direction through `pixel` in camera axes (z = 1).
    pub fn ray(&self, pixel: [f64; 2]) -> Vector3<f64> {
        let [cx, cy] = self.centre();
        Vector3::new(
            (pixel[0] - cx) / self.focal_px,
            (pixel[1] - cy) / self.focal_px,
            1.0,
        )
    }
}

/// What the camera shows of a point on the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Its pixel, if it is in front of the camera.
    pub pixel: Option<[f64; 2]>,
    /// Whether that pixel is inside the image.
    pub in_view: bool,
    /// Range from the camera, m.
    pub slant_range_m: f64,
    /// The ground sample distance there, m per pixel: the geometric mean
    /// of a pixel's ground footprint across the line of sight (range / f)
    /// and along it (range / (f sin ε), ε the line of sight's depression
    /// below the horizon).
    pub gsd_m: f64,
}

/// What `camera` at `pose` shows of the ground point `point_ned`.
pub fn view(camera: &Pinhole, pose: &CameraPose, point_ned: &Vector3<f64>) -> View {
    let p_cam = pose.to_camera(point_ned);
    let pixel = camera.project(&p_cam);
    let range = p_cam.norm();
    let depression = (point_ned.z - pose.position_ned.z) / range.max(1e-9);
    View {
        pixel,
        in_view: pixel.is_some_and(|px| camera.contains(px)),
        slant_range_m: range,
        gsd_m: range / camera.focal_px / depression.max(1e-6).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-9;

    fn camera() -> Pinhole {
        Pinhole::new(1280.0, 720.0, 60f64.to_radians())
    }

    fn nadir() -> GimbalAngles {
        GimbalAngles {
            pan_rad: 0.0,
            tilt_rad: 90f64.to_radians(),
        }
    }

    #[test]
    fn the_frames_are_rotations() {
        let m = gimbal_from_camera().into_inner();
        assert!((m.determinant() - 1.0).abs() < EPS);
        assert!((m * m.transpose() - Matrix3::identity()).norm() < EPS);
        // The camera's optical axis is the gimbal's x axis.
        assert!((gimbal_from_camera() * Vector3::z() - Vector3::x()).norm() < EPS);
    }

    #[test]
    fn the_optical_axis_follows_pan_and_tilt() {
        let (p, t) = (0.7_f64, 0.4_f64);
        let g = GimbalAngles {
            pan_rad: p,
            tilt_rad: t,
        };
        let axis = g.body_from_gimbal() * Vector3::x();
        let expected = Vector3::new(t.cos() * p.cos(), t.cos() * p.sin(), t.sin());
        assert!((axis - expected).norm() < EPS);
        let back = GimbalAngles::pointing_along(&(axis * 3.0));
        assert!((back.pan_rad - p).abs() < EPS && (back.tilt_rad - t).abs() < EPS);
    }

    /// Level flight heading θ_h with the camera straight down: a ground
    /// point at (forward a, right b) of the aircraft at height h shows at
    /// (cx + f·b/h, cy − f·a/h): right in the image is the right wing,
    /// up in the image is the nose.
    #[test]
    fn a_nadir_camera_in_level_flight_sees_the_predicted_pixel() {
        let cam = camera();
        let h = 250.0;
        for heading in [0.0_f64, 0.9, -2.4] {
            let att = Attitude {
                yaw_rad: heading,
                ..Attitude::default()
            };
            let pose = CameraPose::new(Vector3::new(100.0, -40.0, -h), &att, &nadir());
            let (a, b) = (30.0, -55.0);
            let (c, s) = (heading.cos(), heading.sin());
            let target = Vector3::new(100.0 + a * c - b * s, -40.0 + a * s + b * c, 0.0);
            let v = view(&cam, &pose, &target);
            let px = v.pixel.expect("in front");
            let [cx, cy] = cam.centre();
            assert!((px[0] - (cx + cam.focal_px * b / h)).abs() < 1e-6, "{px:?}");
            assert!((px[1] - (cy - cam.focal_px * a / h)).abs() < 1e-6, "{px:?}");
            assert!(v.in_view);
            assert!((v.slant_range_m - (a * a + b * b + h * h).sqrt()).abs() < 1e-6);
            // And the ray back through that pixel lands on the target.
            let g = pose.ground_point(&cam, px).expect("on the ground");
            assert!((g[0] - target.x).abs() < 1e-6 && (g[1] - target.y).abs() < 1e-6);
        }
        // Straight below, the ground sample distance is h / f.
        let pose = CameraPose::new(Vector3::new(0.0, 0.0, -h), &Attitude::default(), &nadir());
        let v = view(&cam, &pose, &Vector3::zeros());
        assert!((v.gsd_m - h / cam.focal_px).abs() < 1e-9);
    }

    /// A camera fixed straight down through the belly, the airframe banked
    /// φ in a steady level turn: the image centre lands h·tan φ from the
    /// point below the aircraft, to the side away from the turn.
    #[test]
    fn in_a_steady_turn_the_footprint_shifts_by_h_tan_bank() {
        let cam = camera();
        let h = 300.0;
        for (bank_deg, heading) in [(25.0_f64, 0.0_f64), (-18.0, 1.3), (35.0, -2.0)] {
            let bank = bank_deg.to_radians();
            let att = Attitude {
                roll_rad: bank,
                pitch_rad: 0.0,
                yaw_rad: heading,
            };
            let pose = CameraPose::new(Vector3::new(0.0, 0.0, -h), &att, &nadir());
            let g = pose.ground_point(&cam, cam.centre()).expect("below");
            let shift = g[0].hypot(g[1]);
            assert!((shift - h * bank.abs().tan()).abs() < 1e-6, "{shift}");
            // Away from the turn: banked right (φ > 0), the footprint moves
            // to the aircraft's left.
            let right = [-heading.sin(), heading.cos()];
            let side = g[0] * right[0] + g[1] * right[1];
            assert!((side + h * bank.tan()).abs() < 1e-6, "{side}");
        }
    }

    #[test]
    fn the_pixel_jacobian_matches_finite_differences() {
        let cam = camera();
        let p = Vector3::new(12.0, -7.0, 180.0);
        let j = cam.jacobian(&p);
        for k in 0..3 {
            let mut dp = Vector3::zeros();
            dp[k] = 1e-4;
            let (a, b) = (
                cam.project(&(p + dp)).unwrap(),
                cam.project(&(p - dp)).unwrap(),
            );
            for i in 0..2 {
                let fd = (a[i] - b[i]) / 2e-4;
                assert!(
                    (fd - j[(i, k)]).abs() < 1e-6,
                    "{i},{k}: {fd} vs {}",
                    j[(i, k)]
                );
            }
        }
    }

    #[test]
    fn points_behind_or_beside_the_image_are_not_in_view() {
        let cam = camera();
        let pose = CameraPose::new(
            Vector3::new(0.0, 0.0, -200.0),
            &Attitude::default(),
            &nadir(),
        );
        // Behind the camera: above it.
        assert!(!view(&cam, &pose, &Vector3::new(0.0, 0.0, -400.0)).in_view);
        // Beyond the half field of view (30° across): 200·tan 31° to the right.
        let off = 200.0 * 31f64.to_radians().tan();
        assert!(!view(&cam, &pose, &Vector3::new(0.0, off, 0.0)).in_view);
        let near = 200.0 * 29f64.to_radians().tan();
        assert!(view(&cam, &pose, &Vector3::new(0.0, near, 0.0)).in_view);
    }
}
