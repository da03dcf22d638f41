//! The air mass: the steady wind and its gust steps, changed at their
//! times.

use super::{Bus, RunFailure, Stage, Tick};
use crate::runner::clock::Clock;
use crate::wind::WindField;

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
    fn due(&self, now: Tick, _bus: &Bus) -> bool {
        !self.started || self.changes.get(self.next).is_some_and(|k| *k <= now)
    }

    fn run(&mut self, now: Tick, bus: &mut Bus) -> Result<(), RunFailure> {
        self.started = true;
        while self.changes.get(self.next).is_some_and(|k| *k <= now) {
            self.next += 1;
        }
        bus.wind = self.field.at(self.clock.time(now));
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        self.changes.iter().copied().find(|k| *k > now)
    }
}
