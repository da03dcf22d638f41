//! The target's legs on time-series panels: every other leg shaded, each
//! labelled in the top panel, under the data.

use gtt_sim::records::summary::Summary;
use plotters::prelude::*;

use super::axes::{Chart, Ranges};

/// A target leg's time span, for the shading of time-series figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LegSpan {
    pub(super) leg: usize,
    pub(super) start_s: f64,
    pub(super) end_s: f64,
}

/// The legs of a run, from its summary.
pub(super) fn spans(summary: &Summary) -> Vec<LegSpan> {
    summary
        .legs
        .iter()
        .map(|l| LegSpan {
            leg: l.leg,
            start_s: l.start_s,
            end_s: l.end_s,
        })
        .collect()
}

/// Shades every odd leg of a chart whose x is time, and labels each leg
/// if `label`; nothing for a run of one leg.
pub(super) fn shade<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    legs: &[LegSpan],
    ((x0, x1), (y0, y1)): Ranges,
    label: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    if legs.len() <= 1 {
        return Ok(());
    }
    let shade = RGBColor(225, 225, 235).mix(0.6).filled();
    chart
        .draw_series(
            legs.iter()
                .filter(|l| l.leg % 2 == 1)
                .map(|l| Rectangle::new([(l.start_s.max(x0), y0), (l.end_s.min(x1), y1)], shade)),
        )
        .map_err(e)?;
    if label {
        let font = ("sans-serif", 13).into_font().color(&RGBColor(90, 90, 110));
        chart
            .draw_series(legs.iter().filter(|l| l.start_s < x1).map(|l| {
                Text::new(
                    format!("leg {}", l.leg),
                    (l.start_s.max(x0) + 0.005 * (x1 - x0), y1 - 0.02 * (y1 - y0)),
                    font.clone(),
                )
            }))
            .map_err(e)?;
    }
    Ok(())
}
