//! The law evaluates without touching the heap (a flight computer's
//! control loop must not allocate): counted with a global allocator that
//! records every allocation made on the thread that evaluates the law.
//!
//! Only that thread counts: the test harness's own threads (its main
//! thread waiting for results, its output capture) may allocate at any
//! moment, and counting them made the test fail on a loaded machine
//! with allocations the law never made.

#![allow(clippy::unwrap_used, missing_docs)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use gtt_guidance::path::{FlightVelocity, MovingPath, PathShape};
use gtt_guidance::{
    CircleFrame, Direction, L1Law, L1Params, LgvfLaw, LgvfParams, MovingPathLaw, MovingPathParams,
    NpfgLaw, NpfgParams, OrbitFollower, OrbitParams, TargetKinematics, TrackingInput, TrackingLaw,
};

struct Counting;

thread_local! {
    // Const-initialised cells of `Copy` types: reading them never
    // allocates and registers no destructor, so the allocator may use them.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Allocations made so far on the calling thread.
fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: defers to the system allocator; only counts.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: a thread being torn down has no cell left to count in.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn law_and_error_space_do_not_allocate() {
    let law = MovingPathLaw::new(MovingPathParams::paper(Direction::Ccw)).unwrap();
    let orbit = OrbitFollower::new(OrbitParams::new(150.0, Direction::Cw)).unwrap();
    // The rivals, every form: evaluated through the trait, as the runner
    // does (a `dyn` call allocates nothing either).
    let rivals: [&dyn TrackingLaw; 5] = [
        &LgvfLaw::new(LgvfParams::new(150.0, Direction::Cw)).unwrap(),
        &NpfgLaw::new(NpfgParams::new(150.0, Direction::Ccw, CircleFrame::Loiter)).unwrap(),
        &NpfgLaw::new(NpfgParams::new(150.0, Direction::Cw, CircleFrame::Moving)).unwrap(),
        &L1Law::new(L1Params::new(150.0, Direction::Ccw, CircleFrame::Loiter)).unwrap(),
        &L1Law::new(L1Params::new(150.0, Direction::Cw, CircleFrame::Moving)).unwrap(),
    ];
    let path = MovingPath::new(
        PathShape::Helix {
            radius_m: 120.0,
            direction: Direction::Cw,
            climb_rad: 0.1,
        },
        nalgebra::Vector3::zeros(),
        nalgebra::Vector3::new(3.0, 1.0, 0.0),
    )
    .unwrap();
    let mut input = TrackingInput {
        uav_n_m: 400.0,
        uav_e_m: -30.0,
        airspeed_mps: 18.0,
        wind_n_mps: 3.0,
        target: TargetKinematics {
            vn_mps: 6.0,
            speed_rate_mps2: 0.1,
            ..Default::default()
        },
        ..Default::default()
    };
    // The counter sees this thread's allocations (else a pass proves nothing).
    let probe = allocations();
    drop(std::hint::black_box(Box::new(1_u64)));
    assert_eq!(allocations(), probe + 1, "the counting allocator counts");

    let before = allocations();
    let mut acc = 0.0;
    for k in 0..10_000 {
        input.course_rad = f64::from(k) * 1e-3;
        acc += law.evaluate(&input).unwrap().bank_cmd_rad;
        acc += orbit.command(&input).unwrap().bank_cmd_rad;
        for law in rivals {
            acc += law.command(&input).unwrap().bank_cmd_rad;
        }
        let e = path
            .errors(nalgebra::Vector3::new(100.0, f64::from(k) * 0.01, 2.0), 1.0)
            .unwrap();
        acc += path
            .error_rates(
                &e,
                FlightVelocity {
                    speed_mps: 18.0,
                    gamma_rad: 0.0,
                    course_rad: 0.2,
                },
            )
            .y1_dot_mps;
    }
    let after = allocations();
    assert!(acc.is_finite());
    assert_eq!(
        after - before,
        0,
        "the guidance code allocated {} times",
        after - before
    );
}
