//! The paper's flight on the kinematic plant (goal < 20 ms: docs/design.md,
//! 'Performance goals'),
//! with the log discarded and with the CSV written to memory; and the same
//! flight with the gimbal camera watching (`scripts/paper_camera.toml`),
//! for the camera stage's cost.

#![allow(missing_docs, clippy::unwrap_used)]

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use gtt_sim::aircraft::plant::KinematicPlant;
use gtt_sim::records::log::{CsvLog, NullLog};
use gtt_sim::runner::{RunOptions, run};
use gtt_sim::scenario::load;

fn paper_flight(c: &mut Criterion) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/paper_flight_test.toml");
    let s = load(&script).unwrap();
    let mut group = c.benchmark_group("paper_flight_kinematic");
    group.sample_size(30);
    group.bench_function("no_log", |b| {
        b.iter(|| {
            let mut plant = KinematicPlant::new(&s);
            let mut log = NullLog::default();
            run(&s, &mut plant, &mut log, RunOptions::default()).unwrap()
        })
    });
    group.bench_function("csv_in_memory", |b| {
        b.iter(|| {
            let mut plant = KinematicPlant::new(&s);
            let mut log = CsvLog::new(Vec::with_capacity(4 << 20)).unwrap();
            run(&s, &mut plant, &mut log, RunOptions::default()).unwrap()
        })
    });
    group.finish();
    let camera = load(&script.with_file_name("paper_camera.toml")).unwrap();
    let mut group = c.benchmark_group("paper_camera_kinematic");
    group.sample_size(30);
    group.bench_function("no_log", |b| {
        b.iter(|| {
            let mut plant = KinematicPlant::new(&camera);
            let mut log = NullLog::default();
            run(&camera, &mut plant, &mut log, RunOptions::default()).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, paper_flight);
criterion_main!(benches);
