//! Fig. 9 of the seed: the target's speed and the wind's, truth and
//! estimate.

use super::layout::{TIME, TIME_SERIES};
use crate::plots::colors::{BLUE, ORANGE};
use crate::plots::columns::Column::{TargetEstSpeed, TargetSpeed, Wind, WindEst};
use crate::plots::spec::{FigureSpec, Kind, LineSpec as Line, Needs, PanelSpec as Panel};

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig09_target_wind",
    title: "{scenario}: target speed and wind (cf. seed Fig. 9)",
    needs: Needs::Nothing,
    kind: Kind::Stack {
        x_label: TIME,
        panels: &[
            Panel::new(
                "target speed (m/s)",
                &[
                    Line::new(TargetSpeed, "truth", BLUE),
                    Line::new(TargetEstSpeed, "estimate", ORANGE),
                ],
            ),
            Panel::new(
                "wind speed (m/s)",
                &[
                    Line::new(Wind, "truth", BLUE),
                    Line::new(WindEst, "onboard estimate", ORANGE),
                ],
            ),
        ],
    },
    size: TIME_SERIES,
};
