//! Legs of constant course and speed, joined by turns at a finite rate and
//! speed changes at a finite acceleration.

use std::f64::consts::TAU;

use gtt_guidance::angle::wrap_pi;

use super::{Planar, TargetMotion, TargetState, slew};
use crate::scenario::{Leg, Target as TargetSpec, TurnSense};

/// A target flying the script's legs in order.
#[derive(Debug, Clone)]
pub struct LegsMotion {
    legs: Vec<Leg>,
    turn_rate_rps: f64,
    accel_mps2: f64,
    /// Course unwrapped while turning, so that a turn through ±180° slews
    /// continuously toward `goal_course`.
    k: Planar,
    goal_course: f64,
    leg: usize,
    leg_elapsed_s: f64,
}

impl LegsMotion {
    /// From the script's `[target]` table and its `[[target.leg]]`s.
    pub fn new(spec: &TargetSpec) -> Self {
        let mut m = Self {
            legs: spec.leg.clone(),
            turn_rate_rps: spec.turn_rate_deg_s.to_radians(),
            accel_mps2: spec.accel_mps2,
            k: Planar::new(spec),
            goal_course: spec.course_deg.to_radians(),
            leg: 0,
            leg_elapsed_s: 0.0,
        };
        m.start_leg(0);
        m
    }

    fn start_leg(&mut self, k: usize) {
        self.leg = k;
        self.leg_elapsed_s = 0.0;
        self.k.wrap_course();
        let Some(leg) = self.legs.get(k) else { return };
        let short = wrap_pi(leg.course_deg.to_radians() - self.k.course());
        let diff = match leg.turn {
            TurnSense::Shortest => short,
            TurnSense::Right if short < 0.0 => short + TAU,
            TurnSense::Left if short > 0.0 => short - TAU,
            _ => short,
        };
        self.goal_course = self.k.course() + diff;
    }

    fn goal_speed(&self) -> f64 {
        self.legs
            .get(self.leg)
            .or(self.legs.last())
            .map_or(self.k.speed(), |l| l.speed_mps)
    }

    fn sub_step(&mut self, h: f64) {
        let course = slew(self.k.course(), self.goal_course, self.turn_rate_rps, h);
        let speed = slew(self.k.speed(), self.goal_speed(), self.accel_mps2, h);
        self.k.step(speed, course, h);
        self.leg_elapsed_s += h;
    }
}

impl TargetMotion for LegsMotion {
    fn state(&self) -> TargetState {
        self.k
            .state(self.leg.min(self.legs.len().saturating_sub(1)))
    }

    fn advance(&mut self, dt_s: f64) {
        let mut remaining = dt_s;
        while remaining > 0.0 {
            let left_in_leg = match self.legs.get(self.leg) {
                // Within 1 ns of the leg's end counts as the end, so that
                // float rounding never leaves a zero-length sub-step.
                Some(l) if self.leg + 1 < self.legs.len() => {
                    (l.duration_s - self.leg_elapsed_s).max(0.0)
                }
                _ => f64::INFINITY,
            };
            if left_in_leg <= 1e-9 {
                self.start_leg(self.leg + 1);
                continue;
            }
            let h = remaining.min(left_in_leg);
            self.sub_step(h);
            remaining -= h;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Estimator, Gps};

    fn spec(legs: Vec<Leg>) -> TargetSpec {
        TargetSpec {
            north_m: 0.0,
            east_m: 0.0,
            course_deg: 0.0,
            speed_mps: 8.0,
            turn_rate_deg_s: 6.0,
            accel_mps2: 0.5,
            leg: legs,
            waypoint: vec![],
            capture_radius_m: 15.0,
            track_csv: None,
            gps: Gps::default(),
            estimator: Estimator::default(),
        }
    }

    fn leg(course_deg: f64, speed_mps: f64, duration_s: f64, turn: TurnSense) -> Leg {
        Leg {
            course_deg,
            speed_mps,
            duration_s,
            turn,
        }
    }

    #[test]
    fn straight_leg_covers_speed_times_time() {
        let mut m = LegsMotion::new(&spec(vec![leg(0.0, 8.0, 100.0, TurnSense::Shortest)]));
        for _ in 0..1000 {
            m.advance(0.1);
        }
        let s = m.state();
        assert!((s.n_m - 800.0).abs() < 1e-6, "{}", s.n_m);
        assert!(s.e_m.abs() < 1e-9);
    }

    #[test]
    fn turns_at_the_set_rate_then_holds() {
        // North → West: a 90° left turn at 6°/s takes 15 s.
        let mut m = LegsMotion::new(&spec(vec![
            leg(0.0, 8.0, 10.0, TurnSense::Shortest),
            leg(270.0, 8.0, 100.0, TurnSense::Shortest),
        ]));
        for _ in 0..100 {
            m.advance(0.1);
        }
        assert_eq!(m.state().leg, 0);
        m.advance(0.05);
        let s = m.state();
        assert_eq!(s.leg, 1);
        assert!((s.course_rate_rps + 6f64.to_radians()).abs() < 1e-12);
        // 15.05 s into the leg: the 15 s turn is over.
        for _ in 0..150 {
            m.advance(0.1);
        }
        let s = m.state();
        assert!(
            s.course_rate_rps.abs() < 1e-12,
            "turn should be over: {}",
            s.course_rate_rps
        );
        assert!((wrap_pi(s.course_rad - 270f64.to_radians())).abs() < 1e-9);
        // The 90° turn at radius v/ω = 8/(6°/s) = 76.4 m displaces the target
        // by that radius north and west.
        let r = 8.0 / 6f64.to_radians();
        assert!((s.n_m - (80.0 + r)).abs() < 0.1, "n = {}", s.n_m);
    }

    #[test]
    fn turn_sense_and_speed_change() {
        // Forced right turn from North to West: 270° at 6°/s = 45 s.
        let mut m = LegsMotion::new(&spec(vec![leg(270.0, 15.0, 100.0, TurnSense::Right)]));
        m.advance(1.0);
        assert!(m.state().course_rate_rps > 0.0);
        assert!((m.state().speed_rate_mps2 - 0.5).abs() < 1e-12);
        for _ in 0..60 {
            m.advance(1.0);
        }
        let s = m.state();
        assert!((s.speed_mps - 15.0).abs() < 1e-12 && s.speed_rate_mps2.abs() < 1e-12);
        assert!((wrap_pi(s.course_rad + std::f64::consts::FRAC_PI_2)).abs() < 1e-9);
    }
}
