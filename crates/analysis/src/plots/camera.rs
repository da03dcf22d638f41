//! The camera's figure: the image with the target's pixel track (image
//! rows down, as on a screen) coloured by leg, and beside it a bar per leg
//! of the fraction of frames with the target in view.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::Point;
use super::colors::{BLUE, ORANGE, nth};
use super::geometry::Layout;
use super::legend::{Entry, Glyph, legend_above};

/// What [`draw_camera`] draws.
pub(super) struct CameraFigure {
    pub(super) title: String,
    /// The image chart's axis labels, (x, y).
    pub(super) image_labels: (&'static str, &'static str),
    /// The bar chart's axis labels, (x, y).
    pub(super) bar_labels: (&'static str, &'static str),
    pub(super) image_px: (f64, f64),
    /// Pixel track points per leg.
    pub(super) track: Vec<(usize, Vec<Point>)>,
    /// Per leg: its index, the fraction in view over the leg and after
    /// convergence.
    pub(super) in_view: Vec<(usize, f64, Option<f64>)>,
}

/// The image, 15 % of margin around it, with the pixel track (points off
/// the margin drawn on its edge) and the image centre; the bars to the
/// right; each chart's legend above it.
pub(super) fn draw_camera<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    c: &CameraFigure,
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let rest = root.titled(&c.title, ("sans-serif", 22)).map_err(e)?;
    layout.title(root, &rest);
    let (left, right) = rest.split_horizontally(1000);
    let mut entries = vec![Entry::new("image", Glyph::Line(BLACK, 2))];
    entries.extend(
        c.track
            .iter()
            .enumerate()
            .map(|(k, (leg, _))| Entry::new(format!("leg {leg}"), Glyph::Dot(nth(k)))),
    );
    entries.push(Entry::new("image centre", Glyph::Cross(BLACK)));
    let left = legend_above(&left, &entries, 13, layout)?;
    let (w, h) = c.image_px;
    let (mx, my) = (0.15 * w, 0.15 * h);
    // The chart a little wider than the margin, so that a dot on its edge
    // stays inside the plot area.
    let (cx, cy) = (1.05 * mx, 1.05 * my);
    let mut chart = ChartBuilder::on(&left)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(-cx..w + cx, h + cy..-cy)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(c.image_labels.0)
        .y_desc(c.image_labels.1)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    layout.chart(&chart, &left);
    chart
        .draw_series([Rectangle::new([(0.0, 0.0), (w, h)], BLACK.stroke_width(2))])
        .map_err(e)?;
    let clip = |(u, v): Point| (u.clamp(-mx, w + mx), v.clamp(-my, h + my));
    for (k, (_, pts)) in c.track.iter().enumerate() {
        let color = nth(k);
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Circle::new(clip(*p), 1, color.mix(0.5).filled())),
            )
            .map_err(e)?;
        layout.points(&chart, pts.iter().map(|p| clip(*p)));
    }
    chart
        .draw_series([Cross::new((0.5 * w, 0.5 * h), 8, BLACK.stroke_width(2))])
        .map_err(e)?;
    draw_in_view_bars(&right, c.bar_labels, &c.in_view, layout)
}

/// Bars of the in-view fraction per leg, from 0 (a bar from anywhere else
/// makes 0.995 look like a collapse): over the leg, and after the tracking
/// converged.
fn draw_in_view_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x_label, y_label): (&str, &str),
    in_view: &[(usize, f64, Option<f64>)],
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let entries = [
        Entry::new("whole leg", Glyph::Bar(BLUE)),
        Entry::new("after convergence", Glyph::Bar(ORANGE)),
    ];
    let area = legend_above(area, &entries, 13, layout)?;
    let n = in_view.len().max(1) as f64;
    let mut chart = ChartBuilder::on(&area)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..n - 0.5, 0.0..1.05)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(in_view.len().max(1))
        .x_label_formatter(&|x| format!("{}", x.round()))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    layout.chart(&chart, &area);
    let bar = |k: usize, v: f64, side: f64, color: RGBColor| {
        let x = k as f64 + side;
        Rectangle::new([(x - 0.18, 0.0), (x + 0.18, v)], color.filled())
    };
    let whole = in_view
        .iter()
        .enumerate()
        .map(|(k, (_, w, _))| (k, *w, -0.2, BLUE));
    let after = in_view
        .iter()
        .enumerate()
        .filter_map(|(k, (_, _, a))| Some((k, (*a)?, 0.2, ORANGE)));
    let bars: Vec<_> = whole.chain(after).collect();
    chart
        .draw_series(bars.iter().map(|&(k, v, side, c)| bar(k, v, side, c)))
        .map_err(e)?;
    layout.points(
        &chart,
        bars.iter().map(|&(k, v, side, _)| (k as f64 + side, v)),
    );
    Ok(())
}
