//! Stacked (x, y) panels a caller fills: `gtt sweep merge`'s metrics
//! against a parameter, `gtt fidelity`'s history of a case.

use crate::plots::spec::Size;

/// 1200 px wide, 230 px per panel.
pub(super) const SIZE: Size = Size::Stacked {
    width: 1200,
    panel: 230,
    title: 60,
};
