//! What a panel of stacked panels holds: its labelled series.

use plotters::style::RGBColor;

/// One line (or set of points) of a panel.
pub(super) struct Series {
    pub(super) label: String,
    pub(super) color: RGBColor,
    pub(super) points: Vec<(f64, f64)>,
    /// Drawn as dots, not joined (on/off signals).
    pub(super) dots: bool,
    /// The period of a wrapped angle (360 for ψ̃ in (−180°, 180°]): the
    /// line is broken where it wraps instead of drawn across the panel.
    pub(super) wrap: Option<f64>,
}

impl Series {
    /// A plain line of `points`, drawn even if there are none.
    pub(super) fn new(label: String, color: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Self {
            label,
            color,
            points,
            dots: false,
            wrap: None,
        }
    }

    /// A line of `points`, or `None` where there are none to draw.
    pub(super) fn line(label: &str, color: RGBColor, points: Vec<(f64, f64)>) -> Option<Self> {
        (!points.is_empty()).then(|| Self::new(label.to_owned(), color, points))
    }
}

/// One of a figure's stacked panels: its y label and its series.
pub(super) struct Panel {
    pub(super) y_label: String,
    pub(super) series: Vec<Series>,
}

impl Panel {
    /// A panel of the series that have data; absent columns drop out.
    pub(super) fn of(y_label: &str, series: impl IntoIterator<Item = Option<Series>>) -> Self {
        Self {
            y_label: y_label.to_owned(),
            series: series.into_iter().flatten().collect(),
        }
    }
}
