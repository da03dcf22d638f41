//! Tests that prove the guidance math: the Lyapunov identity of Eq. 44 on
//! closed-loop trajectories, convergence, the seed's Eq. 28, the error
//! space against numerical derivatives, and the law's bounds everywhere.

#![allow(clippy::unwrap_used, clippy::float_cmp, missing_docs)]

mod closed_loop;
mod domain;
mod error_space;
mod law_bounds;
mod loiter_laws;
mod rivals;
mod support;
