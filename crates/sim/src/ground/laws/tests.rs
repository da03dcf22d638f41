//! Building a law by name from its script fields.

use gtt_guidance::{TargetKinematics, TrackingInput};

use super::{LawFieldsError, LawSpec, build_named};

fn table(text: &str) -> toml::Table {
    toml::from_str(text).unwrap()
}

fn refusal(law: &str, fields: &str) -> Vec<(String, String)> {
    match build_named(law, table(fields)) {
        Err(LawFieldsError::Fields(f)) => f,
        Err(e) => panic!("refused for another reason: {e}"),
        Ok(_) => panic!("built {law} from {fields}"),
    }
}

fn one(field: &str, message: &str) -> Vec<(String, String)> {
    vec![(field.to_owned(), message.to_owned())]
}

#[test]
fn an_unknown_law_is_refused_with_the_nearest_name() {
    assert_eq!(
        refusal("orbt", "radius_m = 200.0"),
        one(
            "law",
            "unknown law `orbt` (did you mean \"orbit\"?); the laws are moving-path, lgvf, orbit, npfg, npfg-moving, l1, l1-moving, external"
        )
    );
}

#[test]
fn an_unknown_field_is_refused_with_the_scripts_did_you_mean() {
    assert_eq!(
        refusal("orbit", "radius_m = 200.0\nk_orbt = 2.0"),
        one(
            "k_orbt",
            "unknown field `k_orbt` (did you mean `k_orbit`?): law = \"orbit\" takes k_course_rps, k_orbit; every law takes radius_m, direction, bank_limit_deg, latency_compensation, placement, turn_commitment"
        )
    );
    let e = build_named("lgvf", table("radius_m = 200.0\nk_orbit = 2.0"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.starts_with("field `k_orbit`: unknown field `k_orbit`")
            && e.contains("law = \"lgvf\" takes k_course_rps;"),
        "{e}"
    );
}

#[test]
fn out_of_range_and_missing_fields_are_refused_with_the_scripts_ranges() {
    assert_eq!(
        refusal("orbit", "radius_m = 10.0\nk_orbit = 50.0"),
        vec![
            (
                "radius_m".to_owned(),
                "= 10: must be in [20, 5000] m".to_owned()
            ),
            ("k_orbit".to_owned(), "= 50: must be in (0, 20]".to_owned()),
        ]
    );
    assert_eq!(
        refusal("moving-path", "radius_m = 200.0\nbank_limit_deg = 70.0"),
        one("bank_limit_deg", "= 70: must be in (0, 60] deg")
    );
    assert_eq!(
        refusal("lgvf", "k_course_rps = 0.3"),
        one("radius_m", "missing field `radius_m`")
    );
    assert_eq!(
        refusal("orbit", "radius_m = 200.0\nlaw = \"lgvf\""),
        one("law", "the law is named apart from its fields")
    );
}

#[test]
fn every_law_builds_and_commands_a_finite_bank_within_its_limit() {
    let limit = 25f64.to_radians();
    // The external law is a process gtt starts for a flight, not a pure
    // law to build here (tests/cli/external_law.rs flies it).
    for name in LawSpec::NAMES
        .iter()
        .filter(|n| **n != super::external::NAME)
    {
        let law = build_named(name, table("radius_m = 200.0\nbank_limit_deg = 25.0")).unwrap();
        assert_eq!(law.name(), *name);
        for (n, e, course) in [(-500.0, 0.0, 0.0), (200.0, 0.0, 1.5), (30.0, -40.0, 3.0)] {
            let input = TrackingInput {
                uav_n_m: n,
                uav_e_m: e,
                course_rad: course,
                airspeed_mps: 18.0,
                wind_n_mps: 3.0,
                wind_e_mps: -2.0,
                target: TargetKinematics {
                    n_m: 0.0,
                    e_m: 0.0,
                    vn_mps: 4.0,
                    ve_mps: 1.0,
                    speed_rate_mps2: 0.0,
                    course_rate_rps: 0.0,
                },
            };
            let c = law.command(&input).unwrap();
            assert!(c.psidot_cmd_rps.is_finite(), "{name}");
            assert!(
                c.bank_cmd_rad.is_finite() && c.bank_cmd_rad.abs() <= limit + 1e-12,
                "{name}: {}",
                c.bank_cmd_rad
            );
        }
    }
}

#[test]
fn the_autopilots_parameters_are_refused_outside_their_sources_ranges() {
    assert_eq!(
        refusal(
            "npfg",
            "radius_m = 200.0\nnpfg_period = 0.5\nnpfg_damping = 1.5\nnpfg_roll_tc = 3.0\nnpfg_period_sf = 0.5"
        ),
        vec![
            (
                "npfg_period".to_owned(),
                "= 0.5: must be in [1, 100] s".to_owned()
            ),
            (
                "npfg_damping".to_owned(),
                "= 1.5: must be in [0.1, 1]".to_owned()
            ),
            (
                "npfg_roll_tc".to_owned(),
                "= 3: must be in [0, 2] s".to_owned()
            ),
            (
                "npfg_period_sf".to_owned(),
                "= 0.5: must be in [1, 10]".to_owned()
            ),
        ]
    );
    assert_eq!(
        refusal(
            "l1-moving",
            "radius_m = 200.0\nnavl1_period = 0.0\nnavl1_damping = 0.5"
        ),
        vec![
            (
                "navl1_period".to_owned(),
                "= 0: must be in [1, 60] s".to_owned()
            ),
            (
                "navl1_damping".to_owned(),
                "= 0.5: must be in [0.6, 1]".to_owned()
            ),
        ]
    );
    // A parameter of the other autopilot is named as unknown, with the
    // law's own list.
    let e = build_named("l1", table("radius_m = 200.0\nnpfg_period = 10.0"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("unknown field `npfg_period`")
            && e.contains("law = \"l1\" takes navl1_period, navl1_damping;"),
        "{e}"
    );
    // The sources' defaults build, in both frames.
    for name in ["npfg", "npfg-moving", "l1", "l1-moving"] {
        assert_eq!(
            build_named(name, table("radius_m = 200.0")).unwrap().name(),
            name
        );
    }
}
