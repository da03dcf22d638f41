//! The paper's flight in 6-DOF against bare JSBSim stepping of the same
//! model for the same simulated time (goals in docs/design.md, 'Performance
//! goals': ≥ 0.95× the bare loop's steps/s; under 3 s of wall time on 2
//! cores).
//!
//! Both start the same way (spin-up, trim, engage: timed separately); the
//! bare loop then runs `fdm.run()` from Python for 820 s of flight; the
//! coupled run is the whole closed loop (target, GPS, estimator, link,
//! watchdog, law, 10 Hz log into memory). Five repetitions, median.

#![allow(missing_docs, clippy::unwrap_used)]

use std::path::Path;
use std::time::Instant;

use gtt_jsbsim::aircraft::{StartOptions, start};
use gtt_jsbsim::fdm::InitialConditions;
use gtt_jsbsim::plant::JsbsimPlant;
use gtt_sim::records::log::CsvLog;
use gtt_sim::runner::{RunOptions, run};
use gtt_sim::scenario::load;
use gtt_sim::world::wind::WindField;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    if std::env::args().any(|a| a == "--test") {
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap();
    let s = load(&root.join("scripts/paper_flight_test.toml")).unwrap();
    let steps = (s.duration_s * 120.0).round() as u32;
    let (mut bare, mut coupled, mut starts, mut totals) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..5 {
        let t = Instant::now();
        let started = start(
            s.vehicle(),
            &StartOptions {
                ic: InitialConditions {
                    latitude_rad: s.origin.lat_deg.to_radians(),
                    longitude_rad: s.origin.lon_deg.to_radians(),
                    terrain_elevation_m: 0.0,
                    altitude_msl_m: s.aircraft.altitude_m,
                    calibrated_airspeed_mps: s.aircraft.airspeed_mps,
                    heading_rad: 0.0,
                },
                wind_ned_mps: WindField::new(&s.wind).at(0.0),
            },
        )
        .unwrap();
        starts.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        assert!(started.fdm.bare_loop(steps).unwrap());
        bare.push(f64::from(steps) / t.elapsed().as_secs_f64());

        let t0 = Instant::now();
        let mut plant = JsbsimPlant::new(&s).unwrap();
        let t = Instant::now();
        let mut log = CsvLog::new(Vec::with_capacity(4 << 20)).unwrap();
        let report = run(&s, &mut plant, &mut log, RunOptions::default()).unwrap();
        assert!(report.summary.complete);
        coupled.push(f64::from(steps) / t.elapsed().as_secs_f64());
        totals.push(t0.elapsed().as_secs_f64());
    }
    let (b, c) = (median(bare), median(coupled));
    println!(
        "start (spin-up, trim, engage, wind pre-roll): {:.3} s",
        median(starts)
    );
    println!("bare fdm.run() loop, {steps} steps:          {b:9.0} steps/s");
    println!("coupled closed loop, same steps, log on:   {c:9.0} steps/s");
    println!("ratio coupled/bare: {:.3} (goal >= 0.95)", c / b);
    println!(
        "whole 6-DOF paper flight (start + {:.0} s of flight): {:.2} s wall, {:.0}x real time (goal < 3 s)",
        s.duration_s,
        median(totals.clone()),
        s.duration_s / median(totals)
    );
}
