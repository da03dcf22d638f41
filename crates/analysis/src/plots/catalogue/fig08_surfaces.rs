//! Fig. 8 of the seed: the control surfaces, for a plant that has them
//! (not the kinematic one), drawn from every plant step (the run's
//! `surfaces.csv`, the steps the summary's figures are measured on), with
//! each surface's travel limit and the end of its linear range.

use super::layout::{TIME, TIME_SERIES};
use crate::plots::colors::{BLUE, GREEN, ORANGE};
use crate::plots::columns::Column::{Aileron, Elevator, Rudder};
use crate::plots::spec::{FigureSpec, Kind, LineSpec as Line, Needs, PanelSpec as Panel, Rules};
use gtt_sim::records::surfaces::SurfaceChannel;

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig08_surfaces",
    title: "{scenario}: control surfaces (cf. seed Fig. 8)",
    needs: Needs::Column(Aileron),
    kind: Kind::Stack {
        x_label: TIME,
        panels: &[
            Panel::new("aileron (deg)", &[Line::new(Aileron, "aileron", BLUE)])
                .ruled(Rules::SurfaceLimits(SurfaceChannel::Aileron)),
            Panel::new("elevator (deg)", &[Line::new(Elevator, "elevator", ORANGE)])
                .ruled(Rules::SurfaceLimits(SurfaceChannel::Elevator)),
            Panel::new("rudder (deg)", &[Line::new(Rudder, "rudder", GREEN)])
                .ruled(Rules::SurfaceLimits(SurfaceChannel::Rudder)),
        ],
    },
    size: TIME_SERIES,
};
