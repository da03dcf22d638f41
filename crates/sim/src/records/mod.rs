//! What a run leaves: the [`log`] (`log.csv`, `commands.csv`), the
//! [`summary`] (`summary.json`) with its online [`stats`] and
//! [`quantiles`], the surface figures measured at every plant step
//! ([`surfaces`]) and their envelope for the figure ([`envelope`],
//! `surfaces.csv`), the camera's figures ([`camera`]), and the run's
//! [`frame`] the plots and maps need.

pub mod camera;
pub mod envelope;
pub mod frame;
pub mod log;
pub mod quantiles;
pub mod stats;
pub mod summary;
pub mod surfaces;
