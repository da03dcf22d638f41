//! The target located from pixels: a filter on the target's ground
//! position, velocity and acceleration (north and east), updated by the
//! camera's detections and, when fused, by GPS fixes. Its model is one of
//! [`GeoModel`]: an extended Kalman filter under white jerk that takes each
//! pixel through the pinhole model, or the straight-or-manoeuvring IMM
//! that takes each pixel's ground point.
//!
//! A detection carries the pixel and the camera pose the aircraft's
//! navigation believed at that frame (its GPS position and attitude, with
//! their errors, and the gimbal's angles). The measurement model is the
//! projection of the target (on the ground plane) into that camera; its
//! Jacobian is the pinhole's times the camera's rotation. The navigation
//! errors that vary frame to frame enter as measurement noise, mapped to
//! the image plane at first order: an attitude error σ_a moves a pixel by
//! f·σ_a, a position error σ_p by f·σ_p / depth. A bias cannot be told
//! from the target's position by one frame; it is not estimated, and shows
//! in the geolocation error (first order: range·δ / sin ε for a roll bias
//! δ on a target abeam at depression ε).
//!
//! Measurements reach the ground station out of time order (detections
//! with the telemetry, fixes after their own delay). The filter keeps the
//! last `window_s` of them: one older than its newest is inserted in time
//! order and the window filtered again from the state before it. One older
//! than the window is dropped and counted.
//!
//! A target out of view leaves the filter coasting. Its acceleration is
//! extrapolated for [`COAST_S`] past the last measurement and the velocity
//! held after that, so a stale estimate drifts linearly, not
//! quadratically; a measurement after more than [`RESTART_AFTER_S`]
//! without one starts the track again from itself (counted), since the
//! coasted state is no longer a linearisation point to trust.

use gtt_guidance::TargetKinematics;
use nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3};

use crate::aircraft::camera::geometry::{CameraPose, Pinhole};
use crate::ground::estimators::{AxisFilter, Imm, ImmSettings, Motion};

/// How long past its last measurement the estimate extrapolates the
/// target's acceleration, s (the ground's detections come in 1 s batches;
/// this spans a few lost packets).
pub const COAST_S: f64 = 5.0;

/// A gap between measurements after which the track starts again, s.
pub const RESTART_AFTER_S: f64 = 10.0;

type State = SVector<f64, 6>;
type Cov = SMatrix<f64, 6, 6>;

/// One detection of the target in a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection {
    /// The frame's time, s.
    pub t_s: f64,
    /// The target's measured pixel.
    pub pixel: [f64; 2],
    /// The camera pose the aircraft's navigation gave for that frame.
    pub pose: CameraPose,
}

/// What the filter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Measurement {
    /// A camera detection.
    Pixel(Detection),
    /// A GPS fix of the target: time, north, east.
    Fix {
        /// When it was taken, s.
        t_s: f64,
        /// North, m.
        n_m: f64,
        /// East, m.
        e_m: f64,
    },
}

impl Measurement {
    fn t_s(&self) -> f64 {
        match self {
            Measurement::Pixel(d) => d.t_s,
            Measurement::Fix { t_s, .. } => *t_s,
        }
    }
}

/// The filter's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoSettings {
    /// The camera.
    pub camera: Pinhole,
    /// White-jerk PSD of the target's motion, m²/s⁵.
    pub jerk_psd: f64,
    /// Pixel noise, 1σ, px.
    pub pixel_noise_px: f64,
    /// Frame-to-frame attitude noise, 1σ, rad.
    pub attitude_noise_rad: f64,
    /// Aircraft position noise, 1σ per axis, m.
    pub position_noise_m: f64,
    /// Variance of a GPS fix of the target, m² (when fused).
    pub fix_variance_m2: f64,
    /// How far back a late measurement is still filtered in, s.
    pub window_s: f64,
    /// The target's motion model.
    pub model: GeoModel,
}

/// The geolocation filter's motion model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GeoModel {
    /// One constant-acceleration model under white jerk (`jerk_psd`), the
    /// pixels taken through the pinhole (an extended Kalman filter).
    ConstantAcceleration,
    /// The straight-or-manoeuvring IMM of [`crate::ground::estimators`], each
    /// pixel converted to the ground point its ray meets, with that
    /// point's variance on each axis mapped from the pixel's at first
    /// order (a converted-measurement filter: the correlation between the
    /// axes is dropped, as the IMM's axes are independent).
    Imm(ImmSettings),
}

