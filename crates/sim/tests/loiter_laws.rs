//! PX4's NPFG and ArduPlane's L1 loiter flown by gtt's kinematic plant
//! through the whole loop (estimator, link, inner loop): on
//! `scripts/still_target.toml` (a parked target, 3 m/s wind, 1 m GPS
//! noise) every form settles on the circle; on the speed-ratio study's base
//! (`scripts/sweeps/ratio_base.toml`: a target driving at half the
//! airspeed, known exactly) the moving forms hold the circle, which the
//! loiter forms, re-centred on a target they do not know moves, cannot.

#![allow(clippy::unwrap_used, missing_docs)]

mod support;

use gtt_sim::records::summary::ErrorStats;

/// The errors after settling of `script` flown kinematically with
/// `law = name`.
fn fly(script: &str, name: &str, link_hz: f64) -> ErrorStats {
    let e = support::fly_edited(script, |doc| {
        doc["guidance"]["law"] = toml_edit::value(name);
        if doc.get("link").is_none() {
            doc["link"] = toml_edit::table();
        }
        doc["link"]["rate_hz"] = toml_edit::value(link_hz);
    });
    eprintln!(
        "{script} {name} {link_hz} Hz: y1 rms {:.2} m, p95 {:.2} m, max {:.2} m, bank saturated {:.3}",
        e.y1_rms_m, e.y1_p95_m, e.y1_max_m, e.bank_saturation_fraction
    );
    e
}

const LAWS: [&str; 4] = ["npfg", "npfg-moving", "l1", "l1-moving"];

/// The simplest cell's link: 10 Hz (0.2 s latency, 0.05 s jitter).
const TEN_HZ: f64 = 10.0;

#[test]
fn every_form_settles_on_a_still_targets_circle() {
    for name in LAWS {
        let e = fly("still_target.toml", name, TEN_HZ);
        // The target's 1 m GPS noise through the estimator and the 3 m/s
        // wind: within 5 m of the circle 95 % of the time.
        assert!(e.y1_p95_m < 5.0, "{name}: y1 p95 {:.2} m", e.y1_p95_m);
        assert!(e.bank_saturation_fraction < 0.05, "{name}");
    }
}

#[test]
fn the_moving_forms_hold_the_circle_of_a_target_at_half_the_airspeed() {
    for law in ["npfg", "l1"] {
        let loiter = fly("sweeps/ratio_base.toml", law, TEN_HZ).y1_p95_m;
        let moving = fly("sweeps/ratio_base.toml", &format!("{law}-moving"), TEN_HZ).y1_p95_m;
        // Following the target's motion holds the circle to 6 m; the
        // re-centred loiter, unaware that its centre moves, lags behind
        // by more than four times that.
        assert!(moving < 6.0, "{law}-moving: y1 p95 {moving:.2} m");
        assert!(
            loiter > 4.0 * moving,
            "{law}: y1 p95 {loiter:.2} m against {moving:.2} m"
        );
    }
}

/// A finding kept as a test (README, "Rival laws"): on the seed's 1 Hz
/// link a ground station flying NPFG at PX4's defaults (a 10 s period,
/// made to run onboard at tens of hertz) limit-cycles on a still target,
/// its bank at the limit most of the time, where L1 at ArduPilot's
/// defaults (a 17 s period) holds the circle.
#[test]
fn on_the_seeds_1_hz_link_npfg_at_px4s_defaults_limit_cycles_and_l1_does_not() {
    let npfg = fly("still_target.toml", "npfg", 1.0);
    assert!(
        npfg.bank_saturation_fraction > 0.5 && npfg.y1_p95_m > 20.0,
        "{npfg:?}"
    );
    let l1 = fly("still_target.toml", "l1", 1.0);
    assert!(
        l1.bank_saturation_fraction < 0.01 && l1.y1_p95_m < 3.0,
        "{l1:?}"
    );
}
