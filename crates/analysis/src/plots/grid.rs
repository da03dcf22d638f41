//! Maps over two swept fields (`gtt sweep merge`): small multiples of
//! heat maps, one panel per law, on one colour scale so that the panels
//! compare; and a map of categories (which law is best in each cell). Each
//! cell carries its own text (its value, or why it has none), so a reader
//! never has to match a colour to a scale to read a number, and a cell
//! without a value is drawn and labelled, never left blank.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::colors::GREY;
use super::geometry::Layout;

/// How a cell is filled.
#[derive(Debug, Clone, PartialEq)]
pub enum Fill {
    /// A value on the figure's colour scale.
    Value(f64),
    /// The `k`-th category's colour (a law).
    Category(usize),
    /// The `k`-th category's colour, faded: undecided (a tie).
    Faded(usize),
    /// No value: grey, hatched; its text says why.
    Missing,
}

/// One cell of a panel: its fill and its lines of text.
#[derive(Debug, Clone, PartialEq)]
pub struct GridCell {
    /// The fill.
    pub fill: Fill,
    /// Lines of text, centred in the cell.
    pub text: Vec<String>,
}

/// One panel: a title and its cells, `cells[y][x]` (y up the page).
#[derive(Debug, Clone, PartialEq)]
pub struct GridPanel {
    /// The panel's title (the law).
    pub title: String,
    /// The cells, row `y` (0 at the bottom) of column `x`.
    pub cells: Vec<Vec<GridCell>>,
}

/// What the colours mean.
#[derive(Debug, Clone, PartialEq)]
pub enum Scale {
    /// Values from `lo` to `hi` (logarithmic if `log`), under `label`.
    Values {
        /// The scale's bottom.
        lo: f64,
        /// Its top.
        hi: f64,
        /// Whether it is logarithmic.
        log: bool,
        /// What the values are.
        label: String,
    },
    /// Named categories, in their colours' order.
    Categories(Vec<String>),
}

/// A figure of panels over the same two axes.
#[derive(Debug, Clone, PartialEq)]
pub struct GridFigure {
    /// The title: its first line large, the lines after a newline
    /// smaller; each wrapped at spaces to the figure's width.
    pub title: String,
    /// The x axis's label and its columns' ticks.
    pub x: (String, Vec<String>),
    /// The y axis's label and its rows' ticks.
    pub y: (String, Vec<String>),
    /// The panels, laid out `columns` to a row.
    pub panels: Vec<GridPanel>,
    /// Panels to a row.
    pub columns: usize,
    /// Each panel's size in pixels.
    pub panel_px: (u32, u32),
    /// The colours' meaning, drawn beside the panels.
    pub scale: Scale,
}

/// Width of the strip beside the panels that explains the colours.
const KEY_W: u32 = 250;
/// Height of the figure's title when it takes two lines or fewer.
const TITLE_H: u32 = 64;
/// The pitch of the title's lines after the first.
const SUBTITLE_PITCH: u32 = 22;
/// The title's left margin, and the least left free at its right.
const TITLE_MARGIN: u32 = 12;

impl GridFigure {
    /// The figure's size in pixels.
    pub(super) fn pixels(&self) -> (u32, u32) {
        let cols = self.columns.clamp(1, self.panels.len().max(1)) as u32;
        let rows = self.panels.len().div_ceil(cols as usize).max(1) as u32;
        let width = self.panel_px.0 * cols + KEY_W;
        (
            width,
            self.panel_px.1 * rows + title_height(&self.title, width),
        )
    }
}

/// The title's lines as drawn on a figure `width` pixels wide, each with
/// its font size: every line of `title` wrapped at spaces so that none
/// runs past the right edge (a word wider than the figure keeps its own
/// line), where an unwrapped subtitle was cut off on a narrow map.
fn title_lines(title: &str, width: u32) -> Vec<(String, u32)> {
    let room = width.saturating_sub(2 * TITLE_MARGIN);
    let mut out = Vec::new();
    for (k, line) in title.lines().enumerate() {
        let size = if k == 0 { 20 } else { 15 };
        let font = ("sans-serif", size).into_font();
        let fits = |s: &str| font.box_size(s).map_or(true, |(w, _)| w <= room);
        let mut current = String::new();
        for word in line.split(' ') {
            let joined = if current.is_empty() {
                word.to_owned()
            } else {
                format!("{current} {word}")
            };
            if fits(&joined) || current.is_empty() {
                current = joined;
            } else {
                out.push((std::mem::replace(&mut current, word.to_owned()), size));
            }
        }
        out.push((current, size));
    }
    out
}

/// Where the title's line `k` sits below the figure's top edge.
fn title_line_y(k: usize) -> i32 {
    match k {
        0 => 8,
        k => 36 + (SUBTITLE_PITCH * (k as u32 - 1)) as i32,
    }
}

/// The title's height on a figure `width` pixels wide: [`TITLE_H`] for
/// two lines, one pitch more for each line after.
fn title_height(title: &str, width: u32) -> u32 {
    lines_height(title_lines(title, width).len())
}

