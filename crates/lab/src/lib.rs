//! gtt-lab: gtt's experiment management, as a library. It flies many
//! flights as parallel `gtt fly` processes ([`pool`]) and judges them:
//!
//! - [`fidelity`]: a suite of flights with bounds, golden profiles and
//!   kinematic-vs-6-DOF agreement, reported as Markdown, HTML ([`html`])
//!   and JUnit XML ([`junit`]), with a SQLite history of its metrics
//!   ([`history`]);
//! - [`sweep`]: flights over a grid or a Latin hypercube of script fields,
//!   in shards, merged into one table and plots;
//! - [`tune`]: script fields chosen by a particle swarm or a simplex over
//!   several scripts, the trade-offs drawn;
//! - [`compare`]: surface-deflection profiles of runs side by side, or a
//!   run against a golden profile.
//!
//! Each takes plain options (no command line): a suite is run with
//! [`fidelity::plan`] and [`fidelity::Plan::run`], a sweep with
//! [`sweep::Sweep::load`], [`sweep::Sweep::prepare`] and
//! [`sweep::Batch::run`], a tune with [`tune::load`] and [`tune::run`],
//! the flights in a [`Pool`] of `gtt` processes.
//! Results come back as values (the checks, the counts, the report
//! files); progress, warnings and drift notes are written to stderr as
//! the flights go. Errors are [`Error`]s, each layer of context over its
//! cause.

pub mod check;
pub mod compare;
pub mod error;
pub mod escape;
pub mod fidelity;
pub mod flight;
pub mod history;
pub mod html;
pub mod junit;
pub mod plants;
pub mod pool;
pub mod provenance;
pub mod report;
pub mod rundir;
pub mod script;
pub mod signals;
pub mod sweep;
pub mod tune;
pub mod verdict;

pub use error::{Error, Result};
pub use pool::{Job, Outcome, Pool};
