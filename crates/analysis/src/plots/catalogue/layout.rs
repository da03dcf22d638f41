//! What the figures of a run share: their x label and size.

use crate::plots::spec::Size;

/// The x label of a run's time series.
pub(super) const TIME: &str = "time (s)";

/// A run's time series: 1200 px wide, 260 px per panel.
pub(super) const TIME_SERIES: Size = Size::Stacked {
    width: 1200,
    panel: 260,
    title: 60,
};
