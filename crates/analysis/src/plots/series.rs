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
    /// Opacity, 0–1: below 1 where lines of several runs overlap, so the
    /// one drawn last does not hide the others.
    pub(super) opacity: f64,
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
            opacity: 1.0,
        }
    }

    /// A line of `points`, or `None` where there are none to draw.
    pub(super) fn line(label: &str, color: RGBColor, points: Vec<(f64, f64)>) -> Option<Self> {
        (!points.is_empty()).then(|| Self::new(label.to_owned(), color, points))
    }
}

/// A reference line across a panel, in the legend by its label: a limit
/// (horizontal, at a y value) or an instant (vertical, at a time).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Rule {
    pub(super) label: String,
    pub(super) color: RGBColor,
    /// Where it is drawn: each y (horizontal) or each x (vertical).
    pub(super) at: Vec<f64>,
    pub(super) vertical: bool,
}

/// One of a figure's stacked panels: its y label, its series, its
/// reference lines, and its y range where the data's own would not do.
pub(super) struct Panel {
    pub(super) y_label: String,
    pub(super) series: Vec<Series>,
    pub(super) rules: Vec<Rule>,
    /// A fixed y range (a close-up): the lines are cut where they leave
    /// it. `None`: the data's range, the rules included.
    pub(super) y_range: Option<(f64, f64)>,
    /// The y range starts at 0 whatever the data (fractions, counts).
    pub(super) from_zero: bool,
}

impl Panel {
    /// A panel of `series`, on the data's range, without rules.
    pub(super) fn new(y_label: impl Into<String>, series: Vec<Series>) -> Self {
        Self {
            y_label: y_label.into(),
            series,
            rules: Vec::new(),
            y_range: None,
            from_zero: false,
        }
    }

    /// A panel of the series that have data; absent columns drop out.
    pub(super) fn of(y_label: &str, series: impl IntoIterator<Item = Option<Series>>) -> Self {
        Self::new(y_label, series.into_iter().flatten().collect())
    }
}
