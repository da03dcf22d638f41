//! With a camera: the geolocation error at the ground station, the slant
//! range, and the target in view (dots).

use super::layout::{TIME, TIME_SERIES};
use crate::plots::colors::{BLUE, ORANGE, RED};
use crate::plots::columns::Column::{CamInView, CamRange, GeoError};
use crate::plots::spec::{FigureSpec, Kind, LineSpec as Line, Needs, PanelSpec as Panel, Style};

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig14_geolocation",
    title: "{scenario}: the target located from the camera's pixels",
    needs: Needs::Camera,
    kind: Kind::Stack {
        x_label: TIME,
        panels: &[
            Panel::new(
                "geolocation error (m)",
                &[Line::new(GeoError, "at the ground station", BLUE)],
            ),
            Panel::new(
                "slant range (m)",
                &[Line::new(CamRange, "camera to target", ORANGE)],
            ),
            Panel::new(
                "in view: yes 1, no 0",
                &[Line::new(CamInView, "in view (1) / not (0)", RED).drawn(Style::Dots)],
            ),
        ],
    },
    size: TIME_SERIES,
};
