//! The air mass: the steady wind and its gust steps, changed at their
//! times.

use crate::runner::clock::{Clock, Tick};
use crate::runner::failure::RunFailure;
use crate::runner::stage::Stage;
use crate::world::wind::{WindField, WindNed};

/// Publishes the true wind when it changes.
pub struct WindStage {
    field: WindField,
    clock: Clock,
    /// Ticks at which the wind changes, ascending; `changes[next]` is due.
    changes: Vec<Tick>,
    next: usize,
    started: bool,
}

impl WindStage {
    /// From the script's `[wind]`.
    pub fn new(field: WindField, clock: Clock) -> Self {
        let changes = field
            .change_times()
            .into_iter()
            .map(|t| clock.tick_at(t))
            .collect();
        Self {
            field,
            clock,
            changes,
            next: 0,
            started: false,
        }
    }
}

impl Stage for WindStage {
    type Input<'a> = ();
    type Output = WindNed;

    fn due(&self, now: Tick, _: &()) -> bool {
        !self.started || self.changes.get(self.next).is_some_and(|k| *k <= now)
    }

    fn step(&mut self, now: Tick, _: &(), wind: &mut WindNed) -> Result<(), RunFailure> {
        self.started = true;
        while self.changes.get(self.next).is_some_and(|k| *k <= now) {
            self.next += 1;
        }
        *wind = self.field.at(self.clock.time(now));
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        self.changes.iter().copied().find(|k| *k > now)
    }
}
