//! The yardstick: y₁ and ψ̃ of the moving-path error space, measured
//! against the truth whatever law flies, once per tick for every observer
//! that asks.

use std::cell::Cell;
use std::rc::Rc;

use gtt_guidance::MovingPathLaw;

use super::board::Board;
use super::clock::Tick;
use crate::ground::sensing::TargetEstimator;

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
    pub fn at(&self, now: Tick, board: &Board) -> Errors {
        if let Some((k, errors)) = self.last.get()
            && k == now
        {
            return errors;
        }
        let errors = self.measure(board);
        self.last.set(Some((now, errors)));
        errors
    }

    fn measure(&self, board: &Board) -> Errors {
        let target = TargetEstimator::Truth.estimate(board.t_s, &board.target.state)?;
        let input = board
            .aircraft
            .tracking_input([board.wind[0], board.wind[1]], target);
        let terms = self.law.evaluate(&input).ok()?;
        Some((terms.y1_m, terms.psi_tilde_rad))
    }
}
