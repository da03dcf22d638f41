//! One panel of stacked panels: its legend in a band above it, its mesh,
//! the legs shaded, its reference lines, and its series (wrapped angles
//! run by run, on/off signals as dots, a close-up's lines cut where they
//! leave its range, every line cut where it turns back: `joins.rs`).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{Chart, Point, Ranges, bounds};
use super::geometry::Layout;
use super::joins::draw_line;
use super::legend::{Entry, Glyph, legend_above};
use super::legs::{LegSpan, shade};
use super::series::{Panel, Rule, Series};
use super::wrap::unwrapped_runs;

/// Draws `panel` on `area`, the legs labelled if `label_legs`.
pub(super) fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x_label: &str,
    legs: &[LegSpan],
    label_legs: bool,
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let area = legend_above(area, &entries(panel), 13, layout)?;
    let ranges = ranges(panel);
    let ((x0, x1), (y0, y1)) = ranges;
    let mut chart = ChartBuilder::on(&area)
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
    layout.chart(&chart, &area);
    shade(&mut chart, legs, ranges, label_legs)?;
    for r in &panel.rules {
        draw_rule(&mut chart, r, ranges)?;
    }
    for s in &panel.series {
        draw_series(&mut chart, s, (y0, y1), layout)?;
    }
    Ok(())
}

/// The legend's entries: each series, then each reference line.
fn entries(panel: &Panel) -> Vec<Entry> {
    let series = panel.series.iter().map(|s| {
        let glyph = if s.dots {
            Glyph::Dot(s.color)
        } else {
            Glyph::Line(s.color, 2)
        };
        Entry::new(s.label.as_str(), glyph)
    });
    let rules = panel
        .rules
        .iter()
        .map(|r| Entry::new(r.label.as_str(), Glyph::Line(r.color, 1)));
    series.chain(rules).collect()
}

/// The panel's ranges: the data's and its reference lines', padded; the
/// panel's own y range if it has one, or from 0 if it says so.
fn ranges(panel: &Panel) -> Ranges {
    let data = || panel.series.iter().flat_map(|s| s.points.iter().copied());
    let ((x0, x1), (y0, y1)) = bounds(data());
    let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let rules = panel.rules.iter().flat_map(|r| {
        r.at.iter()
            .map(move |&v| if r.vertical { (v, ym) } else { (xm, v) })
    });
    let (x, (mut y0, y1)) = bounds(data().chain(rules));
    if panel.from_zero && data().all(|(_, y)| y >= 0.0) {
        y0 = 0.0;
    }
    (x, panel.y_range.unwrap_or((y0, y1)))
}

/// A reference line across the chart.
fn draw_rule<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    r: &Rule,
    ((x0, x1), (y0, y1)): Ranges,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let style = r.color.stroke_width(1);
    let lines = r.at.iter().map(|&v| {
        let ends = if r.vertical {
            vec![(v, y0), (v, y1)]
        } else {
            vec![(x0, v), (x1, v)]
        };
        PathElement::new(ends, style)
    });
    chart
        .draw_series(lines)
        .map(|_| ())
        .map_err(|err| err.to_string())
}

/// The runs of `points` inside `[y0, y1]`: a line leaving a close-up's
/// range is cut, not drawn beyond it.
fn inside(points: &[Point], (y0, y1): (f64, f64)) -> Vec<&[Point]> {
    points
        .split(|&(_, y)| !(y0..=y1).contains(&y))
        .filter(|r| !r.is_empty())
        .collect()
}

/// One series: dots, or a line (a wrapped angle run by run, never across
/// its wrap), the points drawn recorded in `layout`.
fn draw_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    s: &Series,
    y: (f64, f64),
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let color = s.color.mix(s.opacity);
    for run in unwrapped_runs(&s.points, s.wrap) {
        for seen in inside(run, y) {
            layout.points(chart, seen.iter().copied());
            if s.dots {
                chart
                    .draw_series(seen.iter().map(|p| Circle::new(*p, 1, color.filled())))
                    .map_err(e)?;
                continue;
            }
            draw_line(chart, seen, color.stroke_width(2))?;
        }
    }
    Ok(())
}