/// The filter's state at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ekf {
    t_s: f64,
    /// (n, vn, an, e, ve, ae).
    x: State,
    p: Cov,
}

impl Ekf {
    fn start(s: &GeoSettings, m: &Measurement) -> Option<Self> {
        let (t_s, n, e, var) = match m {
            Measurement::Fix { t_s, n_m, e_m } => (*t_s, *n_m, *e_m, s.fix_variance_m2),
            Measurement::Pixel(d) => {
                let [n, e] = d.pose.ground_point(&s.camera, d.pixel)?;
                // A first fix from the ray: its range times the angular
                // noise, stretched along the ground by the grazing angle.
                let range = (Vector3::new(n, e, 0.0) - d.pose.position_ned).norm();
                let sin_e = (-d.pose.position_ned.z / range).max(0.1);
                let angle = (s.pixel_noise_px / s.camera.focal_px).hypot(s.attitude_noise_rad);
                let sd = range * angle / sin_e + s.position_noise_m;
                (d.t_s, n, e, sd * sd + 25.0)
            }
        };
        let axis = AxisFilter::new(0.0).p;
        let mut p = Cov::zeros();
        p.fixed_view_mut::<3, 3>(0, 0).copy_from(&axis);
        p.fixed_view_mut::<3, 3>(3, 3).copy_from(&axis);
        p[(0, 0)] = var;
        p[(3, 3)] = var;
        Some(Self {
            t_s,
            x: State::from_column_slice(&[n, 0.0, 0.0, e, 0.0, 0.0]),
            p,
        })
    }

    fn transition(dt: f64) -> (Cov, Cov) {
        let (f3, q3) = (
            AxisFilter::transition(dt, Motion::Acceleration),
            AxisFilter::noise(dt, Motion::Acceleration),
        );
        let (mut f, mut q) = (Cov::zeros(), Cov::zeros());
        for k in [0, 3] {
            f.fixed_view_mut::<3, 3>(k, k).copy_from(&f3);
            q.fixed_view_mut::<3, 3>(k, k).copy_from(&q3);
        }
        (f, q)
    }

    fn predict(&mut self, t_s: f64, q: f64) {
        let dt = t_s - self.t_s;
        if dt > 0.0 {
            let (f, qd) = Self::transition(dt);
            self.x = f * self.x;
            self.p = f * self.p * f.transpose() + qd * q;
            self.t_s = t_s;
        }
    }

    /// The state at `t_s` under the model.
    fn predicted(&self, t_s: f64) -> State {
        let dt = (t_s - self.t_s).max(0.0);
        Self::transition(dt).0 * self.x
    }

    /// The Kalman update with residual `y`, measurement matrix `h` (2×6)
    /// and noise `r`.
    fn correct(&mut self, y: Vector2<f64>, h: SMatrix<f64, 2, 6>, r: Matrix2<f64>) -> bool {
        let s = h * self.p * h.transpose() + r;
        let Some(s_inv) = s.try_inverse() else {
            return false;
        };
        let k = self.p * h.transpose() * s_inv;
        self.x += k * y;
        // Joseph form: stays symmetric and positive.
        let i_kh = Cov::identity() - k * h;
        self.p = i_kh * self.p * i_kh.transpose() + k * r * k.transpose();
        true
    }

    fn update(&mut self, s: &GeoSettings, m: &Measurement) -> bool {
        self.predict(m.t_s(), s.jerk_psd);
        match m {
            Measurement::Fix { n_m, e_m, .. } => {
                let mut h = SMatrix::<f64, 2, 6>::zeros();
                h[(0, 0)] = 1.0;
                h[(1, 3)] = 1.0;
                let y = Vector2::new(n_m - self.x[0], e_m - self.x[3]);
                self.correct(y, h, Matrix2::identity() * s.fix_variance_m2)
            }
            Measurement::Pixel(d) => {
                let target = Vector3::new(self.x[0], self.x[3], 0.0);
                let p_cam = d.pose.to_camera(&target);
                let Some(predicted) = s.camera.project(&p_cam) else {
                    return false;
                };
                let j = pixel_by_ground(s, d, &p_cam);
                let mut h = SMatrix::<f64, 2, 6>::zeros();
                for i in 0..2 {
                    h[(i, 0)] = j[(i, 0)];
                    h[(i, 3)] = j[(i, 1)];
                }
                let var = pixel_variance(s, p_cam.z);
                let y = Vector2::new(d.pixel[0] - predicted[0], d.pixel[1] - predicted[1]);
                self.correct(y, h, Matrix2::identity() * var)
            }
        }
    }
}

