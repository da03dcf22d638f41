//! Results that do not depend on where on Earth the flight is (regression:
//! with the origin at 179.995° E the 6-DOF plant's east coordinate jumped
//! by 38 000 km when the UAV crossed the antimeridian, and the run reported
//! y₁ RMS 34 454 km with exit 0).
//!
//! The paper flight in 6-DOF with only its origin changed: the tracks of
//! the UAV relative to the target agree within 0.5 m at Sintra, just east
//! and just west of the antimeridian, and across it. At ±80° latitude,
//! where gravity and the Earth's rotation differ (so tracks may differ
//! physically), the summary's figures stay within 10 % and the map lands
//! where the FDM flew. A position jump no aircraft could fly fails the run.

use gtt_jsbsim::plant::JsbsimPlant;
use gtt_sim::aircraft::plant::{
    AutopilotCommand, Environment, KinematicPlant, Plant, PlantError, PlantState, StepSample,
};
use gtt_sim::records::log::LogRow;
use gtt_sim::records::summary::Summary;
use gtt_sim::runner::{RunFailure, RunOptions, Stop, run};
use gtt_sim::scenario::{Scenario, load};

use crate::support::{MemLog, script};

fn fly_at(base: &Scenario, lat_deg: f64, lon_deg: f64) -> (Vec<LogRow>, Summary) {
    let mut s = base.clone();
    s.origin.lat_deg = lat_deg;
    s.origin.lon_deg = lon_deg;
    let mut log = MemLog::default();
    let report = run(
        &s,
        &mut JsbsimPlant::new(&s).unwrap(),
        &mut log,
        RunOptions::default(),
    )
    .unwrap();
    assert!(
        matches!(report.stop, Stop::Completed),
        "origin {lat_deg}, {lon_deg}: {:?}",
        report.stop
    );
    (log.0, report.summary)
}

/// The largest difference of the UAV's position relative to the target
/// between two runs, at their common rows, m.
fn track_gap(a: &[LogRow], b: &[LogRow]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let dx = (x.uav_n_m - x.target_n_m) - (y.uav_n_m - y.target_n_m);
            let dy = (x.uav_e_m - x.target_e_m) - (y.uav_e_m - y.target_e_m);
            dx.hypot(dy)
        })
        .fold(0.0, f64::max)
}

#[test]
fn crossing_the_antimeridian_changes_nothing() {
    let s = load(&script("paper_flight_test.toml")).unwrap();
    let lat = s.origin.lat_deg;
    let (sintra, summary) = fly_at(&s, lat, s.origin.lon_deg);
    // The flight goes about 1.2 km west and 0.3 km east of its origin:
    // from 179.995° W (the antimeridian 433 m west at this latitude) and
    // from 179.9999° E (9 m east) it crosses; from 179.995° E it flies next
    // to it.
    let (west, east) = sintra.iter().fold((0.0f64, 0.0f64), |(w, e), r| {
        (w.min(r.uav_e_m), e.max(r.uav_e_m))
    });
    assert!(west < -433.0 && east > 9.0, "west {west}, east {east}");
    for (lon, crosses) in [(179.995, false), (-179.995, true), (179.9999, true)] {
        let (rows, other) = fly_at(&s, lat, lon);
        let gap = track_gap(&sintra, &rows);
        let crossed = rows
            .windows(2)
            .any(|w| w[0].uav_lon_deg.signum() != w[1].uav_lon_deg.signum());
        eprintln!(
            "origin lon {lon}: largest track difference {gap:.2e} m, crossed the antimeridian: {crossed}"
        );
        // The same flight in other coordinates: only floating-point
        // differences. Measured 2026-12-17 (this test, --nocapture): at most
        // 6.8e-8 m. Tightened from 0.5 m to 0.1 mm (1500× the measurement):
        // a wrap of the longitude mishandled anywhere moves the track by
        // metres.
        assert!(
            gap <= 1e-4,
            "origin lon {lon}: tracks differ by {gap:.3e} m"
        );
        assert!(
            (other.after_convergence.unwrap().y1_rms_m
                - summary.after_convergence.unwrap().y1_rms_m)
                .abs()
                < 0.05
        );
        assert_eq!(
            crossed, crosses,
            "origin lon {lon}: crossed the antimeridian?"
        );
    }
}

