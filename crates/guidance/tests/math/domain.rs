//! The law on extreme finite inputs: every evaluation either gives finite
//! terms or an error that names the fields outside the numeric domain; and
//! the domain's own corners evaluate to finite terms.

use gtt_guidance::domain::{self, NAMES};
use gtt_guidance::{
    Direction, GroundSpeedModel, GuidanceError, MovingPathLaw, MovingPathParams, MovingPathTerms,
    TargetKinematics, TrackingInput, TurnConversion,
};

use crate::support::Cases;

/// Magnitudes from the smallest subnormal to the largest finite double.
const MAGNITUDES: [f64; 12] = [
    0.0,
    5e-324,
    1e-300,
    1e-8,
    1.0,
    18.0,
    1e4,
    1e8,
    1e154,
    1e300,
    1.7e308,
    f64::MAX,
];

fn pick(c: &mut Cases) -> f64 {
    let m = MAGNITUDES[(c.uniform(0.0, MAGNITUDES.len() as f64) as usize).min(11)];
    if c.uniform(0.0, 1.0) < 0.5 { -m } else { m }
}

fn terms_finite(t: &MovingPathTerms) -> bool {
    [
        t.rho_m,
        t.lambda_rad,
        t.psi_sf_rad,
        t.y1_m,
        t.ground_speed_mps,
        t.dground_speed_dcourse,
        t.psibar_rad,
        t.v_n_mps,
        t.psibar_d_rad,
        t.psi_tilde_rad,
        t.sdot_mps,
        t.rho_prime,
        t.p,
        t.gamma,
        t.psidot_cmd_rps,
        t.bank_turn_rate_rps,
        t.bank_cmd_rad,
    ]
    .iter()
    .all(|v| v.is_finite())
}

/// The inputs of a case by name, for checking what an error names.
fn value(name: &str, p: &MovingPathParams, i: &TrackingInput) -> f64 {
    match name {
        "x_m" => i.uav_n_m,
        "y_m" => i.uav_e_m,
        "course_rad" => i.course_rad,
        "airspeed_mps" => i.airspeed_mps,
        "wind_n_mps" => i.wind_n_mps,
        "wind_e_mps" => i.wind_e_mps,
        "target_n_m" => i.target.n_m,
        "target_e_m" => i.target.e_m,
        "target_vn_mps" => i.target.vn_mps,
        "target_ve_mps" => i.target.ve_mps,
        "target_accel_mps2" => i.target.speed_rate_mps2,
        "target_course_rate_rps" => i.target.course_rate_rps,
        "radius_m" => p.radius_m,
        "g1" => p.g1,
        "g2" => p.g2,
        "gravity_mps2" => p.gravity_mps2,
        _ => 0.0,
    }
}

fn case(c: &mut Cases, extreme: &[bool; 15]) -> (MovingPathParams, TrackingInput) {
    let mut v = [0.0; 15];
    let nominal = [
        -500.0, 30.0, 0.3, 18.0, 2.0, -3.0, 10.0, 20.0, 4.0, -1.0, 0.1, 0.01, 200.0, 0.25, 3e-5,
    ];
    for k in 0..15 {
        v[k] = if extreme[k] { pick(c) } else { nominal[k] };
    }
    let mut p = MovingPathParams::paper(if c.uniform(0.0, 1.0) < 0.5 {
        Direction::Cw
    } else {
        Direction::Ccw
    });
    p.radius_m = v[12].abs();
    p.g1 = v[13].abs();
    p.g2 = v[14].abs();
    if c.uniform(0.0, 1.0) < 0.5 {
        p.ground_speed = GroundSpeedModel::WindTriangle;
    }
    if c.uniform(0.0, 1.0) < 0.5 {
        p.turn = TurnConversion::HeadingRate;
    }
    let i = TrackingInput {
        uav_n_m: v[0],
        uav_e_m: v[1],
        course_rad: v[2],
        airspeed_mps: v[3].abs(),
        wind_n_mps: v[4],
        wind_e_mps: v[5],
        target: TargetKinematics {
            n_m: v[6],
            e_m: v[7],
            vn_mps: v[8],
            ve_mps: v[9],
            speed_rate_mps2: v[10],
            course_rate_rps: v[11],
        },
    };
    (p, i)
}

