//! The fixed-point lost-comm loiter's entry, flown through the whole loop
//! on `scripts/link_outage.toml` (kinematic plant): a 10 s outage while
//! the aircraft tracks a cw circle about a slow target, the loiter cw
//! about the ground station 1.2 km away. Where the outage finds the
//! aircraft on its circle is luck: heading north, the shortest turn
//! toward the loiter's point is to the left, against both circles; heading
//! south it is to the right. The loiter joins its circle turning the way
//! the circle goes, so the outage costs the same whichever way the
//! aircraft was heading.

#![allow(clippy::unwrap_used, missing_docs)]

mod support;

/// y1 RMS after settling of `link_outage.toml` on `seed`.
fn y1_rms(seed: i64) -> f64 {
    let e = support::fly_edited("link_outage.toml", |doc| {
        doc["seed"] = toml_edit::value(seed);
    });
    eprintln!(
        "seed {seed}: y1 rms {:.2} m, max {:.2} m",
        e.y1_rms_m, e.y1_max_m
    );
    e.y1_rms_m
}

#[test]
fn a_ten_second_outage_costs_the_same_whichever_way_the_aircraft_was_heading() {
    // Seed 1 meets the outage heading north (the shortest turn to the
    // loiter is ccw), seed 5 heading south (it is cw).
    let north = y1_rms(1);
    let south = y1_rms(5);
    assert!(
        north <= 1.25 * south,
        "heading north: y1 rms {north:.2} m against {south:.2} m heading south"
    );
}
