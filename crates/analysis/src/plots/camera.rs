//! The camera's figure: the image with the target's pixel track (image
//! rows down, as on a screen) coloured by leg, and beside it a bar per leg
//! of the fraction of frames with the target in view.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::Point;
use super::colors::{BLUE, ORANGE, nth};
use super::legend::legend_at;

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
/// right.
pub(super) fn draw_camera<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    c: &CameraFigure,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let root = root.titled(&c.title, ("sans-serif", 22)).map_err(e)?;
    let (left, right) = root.split_horizontally(1000);
    let (w, h) = c.image_px;
    let (mx, my) = (0.15 * w, 0.15 * h);
    let mut chart = ChartBuilder::on(&left)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(-mx..w + mx, h + my..-my)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(c.image_labels.0)
        .y_desc(c.image_labels.1)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    chart
        .draw_series([Rectangle::new([(0.0, 0.0), (w, h)], BLACK.stroke_width(2))])
        .map_err(e)?
        .label("image")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    let clip = |(u, v): Point| (u.clamp(-mx, w + mx), v.clamp(-my, h + my));
    for (k, (leg, pts)) in c.track.iter().enumerate() {
        let color = nth(k);
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Circle::new(clip(*p), 1, color.mix(0.5).filled())),
            )
            .map_err(e)?
            .label(format!("leg {leg}"))
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
    }
    chart
        .draw_series([Cross::new((0.5 * w, 0.5 * h), 8, BLACK.stroke_width(2))])
        .map_err(e)?
        .label("image centre")
        .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
    legend_at(&mut chart, SeriesLabelPosition::UpperRight, 13)?;
    draw_in_view_bars(&right, c.bar_labels, &c.in_view)
}

/// Bars of the in-view fraction per leg: over the leg, and after the
/// tracking converged.
fn draw_in_view_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x_label, y_label): (&str, &str),
    in_view: &[(usize, f64, Option<f64>)],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let n = in_view.len().max(1) as f64;
    let low = in_view
        .iter()
        .flat_map(|(_, w, a)| [Some(*w), *a])
        .flatten()
        .fold(1.0_f64, f64::min);
    let y0 = (low - 0.05).clamp(0.0, 0.9);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..n - 0.5, y0..1.0 + 0.12 * (1.0 - y0))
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
    let bar = |k: usize, v: f64, side: f64, color: RGBColor| {
        let x = k as f64 + side;
        Rectangle::new([(x - 0.18, y0), (x + 0.18, v)], color.filled())
    };
    chart
        .draw_series(
            in_view
                .iter()
                .enumerate()
                .map(|(k, (_, w, _))| bar(k, *w, -0.2, BLUE)),
        )
        .map_err(e)?
        .label("whole leg")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], BLUE.filled()));
    chart
        .draw_series(
            in_view
                .iter()
                .enumerate()
                .filter_map(|(k, (_, _, a))| Some(bar(k, (*a)?, 0.2, ORANGE))),
        )
        .map_err(e)?
        .label("after convergence")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], ORANGE.filled()));
    legend_at(&mut chart, SeriesLabelPosition::UpperRight, 13)
}
