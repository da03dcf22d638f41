//! Lines cut where they turn back on themselves, in pixels.
//!
//! The bitmap backend strokes a line wider than a pixel by turning it
//! into a polygon whose corners are the mitres of its joins
//! (plotters-backend's `rasterizer/path.rs`): where a line turns back by
//! nearly 180° over a few pixels (every decimated spike, whose bin goes
//! from its minimum to its maximum and back), the mitre on the inside of
//! the turn is not capped and lands hundreds of pixels away, a stray
//! vertical line through the axis below the plot. Cut there, each piece
//! ends square and no join is sharper than a right angle, whose mitre is
//! at most √2 half-widths long. SVG viewers cap mitres themselves; the
//! same pieces are drawn in both.

use std::ops::Range;

use plotters::prelude::*;

use super::axes::{Chart, Point};

/// Draws `points` as a line in `style` on `chart`, cut into [`pieces`].
pub(super) fn draw_line<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    points: &[Point],
    style: ShapeStyle,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let px: Vec<(i32, i32)> = points.iter().map(|p| chart.backend_coord(p)).collect();
    for piece in pieces(&px) {
        chart
            .draw_series(LineSeries::new(points[piece].iter().copied(), style))
            .map_err(|err| err.to_string())?;
    }
    Ok(())
}

/// The index ranges of `pixels` to draw as separate lines: cut at every
/// point where the line turns by more than a right angle (the point ends
/// one piece and starts the next). Repeated pixels do not count as turns.
pub(super) fn pieces(pixels: &[(i32, i32)]) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    // The direction of the last segment of non-zero length.
    let mut last: Option<(i64, i64)> = None;
    for i in 1..pixels.len() {
        let d = (
            i64::from(pixels[i].0 - pixels[i - 1].0),
            i64::from(pixels[i].1 - pixels[i - 1].1),
        );
        if d == (0, 0) {
            continue;
        }
        if let Some(p) = last
            && p.0 * d.0 + p.1 * d.1 < 0
        {
            out.push(start..i);
            start = i - 1;
        }
        last = Some(d);
    }
    if pixels.len() > start {
        out.push(start..pixels.len());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_cut_where_it_turns_back_only() {
        // Up, up, right (a right angle: kept), down-left (turns back: cut).
        let px = [(0, 0), (0, -5), (0, -5), (0, -9), (4, -9), (0, 40)];
        assert_eq!(pieces(&px), vec![0..5, 4..6]);
        // A spike: up 100 px and straight back down.
        let spike = [(0, 100), (1, 0), (2, 100)];
        assert_eq!(pieces(&spike), vec![0..2, 1..3]);
        assert_eq!(pieces(&[(1, 1)]), vec![0..1]);
        assert!(pieces(&[]).is_empty());
    }
}
