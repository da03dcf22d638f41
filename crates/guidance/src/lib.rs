//! # gtt-guidance
//!
//! Guidance laws for fixed-wing ground target tracking, and the moving-path
//! error space they are built on. Pure math: no I/O, no allocation, and
//! `no_std` (trigonometry from `libm`, so results are bit-identical on every
//! platform), so the same code can fly on a flight computer.
//!
//! - [`moving_path`]: the seed's law (Oliveira & Encarnação, Eq. 24–46),
//!   every intermediate term exposed.
//! - [`path`]: the 3-D moving-path error space (Eq. 1–23) for lines,
//!   circles and helices that translate with a ground velocity.
//! - [`orbit`]: orbit following about a (moving) centre.
//! - [`npfg`], [`l1`]: PX4's NPFG and ArduPlane's L1 loiter, about the
//!   target or in its frame ([`frame`]).
//! - [`law`]: the [`TrackingLaw`] trait and its input and output types.
//!
//! ```
//! use gtt_guidance::{Direction, MovingPathLaw, MovingPathParams, TrackingInput, TrackingLaw};
//! use gtt_guidance::law::TargetKinematics;
//!
//! let law = MovingPathLaw::new(MovingPathParams::paper(Direction::Cw))?;
//! let input = TrackingInput {
//!     uav_n_m: -800.0,
//!     uav_e_m: 150.0,
//!     course_rad: 0.3,
//!     airspeed_mps: 18.0,
//!     wind_n_mps: 2.8,
//!     wind_e_mps: 1.0,
//!     target: TargetKinematics { vn_mps: 8.0, ..Default::default() },
//! };
//! let cmd = law.command(&input)?;
//! assert!(cmd.bank_cmd_rad.abs() <= 25f64.to_radians() + 1e-12);
//! # Ok::<(), gtt_guidance::GuidanceError>(())
//! ```
#![cfg_attr(not(test), no_std)]

pub mod angle;
pub mod domain;
pub mod error;
pub mod frame;
pub mod l1;
pub mod law;
pub mod lgvf;
pub mod moving_path;
pub mod npfg;
pub mod orbit;
pub mod path;
pub mod steer;
pub mod vec2;

pub use error::GuidanceError;
pub use frame::CircleFrame;
pub use l1::{L1Law, L1Params};
pub use law::{
    Direction, Guard, Guards, TargetKinematics, TrackingInput, TrackingLaw, TurnCommand,
};
pub use lgvf::{LgvfLaw, LgvfParams};
pub use moving_path::{
    GroundSpeedModel, MovingPathLaw, MovingPathParams, MovingPathTerms, TurnConversion,
};
pub use npfg::{NpfgLaw, NpfgParams};
pub use orbit::{OrbitFollower, OrbitParams};
