//! What the figures need of a run, gathered in one streaming pass over its
//! log: every column decimated to the figures' pixels
//! ([`crate::decimate`]), both tracks and the camera's pixels subsampled.
//! Memory and file sizes do not grow with the flight's length.

use std::path::Path;

use gtt_sim::records::log::read_rows;
use gtt_sim::records::summary::Summary;
use plotters::style::RGBColor;

use super::axes::Point;
use super::columns::Column;
use super::error::PlotError;
use super::series::Series;
use crate::decimate::{Every, MinMax};

/// Time bins per figure: two per pixel column of the 1200 px figures.
pub(super) const BINS: usize = 2400;
/// Points kept of each track (UAV, target) on the plane and the map.
pub const MAX_TRACK_POINTS: usize = 20_000;

/// A run's data, as the figures draw it.
pub(super) struct RunData {
    /// Per [`Column::ALL`], decimated.
    series: Vec<MinMax>,
    /// The UAV's track, (east, north).
    pub(super) uav: Vec<Point>,
    /// The target's track, (east, north).
    pub(super) target: Vec<Point>,
    /// The target's pixel and leg, in the frames it was in front of the
    /// camera.
    pub(super) pixels: Vec<(usize, f64, f64)>,
}

impl RunData {
    /// Reads the run whose log is `log` and summary `summary`.
    pub(super) fn read(log: &Path, summary: &Summary) -> Result<Self, PlotError> {
        let end = summary.simulated_s.max(summary.duration_s.min(1.0));
        let mut series: Vec<MinMax> = Column::ALL
            .iter()
            .map(|_| MinMax::new(0.0, end, BINS))
            .collect();
        let expected = (summary.simulated_s * summary.log_rate_hz).ceil() as usize + 1;
        let mut uav = Every::new(expected, MAX_TRACK_POINTS);
        let mut target = Every::new(expected, MAX_TRACK_POINTS);
        let mut pixels = Every::new(expected, MAX_TRACK_POINTS);
        for row in read_rows(log)? {
            let r = row?;
            for (c, d) in Column::ALL.iter().zip(&mut series) {
                if let Some(v) = c.read(&r) {
                    d.push(r.t_s, v);
                }
            }
            uav.push((r.uav_e_m, r.uav_n_m));
            target.push((r.target_e_m, r.target_n_m));
            if let (Some(u), Some(v)) = (r.cam_u_px, r.cam_v_px) {
                pixels.push((r.target_leg, u, v));
            }
        }
        Ok(Self {
            series,
            uav: uav.into_points(),
            target: target.into_points(),
            pixels: pixels.into_points(),
        })
    }

    /// Whether the log has any of `column`.
    pub(super) fn has(&self, column: Column) -> bool {
        !self.series[column.index()].points().is_empty()
    }

    /// `column` as a line, or `None` where the log has none of it.
    pub(super) fn line(&self, column: Column, label: &str, color: RGBColor) -> Option<Series> {
        Series::line(label, color, self.series[column.index()].points())
    }
}
