//! # gtt-sim
//!
//! Everything between a flight script and a log: the scenario schema, the
//! target and its GPS, the ground station's estimator, wind, the telemetry
//! link and the onboard watchdog, the [`Plant`](plant::Plant) trait with
//! the `ideal` and `kinematic` plants, and the closed-loop runner.

pub mod csvin;
pub mod geo;
pub mod link;
pub mod log;
pub mod plant;
pub mod rng;
pub mod runner;
pub mod scenario;
pub mod sensing;
pub mod summary;
pub mod target;
pub mod watchdog;
pub mod wind;
