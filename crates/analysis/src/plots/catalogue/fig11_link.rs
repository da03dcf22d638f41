//! Fig. 11 of the seed: the link's latency, and its losses as dots.

use super::layout::{TIME, TIME_SERIES};
use crate::plots::colors::{BLUE, RED};
use crate::plots::columns::Column::{Latency, LinkUp};
use crate::plots::spec::{FigureSpec, Kind, LineSpec as Line, Needs, PanelSpec as Panel, Style};

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig11_link",
    title: "{scenario}: link latency and losses (cf. seed Fig. 11)",
    needs: Needs::Nothing,
    kind: Kind::Stack {
        x_label: TIME,
        panels: &[
            Panel::new(
                "latency (s)",
                &[Line::new(Latency, "telemetry-to-command latency", BLUE)],
            ),
            Panel::new(
                "link: up 1, down 0",
                &[Line::new(LinkUp, "link up (1) / down (0)", RED).drawn(Style::Dots)],
            ),
        ],
    },
    size: TIME_SERIES,
};
