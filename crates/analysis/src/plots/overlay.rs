//! Several runs overlaid, channel by channel: each run's time series
//! (decimated, its time shifted to align the runs, drawn part transparent
//! so the run drawn last does not hide the others) and its histogram, on
//! bins fitted to the runs' range (fixed bins over ±30° put a flight that
//! stays within ±5° into ten of them). The legs of the first run are
//! shaded.

use gtt_sim::records::log::LogRow;

use super::axes::Point;
use super::colors::nth;
use super::columns::Column;
use super::legs::LegSpan;
use super::run_data::BINS;
use super::series::{Panel, Series};
use super::spec::OverlaySpec;
use crate::decimate::MinMax;
use crate::runlog::RunLog;

/// Opacity of each run's line.
const OPACITY: f64 = 0.65;

/// Bin widths a histogram may have, in the channel's unit.
const WIDTHS: [f64; 10] = [0.01, 0.02, 0.05, 0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 5.0];

/// Histogram bins: `count` of `width` from `low`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Bins {
    pub(super) low: f64,
    pub(super) width: f64,
    pub(super) count: usize,
}

impl Bins {
    /// About `target` bins of a round width over `[lo, hi]`, their edges
    /// on whole multiples of the width.
    pub(super) fn fitted(lo: f64, hi: f64, target: usize) -> Self {
        let span = (hi - lo).max(f64::MIN_POSITIVE);
        let ideal = span / target.max(1) as f64;
        let width = WIDTHS
            .iter()
            .copied()
            .find(|w| *w >= ideal)
            .unwrap_or_else(|| (ideal / 10.0).ceil() * 10.0);
        // The nudge keeps a value on an edge in the bin it opens, whatever
        // the rounding of the division.
        let low = (lo / width + 1e-9).floor() * width;
        let count = (((hi - low) / width + 1e-9).floor() as usize + 1).max(1);
        Self { low, width, count }
    }

    /// The bin of `v` (values beyond count in the end bins).
    fn of(self, v: f64) -> usize {
        (((v - self.low) / self.width).floor().max(0.0) as usize).min(self.count - 1)
    }
}

/// `column`'s finite values in `log`.
fn values(log: &RunLog, column: Column) -> impl Iterator<Item = (&LogRow, f64)> {
    log.rows()
        .iter()
        .filter_map(move |r| Some((r, column.read(r).filter(|v| v.is_finite())?)))
}

/// One run's `column`: its time series, shifted by `shift`, and its
/// histogram on `bins` as the fraction of samples in each bin; `None`
/// without a finite sample.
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
    let mut n = 0usize;
    for (r, v) in values(log, column) {
        d.push(r.t_s - shift, v);
        counts[bins.of(v)] += 1;
        n += 1;
    }
    if n == 0 {
        return None;
    }
    let hist = counts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let centre = bins.low + (i as f64 + 0.5) * bins.width;
            (centre, *c as f64 / n as f64)
        })
        .collect();
    Some((d.points(), hist))
}

/// The legs of a log (its target leg column), times shifted by `shift`.
pub(super) fn log_legs(log: &RunLog, shift: f64) -> Vec<LegSpan> {
    let mut out: Vec<LegSpan> = Vec::new();
    for r in log.rows() {
        let t = r.t_s - shift;
        match out.last_mut() {
            Some(l) if l.leg == r.target_leg => l.end_s = t,
            _ => out.push(LegSpan {
                leg: r.target_leg,
                start_s: t,
                end_s: t,
            }),
        }
    }
    out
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
        let (lo, hi) = runs
            .iter()
            .flat_map(|(_, log, _)| values(log, column).map(|(_, v)| v))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let bins = Bins::fitted(lo, hi, spec.bins);
        let mut ts = Vec::new();
        let mut hs = Vec::new();
        for (k, (name, log, shift)) in runs.iter().enumerate() {
            let Some((time, hist)) = run_series(log, *shift, column, bins) else {
                continue;
            };
            hs.push(Series {
                opacity: OPACITY,
                ..Series::new((*name).to_owned(), nth(k), hist)
            });
            ts.push(Series {
                opacity: OPACITY,
                ..Series::new((*name).to_owned(), nth(k), time)
            });
        }
        time_panels.push(Panel::new(label, ts));
        // The histogram's height is a share of the samples, no unit: the
        // channel's unit belongs to the x axis.
        let channel = label.split(" (").next().unwrap_or(label);
        let mut hist = Panel::new(format!("{}{channel}", spec.hist_y_prefix), hs);
        hist.from_zero = true;
        hist_panels.push(hist);
    }
    (time_panels, hist_panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_fit_the_range_in_round_widths() {
        // ±5° in about 60 bins: 0.2° wide, not 10 bins of 1°.
        let b = Bins::fitted(-5.0, 5.0, 60);
        assert!((b.width - 0.2).abs() < 1e-12, "{b:?}");
        assert!((b.low + 5.0).abs() < 1e-9, "{b:?}");
        assert_eq!(b.count, 51);
        assert_eq!(b.of(-5.0), 0);
        assert_eq!(b.of(5.0), 50);
        assert_eq!(b.of(99.0), 50);
        // ±30° in 1° bins.
        assert!((Bins::fitted(-30.0, 30.0, 60).width - 1.0).abs() < 1e-12);
        // One value: one bin.
        assert_eq!(Bins::fitted(2.0, 2.0, 60).count, 1);
    }
}
