//! The law's output is finite and within the bank limit for every input,
//! including the degenerate ones the law guards against (the UAV exactly
//! over the target, a target much faster than the UAV, ψ̃ at 0 and ±π).

use std::f64::consts::PI;

use gtt_guidance::{
    Direction, GroundSpeedModel, MovingPathLaw, MovingPathParams, TargetKinematics, TrackingInput,
    TrackingLaw, TurnConversion,
};
use proptest::prelude::*;

fn params() -> impl Strategy<Value = MovingPathParams> {
    (
        1.0..2000.0f64,
        any::<bool>(),
        1e-4..10.0f64,
        1e-9..1e-1f64,
        0.01..1.5f64,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(
            |(radius_m, cw, g1, g2, bank, exact, heading)| MovingPathParams {
                radius_m,
                direction: if cw { Direction::Cw } else { Direction::Ccw },
                g1,
                g2,
                bank_limit_rad: bank,
                ground_speed: if exact {
                    GroundSpeedModel::WindTriangle
                } else {
                    GroundSpeedModel::Paper
                },
                turn: if heading {
                    TurnConversion::HeadingRate
                } else {
                    TurnConversion::Paper
                },
                gravity_mps2: 9.80665,
            },
        )
}

fn input() -> impl Strategy<Value = TrackingInput> {
    (
        (-5e4..5e4f64, -5e4..5e4f64, -20.0..20.0f64, 0.1..80.0f64),
        (-60.0..60.0f64, -60.0..60.0f64),
        (
            -5e4..5e4f64,
            -5e4..5e4f64,
            -80.0..80.0f64,
            -80.0..80.0f64,
            -20.0..20.0f64,
            -3.0..3.0f64,
        ),
        prop_oneof![Just(0u8), Just(1), Just(2), Just(3)],
    )
        .prop_map(|(uav, wind, tgt, special)| {
            let mut i = TrackingInput {
                uav_n_m: uav.0,
                uav_e_m: uav.1,
                course_rad: uav.2,
                airspeed_mps: uav.3,
                wind_n_mps: wind.0,
                wind_e_mps: wind.1,
                target: TargetKinematics {
                    n_m: tgt.0,
                    e_m: tgt.1,
                    vn_mps: tgt.2,
                    ve_mps: tgt.3,
                    speed_rate_mps2: tgt.4,
                    course_rate_rps: tgt.5,
                },
            };
            match special {
                // Exactly over the target.
                1 => {
                    i.uav_n_m = i.target.n_m;
                    i.uav_e_m = i.target.e_m;
                }
                // Target much faster than the UAV.
                2 => {
                    i.target.vn_mps = 3.0 * i.airspeed_mps + 10.0;
                }
                // Still air, still target: the plainest case.
                3 => {
                    i.wind_n_mps = 0.0;
                    i.wind_e_mps = 0.0;
                    i.target.vn_mps = 0.0;
                    i.target.ve_mps = 0.0;
                }
                _ => {}
            }
            i
        })
}

fn check(law: &MovingPathLaw, i: &TrackingInput) -> Result<(), TestCaseError> {
    let t = law
        .evaluate(i)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let limit = law.params().bank_limit_rad;
    for (name, v) in [
        ("psi_sf", t.psi_sf_rad),
        ("y1", t.y1_m),
        ("psibar", t.psibar_rad),
        ("psibar_d", t.psibar_d_rad),
        ("psi_tilde", t.psi_tilde_rad),
        ("sdot", t.sdot_mps),
        ("p", t.p),
        ("gamma", t.gamma),
        ("psidot", t.psidot_cmd_rps),
        ("bank", t.bank_cmd_rad),
        ("v_t", t.ground_speed_mps),
    ] {
        prop_assert!(v.is_finite(), "{name} = {v} for {i:?}");
    }
    prop_assert!(
        t.bank_cmd_rad.abs() <= limit,
        "bank {} beyond {limit}",
        t.bank_cmd_rad
    );
    prop_assert!(t.psi_tilde_rad > -PI && t.psi_tilde_rad <= PI);
    let cmd = law
        .command(i)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(cmd.bank_cmd_rad.to_bits(), t.bank_cmd_rad.to_bits());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4096))]

    #[test]
    fn finite_and_within_the_bank_limit(p in params(), i in input()) {
        let law = MovingPathLaw::new(p).unwrap();
        check(&law, &i)?;
    }

    /// ψ̃ = 0 exactly and ψ̃ = ±π: the course set from the law's own terms.
    #[test]
    fn finite_at_psi_tilde_zero_and_pi(p in params(), i in input(), which in 0..3u8) {
        let law = MovingPathLaw::new(p).unwrap();
        let offset = match which { 0 => 0.0, 1 => PI, _ => -PI };
        // ψ̄_d depends on the course through V_t (wind): iterate to the fixed
        // point course = ψ_sf + ψ̄_d(course) + offset.
        let mut i2 = i;
        for _ in 0..8 {
            let t = law.evaluate(&i2).unwrap();
            i2.course_rad = t.psi_sf_rad + t.psibar_d_rad + offset;
        }
        check(&law, &i2)?;
    }
}

#[test]
fn psi_tilde_zero_is_smooth() {
    // ψ̇ is continuous through ψ̃ = 0 (the series of sin x/x and
    // (1 − cos x)/x): |ψ̇(δ) − ψ̇(0)| ≤ L|δ| with L = 1 s⁻¹, well above the
    // law's slope here (g₁ + g₂V_t|y₁| + … ≈ 0.3 s⁻¹). Still air, so the
    // course does not move ψ̄_d.
    let law = MovingPathLaw::new(MovingPathParams::paper(Direction::Cw)).unwrap();
    let base = TrackingInput {
        uav_n_m: 320.0,
        uav_e_m: -40.0,
        airspeed_mps: 18.0,
        target: TargetKinematics {
            vn_mps: 5.0,
            ve_mps: 3.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let t = law.evaluate(&base).unwrap();
    let at = |offset: f64| {
        law.evaluate(&TrackingInput {
            course_rad: t.psi_sf_rad + t.psibar_d_rad + offset,
            ..base
        })
        .unwrap()
    };
    let zero = at(0.0);
    assert!(zero.psi_tilde_rad.abs() < 1e-12);
    for off in [1e-12, -1e-12, 1e-9, -1e-9, 1e-7, -1e-5] {
        let jump = (at(off).psidot_cmd_rps - zero.psidot_cmd_rps).abs();
        assert!(
            jump <= 1.0 * off.abs() + 1e-15,
            "δ = {off:e}: ψ̇ moved by {jump:e}"
        );
    }
}
