//! A plane figure of the UAV's and the target's tracks at equal scales,
//! with circles about the target.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{Point, Ranges, bounds};
use super::colors::{BLUE, GREY, RED};
use super::geometry::Layout;
use super::joins::draw_line;
use super::legend::{Entry, Glyph, legend_above};

/// What [`draw_tracks`] draws.
pub(super) struct Tracks {
    pub(super) title: String,
    pub(super) x_label: &'static str,
    pub(super) y_label: &'static str,
    pub(super) uav: Vec<Point>,
    pub(super) target: Vec<Point>,
    pub(super) circles: Vec<Vec<Point>>,
}

/// `points`' ranges, the narrower widened to the aspect of an area of
/// `(w, h)` pixels less its axes: equal scales.
fn equal_scales(points: impl Iterator<Item = Point>, (w, h): (u32, u32)) -> Ranges {
    let ((mut x0, mut x1), (mut y0, mut y1)) = bounds(points);
    let aspect = f64::from(w.saturating_sub(80)) / f64::from(h.saturating_sub(90)).max(1.0);
    let (dx, dy) = (x1 - x0, y1 - y0);
    if dx / dy < aspect {
        let grow = (dy * aspect - dx) / 2.0;
        x0 -= grow;
        x1 += grow;
    } else {
        let grow = (dx / aspect - dy) / 2.0;
        y0 -= grow;
        y1 += grow;
    }
    ((x0, x1), (y0, y1))
}

/// The tracks, east to the right and north up, at equal scales; each
/// track's start a dot; the legend above the chart.
pub(super) fn draw_tracks<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &Tracks,
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let (uav, target) = (&t.uav, &t.target);
    let rest = root.titled(&t.title, ("sans-serif", 22)).map_err(e)?;
    layout.title(root, &rest);
    let entries = [
        Entry::new("circle about the target", Glyph::Line(GREY, 1)),
        Entry::new("target", Glyph::Line(RED, 3)),
        Entry::new("UAV", Glyph::Line(BLUE, 2)),
        Entry::new("start", Glyph::Dot(BLACK)),
    ];
    let area = legend_above(&rest, &entries, 14, layout)?;
    let all = uav.iter().chain(target.iter());
    let ranges = equal_scales(
        all.chain(t.circles.iter().flatten()).copied(),
        area.dim_in_pixel(),
    );
    let ((x0, x1), (y0, y1)) = ranges;
    let mut chart = ChartBuilder::on(&area)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(t.x_label)
        .y_desc(t.y_label)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    layout.chart(&chart, &area);
    for c in &t.circles {
        chart
            .draw_series(LineSeries::new(c.iter().copied(), GREY.stroke_width(1)))
            .map_err(e)?;
    }
    for (track, style) in [(target, RED.stroke_width(3)), (uav, BLUE.stroke_width(1))] {
        draw_line(&mut chart, track, style)?;
        layout.points(&chart, track.iter().copied());
    }
    if let (Some(u), Some(t)) = (uav.first(), target.first()) {
        chart
            .draw_series([
                Circle::new(*u, 5, BLUE.filled()),
                Circle::new(*t, 5, RED.filled()),
            ])
            .map_err(e)?;
    }
    Ok(())
}
