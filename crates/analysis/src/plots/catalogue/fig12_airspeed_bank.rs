//! Fig. 12 of the seed: airspeed and bank, reference and actual.

use super::layout::{TIME, TIME_SERIES};
use crate::plots::colors::{BLUE, GREEN, ORANGE};
use crate::plots::columns::Column::{Airspeed, AirspeedCmd, AirspeedTas, Bank, BankCmd};
use crate::plots::spec::{FigureSpec, Kind, LineSpec as Line, Needs, PanelSpec as Panel};

pub(super) const SPEC: FigureSpec = FigureSpec {
    stem: "fig12_airspeed_bank",
    title: "{scenario}: airspeed and bank, reference and actual (cf. seed Fig. 12)",
    needs: Needs::Nothing,
    kind: Kind::Stack {
        x_label: TIME,
        panels: &[
            Panel::new(
                "airspeed (m/s)",
                &[
                    Line::new(AirspeedCmd, "reference (calibrated)", ORANGE),
                    Line::new(Airspeed, "calibrated", BLUE),
                    Line::new(AirspeedTas, "true", GREEN),
                ],
            ),
            Panel::new(
                "bank (deg)",
                &[
                    Line::new(BankCmd, "reference", ORANGE),
                    Line::new(Bank, "actual", BLUE),
                ],
            ),
        ],
    },
    size: TIME_SERIES,
};
