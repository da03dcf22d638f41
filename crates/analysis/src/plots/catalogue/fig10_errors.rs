//! Fig. 10 of the seed: the cross-track error y₁ and the course error ψ̃
//! (broken where it wraps at ±180°).

use super::layout::{TIME, TIME_SERIES};
use crate::plots::colors::{BLUE, ORANGE};
use crate::plots::columns::Column::{PsiTilde, Y1};
use crate::plots::spec::{FigureSpec, Kind, LineSpec as Line, Needs, PanelSpec as Panel, Style};

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig10_errors",
    title: "{scenario}: cross-track and course errors (cf. seed Fig. 10)",
    needs: Needs::Nothing,
    kind: Kind::Stack {
        x_label: TIME,
        panels: &[
            Panel {
                y_label: "y1 (m)",
                lines: &[Line::new(Y1, "y1", BLUE)],
            },
            Panel {
                y_label: "psi~ (deg)",
                lines: &[Line::new(PsiTilde, "psi~", ORANGE).drawn(Style::Wrapped(360.0))],
            },
        ],
    },
    size: TIME_SERIES,
};
