//! Driving to waypoints in order, steering at a finite turn rate.

use gtt_guidance::angle::wrap_pi;

use super::{Planar, TargetMotion, TargetState, slew};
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
    k: Planar,
    next: usize,
}

impl WaypointMotion {
    /// From the script's `[target]` table and its `[[target.waypoint]]`s.
    pub fn new(spec: &TargetSpec) -> Self {
        Self {
            points: spec.waypoint.clone(),
            turn_rate_rps: spec.turn_rate_deg_s.to_radians(),
            accel_mps2: spec.accel_mps2,
            capture_m: spec.capture_radius_m,
            k: Planar::new(spec),
            next: 0,
        }
    }
}

impl TargetMotion for WaypointMotion {
    fn state(&self) -> TargetState {
        self.k
            .state(self.next.min(self.points.len().saturating_sub(1)))
    }

    fn advance(&mut self, dt_s: f64) {
        let (n, e) = self.k.position();
        while let Some(w) = self.points.get(self.next) {
            if (w.north_m - n).hypot(w.east_m - e) > self.capture_m {
                break;
            }
            self.next += 1;
        }
        let (goal_speed, course_rate) = match self.points.get(self.next) {
            Some(w) => {
                let bearing = (w.east_m - e).atan2(w.north_m - n);
                let err = wrap_pi(bearing - self.k.course());
                let rate = (STEER_GAIN_PER_S * err).clamp(-self.turn_rate_rps, self.turn_rate_rps);
                (w.speed_mps, rate)
            }
            None => (0.0, 0.0),
        };
        let course1 = self.k.course() + course_rate * dt_s;
        let speed = slew(self.k.speed(), goal_speed, self.accel_mps2, dt_s);
        self.k.step(speed, (course1, course_rate), dt_s);
        self.k.wrap_course();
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
