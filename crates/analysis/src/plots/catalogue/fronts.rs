//! `gtt tune`'s trade-off fronts, side by side.

use crate::plots::spec::Size;

/// 620 by 600 px per front.
pub(super) const SIZE: Size = Size::SideBySide {
    panel: 620,
    height: 600,
};
