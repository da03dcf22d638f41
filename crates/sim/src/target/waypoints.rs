//! Driving to waypoints in order, steering at a finite turn rate.

use gtt_guidance::angle::wrap_pi;

use super::{TargetMotion, TargetState, integrate, slew};
use crate::scenario::{Target as TargetSpec, Waypoint};

/// Steering gain toward the waypoint's bearing, 1/s: course rate
/// k·(bearing − course), limited to the turn rate.
const STEER_GAIN_PER_S: f64 = 1.0;

/// A target driving to the script's waypoints; it stops after the last.
#[derive(Debug, Clone)]
pub struct WaypointMotion {
    points: Vec<Waypoint>,
    turn_rate_rps: f64,
    accel_mps2: f64,
    capture_m: f64,
    n: f64,
    e: f64,
    speed: f64,
    course: f64,
    next: usize,
    speed_rate: f64,
    course_rate: f64,
}

impl WaypointMotion {
    /// From the script's `[target]` table and its `[[target.waypoint]]`s.
    pub fn new(spec: &TargetSpec) -> Self {
        Self {
            points: spec.waypoint.clone(),
            turn_rate_rps: spec.turn_rate_deg_s.to_radians(),
            accel_mps2: spec.accel_mps2,
            capture_m: spec.capture_radius_m,
            n: spec.north_m,
            e: spec.east_m,
            speed: spec.speed_mps,
            course: spec.course_deg.to_radians(),
            next: 0,
            speed_rate: 0.0,
            course_rate: 0.0,
        }
    }
}

impl TargetMotion for WaypointMotion {
    fn state(&self) -> TargetState {
        TargetState {
            n_m: self.n,
            e_m: self.e,
            speed_mps: self.speed,
            course_rad: wrap_pi(self.course),
            speed_rate_mps2: self.speed_rate,
            course_rate_rps: self.course_rate,
            leg: self.next.min(self.points.len().saturating_sub(1)),
        }
    }

    fn advance(&mut self, dt_s: f64) {
        while let Some(w) = self.points.get(self.next) {
            if (w.north_m - self.n).hypot(w.east_m - self.e) > self.capture_m {
                break;
            }
            self.next += 1;
        }
        let (goal_speed, course_rate) = match self.points.get(self.next) {
            Some(w) => {
                let bearing = (w.east_m - self.e).atan2(w.north_m - self.n);
                let err = wrap_pi(bearing - self.course);
                let rate = (STEER_GAIN_PER_S * err).clamp(-self.turn_rate_rps, self.turn_rate_rps);
                (w.speed_mps, rate)
            }
            None => (0.0, 0.0),
        };
        let course1 = self.course + course_rate * dt_s;
        let (speed1, speed_rate) = slew(self.speed, goal_speed, self.accel_mps2, dt_s);
        integrate(
            &mut self.n,
            &mut self.e,
            self.speed,
            self.course,
            speed1,
            course1,
            dt_s,
        );
        self.course = wrap_pi(course1);
        self.speed = speed1;
        self.course_rate = course_rate;
        self.speed_rate = speed_rate;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Estimator, Gps};

    #[test]
    fn visits_waypoints_in_order_then_stops() {
        let spec = TargetSpec {
            north_m: 0.0,
            east_m: 0.0,
            course_deg: 0.0,
            speed_mps: 5.0,
            turn_rate_deg_s: 20.0,
            accel_mps2: 1.0,
            leg: vec![],
            waypoint: vec![
                Waypoint {
                    north_m: 300.0,
                    east_m: 0.0,
                    speed_mps: 5.0,
                },
                Waypoint {
                    north_m: 300.0,
                    east_m: 300.0,
                    speed_mps: 8.0,
                },
            ],
            capture_radius_m: 15.0,
            track_csv: None,
            gps: Gps::default(),
            estimator: Estimator::default(),
        };
        let mut m = WaypointMotion::new(&spec);
        let mut visited_second = false;
        for _ in 0..2000 {
            m.advance(0.1);
            visited_second |= m.state().leg == 1;
        }
        let s = m.state();
        assert!(visited_second);
        assert!(s.speed_mps.abs() < 1e-12, "stopped after the last waypoint");
        assert!(
            (s.n_m - 300.0).abs() < 40.0 && (s.e_m - 300.0).abs() < 40.0,
            "{s:?}"
        );
    }
}
