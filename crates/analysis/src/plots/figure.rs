//! The kinds of figure the engine draws, and the drawing of any of them on
//! a white page.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::camera::{CameraFigure, draw_camera};
use super::front::{Fronts, draw_fronts};
use super::geometry::Layout;
use super::grid::{GridFigure, draw_grid};
use super::stack::{Stack, draw_stack};
use super::tracks::{Tracks, draw_tracks};

/// A figure, ready to draw.
pub(super) enum Figure {
    /// Stacked panels: time series, overlays, histograms, sweep lines.
    Stack(Stack),
    /// Tracks on the plane.
    Tracks(Tracks),
    /// Trade-off fronts, side by side.
    Fronts(Fronts),
    /// The camera's image with the target's pixel track, and the in-view
    /// fraction per leg.
    Camera(CameraFigure),
    /// Maps over two swept fields, a panel per law.
    Grid(GridFigure),
}

impl Figure {
    /// How many panels the figure lays out (a figure's size may grow
    /// with them).
    pub(super) fn panels(&self) -> usize {
        match self {
            Self::Stack(s) => s.panels.len(),
            Self::Fronts(f) => f.panels.len(),
            Self::Grid(g) => g.panels.len(),
            Self::Tracks(_) | Self::Camera(_) => 1,
        }
    }
}

/// Draws `fig` on `root`, a white page; returns where it put things.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<Layout, String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    root.fill(&WHITE).map_err(e)?;
    let mut layout = Layout::default();
    let l = &mut layout;
    match fig {
        Figure::Stack(s) => draw_stack(root, s, l)?,
        Figure::Tracks(t) => draw_tracks(root, t, l)?,
        Figure::Fronts(f) => draw_fronts(root, f, l)?,
        Figure::Camera(c) => draw_camera(root, c, l)?,
        Figure::Grid(g) => draw_grid(root, g, l)?,
    }
    root.present().map_err(e)?;
    Ok(layout)
}