/// The height of a title of `n` lines.
fn lines_height(n: usize) -> u32 {
    TITLE_H + SUBTITLE_PITCH * (n as u32).saturating_sub(2)
}

/// The categories' colours: matplotlib's "tab10", enough for ten laws.
const CATEGORIES: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];

fn category(k: usize) -> RGBColor {
    CATEGORIES[k % CATEGORIES.len()]
}

/// Viridis at five stops, interpolated: dark (low) to yellow (high), read
/// in grey too.
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let pos = t * 4.0;
    let i = (pos.floor() as usize).min(3);
    let f = pos - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Where `v` falls on `scale`, 0 to 1.
fn position(scale: &Scale, v: f64) -> f64 {
    match scale {
        Scale::Values { lo, hi, log, .. } => {
            let (a, b, x) = if *log {
                (lo.ln(), hi.ln(), v.max(*lo).ln())
            } else {
                (*lo, *hi, v)
            };
            if b > a { (x - a) / (b - a) } else { 0.5 }
        }
        Scale::Categories(_) => 0.0,
    }
}

/// A cell's colour.
fn fill_color(scale: &Scale, fill: &Fill) -> RGBColor {
    match fill {
        Fill::Value(v) => viridis(position(scale, *v)),
        Fill::Category(k) => category(*k),
        Fill::Faded(k) => {
            let RGBColor(r, g, b) = category(*k);
            let fade = |c: u8| ((u16::from(c) + 3 * 255) / 4) as u8;
            RGBColor(fade(r), fade(g), fade(b))
        }
        Fill::Missing => RGBColor(225, 225, 225),
    }
}

/// Black or white, whichever reads on `c`.
fn ink(c: RGBColor) -> RGBColor {
    let RGBColor(r, g, b) = c;
    let luma = 0.299 * f64::from(r) + 0.587 * f64::from(g) + 0.114 * f64::from(b);
    if luma > 140.0 { BLACK } else { WHITE }
}

/// Draws `fig` on `root`: the title, the panels, the key at the right.
pub(super) fn draw_grid<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &GridFigure,
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let (width, _) = root.dim_in_pixel();
    let lines = title_lines(&fig.title, width);
    let (title, rest) = root.split_vertically(lines_height(lines.len()));
    for (k, (line, size)) in lines.into_iter().enumerate() {
        title
            .draw(&Text::new(
                line,
                (TITLE_MARGIN as i32, title_line_y(k)),
                ("sans-serif", size).into_font(),
            ))
            .map_err(e)?;
    }
    layout.title(root, &rest);
    let (w, _) = rest.dim_in_pixel();
    let (panels, key) = rest.split_horizontally(w.saturating_sub(KEY_W));
    let cols = fig.columns.clamp(1, fig.panels.len().max(1));
    let rows = fig.panels.len().div_ceil(cols).max(1);
    let areas = panels.split_evenly((rows, cols));
    for (area, panel) in areas.iter().zip(&fig.panels) {
        draw_panel(area, fig, panel, layout)?;
    }
    draw_key(&key, &fig.scale).map_err(e)
}

