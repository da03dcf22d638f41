//! The stages of the loop, each owning its state and running at its own
//! rate. Three kinds, each with what it may touch:
//!
//! - [`Stage`]: a discrete step at its own ticks (or when its inbox holds
//!   input), reading and writing the [`Bus`];
//! - [`Continuous`]: what integrates between events (the target's motion
//!   and the plant), advanced in fixed steps of the grid;
//! - [`Observer`]: reads the bus at its own ticks and never writes it (the
//!   summary's statistics, the log). That an observer cannot change the
//!   flight is in its signature.

pub mod camera;
pub mod downlink;
pub mod ground;
pub mod metrics;
pub mod onboard;
pub mod plant;
pub mod recorder;
pub mod sensing;
pub mod target;
pub mod uplink;
pub mod wind;

use super::RunFailure;
use super::bus::Bus;
use super::clock::Tick;

/// A discrete stage.
pub trait Stage {
    /// Whether it has work at `now`: a timer of its own is due, or its
    /// inbox on the bus holds input.
    fn due(&self, now: Tick, bus: &Bus) -> bool;
    /// Does that work.
    fn run(&mut self, now: Tick, bus: &mut Bus) -> Result<(), RunFailure>;
    /// The first tick after `now` at which a timer of its own falls, or a
    /// packet it carries arrives (`None`: only its inbox drives it).
    fn next(&self, now: Tick) -> Option<Tick>;
    /// At the end of the run (at tick `end`): close any books on the bus.
    fn finish(&mut self, _end: Tick, _bus: &mut Bus) {}
}

/// A continuous part of the loop.
pub trait Continuous {
    /// Advances `steps` grid steps from `now`, publishing the state at the
    /// end on the bus. Advancing n then m steps must equal n + m.
    fn advance(&mut self, now: Tick, steps: u32, bus: &mut Bus) -> Result<(), RunFailure>;
}

/// A passive observer.
pub trait Observer {
    /// Whether it samples at `now`.
    fn due(&self, now: Tick) -> bool;
    /// Samples the bus.
    fn observe(&mut self, now: Tick, bus: &Bus) -> Result<(), RunFailure>;
    /// Its next sampling tick after `now`.
    fn next(&self, now: Tick) -> Option<Tick>;
}
