//! Every plant starts in the state the script gives (regression: after the
//! 30 s wind pre-roll the 6-DOF UAV started at heading 34.5° where
//! `still_target.toml` says 45°, and 355° for the paper flight's 0°; only
//! the position was re-aligned, by shifting the frame, so the KML drew the
//! track (−614, +13) m and (−402, −386) m from where the FDM flew).
//!
//! At t = 0, on every plant and in wind: the script's position within
//! 0.2 m and its heading within 0.5°; and the map's coordinates are the
//! FDM's own geodetic track.

use gtt_jsbsim::plant::JsbsimPlant;
use gtt_sim::aircraft::plant::{IdealPlant, KinematicPlant, Plant};
use gtt_sim::runner::{RunOptions, run};
use gtt_sim::scenario::{Scenario, load};

use crate::support::{MemLog, script};

fn plants(s: &Scenario) -> Vec<Box<dyn Plant>> {
    vec![
        Box::new(IdealPlant::new(s)),
        Box::new(KinematicPlant::new(s)),
        Box::new(JsbsimPlant::new(s).unwrap()),
    ]
}

#[test]
fn every_plant_starts_at_the_script_s_position_and_heading() {
    for name in [
        "still_target.toml",
        "paper_flight_test.toml",
        "strong_crosswind.toml",
    ] {
        let mut s = load(&script(name)).unwrap();
        s.duration_s = 30.0;
        let a = s.aircraft.clone();
        for mut p in plants(&s) {
            let st = p.state();
            let off = (st.n_m - a.north_m).hypot(st.e_m - a.east_m);
            let heading = gtt_guidance::angle::wrap_pi(st.heading_rad - a.heading_deg.to_radians());
            eprintln!(
                "{name} on {}: {off:.3} m and {:.3} deg from the script's start",
                p.name(),
                heading.to_degrees()
            );
            // The kinematic plants start exactly there; the 6-DOF one after
            // its trim and wind pre-roll, re-placed at the start. Measured
            // 2026-12-17 (this test, --nocapture): at most 0.040 m and
            // 0.14° (strong_crosswind.toml on jsbsim). Position tightened
            // from 0.5 to 0.2 m (5× the measurement); the heading keeps
            // 0.5° (3.5×), the regression was 10°.
            assert!(off <= 0.2, "{name} on {}: starts {off:.2} m off", p.name());
            assert!(
                heading.abs() <= 0.5f64.to_radians(),
                "{name} on {}: heading {:.2} deg off",
                p.name(),
                heading.to_degrees()
            );
            // The map is where the plant says it is.
            let mut log = MemLog::default();
            let report = run(&s, p.as_mut(), &mut log, RunOptions::default()).unwrap();
            let frame = s.origin.frame();
            for r in &log.0 {
                let [n, e, _] = frame.to_ned(
                    r.uav_lat_deg.to_radians(),
                    r.uav_lon_deg.to_radians(),
                    s.origin.ground_elevation_m + r.alt_m,
                );
                let gap = (n - r.uav_n_m).hypot(e - r.uav_e_m);
                // The geodetic track (JSBSim's own, on the 6-DOF plant) and
                // the local one through the origin's frame: 1 cm, below
                // anything a map shows and far below the frame mismatch of
                // the regression above (hundreds of metres).
                assert!(
                    gap < 0.01,
                    "{name}: local and geodetic tracks {gap:.3} m apart"
                );
            }
            let kml = gtt_analysis::kml::to_string(&log.0, &report.summary.frame, "x");
            let v = gtt_analysis::kml::track_points(&kml, "UAV")[0];
            let r0 = &log.0[0];
            // The KML prints 7 decimals of a degree (rounding ≤ 5e-8°, 6 mm
            // of latitude); 2e-7° allows four roundings.
            assert!(
                (v[0] - r0.uav_lon_deg).abs() < 2e-7 && (v[1] - r0.uav_lat_deg).abs() < 2e-7,
                "{name}: the map starts at {v:?}, the FDM at {}, {}",
                r0.uav_lon_deg,
                r0.uav_lat_deg
            );
        }
    }
}
