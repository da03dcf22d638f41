//! One evaluation of the seed's law (goal < 1 µs, no allocation:
//! docs/design.md, 'Performance goals').

#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use gtt_guidance::{Direction, MovingPathLaw, MovingPathParams, TargetKinematics, TrackingInput};

fn law_evaluation(c: &mut Criterion) {
    let law = MovingPathLaw::new(MovingPathParams::paper(Direction::Cw)).expect("valid params");
    let input = TrackingInput {
        uav_n_m: -350.0,
        uav_e_m: 120.0,
        course_rad: 0.7,
        airspeed_mps: 18.0,
        wind_n_mps: 2.8,
        wind_e_mps: 1.0,
        target: TargetKinematics {
            n_m: 10.0,
            e_m: -5.0,
            vn_mps: 7.5,
            ve_mps: -1.2,
            speed_rate_mps2: 0.1,
            course_rate_rps: 0.02,
        },
    };
    c.bench_function("moving_path_law_evaluate", |b| {
        b.iter(|| law.evaluate(black_box(&input)))
    });
}

criterion_group!(benches, law_evaluation);
criterion_main!(benches);
