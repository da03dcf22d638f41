//! Fig. 8 of the seed: the control surfaces, for a plant that has them
//! (not the kinematic one).

use super::layout::{TIME, TIME_SERIES};
use crate::plots::colors::{BLUE, GREEN, ORANGE};
use crate::plots::columns::Column::{Aileron, Elevator, Rudder};
use crate::plots::spec::{FigureSpec, Kind, LineSpec as Line, Needs, PanelSpec as Panel};

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig08_surfaces",
    title: "{scenario}: control surfaces (cf. seed Fig. 8)",
    needs: Needs::Column(Aileron),
    kind: Kind::Stack {
        x_label: TIME,
        panels: &[
            Panel {
                y_label: "aileron (deg)",
                lines: &[Line::new(Aileron, "aileron (deg)", BLUE)],
            },
            Panel {
                y_label: "elevator (deg)",
                lines: &[Line::new(Elevator, "elevator (deg)", ORANGE)],
            },
            Panel {
                y_label: "rudder (deg)",
                lines: &[Line::new(Rudder, "rudder (deg)", GREEN)],
            },
        ],
    },
    size: TIME_SERIES,
};