#[test]
fn extreme_finite_inputs_give_finite_terms_or_name_the_fields() {
    let mut c = Cases::new(0x0d0_a1e);
    let (mut finite, mut refused) = (0usize, 0usize);
    for n in 0..12_000 {
        // One, two or all fields extreme.
        let mut extreme = [false; 15];
        match n % 3 {
            0 => extreme[(c.uniform(0.0, 15.0) as usize).min(14)] = true,
            1 => {
                for _ in 0..2 {
                    extreme[(c.uniform(0.0, 15.0) as usize).min(14)] = true;
                }
            }
            _ => extreme = [true; 15],
        }
        let (p, i) = case(&mut c, &extreme);
        let result = MovingPathLaw::new(p).and_then(|law| law.evaluate(&i));
        match result {
            Ok(t) => {
                assert!(terms_finite(&t), "case {n}: {p:?} {i:?} gave {t:?}");
                finite += 1;
            }
            Err(GuidanceError::OutsideDomain { fields }) => {
                // Every field named is out of bounds.
                for name in fields.names() {
                    let v = value(name, &p, &i);
                    let (lo, hi) = domain::range(name);
                    assert!(!(lo..=hi).contains(&v.abs()), "case {n}: {name} = {v}");
                }
                assert!(!fields.is_empty());
                refused += 1;
            }
            // Zero gains, radius or airspeed: refused as before.
            Err(GuidanceError::NonPositive { .. }) => refused += 1,
            Err(e) => panic!("case {n}: {p:?} {i:?}: unexpected {e}"),
        }
    }
    assert!(finite > 2_000 && refused > 2_000, "{finite} / {refused}");
}

#[test]
fn every_corner_of_the_domain_is_finite() {
    // Each field at ± either end of its range, 20 000 of the 4^15 corners
    // sampled.
    let mut c = Cases::new(7);
    for n in 0..20_000 {
        let mut p = MovingPathParams::paper(Direction::Cw);
        let mut corner = |name: &str| {
            let (lo, hi) = domain::range(name);
            match (c.uniform(0.0, 4.0) as usize).min(3) {
                0 => hi,
                1 => -hi,
                2 => lo,
                _ => -lo,
            }
        };
        let positive = f64::abs;
        p.radius_m = positive(corner("radius_m"));
        p.g1 = positive(corner("g1"));
        p.g2 = positive(corner("g2"));
        let i = TrackingInput {
            uav_n_m: corner("x_m"),
            uav_e_m: corner("y_m"),
            course_rad: corner("course_rad"),
            airspeed_mps: positive(corner("airspeed_mps")),
            wind_n_mps: corner("wind_n_mps"),
            wind_e_mps: corner("wind_e_mps"),
            target: TargetKinematics {
                n_m: corner("target_n_m"),
                e_m: corner("target_e_m"),
                vn_mps: corner("target_vn_mps"),
                ve_mps: corner("target_ve_mps"),
                speed_rate_mps2: corner("target_accel_mps2"),
                course_rate_rps: corner("target_course_rate_rps"),
            },
        };
        if n % 2 == 1 {
            p.ground_speed = GroundSpeedModel::WindTriangle;
            p.turn = TurnConversion::HeadingRate;
        }
        let law = MovingPathLaw::new(p).unwrap();
        let t = law
            .evaluate(&i)
            .unwrap_or_else(|e| panic!("corner {n}: {p:?} {i:?}: {e}"));
        assert!(terms_finite(&t), "corner {n}: {p:?} {i:?} gave {t:?}");
    }
    assert_eq!(NAMES.len(), 17);
}
