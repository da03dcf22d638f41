//! The `car` estimator through the whole loop: `scripts/stop_and_go.toml`
//! (nine pull-aways at 2–3 m/s², bends, stops; 1 Hz, 2 m, 1 s-late GPS)
//! flown on the kinematic plant, against the same flights with the target
//! known exactly. The goal set for a car that stops and pulls away: y₁
//! within twice the true target's.

#![allow(clippy::unwrap_used, missing_docs)]

mod support;

/// The mean over seeds 1–4 of y₁ RMS after settling and of the bank's
/// saturation there, `stop_and_go.toml` flown with estimator `kind`.
fn stop_and_go(kind: &str) -> (f64, f64) {
    let (mut y1, mut sat) = (0.0, 0.0);
    let seeds = [1u64, 2, 3, 4];
    for seed in seeds {
        let e = support::fly_edited("stop_and_go.toml", |doc| {
            doc["seed"] = toml_edit::value(i64::try_from(seed).unwrap());
            doc["target"]["estimator"]["kind"] = toml_edit::value(kind);
        });
        y1 += e.y1_rms_m;
        sat += e.bank_saturation_fraction;
    }
    let n = seeds.len() as f64;
    eprintln!(
        "stop_and_go {kind}: y1 rms {:.2} m, bank saturated {:.3}",
        y1 / n,
        sat / n
    );
    (y1 / n, sat / n)
}

/// y₁ within twice the true target's (measured 36.6 against 20.1 m, 36.9
/// before the look-back for a turn's onset in `car.rs`; the
/// speed change's acceleration dying out in 1.5 s, not 2, lagged every
/// pull-away and stop: 41.1 m). The saturation goal (≤ 5 %) is not met
/// by any estimate on this script: the true target's flights saturate
/// 7.3 % of the time (README, the target estimate).
#[test]
fn a_stop_and_go_car_is_tracked_within_twice_the_true_target_s_error() {
    let (car, _) = stop_and_go("car");
    let (truth, _) = stop_and_go("truth");
    assert!(
        car <= 2.0 * truth,
        "car {car:.2} m against truth {truth:.2} m"
    );
}
