//! Fig. 10 of the seed: the cross-track error y₁ and the course error ψ̃
//! (broken where it wraps at ±180°), with the instant the run converged
//! and the convergence criterion's bounds; and y₁ again at ±50 m, where a
//! 300 m start leaves the tracking's detail flat.

use super::layout::{TIME, TIME_SERIES};
use crate::plots::colors::{BLUE, ORANGE};
use crate::plots::columns::Column::{PsiTilde, Y1};
use crate::plots::spec::{
    ErrorBound, FigureSpec, Kind, LineSpec as Line, Needs, PanelSpec as Panel, Rules, Style,
};

/// The close-up's half-range, m.
const CLOSE_UP_M: f64 = 50.0;

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig10_errors",
    title: "{scenario}: cross-track and course errors (cf. seed Fig. 10)",
    needs: Needs::Nothing,
    kind: Kind::Stack {
        x_label: TIME,
        panels: &[
            Panel::new("cross-track error y1 (m)", &[Line::new(Y1, "y1", BLUE)])
                .ruled(Rules::Convergence(ErrorBound::Y1)),
            Panel::new(
                "y1 within 50 m (m)",
                &[Line::new(Y1, "y1 (cut where beyond 50 m)", BLUE)],
            )
            .ruled(Rules::Convergence(ErrorBound::Y1))
            .close_up(-CLOSE_UP_M, CLOSE_UP_M),
            Panel::new(
                "course error psi~ (deg)",
                &[Line::new(PsiTilde, "psi~", ORANGE).drawn(Style::Wrapped(360.0))],
            )
            .ruled(Rules::Convergence(ErrorBound::PsiTilde)),
        ],
    },
    size: TIME_SERIES,
};
