//! The target's GPS: fixes sampled at their rate and delivered after
//! their delay, posted for the ground station's estimators.

use crate::ground::sensing::{Fix, TargetGps};
use crate::runner::board::Mailbox;
use crate::runner::clock::{Clock, Tick};
use crate::runner::failure::RunFailure;
use crate::runner::stage::Stage;
use crate::world::target::TargetState;

/// The target's GPS and the link that carries its fixes.
pub struct TargetSensing {
    gps: TargetGps,
    clock: Clock,
}

impl TargetSensing {
    /// From the script's `[target.gps]`.
    pub fn new(gps: TargetGps, clock: Clock) -> Self {
        Self { gps, clock }
    }

    fn sample_due(&self, now: Tick) -> bool {
        now >= self.clock.tick_at(self.gps.next_sample_s())
    }

    fn arrival_due(&self, now: Tick) -> bool {
        self.gps
            .next_arrival_s()
            .is_some_and(|a| self.clock.tick_at(a) <= now)
    }
}

/// What target sensing reads.
pub struct SensingInput<'a> {
    /// The target as it is.
    pub target: &'a TargetState,
}

impl Stage for TargetSensing {
    type Input<'a> = SensingInput<'a>;
    type Output = Mailbox<Fix>;

    fn due(&self, now: Tick, _: &SensingInput<'_>) -> bool {
        self.sample_due(now) || self.arrival_due(now)
    }

    fn step(
        &mut self,
        now: Tick,
        input: &SensingInput<'_>,
        fixes: &mut Mailbox<Fix>,
    ) -> Result<(), RunFailure> {
        let t = self.clock.time(now);
        if self.sample_due(now) {
            self.gps.sample(t, input.target);
        }
        while let Some(fix) = self.gps.pop_arrived(t) {
            fixes.post(now, fix);
        }
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        let sample = self.clock.tick_at(self.gps.next_sample_s());
        let arrival = self.gps.next_arrival_s().map(|a| self.clock.tick_at(a));
        [Some(sample), arrival]
            .into_iter()
            .flatten()
            .filter(|k| *k > now)
            .min()
    }
}
