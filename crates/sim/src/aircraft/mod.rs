//! The aircraft: the [`plant`] (the inner loop and airframe the loop
//! drives, with the `ideal` and `kinematic` ones), its model's adaptor file
//! ([`adaptor`]) and where a named model is found ([`catalog`]: a
//! folder beside the script, `GTT_AIRCRAFT_PATH`, the models built into
//! gtt), the onboard computer's link [`watchdog`], and the onboard
//! [`camera`] on its gimbal.

pub mod adaptor;
pub mod camera;
pub mod catalog;
pub mod plant;
pub mod watchdog;
