//! `gtt compare`'s overlays: several runs' surfaces and bank, as time
//! series and as histograms of the deflections (1° bins over ±30°, as a
//! fraction of samples).

use crate::plots::columns::Column::{Aileron, Bank, Elevator, Rudder};
use crate::plots::spec::{Bins, OverlaySpec, Size, StackSpec};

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
        x_label: "aligned t (s)",
    },
    histograms: StackSpec {
        stem: "compare_histograms",
        title: "deflection histograms (1 deg bins)",
        x_label: "deflection (deg)",
    },
    hist_y_prefix: "fraction, ",
    bins: Bins {
        low: -30.0,
        count: 60,
    },
    size: Size::Stacked {
        width: 1200,
        panel: 260,
        title: 60,
    },
};
