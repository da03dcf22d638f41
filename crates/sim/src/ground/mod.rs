//! The ground station: the target sensed ([`sensing`]: its GPS fixes and
//! the estimator on them, with the filters of [`estimators`] and the
//! road vehicle's of [`car`]), located
//! from the camera's pixels ([`geolocation`]), and the registry of laws
//! that track it ([`laws`]) with their turn-direction [`commitment`]; a
//! target known to keep to a [`road`] has its estimate put on it;
//! [`law_lines`] runs a law on JSON lines (`gtt law`); [`external`] runs
//! a law in another program (`law = "external"`).

pub mod car;
pub mod commitment;
pub mod estimators;
pub mod external;
pub mod geolocation;
pub mod law_lines;
pub mod laws;
pub mod road;
pub mod sensing;
pub mod turning;
