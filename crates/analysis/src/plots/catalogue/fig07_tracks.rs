//! Fig. 7 of the seed: the tracks of the UAV and the target, east to the
//! right and north up, and the circle about the target at six instants.

use crate::plots::spec::{FigureSpec, Kind, Needs, Size};

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig07_tracks",
    title: "{scenario}: tracks (cf. seed Fig. 7), circle R = {radius_m} m at six instants",
    needs: Needs::Nothing,
    kind: Kind::Tracks {
        x_label: "east (m)",
        y_label: "north (m)",
        instants: 6,
    },
    size: Size::Fixed(1100, 1000),
};
