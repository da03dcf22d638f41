//! What the figures need of a run, gathered in one streaming pass over its
//! log: every column decimated to the figures' pixels
//! ([`crate::decimate`]), both tracks and the camera's pixels subsampled.
//! Memory and file sizes do not grow with the flight's length.

use std::path::Path;

use gtt_sim::records::envelope;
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
    /// Where the surfaces' lines come from, for their legend: every plant
    /// step (the run's envelope file), or the log's rows.
    pub(super) surfaces_from: String,
}

impl RunData {
    /// Reads the run whose log is `log` and summary `summary`.
    pub(super) fn read(log: &Path, summary: &Summary) -> Result<Self, PlotError> {
        let end = span(summary);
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
        let surfaces_from = format!("the {} Hz log", summary.log_rate_hz);
        let mut data = Self {
            series,
            uav: uav.into_points(),
            target: target.into_points(),
            pixels: pixels.into_points(),
            surfaces_from,
        };
        let file = log.with_file_name(envelope::FILE);
        if file.exists() {
            data.use_envelope(&envelope::read(&file)?, summary);
        }
        Ok(data)
    }
    /// Whether the log has any of `column`.
    pub(super) fn has(&self, column: Column) -> bool {
        !self.series[column.index()].points().is_empty()
    }

    /// Replaces the surfaces' lines with those of `buckets`, the
    /// envelope of every plant step of the run of `summary`.
    pub(super) fn use_envelope(&mut self, buckets: &[envelope::Bucket], summary: &Summary) {
        let end = span(summary);
        for (k, c) in [Column::Aileron, Column::Elevator, Column::Rudder]
            .into_iter()
            .enumerate()
        {
            self.series[c.index()] = envelope_series(buckets, k, end);
        }
        self.surfaces_from = format!(
            "every {} Hz plant step, least to greatest per {:.2} s",
            summary.surfaces.sample_rate_hz.round(),
            summary.duration_s / envelope::BUCKETS as f64
        );
    }

    /// `column` as a line, or `None` where the log has none of it.
    pub(super) fn line(&self, column: Column, label: &str, color: RGBColor) -> Option<Series> {
        Series::line(label, color, self.series[column.index()].points())
    }
}

/// The time the figures of the run of `summary` span, s.
fn span(summary: &Summary) -> f64 {
    summary.simulated_s.max(summary.duration_s.min(1.0))
}

/// Channel `k` of the envelope's buckets, each bucket's least and greatest
/// at its middle, decimated as the log's columns are (a bin keeps the
/// least and the greatest of what falls in it, so every extreme stays).
fn envelope_series(buckets: &[envelope::Bucket], k: usize, end: f64) -> MinMax {
    let mut d = MinMax::new(0.0, end, BINS);
    for b in buckets {
        if let Some((lo, hi)) = b.range_deg[k] {
            let t = 0.5 * (b.start_s + b.end_s);
            d.push(t, lo);
            d.push(t, hi);
        }
    }
    d
}
