//! # gtt-jsbsim
//!
//! Drives JSBSim's Python package (pinned to `jsbsim==1.3.3`) from inside
//! the Rust process, embedding the interpreter with pyo3.
//!
//! - [`env`](mod@env): finds a Python environment with the pinned jsbsim, or
//!   provisions a project-local one.
//! - [`runtime`]: starts the embedded interpreter once per process.
//! - [`fdm`]: an FDM's lifecycle — paths, model, initial conditions, trim,
//!   stepping, reset — with typed property handles in SI units, validated
//!   against the model's catalog (JSBSim silently creates misspelt
//!   properties).
//! - [`wind`]: steady wind and Milspec turbulence.
//! - [`plant`]: the 6-DOF plant behind gtt-sim's `Plant` trait.
//! - [`aircraft`]: starting a model of the project's `aircraft/` folder
//!   trimmed, with its autopilot engaged, from a composed copy in
//!   [`cache`] (the user's private model cache) whose file outputs and
//!   sockets [`model_io`] removed.
//!
//! ```no_run
//! use gtt_jsbsim::fdm::{Fdm, FdmPaths, TrimMode};
//! use gtt_jsbsim::runtime::runtime;
//!
//! let root = runtime()?.stock_root_dir()?;
//! let mut fdm = Fdm::new(FdmPaths::standard(root))?;
//! fdm.load_model("c172p")?;
//! fdm.property("ic/h-sl-ft")?.set(900.0)?; // metres: the handle converts
//! fdm.run_ic()?;
//! fdm.trim(TrimMode::Full)?;
//! fdm.step(120)?;
//! let altitude_m = fdm.property("position/h-sl-ft")?.get()?;
//! # Ok::<(), gtt_jsbsim::BridgeError>(())
//! ```
//!
//! `run()` holds the GIL: one interpreter steps one FDM at a time, so
//! parallel runs use processes.

pub mod aircraft;
pub mod cache;
pub mod env;
pub mod error;
pub mod fdm;
mod interpreter;
pub mod model_io;
pub mod plant;
pub mod runtime;
pub mod units;
pub mod validation;
pub mod wind;

pub use error::BridgeError;
