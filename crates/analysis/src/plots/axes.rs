//! The axes every chart shares: f64 by f64, their ranges padded around
//! the data.

use plotters::chart::ChartContext;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;

/// A point of a chart, (x, y).
pub(super) type Point = (f64, f64);

/// An x range and a y range.
pub(super) type Ranges = ((f64, f64), (f64, f64));

/// A chart of f64 x and y axes.
pub(super) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The ranges of `points`, each widened by 5 % on both sides (by a
/// minimum where the data is flat); (0, 1) by (0, 1) without points.
pub(super) fn bounds(points: impl Iterator<Item = Point>) -> Ranges {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        return ((0.0, 1.0), (0.0, 1.0));
    }
    let pad = |a: f64, b: f64| {
        let d = (b - a).abs().max(1e-6) * 0.05;
        (a - d, b + d)
    };
    (pad(x0, x1), pad(y0, y1))
}