/// One panel: its cells as coloured boxes with their text, the axes'
/// ticks at the cells' centres.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &GridFigure,
    p: &GridPanel,
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let (nx, ny) = (fig.x.1.len().max(1), fig.y.1.len().max(1));
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(if fig.y.1.iter().any(|t| t.len() > 6) {
            100
        } else {
            58
        })
        .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
        .map_err(e)?;
    let tick = |ticks: &[String], v: f64| {
        let i = (v - 0.5).round();
        if (v - 0.5 - i).abs() < 1e-6 && i >= 0.0 {
            ticks.get(i as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(2 * nx + 1)
        .y_labels(2 * ny + 1)
        .x_label_formatter(&|v| tick(&fig.x.1, *v))
        .y_label_formatter(&|v| tick(&fig.y.1, *v))
        .x_desc(fig.x.0.as_str())
        .y_desc(fig.y.0.as_str())
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    layout.chart(&chart, area);
    let (px, _) = chart.plotting_area().dim_in_pixel();
    let font = if f64::from(px) / (nx as f64) < 60.0 {
        11
    } else {
        13
    };
    for (yi, row) in p.cells.iter().enumerate() {
        for (xi, c) in row.iter().enumerate() {
            let (x0, y0) = (xi as f64, yi as f64);
            let color = fill_color(&fig.scale, &c.fill);
            chart
                .draw_series([Rectangle::new(
                    [(x0, y0), (x0 + 1.0, y0 + 1.0)],
                    color.filled(),
                )])
                .map_err(e)?;
            if c.fill == Fill::Missing {
                draw_hatch(&mut chart, x0, y0).map_err(e)?;
            }
            let text_color = ink(color);
            let style = TextStyle::from(("sans-serif", font).into_font())
                .color(&text_color)
                .pos(Pos::new(HPos::Center, VPos::Center));
            let n = c.text.len() as f64;
            let line = f64::from(font) + 2.0;
            let lines = c.text.iter().enumerate().map(|(k, s)| {
                let dy = ((k as f64 - (n - 1.0) / 2.0) * line) as i32;
                EmptyElement::at((x0 + 0.5, y0 + 0.5))
                    + Text::new(s.clone(), (0, dy), style.clone())
            });
            chart.draw_series(lines).map_err(e)?;
        }
    }
    Ok(())
}

/// Diagonal grey strokes over a missing cell.
fn draw_hatch<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    x0: f64,
    y0: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let strokes = (1..4).map(|k| {
        let t = f64::from(k) / 4.0;
        PathElement::new(vec![(x0, y0 + t), (x0 + t, y0)], GREY.stroke_width(1))
    });
    chart.draw_series(strokes)?;
    Ok(())
}

/// The key: a colour bar with its ends and middle, or the categories'
/// swatches with their names.
fn draw_key<DB: DrawingBackend>(
    key: &DrawingArea<DB, Shift>,
    scale: &Scale,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font = ("sans-serif", 13).into_font();
    match scale {
        Scale::Values { lo, hi, log, label } => {
            key.draw(&Text::new(label.clone(), (12, 20), font.clone()))?;
            let (top, bottom) = (50, 350);
            for y in top..bottom {
                let t = f64::from(bottom - y) / f64::from(bottom - top);
                key.draw(&Rectangle::new([(16, y), (46, y + 1)], viridis(t).filled()))?;
            }
            let at = |t: f64| {
                if *log {
                    (lo.ln() + t * (hi.ln() - lo.ln())).exp()
                } else {
                    lo + t * (hi - lo)
                }
            };
            for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
                let y = bottom - (t * f64::from(bottom - top)) as i32;
                key.draw(&Text::new(short(at(t)), (54, y - 7), font.clone()))?;
            }
            if *log {
                key.draw(&Text::new("(log scale)", (12, bottom + 14), font))?;
            }
        }
        Scale::Categories(names) => {
            // A name's lines (a law and its options) under one swatch.
            let mut y = 20;
            for (k, name) in names.iter().enumerate() {
                key.draw(&Rectangle::new(
                    [(12, y), (32, y + 18)],
                    category(k).filled(),
                ))?;
                for line in name.lines() {
                    key.draw(&Text::new(line.to_owned(), (40, y + 2), font.clone()))?;
                    y += 17;
                }
                y += 9;
            }
            let y = y + 10;
            key.draw(&Rectangle::new(
                [(12, y), (32, y + 18)],
                fill_color(scale, &Fill::Faded(0)).filled(),
            ))?;
            key.draw(&Text::new("faded: a tie", (40, y + 2), font.clone()))?;
            let y = y + 26;
            key.draw(&Rectangle::new(
                [(12, y), (32, y + 18)],
                fill_color(scale, &Fill::Missing).filled(),
            ))?;
            key.draw(&Text::new("no law flew it", (40, y + 2), font))?;
        }
    }
    Ok(())
}

/// A number in three significant digits or so, for cells and keys.
pub fn short(v: f64) -> String {
    let a = v.abs();
    let s = if !v.is_finite() {
        "-".into()
    } else if a >= 100.0 || a == 0.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else if a >= 0.1 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    };
    // A value that rounds to zero reads without a sign: -0.000 says
    // nothing a reader can use.
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_runs_dark_to_light_and_ink_reads_on_it() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(ink(viridis(0.0)), WHITE);
        assert_eq!(ink(viridis(1.0)), BLACK);
    }

    /// A value that rounds to zero has no sign; others keep theirs.
    #[test]
    fn short_numbers_drop_a_sign_that_rounds_away() {
        assert_eq!(short(-1e-17), "0.000");
        assert_eq!(short(-0.5), "-0.50");
        assert_eq!(short(-37.72), "-37.7");
        assert_eq!(short(1234.4), "1234");
    }

    /// A subtitle wider than a narrow figure is wrapped at its spaces,
    /// every line within the width, and the title grows to hold them; a
    /// title that fits keeps its two lines and its height.
    #[test]
    fn a_title_wider_than_the_figure_wraps_within_it() {
        super::super::font::ensure_font().expect("the embedded font");
        let words = "faded: a tie (it holds 0, or differs by rounding); x N: N laws could not fly some runs";
        let title = format!("the best law\nover seed paired; {words}");
        let narrow = title_lines(&title, 420);
        assert!(narrow.len() > 2, "{narrow:?}");
        for (line, size) in &narrow {
            let (w, _) = ("sans-serif", *size).into_font().box_size(line).unwrap();
            assert!(w + 2 * TITLE_MARGIN <= 420, "{line:?} is {w} px wide");
        }
        let joined: Vec<&str> = narrow.iter().skip(1).map(|(l, _)| l.as_str()).collect();
        assert_eq!(joined.join(" "), format!("over seed paired; {words}"));
        assert!(title_height(&title, 420) > TITLE_H);
        assert_eq!(title_lines(&title, 4000).len(), 2);
        assert_eq!(title_height(&title, 4000), TITLE_H);
    }

    #[test]
    fn a_log_scale_places_the_geometric_middle_halfway() {
        let s = Scale::Values {
            lo: 1.0,
            hi: 100.0,
            log: true,
            label: String::new(),
        };
        assert!((position(&s, 10.0) - 0.5).abs() < 1e-12);
    }
}
