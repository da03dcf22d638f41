//! JSBSim's own c172x (the pinned package's `aircraft/c172x`) through
//! `aircraft/c172x/gtt.toml` and the inner loop it attaches,
//! `gtt_inner_loop.xml`.
//!
//! - Flown as a JSBSim user flies it, without gtt's start: the package's
//!   model alone, trimmed level at decreasing speeds (its own stall, the
//!   adaptor's `stall_mps`); then the composed copy gtt flies (the model
//!   plus the attached loop), initial conditions, JSBSim's trim and the
//!   four contract properties only (`gtt/altitude-cmd-m`,
//!   `gtt/airspeed-cmd-mps`, `gtt/bank-cmd-rad`, `gtt/engage = 1`): an
//!   airspeed step, and a slow deceleration to the stall.
//! - `gtt aircraft check c172x`'s flights ([`gtt_jsbsim::validation`]),
//!   judged by the adaptor's design figures; the table is printed
//!   (`--nocapture`) for aircraft/README.md.

#![allow(clippy::unwrap_used, missing_docs)]

use gtt_jsbsim::aircraft::vehicle_paths;
use gtt_jsbsim::fdm::{Fdm, FdmPaths, InitialConditions, TrimMode};
use gtt_jsbsim::validation::check;
use gtt_sim::aircraft::adaptor::Vehicle;

/// The check's altitude and cruise (`aircraft/c172x/gtt.toml [validation]`).
fn design() -> (f64, f64) {
    let v = Vehicle::resolve("c172x").unwrap();
    let d = v.adaptor.validation.clone().unwrap();
    (d.altitude_m, d.cruise_mps)
}

fn ic(altitude_m: f64, airspeed_mps: f64) -> InitialConditions {
    InitialConditions {
        latitude_rad: 38.83f64.to_radians(),
        longitude_rad: -9.34f64.to_radians(),
        terrain_elevation_m: 0.0,
        altitude_msl_m: altitude_m,
        calibrated_airspeed_mps: airspeed_mps,
        heading_rad: 0.0,
    }
}

/// `paths`' c172x at `airspeed_mps`, engine running, trimmed level; the
/// trim's outcome.
fn trimmed(paths: FdmPaths, altitude_m: f64, airspeed_mps: f64) -> (Fdm, bool) {
    let mut fdm = Fdm::new(paths).unwrap();
    fdm.load_model("c172x").unwrap();
    fdm.set_initial(&ic(altitude_m, airspeed_mps)).unwrap();
    fdm.property("propulsion/set-running")
        .unwrap()
        .set(-1.0)
        .unwrap();
    fdm.run_ic().unwrap();
    let ok = fdm.trim(TrimMode::Longitudinal).is_ok();
    (fdm, ok)
}

/// The design stall speed the adaptor states, and the model's own: the
/// package's c172x (no gtt system) trims level at `stall_mps` and not
/// 0.5 m/s below it (its elevator runs out), so its 1-g minimum speed is
/// that figure, 18 % under the 25.5 m/s of a real 172's POH: its lift is
/// its CLwbh table plus a second lift-curve term, CLalpha, in the same
/// axis (2.58 at the minimum speed against the table's 1.45).
#[test]
fn c172x_trims_level_down_to_its_stated_stall_speed_in_plain_jsbsim() {
    let rt = gtt_jsbsim::runtime::runtime().unwrap();
    let stock = FdmPaths::standard(rt.stock_root_dir().unwrap());
    let v = Vehicle::resolve("c172x").unwrap();
    let d = v.adaptor.validation.clone().unwrap();
    let (fdm, ok) = trimmed(stock.clone(), d.altitude_m, d.stall_mps);
    assert!(ok, "the package's c172x trims level at {} m/s", d.stall_mps);
    let p = |n: &str| fdm.property(n).unwrap().get().unwrap();
    let elevator = p("fcs/elevator-pos-rad").to_degrees();
    let alpha = p("aero/alpha-rad").to_degrees();
    let qs = p("aero/qbar-area");
    let (cl_table, cl_alpha) = (
        p("aero/coefficient/CLwbh") / qs,
        p("aero/coefficient/CLalpha") / qs,
    );
    eprintln!(
        "{} m/s: alpha {alpha:.2} deg, elevator {elevator:.2} deg, CLwbh {cl_table:.2} + \
         CLalpha {cl_alpha:.2}",
        d.stall_mps
    );
    // Past the POH's 10 % band below 25.5 m/s, and at a high angle of attack.
    assert!(
        d.stall_mps < 0.9 * 25.5 && alpha > d.stall_alpha_deg,
        "{alpha}"
    );
    let (_, below) = trimmed(stock, d.altitude_m, d.stall_mps - 0.5);
    assert!(!below, "{} m/s trims too", d.stall_mps - 0.5);
}