/// ∂pixel/∂(north, east) of a ground point at `p_cam` in the camera of
/// detection `d` (the pinhole's Jacobian through the camera's rotation).
fn pixel_by_ground(s: &GeoSettings, d: &Detection, p_cam: &Vector3<f64>) -> Matrix2<f64> {
    let camera_from_ned: Matrix3<f64> = d.pose.ned_from_camera.inverse().into_inner();
    let j = s.camera.jacobian(p_cam) * camera_from_ned;
    Matrix2::new(j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)])
}

/// A pixel's ground point and its variance on each axis (north, east),
/// m²: where the ray through it meets the ground, and the pixel's noise
/// there ([`pixel_variance`] at its depth) mapped through the inverse of
/// ∂pixel/∂ground.
fn converted(s: &GeoSettings, d: &Detection) -> Option<([f64; 2], [f64; 2])> {
    let [n, e] = d.pose.ground_point(&s.camera, d.pixel)?;
    let p_cam = d.pose.to_camera(&Vector3::new(n, e, 0.0));
    let h = pixel_by_ground(s, d, &p_cam);
    let cov = (h.transpose() * h).try_inverse()? * pixel_variance(s, p_cam.z);
    Some(([n, e], [cov[(0, 0)], cov[(1, 1)]]))
}

/// The pixel noise of a detection at depth `depth_m`, px²: the detector's,
/// the attitude noise's and the position noise's at first order.
fn pixel_variance(s: &GeoSettings, depth_m: f64) -> f64 {
    let f = s.camera.focal_px;
    s.pixel_noise_px.powi(2)
        + (f * s.attitude_noise_rad).powi(2)
        + (f * s.position_noise_m / depth_m).powi(2)
}

/// The track the window filters: one model or the IMM.
#[derive(Debug, Clone, PartialEq)]
enum Track {
    Ekf(Box<Ekf>),
    Imm(Box<Imm>),
}

impl Track {
    fn start(s: &GeoSettings, m: &Measurement) -> Option<Self> {
        match s.model {
            GeoModel::ConstantAcceleration => Ekf::start(s, m).map(|f| Track::Ekf(Box::new(f))),
            GeoModel::Imm(settings) => {
                let (t, [n, e], [rn, re]) = Self::position(s, m)?;
                Some(Track::Imm(Box::new(Imm::new(
                    settings,
                    rn.max(re),
                    t,
                    n,
                    e,
                ))))
            }
        }
    }

    /// A measurement as a ground position: time, north and east, and
    /// their variances.
    fn position(s: &GeoSettings, m: &Measurement) -> Option<(f64, [f64; 2], [f64; 2])> {
        match m {
            Measurement::Fix { t_s, n_m, e_m } => {
                Some((*t_s, [*n_m, *e_m], [s.fix_variance_m2; 2]))
            }
            Measurement::Pixel(d) => {
                let (z, r) = converted(s, d)?;
                Some((d.t_s, z, r))
            }
        }
    }

    fn t_s(&self) -> f64 {
        match self {
            Track::Ekf(f) => f.t_s,
            Track::Imm(imm) => imm.last_fix_s(),
        }
    }

    fn update(&mut self, s: &GeoSettings, m: &Measurement) -> bool {
        match self {
            Track::Ekf(f) => f.update(s, m),
            Track::Imm(imm) => match Self::position(s, m) {
                Some((t, z, r)) => {
                    imm.update_with(t, z, r);
                    true
                }
                None => false,
            },
        }
    }

