//! One panel of stacked panels: its mesh, the legs shaded, its series
//! (wrapped angles run by run, on/off signals as dots), and its legend in
//! the corner with the least data.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{Chart, bounds};
use super::legend::legend;
use super::legs::{LegSpan, shade};
use super::series::{Panel, Series};
use super::wrap::unwrapped_runs;

/// Draws `panel` on `area`, the legs labelled if `label_legs`.
pub(super) fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x_label: &str,
    legs: &[LegSpan],
    label_legs: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let ranges = bounds(panel.series.iter().flat_map(|s| s.points.iter().copied()));
    let ((x0, x1), (y0, y1)) = ranges;
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    shade(&mut chart, legs, ranges, label_legs)?;
    for s in &panel.series {
        draw_series(&mut chart, s)?;
    }
    if !panel.series.is_empty() {
        legend(
            &mut chart,
            panel.series.iter().flat_map(|s| s.points.iter().copied()),
            ranges,
            13,
        )?;
    }
    Ok(())
}

/// One series with its legend entry: dots, or a line (a wrapped angle run
/// by run, never across its wrap; only the first run carries the legend).
fn draw_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    s: &Series,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let color = s.color;
    if s.dots {
        chart
            .draw_series(s.points.iter().map(|p| Circle::new(*p, 1, color.filled())))
            .map_err(e)?
            .label(s.label.as_str())
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
        return Ok(());
    }
    for (i, run) in unwrapped_runs(&s.points, s.wrap).into_iter().enumerate() {
        let drawn = chart
            .draw_series(LineSeries::new(run.iter().copied(), color.stroke_width(2)))
            .map_err(e)?;
        if i == 0 {
            drawn.label(s.label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
    }
    Ok(())
}
