//! `gtt compare`'s overlays: several runs' surfaces and bank, as time
//! series and as histograms of the deflections (about 60 bins of a round
//! width over the runs' range, as a fraction of samples).

use crate::plots::columns::Column::{Aileron, Bank, Elevator, Rudder};
use crate::plots::spec::{OverlaySpec, Size, StackSpec};

pub(super) const SPEC: OverlaySpec = OverlaySpec {
    channels: &[
        ("aileron (deg)", Aileron),
        ("elevator (deg)", Elevator),
        ("rudder (deg)", Rudder),
        ("bank (deg)", Bank),
    ],
    timeseries: StackSpec {
        stem: "compare_timeseries",
        title: "surfaces and bank, runs overlaid",
        x_label: "time, aligned (s)",
    },
    histograms: StackSpec {
        stem: "compare_histograms",
        title: "deflection histograms (bins fitted to the runs' range)",
        x_label: "deflection or bank (deg)",
    },
    hist_y_prefix: "share of samples, ",
    bins: 60,
    size: Size::Stacked {
        width: 1200,
        panel: 260,
        title: 60,
    },
};
