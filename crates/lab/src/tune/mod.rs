//! A tune: gains (or any numeric script fields) chosen for tracking,
//! surface wear and energy over several scripts and seeds, by argmin's
//! particle swarm or Nelder–Mead, flights as parallel processes; every
//! evaluation kept, the trade-off fronts drawn, a restart reusing what a
//! folder already holds.
//!
//! ```no_run
//! # fn main() -> gtt_lab::Result<()> {
//! use std::path::Path;
//! use gtt_lab::{Pool, signals::Stops, tune};
//! let t = tune::load(Path::new("scripts/tune/paper_gains.toml"))?;
//! let status = tune::run(&t, Path::new("runs/tune"), false, &Pool::this_binary(2), &Stops::install(), &mut std::io::stdout())?;
//! println!("{status:?}");
//! # Ok(())
//! # }
//! ```

mod cells;
mod front;
mod judge;
mod optim;
mod report;
mod run;
mod spec;
mod store;

pub use report::Status;
pub use run::run;
pub use spec::{Tune, load};
