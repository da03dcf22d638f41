//! # gtt-sim
//!
//! Everything between a flight script and a log: the scenario schema and
//! its registry of laws, the model adaptors, the target and its GPS, the
//! ground station's estimator, wind, the telemetry link and the onboard
//! watchdog, the [`Plant`](plant::Plant) trait with the `ideal` and
//! `kinematic` plants, the closed loop as scheduled stages, the log and
//! the summary.

pub mod adaptor;
pub mod atmosphere;
pub mod camera;
pub mod commitment;
pub mod csvin;
pub mod estimators;
pub mod field_path;
pub mod files;
pub mod frame;
pub mod geo;
pub mod laws;
pub mod link;
pub mod log;
pub mod paths;
pub mod plant;
pub mod quantiles;
pub mod rng;
pub mod runner;
pub mod scenario;
pub mod sensing;
pub mod stats;
pub mod summary;
pub mod surfaces;
pub mod target;
pub mod watchdog;
pub mod wind;
