//! The law evaluates without touching the heap (a flight computer's
//! control loop must not allocate): counted with a global allocator that
//! records every allocation in this test binary.

#![allow(clippy::unwrap_used, missing_docs)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use gtt_guidance::path::{FlightVelocity, MovingPath, PathShape};
use gtt_guidance::{
    Direction, MovingPathLaw, MovingPathParams, OrbitFollower, OrbitParams, TargetKinematics,
    TrackingInput, TrackingLaw,
};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: defers to the system allocator; only counts.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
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
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let mut acc = 0.0;
    for k in 0..10_000 {
        input.course_rad = f64::from(k) * 1e-3;
        acc += law.evaluate(&input).unwrap().bank_cmd_rad;
        acc += orbit.command(&input).unwrap().bank_cmd_rad;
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
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(acc.is_finite());
    assert_eq!(
        after - before,
        0,
        "the guidance code allocated {} times",
        after - before
    );
}
