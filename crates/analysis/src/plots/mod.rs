//! The seed's figures from a run log, and the other figures of gtt, as
//! PNG and SVG:
//!
//! | file | the seed's | shows |
//! |---|---|---|
//! | `fig07_tracks` | Fig. 7 | north–east tracks of UAV and target, the circle at six instants |
//! | `fig08_surfaces` | Fig. 8 | aileron, elevator, rudder |
//! | `fig09_target_wind` | Fig. 9 | target speed and wind speed, truth and estimate |
//! | `fig10_errors` | Fig. 10 | y₁ and ψ̃ |
//! | `fig11_link` | Fig. 11 | link latency and losses |
//! | `fig12_airspeed_bank` | Fig. 12 | airspeed and bank, reference and actual |
//! | `fig13_camera` | — | with a camera: the target's pixel track in the image, coloured by leg, and the fraction of frames with it in view per leg |
//! | `fig14_geolocation` | — | with a camera: the geolocation error at the ground station, slant range, and the target in view |
//! | `compare_timeseries`, `compare_histograms` | — | `gtt compare`: several runs' surfaces and bank overlaid |
//!
//! and the figures whose data the caller gives: stacked (x, y) panels
//! ([`write_xy`]: sweeps, fidelity history) and trade-off fronts
//! ([`write_fronts`]: `gtt tune`) and maps over two swept fields
//! ([`write_grid`]: `gtt sweep merge`'s heat maps and best-law map).
//!
//! Built as an engine and a catalogue. The catalogue (`catalogue/`) holds
//! each figure as a specification, data: which log columns, axes, labels,
//! units, colours, legend style, size (`spec.rs`). The engine draws any
//! of them: stacked panels (`stack.rs`, `panel.rs`) with their series
//! (`series.rs`, wrapped angles in `wrap.rs`), the target's legs shaded
//! (`legs.rs`) and legends placed where the data is not (`legend.rs`), on
//! padded axes (`axes.rs`); tracks (`tracks.rs`), the camera's image
//! (`camera.rs`), trade-off fronts (`front.rs`). A run's data is read in
//! one decimating pass (`run_data.rs`, columns in `columns.rs`); the
//! text's font is built in (`font.rs`); each figure is written as PNG and
//! SVG, atomically (`writer.rs`).

mod axes;
mod build;
mod camera;
mod catalogue;
mod colors;
mod columns;
mod error;
mod figure;
mod font;
mod front;
mod geometry;
mod grid;
mod joins;
mod legend;
mod legs;
mod overlay;
mod panel;
#[cfg(test)]
mod picture_tests;
mod run_data;
mod series;
mod spec;
mod stack;
mod title;
mod tracks;
mod wrap;
mod writer;

use std::path::{Path, PathBuf};

use gtt_sim::records::summary::Summary;

pub use error::PlotError;
pub use font::{FontSource, font_source};
pub use front::FrontPanel;
pub use grid::{Fill, GridCell, GridFigure, GridPanel, Scale, short};
pub use run_data::MAX_TRACK_POINTS;

use colors::nth;
use figure::Figure;
use font::ensure_font;
use front::Fronts;
use run_data::RunData;
use series::{Panel, Series};
use stack::Stack;
use writer::render;

use crate::runlog::RunLog;

/// Draws every figure of the run whose log is `log` and summary `summary`
/// into `dir` as PNG and SVG; returns the files written. The log is
/// streamed and decimated ([`crate::decimate`]): memory and file sizes do
/// not grow with the flight's length. Figures without data (surfaces on a
/// kinematic plant) are left out.
pub fn write_all(log: &Path, summary: &Summary, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let data = RunData::read(log, summary)?;
    let legs = legs::spans(summary);
    let mut written = Vec::new();
    for spec in &catalogue::RUN_FIGURES {
        if let Some(fig) = build::figure(spec, &data, summary, &legs) {
            let size = spec.size.pixels(fig.panels());
            written.extend(render(&fig, &dir.join(spec.stem), size)?);
        }
    }
    Ok(written)
}

/// Overlays of several runs' surfaces and bank (time series, the first
/// run's legs shaded, and histograms of the deflections), as
/// `compare_timeseries` and `compare_histograms` in PNG and SVG. `shift`
/// aligns each run's time.
pub fn write_overlays(
    runs: &[(&str, &RunLog, f64)],
    dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let spec = &catalogue::OVERLAYS;
    let (time_panels, hist_panels) = overlay::overlay_panels(runs, spec);
    let legs = runs
        .first()
        .map(|(_, log, shift)| overlay::log_legs(log, *shift))
        .unwrap_or_default();
    let mut written = Vec::new();
    for (s, panels, legs) in [
        (&spec.timeseries, time_panels, legs),
        (&spec.histograms, hist_panels, Vec::new()),
    ] {
        let fig = stack(s.title.into(), s.x_label.into(), panels, legs);
        let size = spec.size.pixels(fig.panels());
        written.extend(render(&fig, &dir.join(s.stem), size)?);
    }
    Ok(written)
}

/// Stacked `panels` under `title`, `legs` shaded.
fn stack(title: String, x_label: String, panels: Vec<Panel>, legs: Vec<legs::LegSpan>) -> Figure {
    Figure::Stack(Stack {
        title,
        x_label,
        panels,
        legs,
    })
}

/// One panel of [`write_xy`]: its y label and its labelled (x, y) lines.
pub type XyPanel = (String, Vec<(String, Vec<(f64, f64)>)>);

/// A figure of stacked panels of (x, y) lines, one line per labelled
/// group, as `stem`.png and `stem`.svg (sweep plots).
pub fn write_xy(
    stem: &Path,
    title: &str,
    x_label: &str,
    panels: Vec<XyPanel>,
) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let panels: Vec<Panel> = panels
        .into_iter()
        .map(|(y_label, groups)| {
            let series = groups
                .into_iter()
                .enumerate()
                .map(|(k, (label, points))| Series::new(label, nth(k), points))
                .collect();
            Panel::new(y_label, series)
        })
        .collect();
    let fig = stack(title.to_owned(), x_label.to_owned(), panels, Vec::new());
    render(&fig, stem, catalogue::XY.pixels(fig.panels()))
}

/// Trade-off fronts side by side (`gtt tune`), as `stem`.png and
/// `stem`.svg.
pub fn write_fronts(
    stem: &Path,
    title: &str,
    panels: Vec<FrontPanel>,
) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let fig = Figure::Fronts(Fronts {
        title: title.to_owned(),
        panels,
    });
    render(&fig, stem, catalogue::FRONTS.pixels(fig.panels()))
}

/// Maps over two swept fields, a panel per law (`gtt sweep merge`), as
/// `stem`.png and `stem`.svg.
pub fn write_grid(stem: &Path, fig: GridFigure) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let size = fig.pixels();
    render(&Figure::Grid(fig), stem, size)
}
