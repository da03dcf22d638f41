//! Ground target motion: legs joined by finite-rate turns and speed
//! changes, waypoints, or a replayed CSV track.

mod dead_reckoning;
mod legs;
mod replay;
mod waypoints;

use std::path::PathBuf;

pub use dead_reckoning::dead_reckon;
pub use legs::LegsMotion;
pub use replay::ReplayMotion;
pub use waypoints::WaypointMotion;

use crate::scenario::Target as TargetSpec;

/// The target's true state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TargetState {
    /// North, m.
    pub n_m: f64,
    /// East, m.
    pub e_m: f64,
    /// Speed over ground, m/s.
    pub speed_mps: f64,
    /// Course over ground, rad.
    pub course_rad: f64,
    /// Rate of speed, m/s².
    pub speed_rate_mps2: f64,
    /// Rate of course, rad/s.
    pub course_rate_rps: f64,
    /// Index of the leg (or waypoint, or the track's `leg` column) being
    /// driven.
    pub leg: usize,
}

impl TargetState {
    /// North and east velocity, m/s.
    pub fn velocity(&self) -> (f64, f64) {
        (
            self.speed_mps * self.course_rad.cos(),
            self.speed_mps * self.course_rad.sin(),
        )
    }
}

/// How a target moves. Advanced by the runner in its own steps.
pub trait TargetMotion: Send {
    /// The current state.
    fn state(&self) -> TargetState;
    /// Moves on by `dt_s`.
    fn advance(&mut self, dt_s: f64);
}

/// Why a target could not be built.
#[derive(Debug, thiserror::Error)]
pub enum TargetError {
    /// A track file could not be read.
    #[error("cannot read target track {}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A track file is malformed.
    #[error("{}:{line}: {message}", file.display())]
    Track {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The script gives no motion (validation normally catches this).
    #[error("the target has no motion: give [[target.leg]], [[target.waypoint]] or track_csv")]
    NoMotion,
}

/// Builds the target motion the script describes.
pub fn build(spec: &TargetSpec) -> Result<Box<dyn TargetMotion>, TargetError> {
    if !spec.leg.is_empty() {
        Ok(Box::new(LegsMotion::new(spec)))
    } else if !spec.waypoint.is_empty() {
        Ok(Box::new(WaypointMotion::new(spec)))
    } else if let Some(path) = &spec.track_csv {
        Ok(Box::new(ReplayMotion::from_csv(path)?))
    } else {
        Err(TargetError::NoMotion)
    }
}

/// The point-mass state the scripted motions (legs, waypoints) share:
/// position, speed and course, and the rates of the last step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Planar {
    n: f64,
    e: f64,
    speed: f64,
    /// Course; callers may keep it unwrapped while turning.
    course: f64,
    speed_rate: f64,
    course_rate: f64,
}

impl Planar {
    /// At the script's start position, speed and course, at rest in rates.
    pub(crate) fn new(spec: &TargetSpec) -> Self {
        Self {
            n: spec.north_m,
            e: spec.east_m,
            speed: spec.speed_mps,
            course: spec.course_deg.to_radians(),
            speed_rate: 0.0,
            course_rate: 0.0,
        }
    }

    pub(crate) fn position(&self) -> (f64, f64) {
        (self.n, self.e)
    }

    pub(crate) fn speed(&self) -> f64 {
        self.speed
    }

    pub(crate) fn course(&self) -> f64 {
        self.course
    }

    /// Wraps the stored course into (−π, π].
    pub(crate) fn wrap_course(&mut self) {
        self.course = gtt_guidance::angle::wrap_pi(self.course);
    }

    /// Moves by `dt_s` to `speed1` and `course1`, both changing at a
    /// constant rate over the step (second-order midpoint rule), and records
    /// the rates to report.
    pub(crate) fn step(
        &mut self,
        (speed1, speed_rate): (f64, f64),
        (course1, course_rate): (f64, f64),
        dt_s: f64,
    ) {
        let speed = 0.5 * (self.speed + speed1);
        let course = 0.5 * (self.course + course1);
        self.n += speed * course.cos() * dt_s;
        self.e += speed * course.sin() * dt_s;
        self.speed = speed1;
        self.course = course1;
        self.speed_rate = speed_rate;
        self.course_rate = course_rate;
    }

    /// The state as the runner sees it, course wrapped, driving `leg`.
    pub(crate) fn state(&self, leg: usize) -> TargetState {
        TargetState {
            n_m: self.n,
            e_m: self.e,
            speed_mps: self.speed,
            course_rad: gtt_guidance::angle::wrap_pi(self.course),
            speed_rate_mps2: self.speed_rate,
            course_rate_rps: self.course_rate,
            leg,
        }
    }
}

/// Moves `value` toward `goal` at `rate` for `dt_s`. Returns the new value
/// and the rate now: ±`rate` while still slewing, 0 once the goal is
/// reached.
pub(crate) fn slew(value: f64, goal: f64, rate: f64, dt_s: f64) -> (f64, f64) {
    let diff = goal - value;
    let max = rate * dt_s;
    if diff.abs() <= max {
        (goal, 0.0)
    } else {
        (value + max.copysign(diff), rate.copysign(diff))
    }
}