    /// (n, vn, an, e, ve, ae) at `t_s`: the acceleration extrapolated for
    /// at most [`COAST_S`], the velocity held after that.
    fn predicted(&self, t_s: f64) -> State {
        let last = self.t_s();
        let upto = t_s.min(last + COAST_S).max(last);
        let mut x = match self {
            Track::Ekf(f) => f.predicted(upto),
            Track::Imm(imm) => {
                let (n, e) = imm.predicted(upto);
                State::from_column_slice(&[n[0], n[1], n[2], e[0], e[1], e[2]])
            }
        };
        let coast = t_s - upto;
        if coast > 0.0 {
            x[0] += x[1] * coast;
            x[3] += x[4] * coast;
            x[2] = 0.0;
            x[5] = 0.0;
        }
        x
    }
}

/// The geolocation filter with its window of late measurements.
#[derive(Debug, Clone)]
pub struct Geolocation {
    settings: GeoSettings,
    /// Every measurement before the window applied.
    committed: Option<Track>,
    /// The window, in time order, all newer than `committed`.
    window: Vec<Measurement>,
    /// `committed` with the window applied.
    head: Option<Track>,
    /// The newest measurement's time, s.
    newest_s: f64,
    counts: GeoCounts,
}

/// What the filter did with what it was given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct GeoCounts {
    /// Detections given.
    pub detections: u64,
    /// GPS fixes given.
    pub fixes: u64,
    /// Measurements older than the window, dropped.
    pub dropped_late: u64,
    /// Measurements the filter could not use (a ray above the horizon, a
    /// target behind the camera, a singular innovation).
    pub rejected: u64,
    /// Tracks started again after a gap of more than
    /// [`RESTART_AFTER_S`] without a measurement.
    #[serde(default)]
    pub restarts: u64,
}

impl Geolocation {
    /// An empty filter.
    pub fn new(settings: GeoSettings) -> Self {
        Self {
            settings,
            committed: None,
            window: Vec::new(),
            head: None,
            newest_s: f64::NEG_INFINITY,
            counts: GeoCounts::default(),
        }
    }

    /// What it was given so far.
    pub fn counts(&self) -> GeoCounts {
        self.counts
    }

    /// Takes one measurement, in any order.
    pub fn insert(&mut self, m: Measurement) {
        match m {
            Measurement::Pixel(_) => self.counts.detections += 1,
            Measurement::Fix { .. } => self.counts.fixes += 1,
        }
        let t = m.t_s();
        if t < self.newest_s - self.settings.window_s {
            self.counts.dropped_late += 1;
            return;
        }
        self.newest_s = self.newest_s.max(t);
        let at = self.window.partition_point(|w| w.t_s() <= t);
        let newest = at == self.window.len();
        self.window.insert(at, m);
        if newest {
            let mut head = self.head.take();
            self.apply(&mut head, &m);
            self.head = head;
        } else {
            self.refilter();
        }
        self.commit();
    }

    /// Moves what fell out of the window into the committed state.
    fn commit(&mut self) {
        let cutoff = self.newest_s - self.settings.window_s;
        let old = self.window.partition_point(|w| w.t_s() < cutoff);
        if old == 0 {
            return;
        }
        for m in self.window.drain(..old) {
            Self::apply_with(
                &self.settings,
                &mut self.counts,
                &mut self.committed,
                &m,
                false,
            );
        }
    }

    fn refilter(&mut self) {
        let mut head = self.committed.clone();
        for m in &self.window {
            Self::apply_with(&self.settings, &mut self.counts, &mut head, m, false);
        }
        self.head = head;
    }

    fn apply(&mut self, ekf: &mut Option<Track>, m: &Measurement) {
        Self::apply_with(&self.settings, &mut self.counts, ekf, m, true);
    }

    /// Applies `m` to `ekf` (starting it if there is none); `count`
    /// counts a measurement it cannot use (once: on its first pass).
    fn apply_with(
        s: &GeoSettings,
        counts: &mut GeoCounts,
        ekf: &mut Option<Track>,
        m: &Measurement,
        count: bool,
    ) {
        let used = match ekf {
            Some(f) if m.t_s() - f.t_s() > RESTART_AFTER_S => {
                if count {
                    counts.restarts += 1;
                }
                *ekf = Track::start(s, m);
                ekf.is_some()
            }
            None => {
                *ekf = Track::start(s, m);
                ekf.is_some()
            }
            Some(f) => f.update(s, m),
        };
        if !used && count {
            counts.rejected += 1;
        }
    }