/// The engine behind the two turbulent airspeed holds a throttle alone
/// missed (aircraft/README.md): the package's c172x alone, trimmed at the
/// check's cruise, its throttle stepped to full. Its thrust reaches 63 %
/// of the change only after more than a second (1.47 s: the fixed-pitch
/// propeller has to spin up), so a throttle hold answers a gust that
/// turns in a second about a second late; with that lag even an ideal
/// throttle-only hold misses the bounds, and the inner loop's pitch
/// trades altitude for the airspeed meanwhile.
#[test]
fn c172x_thrust_lags_its_throttle_by_over_a_second_in_plain_jsbsim() {
    let rt = gtt_jsbsim::runtime::runtime().unwrap();
    let (alt, cruise) = design();
    let (fdm, ok) = trimmed(
        FdmPaths::standard(rt.stock_root_dir().unwrap()),
        alt,
        cruise,
    );
    assert!(ok);
    let thrust = fdm.property("propulsion/engine/thrust-lbs").unwrap();
    let t0 = thrust.get().unwrap();
    fdm.property("fcs/throttle-cmd-norm")
        .unwrap()
        .set(1.0)
        .unwrap();
    let dt = fdm.dt().unwrap();
    let series: Vec<f64> = (0..(4.0 / dt) as usize)
        .map(|_| {
            fdm.step(1).unwrap();
            thrust.get().unwrap()
        })
        .collect();
    let end = *series.last().unwrap();
    let t63 = series
        .iter()
        .position(|x| x - t0 >= 0.63 * (end - t0))
        .unwrap() as f64
        * dt;
    eprintln!("thrust {t0:.0} -> {end:.0} lbf, 63 % at {t63:.2} s");
    assert!(end > 1.5 * t0, "full throttle adds thrust: {t0} -> {end}");
    assert!(t63 > 1.0, "63 % at {t63:.2} s");
}

/// One 10 Hz sample: time since the engagement, indicated airspeed (m/s),
/// height above the ground (m), alpha (deg).
type Sample = (f64, f64, f64, f64);

/// The composed c172x (the package's model with `gtt_inner_loop.xml`)
/// trimmed at the check's altitude and cruise and engaged with the four
/// contract properties, then flown `seconds` with `airspeed(t)` written
/// into `gtt/airspeed-cmd-mps` before each 10 Hz sample.
fn engaged_flight(seconds: f64, airspeed: impl Fn(f64) -> f64) -> Vec<Sample> {
    let v = Vehicle::resolve("c172x").unwrap();
    let (alt, cruise) = design();
    let (fdm, ok) = trimmed(vehicle_paths(&v).unwrap(), alt, cruise);
    assert!(ok);
    let p = |n: &str| fdm.property(n).unwrap();
    let (h, vc, alpha) = (
        p("position/h-agl-ft"),
        p("velocities/vc-kts"),
        p("aero/alpha-rad"),
    );
    p("gtt/altitude-cmd-m").set(h.get().unwrap()).unwrap();
    p("gtt/airspeed-cmd-mps").set(vc.get().unwrap()).unwrap();
    p("gtt/bank-cmd-rad").set(0.0).unwrap();
    p("gtt/engage").set(1.0).unwrap();
    let cmd = p("gtt/airspeed-cmd-mps");
    let per = (0.1 / fdm.dt().unwrap()).round() as u32;
    (0..(seconds * 10.0) as usize)
        .map(|i| {
            let t = i as f64 / 10.0;
            cmd.set(airspeed(t)).unwrap();
            fdm.step(per).unwrap();
            (
                t + 0.1,
                vc.get().unwrap(),
                h.get().unwrap(),
                alpha.get().unwrap().to_degrees(),
            )
        })
        .collect()
}

/// The first time from which the airspeed stays within 0.5 m/s of `to`.
fn settled(s: &[Sample], to: f64) -> Option<f64> {
    (0..s.len())
        .find(|&i| s[i..].iter().all(|x| (x.1 - to).abs() <= 0.5))
        .map(|i| s[i].0)
}

