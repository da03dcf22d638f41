//! The bridge's stepping speed against a bare Python `fdm.run()` loop on the
//! same model and run length (goal in docs/design.md, 'Performance goals':
//! ≥ 0.95× the bare loop's steps/s with ~20 properties logged at 10 Hz).
//!
//! Both run in the same embedded interpreter on a freshly trimmed stock
//! c172p, 120 s of flight (14 400 steps at 120 Hz), interleaved, seven
//! repetitions each; the median is reported.

#![allow(missing_docs, clippy::unwrap_used)]

use std::time::Instant;

use gtt_jsbsim::fdm::{Fdm, FdmPaths, InitialConditions, Property, TrimMode, read_all};
use gtt_jsbsim::runtime::runtime;

const LOGGED: [&str; 20] = [
    "position/lat-geod-rad",
    "position/long-gc-rad",
    "position/h-sl-ft",
    "position/h-agl-ft",
    "attitude/phi-rad",
    "attitude/theta-rad",
    "attitude/psi-rad",
    "velocities/vc-kts",
    "velocities/vt-fps",
    "velocities/v-north-fps",
    "velocities/v-east-fps",
    "velocities/v-down-fps",
    "velocities/p-rad_sec",
    "velocities/q-rad_sec",
    "velocities/r-rad_sec",
    "fcs/left-aileron-pos-rad",
    "fcs/elevator-pos-rad",
    "fcs/rudder-pos-rad",
    "fcs/throttle-pos-norm",
    "aero/alpha-rad",
];

fn trimmed() -> Fdm {
    let mut fdm = Fdm::new(FdmPaths::standard(
        runtime().unwrap().stock_root_dir().unwrap(),
    ))
    .unwrap();
    fdm.load_model("c172p").unwrap();
    fdm.set_initial(&InitialConditions {
        latitude_rad: 0.68,
        longitude_rad: -0.16,
        terrain_elevation_m: 0.0,
        altitude_msl_m: 914.4,
        calibrated_airspeed_mps: 51.4,
        heading_rad: 0.0,
    })
    .unwrap();
    fdm.property("propulsion/set-running")
        .unwrap()
        .set(-1.0)
        .unwrap();
    fdm.run_ic().unwrap();
    fdm.property("fcs/mixture-cmd-norm")
        .unwrap()
        .set(1.0)
        .unwrap();
    fdm.property("fcs/throttle-cmd-norm")
        .unwrap()
        .set(0.8)
        .unwrap();
    fdm.trim(TrimMode::Full).unwrap();
    fdm
}

const STEPS: u32 = 14_400;

fn bare() -> f64 {
    let fdm = trimmed();
    let t = Instant::now();
    assert!(fdm.bare_loop(STEPS).unwrap());
    f64::from(STEPS) / t.elapsed().as_secs_f64()
}

fn bridge() -> f64 {
    let fdm = trimmed();
    let props: Vec<Property> = LOGGED.iter().map(|n| fdm.property(n).unwrap()).collect();
    let refs: Vec<&Property> = props.iter().collect();
    let mut row = [0.0; 20];
    let mut sum = 0.0;
    let t = Instant::now();
    // 10 Hz logging at 120 Hz stepping: 12 steps, then 20 reads.
    for _ in 0..STEPS / 12 {
        fdm.step(12).unwrap();
        read_all(&refs, &mut row).unwrap();
        sum += row[2];
    }
    let rate = f64::from(STEPS) / t.elapsed().as_secs_f64();
    assert!(sum.is_finite());
    rate
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    // `cargo test --benches` runs benches with --test or --bench flags; only
    // measure when asked to bench.
    if std::env::args().any(|a| a == "--test") {
        return;
    }
    let _ = (bare(), bridge()); // warm-up
    let (mut b, mut r) = (Vec::new(), Vec::new());
    for _ in 0..7 {
        b.push(bare());
        r.push(bridge());
    }
    let (mb, mr) = (median(b.clone()), median(r.clone()));
    println!(
        "bare Python fdm.run() loop: {mb:9.0} steps/s (median of 7; min {:.0}, max {:.0})",
        b.iter().copied().fold(f64::INFINITY, f64::min),
        b.iter().copied().fold(0.0, f64::max)
    );
    println!(
        "bridge, 20 props at 10 Hz:  {mr:9.0} steps/s (median of 7; min {:.0}, max {:.0})",
        r.iter().copied().fold(f64::INFINITY, f64::min),
        r.iter().copied().fold(0.0, f64::max)
    );
    println!("ratio bridge/bare: {:.3} (goal >= 0.95)", mr / mb);
}
