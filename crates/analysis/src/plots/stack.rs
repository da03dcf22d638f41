//! A figure of stacked panels sharing an x label: the run's time series,
//! the overlays of `gtt compare`, the sweep and history figures.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::geometry::Layout;
use super::legs::LegSpan;
use super::panel::draw_panel;
use super::series::Panel;

/// Stacked panels under a title.
pub(super) struct Stack {
    pub(super) title: String,
    pub(super) x_label: String,
    pub(super) panels: Vec<Panel>,
    /// Target legs to shade and label (time-series figures of a run).
    pub(super) legs: Vec<LegSpan>,
}

/// Draws `stack` on `root`, the panels one above the other; the legs are
/// labelled in the top panel only.
pub(super) fn draw_stack<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    stack: &Stack,
    layout: &mut Layout,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let rest = root.titled(&stack.title, ("sans-serif", 22)).map_err(e)?;
    layout.title(root, &rest);
    let root = rest;
    let areas = root.split_evenly((stack.panels.len().max(1), 1));
    for (k, (area, panel)) in areas.iter().zip(&stack.panels).enumerate() {
        draw_panel(area, panel, &stack.x_label, &stack.legs, k == 0, layout)?;
    }
    Ok(())
}