#[test]
fn high_latitudes_fly_the_same_within_ten_percent_and_map_where_they_flew() {
    let s = load(&script("paper_flight_test.toml")).unwrap();
    let (_, home) = fly_at(&s, s.origin.lat_deg, s.origin.lon_deg);
    let h = home.after_convergence.unwrap();
    for lat in [80.0, -80.0] {
        let (rows, other) = fly_at(&s, lat, 10.0);
        let o = other.after_convergence.unwrap();
        for (name, a, b) in [
            ("y1 RMS", h.y1_rms_m, o.y1_rms_m),
            ("y1 p95", h.y1_p95_m, o.y1_p95_m),
            ("psi~ RMS", h.psi_tilde_rms_rad, o.psi_tilde_rms_rad),
        ] {
            eprintln!("lat {lat}: {name} {b:.3} (Sintra {a:.3})");
            assert!(
                (b / a - 1.0).abs() <= 0.10,
                "lat {lat}: {name} {b} against {a}"
            );
        }
        // The map: the KML's coordinates are the FDM's own geodetic track.
        let kml = gtt_analysis::kml::to_string(&rows, &other.frame, "x");
        let coords = gtt_analysis::kml::track_points(&kml, "UAV");
        assert_eq!(coords.len(), rows.len());
        let frame = gtt_sim::world::geo::LocalFrame::new(lat, 10.0, other.frame.ground_elevation_m);
        for (v, row) in coords.iter().zip(&rows) {
            let (lon_k, lat_k) = (v[0], v[1]);
            // Back to metres about the FDM's own position.
            let [n, e, _] = frame.to_ned(lat_k.to_radians(), lon_k.to_radians(), 0.0);
            let [n0, e0, _] = frame.to_ned(
                row.uav_lat_deg.to_radians(),
                row.uav_lon_deg.to_radians(),
                0.0,
            );
            let off = (n - n0).hypot(e - e0);
            // The KML prints 7 decimals of a degree: 1 cm of latitude.
            assert!(
                off < 0.05,
                "lat {lat}, t = {}: the map is {off:.3} m from the FDM",
                row.t_s
            );
        }
    }
}

/// A plant whose position jumps 5 km at t = 42 s.
struct JumpingPlant(KinematicPlant, f64);

impl Plant for JumpingPlant {
    fn name(&self) -> &'static str {
        "jumping"
    }
    fn step_s(&self) -> f64 {
        self.0.step_s()
    }
    fn state(&self) -> PlantState {
        let mut s = self.0.state();
        if self.1 > 42.0 {
            s.e_m += 5000.0;
        }
        s
    }
    fn command(&mut self, cmd: &AutopilotCommand) {
        self.0.command(cmd);
    }
    fn advance(
        &mut self,
        steps: u32,
        env: &Environment,
        trace: &mut Vec<StepSample>,
    ) -> Result<(), PlantError> {
        self.1 += f64::from(steps) * self.step_s();
        self.0.advance(steps, env, trace)
    }
}

#[test]
fn a_position_jump_fails_the_run_and_says_why() {
    let s = load(&script("still_target.toml")).unwrap();
    let mut p = JumpingPlant(KinematicPlant::new(&s), 0.0);
    let report = run(&s, &mut p, &mut MemLog::default(), RunOptions::default()).unwrap();
    let Stop::Failed { t_s, error } = &report.stop else {
        panic!("a 5 km jump passed: {:?}", report.stop)
    };
    assert!((42.0..42.2).contains(t_s), "failed at {t_s}");
    assert!(matches!(error, RunFailure::Envelope(_)));
    let text = error.to_string();
    let jumped: f64 = text
        .split("jumped ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap();
    assert!(
        (4990.0..5010.0).contains(&jumped) && text.contains("plausible envelope"),
        "{text}"
    );
    assert!(!report.summary.complete);
}
