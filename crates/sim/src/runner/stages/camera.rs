//! The onboard camera: at each frame the gimbal is pointed at the target
//! as the aircraft knows it (the ground's estimate from the last command,
//! dead-reckoned to now; before any, the target designated at launch),
//! through the aircraft's navigation with its errors; the camera then sees
//! the true target through the true pose, and a detection (the pixel with
//! its noise, tagged with the believed pose) waits for the next telemetry
//! packet. The observer here records what each frame showed.

use nalgebra::{Rotation3, Vector3};

use gtt_guidance::TargetKinematics;

use crate::aircraft::camera::geometry::{self, Attitude, CameraPose, GimbalAngles, Pinhole};
use crate::aircraft::camera::gimbal::{Gimbal, GimbalLimits};
use crate::aircraft::camera::pinhole;
use crate::aircraft::plant::PlantState;
use crate::ground::geolocation::Detection;
use crate::records::camera::{CameraLog, FrameSample};
use crate::records::summary::Summary;
use crate::rng::Rng;
use crate::runner::board::{Board, CameraOut, FrameView};
use crate::runner::clock::{Clock, Tick, Timer};
use crate::runner::failure::RunFailure;
use crate::runner::stage::{Observer, Stage};
use crate::scenario::Camera as CameraSpec;
use crate::world::target::{TargetState, dead_reckon};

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
    tick: Timer,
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
            tick: Timer::at_rate(clock, spec.frame_rate_hz),
        }
    }

    /// Where the aircraft believes the target is at `t_s`, on the
    /// ground.
    fn cue(&self, t_s: f64, cue: Option<(f64, TargetKinematics)>) -> Vector3<f64> {
        let [n, e] = match cue {
            Some((t0, k)) => {
                let k = dead_reckon(&k, t_s - t0);
                [k.n_m, k.e_m]
            }
            None => self.designated_ne_m,
        };
        Vector3::new(n, e, 0.0)
    }
}

/// What the camera reads.
pub struct CameraInput<'a> {
    /// Now, s.
    pub t_s: f64,
    /// The aircraft as it is.
    pub aircraft: &'a PlantState,
    /// The target as it is.
    pub target: &'a TargetState,
    /// The onboard computer's latest target estimate from the ground and
    /// its time stamp, s.
    pub cue: Option<(f64, TargetKinematics)>,
}

impl Stage for CameraStage {
    type Input<'a> = CameraInput<'a>;
    type Output = CameraOut;

    fn due(&self, now: Tick, _: &CameraInput<'_>) -> bool {
        self.tick.due(now)
    }

    fn step(
        &mut self,
        now: Tick,
        input: &CameraInput<'_>,
        out: &mut CameraOut,
    ) -> Result<(), RunFailure> {
        self.tick.fire();
        let a = input.aircraft;
        let (believed_pos, believed_rot) = self.nav.believed(a);
        // Pointed with what the aircraft believes.
        let los = believed_rot.inverse() * (self.cue(input.t_s, input.cue) - believed_pos);
        let at_limit = self
            .gimbal
            .step(self.tick.period_s(), &GimbalAngles::pointing_along(&los));
        let g = self.gimbal.angles();
        // Seen through the truth.
        let truth = CameraPose::new(aircraft_ned(a), &attitude(a), &g);
        let target = Vector3::new(input.target.n_m, input.target.e_m, 0.0);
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
            out.detection.post(
                now,
                Detection {
                    t_s: input.t_s,
                    pixel: [
                        u + self.pixel_noise_px * noise[0],
                        v + self.pixel_noise_px * noise[1],
                    ],
                    pose: believed,
                },
            );
            out.detections += 1;
        }
        out.frame = Some(FrameView {
            view,
            gimbal: g,
            at_limit,
        });
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        self.tick.next_after(now)
    }
}

/// Records each frame for the summary.
pub struct CameraObserver {
    camera: Pinhole,
    tick: Timer,
    settle_s: f64,
    spec: CameraSpec,
    log: CameraLog,
}

impl CameraObserver {
    /// Samples at the camera's frame rate; its figures after convergence
    /// start `settle_s` after it.
    pub fn new(spec: &CameraSpec, settle_s: f64, clock: Clock) -> Self {
        Self {
            camera: pinhole(spec),
            tick: Timer::at_rate(clock, spec.frame_rate_hz),
            settle_s,
            spec: *spec,
            log: CameraLog::default(),
        }
    }
}

impl Observer for CameraObserver {
    fn due(&self, now: Tick) -> bool {
        self.tick.due(now)
    }

    fn observe(&mut self, _now: Tick, board: &Board) -> Result<(), RunFailure> {
        self.tick.fire();
        let Some(f) = board.camera.frame else {
            return Ok(());
        };
        let [cx, cy] = self.camera.centre();
        let offset = f
            .view
            .pixel
            .filter(|_| f.view.in_view)
            .map_or(f64::NAN, |[u, v]| (u - cx).hypot(v - cy));
        let truth = &board.target.state;
        let error = board
            .ground
            .track
            .located(board.t_s)
            .map_or(f64::NAN, |k| (k.n_m - truth.n_m).hypot(k.e_m - truth.e_m));
        self.log.push(FrameSample {
            t_s: board.t_s,
            leg: u16::try_from(truth.leg).unwrap_or(u16::MAX),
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
        self.tick.next_after(now)
    }

    /// The camera's figures, after the convergence the tracking statistics
    /// found (they summarize first).
    fn summarize(&self, board: &Board, summary: &mut Summary) {
        summary.camera = Some(self.log.summary(
            &self.spec,
            (summary.convergence.time_s, self.settle_s),
            board.camera.detections,
            board.ground.track.located_counts(),
        ));
    }
}
