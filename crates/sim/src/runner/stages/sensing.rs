//! The target as the ground station senses it: GPS fixes at their rate,
//! delivered after their delay into the estimator on the bus.

use super::{Bus, RunFailure, Stage, Tick};
use crate::camera::geolocation::Measurement;
use crate::runner::clock::Clock;
use crate::scenario::EstimateSource;
use crate::sensing::TargetGps;

/// The target's GPS and the estimator's updates.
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

impl Stage for TargetSensing {
    fn due(&self, now: Tick, _bus: &Bus) -> bool {
        self.sample_due(now) || self.arrival_due(now)
    }

    fn run(&mut self, now: Tick, bus: &mut Bus) -> Result<(), RunFailure> {
        let t = self.clock.time(now);
        if self.sample_due(now) {
            self.gps.sample(t, &bus.target);
        }
        while let Some(fix) = self.gps.pop_arrived(t) {
            bus.estimator.update(&fix);
            if bus.source == EstimateSource::Fused
                && let Some(geo) = &mut bus.geolocation
            {
                geo.insert(Measurement::Fix {
                    t_s: fix.t_s,
                    n_m: fix.n_m,
                    e_m: fix.e_m,
                });
            }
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
