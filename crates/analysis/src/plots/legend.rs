//! Legends, and where they go: in the corner of a chart's data with the
//! fewest points, or where a figure says.

use plotters::prelude::*;

use super::axes::{Chart, Point, Ranges};

/// The corner of a panel whose quarter holds the fewest of its points:
/// where the legend covers the least data.
pub(super) fn quiet_corner(
    points: impl Iterator<Item = Point>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> SeriesLabelPosition {
    // The legend box spans about a third of the width and of the height.
    let (xl, xr) = (x0 + (x1 - x0) / 3.0, x1 - (x1 - x0) / 3.0);
    let (yb, yt) = (y0 + (y1 - y0) / 3.0, y1 - (y1 - y0) / 3.0);
    let mut n = [0usize; 4]; // upper right, upper left, lower right, lower left
    for (x, y) in points {
        let (right, left, top, bottom) = (x >= xr, x <= xl, y >= yt, y <= yb);
        n[0] += usize::from(right && top);
        n[1] += usize::from(left && top);
        n[2] += usize::from(right && bottom);
        n[3] += usize::from(left && bottom);
    }
    let corners = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ];
    // The first of the emptiest, upper right preferred.
    let best = (0..4).min_by_key(|&k| (n[k], k)).unwrap_or(0);
    corners[best].clone()
}

/// A chart's legend, in the corner of its data with the fewest points.
pub(super) fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    points: impl Iterator<Item = Point>,
    (x, y): Ranges,
    font_px: u32,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    legend_at(chart, quiet_corner(points, x, y), font_px)
}

/// A chart's legend at `position`.
pub(super) fn legend_at<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
    font_px: u32,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", font_px))
        .draw()
        .map_err(|err| err.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_goes_where_the_data_is_not() {
        let x = (0.0, 10.0);
        let y = (0.0, 10.0);
        // Data along the top right: the legend goes elsewhere.
        let busy: Vec<(f64, f64)> = (0..100).map(|i| (9.0 + 0.01 * f64::from(i), 9.5)).collect();
        let c = quiet_corner(busy.iter().copied(), x, y);
        assert!(!matches!(c, SeriesLabelPosition::UpperRight), "{c:?}");
        // Data everywhere but the lower left.
        let mut most: Vec<(f64, f64)> = busy.clone();
        most.extend((0..50).map(|i| (0.1 * f64::from(i % 3), 9.0)));
        most.extend((0..50).map(|i| (9.0 + 0.01 * f64::from(i), 0.5)));
        let c = quiet_corner(most.iter().copied(), x, y);
        assert!(matches!(c, SeriesLabelPosition::LowerLeft), "{c:?}");
    }
}
