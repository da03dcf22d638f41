//! With a camera: the target's pixel track in the image, coloured by leg,
//! and the fraction of frames with it in view per leg.

use crate::plots::spec::{FigureSpec, Kind, Needs, Size};

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig13_camera",
    title: "{scenario}: the target in the camera ({image_w}x{image_h} px, {hfov_deg} deg field of view)",
    needs: Needs::Camera,
    kind: Kind::Camera {
        image: ("column (px)", "row (px, down)"),
        bars: ("target leg", "fraction of frames in view"),
    },
    size: Size::Fixed(1500, 620),
};
