//! Several runs overlaid, channel by channel: each run's time series
//! (decimated, its time shifted to align the runs) and its histogram.

use super::axes::Point;
use super::colors::nth;
use super::columns::Column;
use super::run_data::BINS;
use super::series::{Panel, Series};
use super::spec::{Bins, OverlaySpec};
use crate::decimate::MinMax;
use crate::runlog::RunLog;

/// One run's `column`: its time series, shifted by `shift`, and its
/// histogram as the fraction of samples in each bin; `None` without a
/// finite sample.
fn run_series(
    log: &RunLog,
    shift: f64,
    column: Column,
    bins: Bins,
) -> Option<(Vec<Point>, Vec<Point>)> {
    let rows = log.rows();
    let (first, last) = (rows.first()?, rows.last()?);
    let mut d = MinMax::new(first.t_s - shift, last.t_s - shift, BINS);
    let mut counts = vec![0usize; bins.count];
    let top = bins.count as i64 - 1;
    let mut n = 0usize;
    for r in rows {
        if let Some(v) = column.read(r).filter(|v| v.is_finite()) {
            d.push(r.t_s - shift, v);
            counts[((v - bins.low).floor() as i64).clamp(0, top) as usize] += 1;
            n += 1;
        }
    }
    if n == 0 {
        return None;
    }
    let centre = bins.low + 0.5;
    let hist = counts
        .iter()
        .enumerate()
        .map(|(i, c)| (i as f64 + centre, *c as f64 / n as f64))
        .collect();
    Some((d.points(), hist))
}

/// The panels of `spec`'s two figures for `runs` (name, log, time shift):
/// (time series, histograms). Run k is drawn in the palette's k-th colour.
pub(super) fn overlay_panels(
    runs: &[(&str, &RunLog, f64)],
    spec: &OverlaySpec,
) -> (Vec<Panel>, Vec<Panel>) {
    let mut time_panels = Vec::new();
    let mut hist_panels = Vec::new();
    for &(label, column) in spec.channels {
        let mut ts = Vec::new();
        let mut hs = Vec::new();
        for (k, (name, log, shift)) in runs.iter().enumerate() {
            let Some((time, hist)) = run_series(log, *shift, column, spec.bins) else {
                continue;
            };
            hs.push(Series::new((*name).to_owned(), nth(k), hist));
            ts.push(Series::new((*name).to_owned(), nth(k), time));
        }
        time_panels.push(Panel {
            y_label: label.into(),
            series: ts,
        });
        hist_panels.push(Panel {
            y_label: format!("{}{label}", spec.hist_y_prefix),
            series: hs,
        });
    }
    (time_panels, hist_panels)
}
