//! The writers: a figure as PNG and SVG, each drawn in memory and written
//! whole under a temporary name that is renamed when complete
//! ([`gtt_sim::files::write_atomic`]), so that a reader never sees half a
//! figure and a link planted at the temporary name in a shared folder is
//! never written through (the drawing library would open it by name).

use std::path::{Path, PathBuf};

use image::ImageEncoder;
use plotters::prelude::*;

use super::error::PlotError;
use super::figure::{Figure, draw};
use super::geometry::Layout;

/// Renders `fig` as `stem`.png and `stem`.svg of `size` pixels.
pub(super) fn render(
    fig: &Figure,
    stem: &Path,
    size: (u32, u32),
) -> Result<Vec<PathBuf>, PlotError> {
    let png = stem.with_extension("png");
    write(&png, png_bytes(fig, size))?;
    let svg = stem.with_extension("svg");
    write(&svg, svg_text(fig, size).map(|(text, _)| text.into_bytes()))?;
    Ok(vec![png, svg])
}

/// `fig` drawn as SVG text, and where it put things.
pub(super) fn svg_text(fig: &Figure, size: (u32, u32)) -> Result<(String, Layout), String> {
    let mut text = String::new();
    let layout = draw(
        &SVGBackend::with_string(&mut text, size).into_drawing_area(),
        fig,
    )?;
    Ok((text, layout))
}

/// `fig` drawn as RGB pixels, row by row, and where it put things.
pub(super) fn pixels(fig: &Figure, (w, h): (u32, u32)) -> Result<(Vec<u8>, Layout), String> {
    let mut pixels = vec![0u8; w as usize * h as usize * 3];
    let layout = draw(
        &BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area(),
        fig,
    )?;
    Ok((pixels, layout))
}

/// `fig` drawn as the bytes of a PNG image.
fn png_bytes(fig: &Figure, (w, h): (u32, u32)) -> Result<Vec<u8>, String> {
    let (pixels, _) = pixels(fig, (w, h))?;
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(&pixels, w, h, image::ColorType::Rgb8)
        .map_err(|e| e.to_string())?;
    Ok(png)
}

/// Writes a drawn figure whole to `file`.
fn write(file: &Path, drawn: Result<Vec<u8>, String>) -> Result<(), PlotError> {
    let fail = |message: String| PlotError::Draw {
        file: file.to_owned(),
        message,
    };
    let bytes = drawn.map_err(fail)?;
    gtt_sim::files::write_atomic(file, &bytes).map_err(|e| fail(e.reason.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plots::font::ensure_font;
    use crate::plots::legs::LegSpan;
    use crate::plots::series::{Panel, Series};
    use crate::plots::stack::Stack;

    /// Drawn: a ψ̃ series that wraps twice is three polylines in the SVG,
    /// none of them crossing the panel; each odd leg is a shaded band.
    #[test]
    fn a_drawn_wrap_is_three_lines_and_legs_are_shaded() {
        ensure_font().unwrap();
        let color = RGBColor(1, 2, 3);
        let points: Vec<(f64, f64)> = (0..300)
            .map(|k| {
                let t = f64::from(k);
                let v = (t * 2.0 + 150.0 + 180.0).rem_euclid(360.0) - 180.0;
                (t, v)
            })
            .collect();
        let fig = Figure::Stack(Stack {
            title: "t".into(),
            x_label: "t (s)".into(),
            panels: vec![Panel::new(
                "psi~ (deg)",
                vec![Series {
                    wrap: Some(360.0),
                    ..Series::new("psi~".into(), color, points)
                }],
            )],
            legs: vec![
                LegSpan {
                    leg: 0,
                    start_s: 0.0,
                    end_s: 100.0,
                },
                LegSpan {
                    leg: 1,
                    start_s: 100.0,
                    end_s: 200.0,
                },
                LegSpan {
                    leg: 2,
                    start_s: 200.0,
                    end_s: 300.0,
                },
            ],
        });
        let dir = std::env::temp_dir().join(format!("gtt-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let files = render(&fig, &dir.join("wrap"), (800, 400)).unwrap();
        let svg = std::fs::read_to_string(&files[1]).unwrap();
        let lines = svg
            .matches("<polyline")
            .zip(svg.split("<polyline").skip(1))
            .filter(|(_, rest)| {
                rest.split('>')
                    .next()
                    .is_some_and(|tag| tag.contains("#010203"))
            })
            .count();
        // 300 s at 2 deg/s from 150 deg: wraps at t = 15 s and 195 s; the
        // legend's sample line is one more.
        assert_eq!(lines, 3 + 1, "{lines} polylines of the series");
        assert!(
            svg.contains("\nleg 1\n") && svg.contains("\nleg 2\n"),
            "leg labels"
        );
        // One shaded band, for the odd leg 1.
        assert_eq!(svg.matches("fill=\"#E1E1EB\"").count(), 1, "shaded bands");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
