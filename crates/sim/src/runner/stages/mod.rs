//! The stages of the loop, a file each. A stage owns its state, reads the
//! views of other stages' outputs its input type names, and writes only
//! its own output ([`super::stage`]); no stage imports another. The
//! scheduler ([`super::wiring`]) builds them in order and hands each its
//! inputs.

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
