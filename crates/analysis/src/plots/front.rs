//! Trade-off fronts side by side (`gtt tune`): every evaluation, those
//! that broke a constraint, the front, and marked points.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::bounds;
use super::colors::{BLUE, GREEN, GREY, ORANGE, RED};
use super::geometry::Layout;
use super::joins::draw_line;
use super::legend::{Entry, Glyph, legend_above};

/// One trade-off panel of `write_fronts`: every
/// evaluation, those that broke a constraint, the front, and marked points
/// (the defaults, the chosen one).
#[derive(Debug, Clone, Default)]
pub struct FrontPanel {
    /// The x axis's label (a tracking figure).
    pub x_label: String,
    /// The y axis's label (a wear or energy figure).
    pub y_label: String,
    /// Evaluations that met every constraint.
    pub feasible: Vec<(f64, f64)>,
    /// Evaluations that broke one.
    pub infeasible: Vec<(f64, f64)>,
    /// The front, along x.
    pub front: Vec<(f64, f64)>,
    /// Labelled marks.
    pub marks: Vec<(String, (f64, f64))>,
}

/// Trade-off panels side by side under a title.
pub(super) struct Fronts {
    pub(super) title: String,
    pub(super) panels: Vec<FrontPanel>,
}

/// Draws `fronts` on `root`, the panels side by side.
pub(super) fn draw_fronts<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fronts: &Fronts,
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let rest = root.titled(&fronts.title, ("sans-serif", 22)).map_err(e)?;
    layout.title(root, &rest);
    let areas = rest.split_evenly((1, fronts.panels.len().max(1)));
    for (area, panel) in areas.iter().zip(&fronts.panels) {
        draw_front(area, panel, layout)?;
    }
    Ok(())
}

/// The colour of the `k`-th mark.
fn mark_color(k: usize) -> RGBColor {
    [RED, GREEN, ORANGE][k % 3]
}

/// A front panel's legend entries: the kinds of point it has, then each
/// mark.
fn entries(p: &FrontPanel) -> Vec<Entry> {
    let mut out = Vec::new();
    if !p.infeasible.is_empty() {
        out.push(Entry::new("broke a constraint", Glyph::Ring(GREY)));
    }
    out.push(Entry::new("evaluations", Glyph::Dot(BLUE)));
    out.push(Entry::new("front", Glyph::Line(BLACK, 2)));
    for (k, (label, _)) in p.marks.iter().enumerate() {
        out.push(Entry::new(label.as_str(), Glyph::Dot(mark_color(k))));
    }
    out
}

/// One trade-off panel: the evaluations as dots (hollow where a
/// constraint was broken), the front as a line, the marks as large dots;
/// the legend above it.
fn draw_front<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &FrontPanel,
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let area = legend_above(area, &entries(p), 13, layout)?;
    let all = || {
        p.feasible
            .iter()
            .chain(&p.infeasible)
            .chain(p.marks.iter().map(|m| &m.1))
            .copied()
    };
    let ((x0, x1), (y0, y1)) = bounds(all());
    let mut chart = ChartBuilder::on(&area)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    layout.chart(&chart, &area);
    chart
        .draw_series(
            p.infeasible
                .iter()
                .map(|q| Circle::new(*q, 3, GREY.stroke_width(1))),
        )
        .map_err(e)?;
    chart
        .draw_series(
            p.feasible
                .iter()
                .map(|q| Circle::new(*q, 3, BLUE.mix(0.6).filled())),
        )
        .map_err(e)?;
    draw_line(&mut chart, &p.front, BLACK.stroke_width(2))?;
    for (k, (_, q)) in p.marks.iter().enumerate() {
        chart
            .draw_series([Circle::new(*q, 7, mark_color(k).filled())])
            .map_err(e)?;
    }
    layout.points(&chart, all());
    Ok(())
}
