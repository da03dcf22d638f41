//! The summary's samples: y₁ and ψ̃ measured against the truth with the
//! moving-path yardstick (whatever law flies), at `metrics.rate_hz`.

use std::cell::Cell;
use std::rc::Rc;

use gtt_guidance::MovingPathLaw;

use super::{Bus, Observer, RunFailure, Tick};
use crate::runner::clock::{Clock, Every};
use crate::sensing::TargetEstimator;
use crate::stats::{Sample, TrackingStats};

/// (y₁, ψ̃), m and rad, or `None` where the error space is undefined.
pub type Errors = Option<(f64, f64)>;

/// The errors the truth shows: y₁ and ψ̃ of the moving-path error space,
/// from the true target, wind and aircraft state. Shared by the observers
/// that sample it, and evaluated once per tick whoever asks first.
pub struct Yardstick {
    law: MovingPathLaw,
    last: Cell<Option<(Tick, Errors)>>,
}

impl Yardstick {
    /// Measures with `law`'s error space.
    pub fn new(law: MovingPathLaw) -> Rc<Self> {
        Rc::new(Self {
            law,
            last: Cell::new(None),
        })
    }

    /// (y₁, ψ̃) at tick `now`, or `None` where the error space is undefined.
    pub fn at(&self, now: Tick, bus: &Bus) -> Errors {
        if let Some((k, errors)) = self.last.get()
            && k == now
        {
            return errors;
        }
        let errors = self.measure(bus);
        self.last.set(Some((now, errors)));
        errors
    }

    fn measure(&self, bus: &Bus) -> Errors {
        let target = TargetEstimator::Truth.estimate(bus.t_s, &bus.target)?;
        let input = bus
            .aircraft
            .tracking_input([bus.wind[0], bus.wind[1]], target);
        let terms = self.law.evaluate(&input).ok()?;
        Some((terms.y1_m, terms.psi_tilde_rad))
    }
}

/// Feeds the summary's statistics.
pub struct MetricsObserver {
    metric: Rc<Yardstick>,
    clock: Clock,
    tick: Every,
    /// The statistics so far.
    pub stats: TrackingStats,
}

impl MetricsObserver {
    /// Samples at `rate_hz` into `stats`.
    pub fn new(metric: Rc<Yardstick>, rate_hz: f64, clock: Clock, stats: TrackingStats) -> Self {
        Self {
            metric,
            clock,
            tick: Every::new(1.0 / rate_hz),
            stats,
        }
    }
}

impl Observer for MetricsObserver {
    fn due(&self, now: Tick) -> bool {
        self.tick.due(now, &self.clock)
    }

    fn observe(&mut self, now: Tick, bus: &Bus) -> Result<(), RunFailure> {
        self.tick.fire();
        if let Some((y1, psi_tilde)) = self.metric.at(now, bus) {
            self.stats.push(Sample {
                t_s: bus.t_s,
                y1_m: y1,
                psi_tilde_rad: psi_tilde,
                saturated: bus.onboard.saturated(),
                altitude_error_m: bus.aircraft.alt_m - bus.onboard.reference.altitude_m,
                leg: bus.target.leg,
            });
        }
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        Some(self.tick.next_tick(&self.clock)).filter(|k| *k > now)
    }
}