/// A 50 → 55 m/s step settles within 0.5 m/s no later than the engine's
/// full thrust gets there plus 10 s (the check's bound; full thrust
/// measured in the same flight with an unreachable command). Before the
/// throttle PI had anti-windup, a reference slew and a feed-forward, it
/// saturated at full and settled at 27.7 s against 17.8 s.
#[test]
fn c172x_airspeed_step_settles_within_its_engines_allowance_in_plain_jsbsim() {
    let (_, cruise) = design();
    let to = cruise + 5.0;
    let full = engaged_flight(40.0, |_| 3.0 * to);
    let t_full = full.iter().find(|x| x.1 >= to - 0.5).unwrap().0;
    let step = engaged_flight(40.0, |_| to);
    let t = settled(&step, to).unwrap();
    eprintln!("full thrust {t_full:.1} s, settled {t:.1} s");
    assert!(
        t <= t_full + 10.0,
        "settled {t:.1} s, bound {:.1} s",
        t_full + 10.0
    );
}

/// The check's slow deceleration to the stall (0.25 m/s² of airspeed
/// command, altitude held): the altitude within 5 m of its reference
/// until alpha reaches the adaptor's stall alpha, so that the break the
/// check sees is the airframe's, not the loop's. Before the pitch loop was
/// scheduled on dynamic pressure and followed the level-flight pitch, it
/// sank 5 m at alpha 10.6 deg (24.0 m/s).
#[test]
fn c172x_holds_its_altitude_down_to_the_stall_alpha_in_plain_jsbsim() {
    let v = Vehicle::resolve("c172x").unwrap();
    let d = v.adaptor.validation.clone().unwrap();
    let s = engaged_flight(60.0 * d.cruise_mps / 18.0, |t| {
        (d.cruise_mps - 0.25 * t).max(0.6 * d.stall_mps)
    });
    let h0 = s[0].2;
    let brk = s.iter().position(|x| x.2 < h0 - 5.0).unwrap_or(s.len());
    let alpha = s[..brk]
        .iter()
        .map(|x| x.3)
        .fold(f64::NEG_INFINITY, f64::max);
    eprintln!(
        "5 m below at {:.1} s, alpha {alpha:.2} deg",
        s.get(brk).map_or(f64::NAN, |x| x.0)
    );
    assert!(
        alpha >= d.stall_alpha_deg,
        "alpha {alpha:.2} deg at the break"
    );
}

/// A design altitude above 1000 ft is refused before any flight, naming
/// the adaptor and the field: the check's light turbulence and its
/// airspeed bound are the low-altitude model's, and at 500 m (where this
/// adaptor first flew it) JSBSim's gusts are twice as strong.
#[test]
fn a_validation_above_1000_ft_is_refused() {
    let dir = std::env::temp_dir().join(format!("gtt-c172x-ceiling-{}", std::process::id()));
    let model = dir.join("c172x");
    std::fs::create_dir_all(&model).unwrap();
    let shipped = Vehicle::resolve("c172x").unwrap();
    for f in ["gtt.toml", "gtt_inner_loop.xml"] {
        let text = shipped.adaptor_text().unwrap();
        let text = if f == "gtt.toml" {
            let high = text.replace("altitude_m = 300.0", "altitude_m = 500.0");
            assert_ne!(high, text);
            high
        } else {
            std::fs::read_to_string(repo_aircraft().join(f)).unwrap()
        };
        std::fs::write(model.join(f), text).unwrap();
    }
    let v = Vehicle::resolve_from("./c172x", &dir).unwrap();
    let e = check(&v).err().unwrap().to_string();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        e.contains("gtt.toml")
            && e.contains("validation.altitude_m = 500 m: at most 304.8 m (1000 ft)"),
        "{e}"
    );
}

/// The repository's `aircraft/c172x`.
fn repo_aircraft() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../aircraft/c172x")
}

/// Every one of the 58 checks met, the two turbulent airspeed holds
/// included (the raw airspeed of the bank step, the 2 s mean of the
/// orbit's): the loop's energy sharing trades altitude for the gusts the
/// engine answers 1.5 s late (aircraft/c172x/gtt_inner_loop.xml). Before
/// it, the throttle-only airspeed hold missed those two (3.28 and
/// 1.86 m/s against 1.5 and 1).
#[test]
fn c172x_passes_all_its_validation_flights() {
    let report = check(&Vehicle::resolve("c172x").unwrap()).unwrap();
    eprintln!("{}", report.markdown());
    assert_eq!(report.checks.len(), 58);
    let missed: Vec<String> = report
        .failed()
        .map(|c| {
            format!(
                "{} ({}): {:?} against {}",
                c.metric,
                c.condition.name(),
                c.value,
                c.bound
            )
        })
        .collect();
    assert!(missed.is_empty(), "{missed:#?}");
}
