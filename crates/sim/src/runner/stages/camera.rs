//! The onboard camera: at each frame the gimbal is pointed at the target
//! as the aircraft knows it (the ground's estimate from the last command,
//! dead-reckoned to now; before any, the target designated at launch),
//! through the aircraft's navigation with its errors; the camera then sees
//! the true target through the true pose, and a detection (the pixel with
//! its noise, tagged with the believed pose) waits for the next telemetry
//! packet. The observer here records what each frame showed.

use nalgebra::{Rotation3, Vector3};

use super::{Bus, Observer, RunFailure, Stage, Tick};
use crate::camera::geolocation::Detection;
use crate::camera::geometry::{self, Attitude, CameraPose, GimbalAngles, Pinhole, View};
use crate::camera::gimbal::{Gimbal, GimbalLimits};
use crate::camera::stats::{CameraLog, FrameSample};
use crate::plant::PlantState;
use crate::rng::Rng;
use crate::runner::clock::{Clock, Every};
use crate::scenario::Camera as CameraSpec;

/// What the last frame showed (the camera stage's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameView {
    /// What the camera showed of the target.
    pub view: View,
    /// The gimbal's angles.
    pub gimbal: GimbalAngles,
    /// Whether the gimbal was held at a stop short of where it was sent.
    pub at_limit: bool,
}

/// The camera's state on the bus.
#[derive(Debug, Clone, Default)]
pub struct CameraStatus {
    /// The last frame.
    pub frame: Option<FrameView>,
    /// Detections waiting for the next telemetry packet (camera →
    /// downlink).
    pub outbox: Vec<Detection>,
    /// Detections made so far.
    pub detections: u64,
}

/// The aircraft's own idea of its pose: the truth with the script's
/// navigation errors.
struct Navigation {
    attitude_noise_rad: f64,
    attitude_bias: Rotation3<f64>,
    position_noise_m: f64,
    position_bias_m: Vector3<f64>,
    rng: Rng,
}

impl Navigation {
    fn new(spec: &CameraSpec, seed: u64) -> Self {
        let n = &spec.navigation;
        let [r, p, y] = n.attitude_bias_deg.map(f64::to_radians);
        Self {
            attitude_noise_rad: n.attitude_noise_deg.to_radians(),
            attitude_bias: Rotation3::from_euler_angles(r, p, y),
            position_noise_m: n.position_noise_m,
            position_bias_m: Vector3::from(n.position_bias_m),
            rng: Rng::stream(seed, "camera-navigation"),
        }
    }

    /// The believed position (NED, m) and body-to-NED rotation this frame.
    fn believed(&mut self, a: &PlantState) -> (Vector3<f64>, Rotation3<f64>) {
        let mut draw =
            |sd: f64| Vector3::new(self.rng.normal(), self.rng.normal(), self.rng.normal()) * sd;
        let position = aircraft_ned(a) + self.position_bias_m + draw(self.position_noise_m);
        let attitude_error = Rotation3::new(draw(self.attitude_noise_rad)) * self.attitude_bias;
        (position, attitude(a).ned_from_body() * attitude_error)
    }
}

/// The aircraft's position in NED (down from the origin's ground), m.
pub fn aircraft_ned(a: &PlantState) -> Vector3<f64> {
    Vector3::new(a.n_m, a.e_m, -a.alt_m)
}

/// The aircraft's attitude (on a kinematic plant: its coordinated-turn
/// bank, level, nose along its heading).
pub fn attitude(a: &PlantState) -> Attitude {
    Attitude {
        roll_rad: a.bank_rad,
        pitch_rad: a.pitch_rad,
        yaw_rad: a.heading_rad,
    }
}

/// The camera stage.
pub struct CameraStage {
    camera: Pinhole,
    gimbal: Gimbal,
    nav: Navigation,
    pixel_noise_px: f64,
    detection_probability: f64,
    pixel_rng: Rng,
    detector_rng: Rng,
    designated_ne_m: [f64; 2],
    tick: Every,
    period_s: f64,
    clock: Clock,
}

impl CameraStage {
    /// From the script's `[camera]`; `designated_ne_m` is where the target
    /// was at launch.
    pub fn new(spec: &CameraSpec, seed: u64, designated_ne_m: [f64; 2], clock: Clock) -> Self {
        let g = &spec.gimbal;
        let limits = GimbalLimits {
            pan_travel_rad: g.pan_travel_deg.to_radians(),
            tilt_range_rad: [g.tilt_min_deg.to_radians(), g.tilt_max_deg.to_radians()],
            rate_rps: g.rate_deg_s.to_radians(),
            time_constant_s: g.time_constant_s,
        };
        Self {
            camera: pinhole(spec),
            gimbal: Gimbal::new(
                limits,
                GimbalAngles {
                    pan_rad: 0.0,
                    tilt_rad: std::f64::consts::FRAC_PI_2,
                },
            ),
            nav: Navigation::new(spec, seed),
            pixel_noise_px: spec.pixel_noise_px,
            detection_probability: spec.detection_probability,
            pixel_rng: Rng::stream(seed, "camera-pixels"),
            detector_rng: Rng::stream(seed, "camera-detector"),
            designated_ne_m,
            tick: Every::new(1.0 / spec.frame_rate_hz),
            period_s: 1.0 / spec.frame_rate_hz,
            clock,
        }
    }

    /// Where the aircraft believes the target is now, on the ground.
    fn cue(&self, bus: &Bus) -> Vector3<f64> {
        let [n, e] = match bus.onboard.target_cue {
            Some((t0, k)) => {
                let k = super::onboard::dead_reckon(&k, bus.t_s - t0);
                [k.n_m, k.e_m]
            }
            None => self.designated_ne_m,
        };
        Vector3::new(n, e, 0.0)
    }
}

