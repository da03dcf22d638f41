//! The target's true motion, advanced one grid step at a time so that its
//! track does not depend on where the loop's events fall.

use super::{Bus, Continuous, RunFailure, Tick};
use crate::target::TargetMotion;

/// The target's motion.
pub struct TargetTruth {
    motion: Box<dyn TargetMotion>,
    dt_s: f64,
    legs: Vec<usize>,
}

impl TargetTruth {
    /// Wraps a motion; publishes its start on `bus`.
    pub fn new(motion: Box<dyn TargetMotion>, dt_s: f64, bus: &mut Bus) -> Self {
        bus.target = motion.state();
        Self {
            motion,
            dt_s,
            legs: Vec::new(),
        }
    }

    /// The leg after each step of the last advance: what the per-step
    /// surface figures are split by, whatever the advance's length.
    pub fn step_legs(&self) -> &[usize] {
        &self.legs
    }
}

impl Continuous for TargetTruth {
    fn advance(&mut self, _now: Tick, steps: u32, bus: &mut Bus) -> Result<(), RunFailure> {
        self.legs.clear();
        for _ in 0..steps {
            self.motion.advance(self.dt_s);
            self.legs.push(self.motion.state().leg);
        }
        bus.target = self.motion.state();
        Ok(())
    }
}
