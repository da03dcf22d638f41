//! The catalogue: every figure, each a specification (which log columns,
//! axes, labels, units, colours, size) that the engine draws.
//!
//! A new figure of a run is one file here holding its [`FigureSpec`], say
//! `fig15_altitude.rs`:
//!
//! ```text
//! pub(super) const SPEC: FigureSpec = FigureSpec {
//!     stem: "fig15_altitude",
//!     title: "{scenario}: altitude",
//!     needs: Needs::Nothing,
//!     kind: Kind::Stack {
//!         x_label: TIME,
//!         panels: &[Panel { y_label: "altitude (m)", lines: &[Line::new(Altitude, "altitude", BLUE)] }],
//!     },
//!     size: TIME_SERIES,
//! };
//! ```
//!
//! and one line in [`RUN_FIGURES`]; a quantity the log has but no figure
//! drew yet is one more `Column` (`columns.rs`), read off a log row.

mod compare;
mod fig07_tracks;
mod fig08_surfaces;
mod fig09_target_wind;
mod fig10_errors;
mod fig11_link;
mod fig12_airspeed_bank;
mod fig13_camera;
mod fig14_geolocation;
mod fronts;
mod layout;
mod xy;

use super::spec::{FigureSpec, OverlaySpec, Size};

/// A run's figures, in the order they are drawn and listed.
pub(super) const RUN_FIGURES: [FigureSpec; 8] = [
    fig07_tracks::SPEC,
    fig08_surfaces::SPEC,
    fig09_target_wind::SPEC,
    fig10_errors::SPEC,
    fig11_link::SPEC,
    fig12_airspeed_bank::SPEC,
    fig13_camera::SPEC,
    fig14_geolocation::SPEC,
];

/// The overlays of several runs.
pub(super) const OVERLAYS: OverlaySpec = compare::SPEC;

/// The size of caller-filled (x, y) panels.
pub(super) const XY: Size = xy::SIZE;

/// The size of trade-off fronts.
pub(super) const FRONTS: Size = fronts::SIZE;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plots::title::fill;

    #[test]
    fn every_figure_has_its_own_file_and_a_title_with_known_keys() {
        let s = gtt_sim::records::summary::Summary::example();
        assert!(s.camera.is_some(), "the example has a camera");
        let mut stems: Vec<&str> = RUN_FIGURES.iter().map(|f| f.stem).collect();
        stems.extend([OVERLAYS.timeseries.stem, OVERLAYS.histograms.stem]);
        for f in &RUN_FIGURES {
            let title = fill(f.title, &s);
            assert!(!title.contains('{'), "{}: {title}", f.stem);
        }
        let n = stems.len();
        stems.sort_unstable();
        stems.dedup();
        assert_eq!(stems.len(), n, "{stems:?}");
    }
}