/// The script's camera as a pinhole.
pub fn pinhole(spec: &CameraSpec) -> Pinhole {
    Pinhole::new(
        f64::from(spec.width_px),
        f64::from(spec.height_px),
        spec.hfov_deg.to_radians(),
    )
}

impl Stage for CameraStage {
    fn due(&self, now: Tick, _bus: &Bus) -> bool {
        self.tick.due(now, &self.clock)
    }

    fn run(&mut self, _now: Tick, bus: &mut Bus) -> Result<(), RunFailure> {
        self.tick.fire();
        let a = bus.aircraft;
        let (believed_pos, believed_rot) = self.nav.believed(&a);
        // Pointed with what the aircraft believes.
        let los = believed_rot.inverse() * (self.cue(bus) - believed_pos);
        let at_limit = self
            .gimbal
            .step(self.period_s, &GimbalAngles::pointing_along(&los));
        let g = self.gimbal.angles();
        // Seen through the truth.
        let truth = CameraPose::new(aircraft_ned(&a), &attitude(&a), &g);
        let target = Vector3::new(bus.target.n_m, bus.target.e_m, 0.0);
        let view = geometry::view(&self.camera, &truth, &target);
        // Drawn every frame, so that the noise of one frame does not
        // depend on what earlier frames showed.
        let noise = [self.pixel_rng.normal(), self.pixel_rng.normal()];
        let detected = self.detector_rng.uniform() < self.detection_probability;
        if view.in_view
            && detected
            && let Some([u, v]) = view.pixel
        {
            let believed = CameraPose::on_airframe(believed_pos, believed_rot, &g);
            bus.camera.outbox.push(Detection {
                t_s: bus.t_s,
                pixel: [
                    u + self.pixel_noise_px * noise[0],
                    v + self.pixel_noise_px * noise[1],
                ],
                pose: believed,
            });
            bus.camera.detections += 1;
        }
        bus.camera.frame = Some(FrameView {
            view,
            gimbal: g,
            at_limit,
        });
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        Some(self.tick.next_tick(&self.clock)).filter(|k| *k > now)
    }
}

/// Records each frame for the summary.
pub struct CameraObserver {
    camera: Pinhole,
    tick: Every,
    clock: Clock,
    /// The frames so far.
    pub log: CameraLog,
}

impl CameraObserver {
    /// Samples at the camera's frame rate.
    pub fn new(spec: &CameraSpec, clock: Clock) -> Self {
        Self {
            camera: pinhole(spec),
            tick: Every::new(1.0 / spec.frame_rate_hz),
            clock,
            log: CameraLog::default(),
        }
    }
}

impl Observer for CameraObserver {
    fn due(&self, now: Tick) -> bool {
        self.tick.due(now, &self.clock)
    }

    fn observe(&mut self, _now: Tick, bus: &Bus) -> Result<(), RunFailure> {
        self.tick.fire();
        let Some(f) = bus.camera.frame else {
            return Ok(());
        };
        let [cx, cy] = self.camera.centre();
        let offset = f
            .view
            .pixel
            .filter(|_| f.view.in_view)
            .map_or(f64::NAN, |[u, v]| (u - cx).hypot(v - cy));
        let error = bus
            .geolocation
            .as_ref()
            .and_then(|g| g.estimate(bus.t_s))
            .map_or(f64::NAN, |k| {
                (k.n_m - bus.target.n_m).hypot(k.e_m - bus.target.e_m)
            });
        self.log.push(FrameSample {
            t_s: bus.t_s,
            leg: u16::try_from(bus.target.leg).unwrap_or(u16::MAX),
            in_view: f.view.in_view,
            at_limit: f.at_limit,
            offset_px: offset as f32,
            slant_range_m: f.view.slant_range_m as f32,
            gsd_m: f.view.gsd_m as f32,
            geolocation_error_m: error as f32,
        });
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        Some(self.tick.next_tick(&self.clock)).filter(|k| *k > now)
    }
}

/// The ground station's geolocation filter for `s`, if it has a camera:
/// its window covers the latest a measurement can reach the station (a
/// fix's delay, or a frame's wait for its telemetry packet and the link's
/// latency with 4σ of jitter), and a second more.
pub fn geolocation_for(
    s: &crate::scenario::Scenario,
) -> Option<crate::camera::geolocation::Geolocation> {
    use crate::camera::geolocation::{GeoModel, GeoSettings, Geolocation};
    use crate::scenario::EstimatorKind;
    let c = s.camera.as_ref()?;
    let l = &s.link;
    let frame_wait = 1.0 / l.rate_hz + l.latency_s + 4.0 * l.jitter_s;
    Some(Geolocation::new(GeoSettings {
        camera: pinhole(c),
        jerk_psd: s.target.estimator.jerk_psd,
        pixel_noise_px: c.pixel_noise_px.max(0.1),
        attitude_noise_rad: c.navigation.attitude_noise_deg.to_radians(),
        position_noise_m: c.navigation.position_noise_m,
        fix_variance_m2: crate::sensing::fix_variance_m2(&s.target),
        window_s: s.target.gps.delay_s.max(frame_wait) + 1.0,
        model: match s.target.estimator.kind {
            EstimatorKind::Imm => GeoModel::Imm(crate::sensing::imm_settings(&s.target.estimator)),
            EstimatorKind::Kalman | EstimatorKind::Truth => GeoModel::ConstantAcceleration,
        },
    }))
}