    /// The estimate at `t_s`, once the filter has one: position, velocity,
    /// and the speed and course rates its acceleration gives.
    pub fn estimate(&self, t_s: f64) -> Option<TargetKinematics> {
        let f = self.head.as_ref()?;
        let x = f.predicted(t_s);
        Some(crate::ground::sensing::kinematics(
            x[0], x[3], x[1], x[4], x[2], x[5],
        ))
    }

    /// The 1σ position uncertainty of the estimate (the root of the
    /// covariance's largest horizontal eigenvalue), m.
    pub fn position_sd_m(&self) -> Option<f64> {
        let Some(Track::Ekf(f)) = self.head.as_ref() else {
            return None;
        };
        let c = Matrix2::new(f.p[(0, 0)], f.p[(0, 3)], f.p[(3, 0)], f.p[(3, 3)]);
        Some(c.symmetric_eigenvalues().max().max(0.0).sqrt())
    }
}

/// The ground station's geolocation filter for `s`, if it has a camera:
/// its window covers the latest a measurement can reach the station (a
/// fix's delay, or a frame's wait for its telemetry packet and the link's
/// latency with 4σ of jitter), and a second more.
pub fn for_scenario(s: &crate::scenario::Scenario) -> Option<Geolocation> {
    use crate::scenario::EstimatorKind;
    let c = s.camera.as_ref()?;
    let l = &s.link;
    let frame_wait = 1.0 / l.rate_hz + l.latency_s + 4.0 * l.jitter_s;
    Some(Geolocation::new(GeoSettings {
        camera: crate::aircraft::camera::pinhole(c),
        jerk_psd: s.target.estimator.jerk_psd,
        pixel_noise_px: c.pixel_noise_px.max(0.1),
        attitude_noise_rad: c.navigation.attitude_noise_deg.to_radians(),
        position_noise_m: c.navigation.position_noise_m,
        fix_variance_m2: crate::ground::sensing::fix_variance_m2(&s.target),
        window_s: s.target.gps.delay_s.max(frame_wait) + 1.0,
        model: match s.target.estimator.kind {
            EstimatorKind::Imm => {
                GeoModel::Imm(crate::ground::sensing::imm_settings(&s.target.estimator))
            }
            // `car` and `imm-turn` are refused with a camera source; with `gps` the
            // camera's own figures come from the single filter on jerk_psd.
            EstimatorKind::Kalman
            | EstimatorKind::Truth
            | EstimatorKind::Car
            | EstimatorKind::ImmTurn => GeoModel::ConstantAcceleration,
        },
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::camera::geometry::{Attitude, GimbalAngles};
    use crate::rng::Rng;

    fn settings() -> GeoSettings {
        GeoSettings {
            camera: Pinhole::new(1280.0, 720.0, 60f64.to_radians()),
            jerk_psd: 0.05,
            pixel_noise_px: 1.0,
            attitude_noise_rad: 0.5f64.to_radians(),
            position_noise_m: 0.0,
            fix_variance_m2: 4.0,
            window_s: 5.0,
            model: GeoModel::ConstantAcceleration,
        }
    }

    /// The aircraft at 20 m/s on a clockwise circle of radius `r` at
    /// height `h` about the origin, banked right into the turn, the camera
    /// pointed at `target`; `roll_bias` is added to the roll the
    /// navigation reports. Returns (true pose, believed pose).
    fn orbit_pose(
        t: f64,
        r: f64,
        h: f64,
        target: &Vector3<f64>,
        roll_bias: f64,
    ) -> (CameraPose, CameraPose) {
        let w = 20.0 / r;
        let a = w * t;
        let pos = Vector3::new(r * a.cos(), r * a.sin(), -h);
        let att = Attitude {
            roll_rad: (20.0 * w / 9.81).atan(),
            pitch_rad: 0.0,
            yaw_rad: a + std::f64::consts::FRAC_PI_2,
        };
        let los = att.ned_from_body().inverse() * (target - pos);
        let g = GimbalAngles::pointing_along(&los);
        let truth = CameraPose::new(pos, &att, &g);
        let believed = CameraPose::new(
            pos,
            &Attitude {
                roll_rad: att.roll_rad + roll_bias,
                ..att
            },
            &g,
        );
        (truth, believed)
    }

    fn fly(filter: &mut Geolocation, target: &Vector3<f64>, noise: bool, bias: f64) {
        let s = settings();
        let mut rng = Rng::stream(7, "geo-test");
        for k in 0..1200 {
            let t = f64::from(k) * 0.1;
            let (truth, believed) = orbit_pose(t, 250.0, 200.0, target, bias);
            let mut px = s.camera.project(&truth.to_camera(target)).unwrap();
            let mut pose = believed;
            if noise {
                px[0] += s.pixel_noise_px * rng.normal();
                px[1] += s.pixel_noise_px * rng.normal();
                let att_noise =
                    Vector3::new(rng.normal(), rng.normal(), rng.normal()) * s.attitude_noise_rad;
                pose.ned_from_camera = nalgebra::Rotation3::new(att_noise) * pose.ned_from_camera;
            }
            filter.insert(Measurement::Pixel(Detection {
                t_s: t,
                pixel: px,
                pose,
            }));
        }
    }

    /// Either model: the EKF on the pixels, the IMM on their ground
    /// points.
    #[test]
    fn noiseless_pixels_locate_a_still_target_exactly() {
        let target = Vector3::new(30.0, -20.0, 0.0);
        let imm = GeoModel::Imm(ImmSettings {
            straight_psd: 0.05,
            manoeuvre_psd: 0.5,
            straight_s: 15.0,
            manoeuvre_s: 10.0,
        });
        for model in [GeoModel::ConstantAcceleration, imm] {
            let mut f = Geolocation::new(GeoSettings {
                model,
                ..settings()
            });
            fly(&mut f, &target, false, 0.0);
            let e = f.estimate(119.9).unwrap();
            assert!(
                (e.n_m - target.x).hypot(e.e_m - target.y) < 0.05,
                "{model:?}: {e:?}"
            );
            assert!(e.vn_mps.hypot(e.ve_mps) < 0.01, "{model:?}");
            assert_eq!(f.counts().rejected, 0);
        }
    }

    /// Straight down from height h, a pixel's ground point moves h/f
    /// metres per pixel on each axis: its variance is var·(h/f)².
    #[test]
    fn a_nadir_pixel_converts_to_the_ground_with_variance_var_h_over_f_squared() {
        let s = settings();
        let h = 250.0;
        let pose = CameraPose::new(
            Vector3::new(10.0, -5.0, -h),
            &Attitude::default(),
            &GimbalAngles {
                pan_rad: 0.0,
                tilt_rad: std::f64::consts::FRAC_PI_2,
            },
        );
        let d = Detection {
            t_s: 0.0,
            pixel: s.camera.centre(),
            pose,
        };
        let (z, r) = converted(&s, &d).unwrap();
        assert!((z[0] - 10.0).abs() < 1e-9 && (z[1] + 5.0).abs() < 1e-9);
        // The image centre straight down is at depth h.
        let var = pixel_variance(&s, h);
        let want = var * (h / s.camera.focal_px).powi(2);
        assert!((r[0] - want).abs() < 1e-9 * want && (r[1] - want).abs() < 1e-9 * want);
    }

    #[test]
    fn noisy_pixels_and_attitude_locate_within_the_filter_s_own_bound() {
        let target = Vector3::new(0.0, 0.0, 0.0);
        let mut f = Geolocation::new(settings());
        fly(&mut f, &target, true, 0.0);
        let e = f.estimate(119.9).unwrap();
        let err = (e.n_m - target.x).hypot(e.e_m - target.y);
        let sd = f.position_sd_m().unwrap();
        // 0.5° at ~320 m is ~3 m a frame; 1200 frames filter it well
        // below, and the filter's 3σ covers the error.
        assert!(err < 3.0 * sd.max(0.3), "error {err} m, σ {sd} m");
        assert!(sd < 2.0, "σ {sd}");
    }

    /// A roll bias δ on one frame of a target abeam at depression ε and
    /// slant range ρ moves its ground point by ρ·δ / sin ε toward the
    /// aircraft (first order), in the plane of the line of sight.
    #[test]
    fn a_roll_bias_moves_one_frame_s_ground_point_by_range_delta_over_sin_depression() {
        let s = settings();
        let bias = 1f64.to_radians();
        let target = Vector3::new(0.0, 0.0, 0.0);
        let (truth, believed) = orbit_pose(0.0, 250.0, 200.0, &target, bias);
        let px = s.camera.project(&truth.to_camera(&target)).unwrap();
        let g = believed.ground_point(&s.camera, px).unwrap();
        let range = (250.0f64).hypot(200.0);
        let sin_e = 200.0 / range;
        let expected = range * bias / sin_e;
        let moved = g[0].hypot(g[1]);
        assert!(
            (moved - expected).abs() < 0.05 * expected,
            "{moved} m, first order {expected} m"
        );
        // The ground point moves along the line of sight: north, here,
        // with the aircraft north of the target flying east.
        assert!(g[1].abs() < 0.05 * expected, "{g:?}");
    }

    /// Flown round the orbit, the same bias is fixed in the body: the
    /// geolocation keeps it at the first-order size.
    #[test]
    fn a_roll_bias_biases_the_filter_by_the_first_order_figure() {
        let bias = 1f64.to_radians();
        let target = Vector3::new(0.0, 0.0, 0.0);
        let mut f = Geolocation::new(settings());
        fly(&mut f, &target, false, bias);
        let e = f.estimate(119.9).unwrap();
        let range = (250.0f64).hypot(200.0);
        let expected = range * bias / (200.0 / range);
        let err = e.n_m.hypot(e.e_m);
        assert!(
            (err - expected).abs() < 0.08 * expected,
            "{err} m, first order {expected} m"
        );
    }

    /// Out of view, the estimate coasts: its acceleration for `COAST_S`,
    /// its velocity after; a detection after a long gap restarts the track
    /// where the ray lands.
    #[test]
    fn a_coasting_track_drifts_linearly_and_restarts_after_a_gap() {
        let s = settings();
        let mut f = Geolocation::new(s);
        // A target accelerating north at 1 m/s² from rest, fixed each 0.1 s.
        for k in 0..=100 {
            let t = f64::from(k) * 0.1;
            f.insert(Measurement::Fix {
                t_s: t,
                n_m: 0.5 * t * t,
                e_m: 0.0,
            });
        }
        let at = |t: f64| f.estimate(t).unwrap();
        let (e10, e15, e60) = (at(10.0), at(15.0), at(60.0));
        // Held velocity after the coast: linear from 15 s on.
        let v15 = e15.vn_mps;
        assert!((e60.n_m - (e15.n_m + v15 * 45.0)).abs() < 1e-6);
        assert!(e60.speed_rate_mps2.abs() < 1e-12);
        assert!(v15 > e10.vn_mps + 3.0, "accelerated while coasting: {v15}");
        // A detection 30 s later: the track restarts there.
        let target = Vector3::new(400.0, 80.0, 0.0);
        let (truth, _) = orbit_pose(0.0, 250.0, 200.0, &target, 0.0);
        let px = s.camera.project(&truth.to_camera(&target)).unwrap();
        f.insert(Measurement::Pixel(Detection {
            t_s: 40.0,
            pixel: px,
            pose: truth,
        }));
        assert_eq!(f.counts().restarts, 1);
        let e = f.estimate(40.0).unwrap();
        assert!((e.n_m - 400.0).hypot(e.e_m - 80.0) < 1e-6, "{e:?}");
    }

    #[test]
    fn a_late_fix_is_filtered_in_order_and_one_older_than_the_window_dropped() {
        let s = settings();
        let fix = |t: f64, n: f64| Measurement::Fix {
            t_s: t,
            n_m: n,
            e_m: 0.0,
        };
        // In order and out of order, within the window: the same estimate.
        let mut a = Geolocation::new(s);
        let mut b = Geolocation::new(s);
        let ms = [fix(0.0, 0.0), fix(1.0, 1.0), fix(2.0, 2.1), fix(3.0, 2.9)];
        for m in ms {
            a.insert(m);
        }
        for m in [ms[0], ms[2], ms[3], ms[1]] {
            b.insert(m);
        }
        let (ea, eb) = (a.estimate(3.0).unwrap(), b.estimate(3.0).unwrap());
        assert!((ea.n_m - eb.n_m).abs() < 1e-9 && (ea.vn_mps - eb.vn_mps).abs() < 1e-9);
        // Beyond the window: dropped, counted, and the estimate unchanged.
        b.insert(fix(20.0, 20.0));
        let before = b.estimate(20.0).unwrap();
        b.insert(fix(10.0, 50.0));
        assert_eq!(b.counts().dropped_late, 1);
        assert_eq!(b.estimate(20.0).unwrap(), before);
    }
}
