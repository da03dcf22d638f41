//! The figures' colours: matplotlib's first "tab10" colours, and the
//! palette that tells runs, groups and legs apart.

use plotters::style::RGBColor;

/// Blue, the first line of a panel.
pub(super) const BLUE: RGBColor = RGBColor(31, 119, 180);
/// Orange, the second line (a reference, an estimate).
pub(super) const ORANGE: RGBColor = RGBColor(255, 127, 14);
/// Green, the third line.
pub(super) const GREEN: RGBColor = RGBColor(44, 160, 44);
/// Red: the target, and on/off dots.
pub(super) const RED: RGBColor = RGBColor(214, 39, 40);
/// Purple: a reference line (a linear range's end, a convergence bound).
pub(super) const PURPLE: RGBColor = RGBColor(148, 103, 189);
/// Grey: what is context, not data (the circles, broken constraints).
pub(super) const GREY: RGBColor = RGBColor(150, 150, 150);

/// The colours of lines told apart by their index (runs, groups, legs):
/// the k-th is `PALETTE[k % PALETTE.len()]`.
pub(super) const PALETTE: [RGBColor; 6] = [BLUE, ORANGE, GREEN, RED, PURPLE, RGBColor(140, 86, 75)];

/// The colour of the `k`-th of several lines.
pub(super) fn nth(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}
