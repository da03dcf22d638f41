//! The summary's samples: y₁ and ψ̃ measured against the truth with the
//! moving-path yardstick ([`crate::runner::yardstick`], whatever law
//! flies), at `metrics.rate_hz`.

use std::rc::Rc;

use crate::records::stats::{Sample, TrackingStats};
use crate::records::summary::Summary;
use crate::runner::board::Board;
use crate::runner::clock::{Clock, Tick, Timer};
use crate::runner::failure::RunFailure;
use crate::runner::stage::Observer;
use crate::runner::yardstick::Yardstick;

/// Feeds the summary's statistics.
pub struct MetricsObserver {
    metric: Rc<Yardstick>,
    tick: Timer,
    stats: TrackingStats,
}

impl MetricsObserver {
    /// Samples at `rate_hz` into `stats`.
    pub fn new(metric: Rc<Yardstick>, rate_hz: f64, clock: Clock, stats: TrackingStats) -> Self {
        Self {
            metric,
            tick: Timer::at_rate(clock, rate_hz),
            stats,
        }
    }
}

impl Observer for MetricsObserver {
    fn due(&self, now: Tick) -> bool {
        self.tick.due(now)
    }

    fn observe(&mut self, now: Tick, board: &Board) -> Result<(), RunFailure> {
        self.tick.fire();
        if let Some((y1, psi_tilde)) = self.metric.at(now, board) {
            self.stats.push(Sample {
                t_s: board.t_s,
                y1_m: y1,
                psi_tilde_rad: psi_tilde,
                saturated: board.onboard.saturated(),
                altitude_error_m: board.aircraft.alt_m - board.onboard.reference.altitude_m,
                leg: board.target.state.leg,
            });
        }
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        self.tick.next_after(now)
    }

    fn summarize(&self, _board: &Board, summary: &mut Summary) {
        let stats = &self.stats;
        summary.convergence = stats.convergence();
        summary.after_convergence = stats.after_convergence();
        summary.whole_run = stats.whole_run();
        summary.after_settling = stats.after_settling();
        summary.legs = stats.legs();
    }
}
