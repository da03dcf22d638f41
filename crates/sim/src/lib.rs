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
//! names), [`paths`] (where the data lives) and [`rng`] (deterministic
//! random streams).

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
pub mod world;

// The modules' paths before they were grouped by domain, for the crates
// outside this one.
pub use aircraft::{adaptor, plant, watchdog};
pub use ground::{commitment, estimators, law_lines, laws, sensing};
pub use records::{frame, log, quantiles, stats, summary, surfaces};
pub use world::{atmosphere, geo, target, wind};

/// The camera's parts by their paths before the grouping: the camera and
/// gimbal ([`aircraft::camera`]), the geolocation filter
/// ([`ground::geolocation`]) and the camera's figures
/// ([`records::camera`]).
pub mod camera {
    pub use crate::aircraft::camera::{geometry, gimbal, pinhole};
    pub use crate::ground::geolocation;
    pub use crate::records::camera as stats;
}
