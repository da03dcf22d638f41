//! # gtt-analysis
//!
//! What comes after a run: reading `log.csv` back ([`runlog`]), profile
//! comparison ([`compare`]) and golden profiles ([`golden`]), the seed's
//! figures as PNG and SVG ([`plots`], decimated by [`decimate`]), and a
//! KML of both tracks for map viewers ([`kml`]), and statistics over
//! seeds ([`stats`]: the paired bootstrap interval).

pub mod compare;
pub mod decimate;
pub mod golden;
pub mod kml;
pub mod plots;
pub mod runlog;
pub mod stats;

pub use runlog::{RunLog, RunLogError};
