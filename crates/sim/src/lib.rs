//! # gtt-sim
//!
//! Everything between a flight script and a log, grouped as the loop's
//! stages are (`runner::wiring` has the table):
//!
//! | folder | what |
//! |---|---|
//! | [`scenario`] | the flight script: schema, validation, located errors |
//! | [`world`] | the wind, the atmosphere, the target's true motion, geodesy |
//! | [`aircraft`] | the [`Plant`](aircraft::plant::Plant) trait with the `ideal` and `kinematic` plants, the model adaptors, the onboard watchdog, the camera and its gimbal |
//! | [`link`] | the telemetry and command channels: latency, jitter, loss |
//! | [`ground`] | the ground station: the target's GPS and estimators, the geolocation filter, the registry of laws |
//! | [`records`] | the log, the summary and its statistics, the surface figures, the run's frame |
//! | [`runner`] | the closed loop: stages that own their state, wired in one place |
//!
//! and the plumbing every part uses: [`located`] (TOML inputs read with
//! every problem located), [`files`] (whole-or-absent output files),
//! [`csvin`] (the CSV inputs), [`field_path`] (dotted field
//! names), [`paths`] (where the data lives), [`trust`] (which folders
//! another user could change) and [`rng`] (deterministic random streams).

pub mod aircraft;
pub mod csvin;
pub mod field_path;
pub mod files;
pub mod ground;
pub mod link;
pub mod located;
pub mod paths;
pub mod records;
pub mod rng;
pub mod runner;
pub mod scenario;
pub mod trust;
pub mod world;
