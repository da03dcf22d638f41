//! Validation of `aircraft/antex_x02` and its Piccolo-like autopilot: the
//! flights of `gtt aircraft check` ([`gtt_jsbsim::validation`], where each
//! bound is stated and justified), calm, in a 3 m/s wind and in light
//! Milspec turbulence, judged by the design figures in the model's adaptor
//! (`aircraft/antex_x02/gtt.toml [validation]`). The table is printed
//! (`--nocapture`) for the model's documentation.

#![allow(clippy::unwrap_used, missing_docs)]

use gtt_jsbsim::validation::{Condition, check};
use gtt_sim::aircraft::adaptor::Vehicle;

#[test]
fn antex_x02_passes_its_validation_flights() {
    let report = check(&Vehicle::resolve("antex_x02").unwrap()).unwrap();
    eprintln!("{}", report.markdown());
    // Every flight ran in every condition.
    for (metric, _) in report.rows() {
        if metric.contains("raw |Δv| in turbulence") {
            continue;
        }
        for c in Condition::ALL {
            assert!(report.get(metric, c).is_some(), "{metric}: no {c:?} check");
        }
    }
    // The validation's 20 design figures: 19 flown in each of the three
    // conditions and the turbulence-only raw |Δv|, 3 · 19 + 1 = 58 checks
    // (the count `gtt aircraft check` prints, tests/cli/aircraft.rs).
    // Was `>= 20`: the floor was the exact count.
    assert_eq!(report.rows().len(), 20, "{} rows", report.rows().len());
    let checks: usize = report
        .rows()
        .iter()
        .map(|(metric, _)| {
            Condition::ALL
                .iter()
                .filter(|&&c| report.get(metric, c).is_some())
                .count()
        })
        .sum();
    assert_eq!(checks, 58, "checks");
    let failed: Vec<String> = report
        .failed()
        .map(|c| {
            format!(
                "{} ({}): {:?} not in {}",
                c.metric,
                c.condition.name(),
                c.value,
                c.bound
            )
        })
        .collect();
    assert!(
        failed.is_empty(),
        "{} failed:\n  {}",
        failed.len(),
        failed.join("\n  ")
    );
}
