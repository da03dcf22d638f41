//! What a part of the loop is, by kind, and what each may touch:
//!
//! - [`Stage`]: a discrete step at its own ticks (or when a mailbox it
//!   reads holds input). It is handed its inputs, read-only views of other
//!   stages' outputs that the scheduler builds ([`super::wiring`]), and
//!   its own output, the one thing it writes.
//! - [`Continuous`]: what integrates between events (the target's motion
//!   and the plant), advanced in whole steps of the grid; its output is
//!   written at the end of each advance.
//! - [`Observer`]: samples the whole board at its own ticks and never
//!   writes it (the summary's statistics, the camera's frames, the log).
//!   That an observer cannot change the flight is in its signature.

use super::board::Board;
use super::clock::Tick;
use super::failure::RunFailure;
use crate::records::summary::Summary;

/// A discrete stage.
pub trait Stage {
    /// The views of other stages' outputs it reads.
    type Input<'a>;
    /// What it publishes.
    type Output;
    /// Whether it has work at `now`: a timer of its own is due, or a
    /// mailbox among its inputs holds something.
    fn due(&self, now: Tick, input: &Self::Input<'_>) -> bool;
    /// Does that work.
    fn step(
        &mut self,
        now: Tick,
        input: &Self::Input<'_>,
        out: &mut Self::Output,
    ) -> Result<(), RunFailure>;
    /// The first tick after `now` at which a timer of its own falls, or a
    /// packet it carries arrives (`None`: only its inputs drive it).
    fn next(&self, now: Tick) -> Option<Tick>;
    /// At the end of the run (at tick `end`): closes any books in its
    /// output.
    fn finish(&mut self, _end: Tick, _out: &mut Self::Output) {}
}

/// Steps `stage` if it has work at `now`.
#[inline]
pub fn step_if_due<S: Stage>(
    stage: &mut S,
    now: Tick,
    input: &S::Input<'_>,
    out: &mut S::Output,
) -> Result<(), RunFailure> {
    if stage.due(now, input) {
        stage.step(now, input, out)?;
    }
    Ok(())
}

/// A continuous part of the loop.
pub trait Continuous {
    /// The views of other stages' outputs it reads.
    type Input<'a>;
    /// What it publishes at the end of each advance.
    type Output;
    /// Advances `steps` grid steps from `now`. Advancing n then m steps
    /// must equal n + m.
    fn advance(
        &mut self,
        now: Tick,
        steps: u32,
        input: &Self::Input<'_>,
        out: &mut Self::Output,
    ) -> Result<(), RunFailure>;
}

/// A passive observer.
pub trait Observer {
    /// Whether it samples at `now`.
    fn due(&self, now: Tick) -> bool;
    /// Samples the board.
    fn observe(&mut self, now: Tick, board: &Board) -> Result<(), RunFailure>;
    /// Its next sampling tick after `now`.
    fn next(&self, now: Tick) -> Option<Tick>;
    /// Writes out what it buffered (at the end of the run).
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
    /// Fills its part of the summary from what it sampled and the final
    /// board. Observers summarize in the order of the schedule's list, so
    /// one may read what an earlier one wrote (the camera's figures after
    /// convergence read the convergence the tracking statistics found).
    fn summarize(&self, _board: &Board, _summary: &mut Summary) {}
}
