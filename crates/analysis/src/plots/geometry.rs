//! Where a drawn figure put things, in the figure's pixels: each chart's
//! plot area, its axes and labels, each legend's box, the title, and every
//! data point drawn. The engine reports it so that tests can hold the
//! figures to their promises (nothing drawn outside a plot area, no point
//! under a legend) by looking at the pixels, as a reader does.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{Chart, Point};

/// A rectangle of pixels, half-open: x in `x`, y in `y`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Rect {
    pub(super) x: Range<i32>,
    pub(super) y: Range<i32>,
}

impl Rect {
    /// The rectangle a drawing area covers.
    pub(super) fn of<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> Self {
        let (x, y) = area.get_pixel_range();
        Self { x, y }
    }

    /// Whether the pixel `(x, y)` is inside.
    #[cfg(test)]
    pub(super) fn contains(&self, (x, y): (i32, i32)) -> bool {
        self.x.contains(&x) && self.y.contains(&y)
    }
}

/// Where a drawn figure put things.
#[derive(Debug, Default)]
pub(super) struct Layout {
    /// Each chart's plot area, where its data goes.
    pub(super) plots: Vec<Rect>,
    /// Each chart's whole area (plot, axes, tick labels, axis titles) and
    /// the figure's title: where text and axes go.
    pub(super) chrome: Vec<Rect>,
    /// Each legend's box.
    pub(super) legends: Vec<Rect>,
    /// Every data point drawn, in pixels.
    pub(super) points: Vec<(i32, i32)>,
}

impl Layout {
    /// Records `chart`'s plot area and the whole `area` it was built on.
    pub(super) fn chart<'a, DB: DrawingBackend + 'a>(
        &mut self,
        chart: &Chart<'a, DB>,
        area: &DrawingArea<DB, Shift>,
    ) {
        let (x, y) = chart.plotting_area().get_pixel_range();
        self.plots.push(Rect { x, y });
        self.chrome.push(Rect::of(area));
    }

    /// Records the data points `points` drawn on `chart`.
    pub(super) fn points<'a, DB: DrawingBackend + 'a>(
        &mut self,
        chart: &Chart<'a, DB>,
        points: impl IntoIterator<Item = Point>,
    ) {
        self.points
            .extend(points.into_iter().map(|p| chart.backend_coord(&p)));
    }

    /// Records the title band: `whole` less the `rest` below it.
    pub(super) fn title<DB: DrawingBackend>(
        &mut self,
        whole: &DrawingArea<DB, Shift>,
        rest: &DrawingArea<DB, Shift>,
    ) {
        let mut r = Rect::of(whole);
        r.y.end = rest.get_base_pixel().1;
        self.chrome.push(r);
    }
}
