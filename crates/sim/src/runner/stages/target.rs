//! The target's true motion, advanced one grid step at a time so that its
//! track does not depend on where the loop's events fall.

use crate::runner::board::TargetOut;
use crate::runner::clock::Tick;
use crate::runner::failure::RunFailure;
use crate::runner::stage::Continuous;
use crate::world::target::TargetMotion;

/// The target's motion.
pub struct TargetTruth {
    motion: Box<dyn TargetMotion>,
    dt_s: f64,
}

impl TargetTruth {
    /// Wraps a motion stepped every `dt_s`.
    pub fn new(motion: Box<dyn TargetMotion>, dt_s: f64) -> Self {
        Self { motion, dt_s }
    }

    /// Where it starts.
    pub fn start(&self) -> TargetOut {
        TargetOut {
            state: self.motion.state(),
            step_legs: Vec::new(),
        }
    }
}

impl Continuous for TargetTruth {
    type Input<'a> = ();
    type Output = TargetOut;

    fn advance(
        &mut self,
        _now: Tick,
        steps: u32,
        _: &(),
        out: &mut TargetOut,
    ) -> Result<(), RunFailure> {
        out.step_legs.clear();
        for _ in 0..steps {
            self.motion.advance(self.dt_s);
            out.step_legs.push(self.motion.state().leg);
        }
        out.state = self.motion.state();
        Ok(())
    }
}
