//! Legends, drawn in a band above their chart's plot area, never inside
//! it: a legend inside covers whatever data runs under it (the airspeed
//! over the first 100 s, a leg's label, a latency sample), and where the
//! data is quiet in one run it is busy in the next. The band grows a row
//! per line of entries that do not fit the chart's width.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::geometry::{Layout, Rect};

/// Height of one row of entries, px.
const ROW_PX: i32 = 20;
/// Width of an entry's sample (line, dot, bar), px.
const SAMPLE_PX: i32 = 22;
/// Space between the sample and its label, and between entries, px.
const GAP_PX: i32 = 14;
/// Space from the area's right edge, as the charts' margin.
const MARGIN_PX: i32 = 8;

/// How an entry's sample is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Glyph {
    /// A line of this colour and width.
    Line(RGBColor, u32),
    /// A filled dot.
    Dot(RGBColor),
    /// A hollow circle.
    Ring(RGBColor),
    /// A filled bar.
    Bar(RGBColor),
    /// A cross.
    Cross(RGBColor),
}

/// One entry of a legend.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Entry {
    pub(super) label: String,
    pub(super) glyph: Glyph,
}

impl Entry {
    /// An entry labelled `label`, drawn as `glyph`.
    pub(super) fn new(label: impl Into<String>, glyph: Glyph) -> Self {
        Self {
            label: label.into(),
            glyph,
        }
    }
}

/// Draws `entries` as a legend in a band at the top of `area`, right
/// aligned, recording its box in `layout`; returns the rest of the area,
/// for the chart. No entries, no band.
pub(super) fn legend_above<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    font_px: u32,
    layout: &mut Layout,
) -> Result<DrawingArea<DB, Shift>, String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    if entries.is_empty() {
        return Ok(area.clone());
    }
    let font = TextStyle::from(("sans-serif", font_px).into_font());
    let widths = entries
        .iter()
        .map(|en| {
            let (w, _) = area.estimate_text_size(&en.label, &font).map_err(e)?;
            Ok(SAMPLE_PX + 4 + w as i32)
        })
        .collect::<Result<Vec<i32>, String>>()?;
    let (area_w, _) = area.dim_in_pixel();
    let rows = pack(&widths, area_w as i32 - 2 * MARGIN_PX - 2 * GAP_PX);
    let band_h = rows.len() as i32 * ROW_PX + 6;
    let (band, rest) = area.split_vertically(band_h);
    let box_w = rows
        .iter()
        .map(|r| row_width(&widths, r))
        .max()
        .unwrap_or(0)
        + 2 * GAP_PX / 2;
    let x0 = area_w as i32 - MARGIN_PX - box_w;
    let frame = Rectangle::new([(x0, 2), (x0 + box_w, band_h - 2)], BLACK.mix(0.5));
    band.draw(&frame).map_err(e)?;
    for (k, row) in rows.iter().enumerate() {
        let y = 3 + k as i32 * ROW_PX + ROW_PX / 2;
        let mut x = x0 + GAP_PX / 2;
        for &i in row {
            draw_glyph(&band, entries[i].glyph, (x, y))?;
            let text_y = y - font_px as i32 / 2 - 1;
            band.draw(&Text::new(
                entries[i].label.as_str(),
                (x + SAMPLE_PX + 4, text_y),
                font.clone(),
            ))
            .map_err(e)?;
            x += widths[i] + GAP_PX;
        }
    }
    let (bx, by) = band.get_base_pixel();
    layout.legends.push(Rect {
        x: bx + x0..bx + x0 + box_w + 1,
        y: by + 2..by + band_h - 1,
    });
    Ok(rest)
}

/// The entries' indices in rows no wider than `width` (each row one entry
/// at least).
fn pack(widths: &[i32], width: i32) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    for (i, _) in widths.iter().enumerate() {
        let row = rows
            .last_mut()
            .filter(|r| r.is_empty() || row_width(widths, r) + GAP_PX + widths[i] <= width);
        match row {
            Some(r) => r.push(i),
            None => rows.push(vec![i]),
        }
    }
    rows
}

/// The width of a row of entries, the gaps between them included.
fn row_width(widths: &[i32], row: &[usize]) -> i32 {
    row.iter().map(|&i| widths[i]).sum::<i32>() + GAP_PX * (row.len() as i32 - 1).max(0)
}

/// An entry's sample, its left end at `(x, y)` (y its middle).
fn draw_glyph<DB: DrawingBackend>(
    band: &DrawingArea<DB, Shift>,
    glyph: Glyph,
    (x, y): (i32, i32),
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let mid = (x + SAMPLE_PX / 2, y);
    match glyph {
        Glyph::Line(c, w) => band.draw(&PathElement::new(
            vec![(x, y), (x + SAMPLE_PX, y)],
            c.stroke_width(w),
        )),
        Glyph::Dot(c) => band.draw(&Circle::new(mid, 4, c.filled())),
        Glyph::Ring(c) => band.draw(&Circle::new(mid, 4, c.stroke_width(1))),
        Glyph::Bar(c) => band.draw(&Rectangle::new(
            [(x + 4, y - 6), (x + SAMPLE_PX - 4, y + 6)],
            c.filled(),
        )),
        Glyph::Cross(c) => band.draw(&Cross::new(mid, 5, c.stroke_width(2))),
    }
    .map_err(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_wrap_into_rows_that_fit() {
        let widths = [100, 100, 100, 250];
        // 100 + 14 + 100 = 214 fits 240; a third does not; 250 alone.
        assert_eq!(pack(&widths, 240), vec![vec![0, 1], vec![2], vec![3]]);
        assert_eq!(pack(&widths, 10_000), vec![vec![0, 1, 2, 3]]);
        assert_eq!(row_width(&widths, &[0, 1]), 214);
    }
}
