//! `gtt law`: golden vectors on JSON lines, errors naming line and field.

use std::io::Write;
use std::process::Stdio;

use crate::support::{gtt, stderr, stdout};

const BASE: &str = r#""course_rad":1.5707963267948966,"airspeed_mps":18,"wind_n_mps":0,"wind_e_mps":0,"target_n_m":0,"target_e_m":0,"target_vn_mps":0,"target_ve_mps":0,"target_accel_mps2":0,"target_course_rate_rps":0,"radius_m":200,"direction":"cw","g1":0.25,"g2":3e-5,"bank_limit_rad":0.4363323129985824"#;

fn law(input: &str) -> std::process::Output {
    law_bytes(input.as_bytes())
}

#[test]
fn law_on_the_circle_commands_the_circle_s_turn_rate() {
    // North of a still target at R, flying East (cw tangent): y₁ = 0,
    // ψ̃ = 0, ψ̇ = V/R = 0.09 rad/s, φ = atan(V²/(gR)) = 9.38°.
    let o = law(&format!("{{\"x_m\":200,\"y_m\":0,{BASE}}}\n"));
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(v["line"], 1);
    assert!(v["y1_m"].as_f64().unwrap().abs() < 1e-9);
    assert!(v["psi_tilde_rad"].as_f64().unwrap().abs() < 1e-12);
    assert!((v["psidot_cmd_rps"].as_f64().unwrap() - 18.0 / 200.0).abs() < 1e-12);
    let bank = (18.0f64 * 18.0 / (9.80665 * 200.0)).atan();
    assert!((v["bank_cmd_rad"].as_f64().unwrap() - bank).abs() < 1e-12);
    assert_eq!(v["guard"], "none");
    for key in [
        "psi_sf_rad",
        "y1_m",
        "psibar_rad",
        "psibar_d_rad",
        "psi_tilde_rad",
        "sdot_mps",
        "p",
        "gamma",
        "psidot_cmd_rps",
        "bank_cmd_rad",
        "ground_speed_mps",
        "guard",
    ] {
        assert!(v.get(key).is_some(), "output lacks {key}");
    }
}

#[test]
fn bad_lines_are_reported_and_the_rest_still_run() {
    let input = format!(
        "{{\"x_m\":200,\"y_m\":0,{BASE}}}\n\
         {{\"x_m\":\"north\",\"y_m\":0,{BASE}}}\n\
         \n\
         {{\"y_m\":0,{BASE}}}\n\
         {{\"x_m\":1,\"y_m\":0,\"wat\":1,{BASE}}}\n\
         {{\"x_m\":500,\"y_m\":0,{}}}\n\
         not json\n\
         {{\"x_m\":-300,\"y_m\":40,{BASE}}}\n",
        BASE.replace("\"g1\":0.25", "\"g1\":-1")
    );
    let o = law(&input);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("stdin line 2: field `x_m`: expected a number"),
        "{e}"
    );
    assert!(e.contains("stdin line 4: field `x_m`: missing"), "{e}");
    assert!(e.contains("stdin line 5: field `wat`: unknown"), "{e}");
    assert!(e.contains("stdin line 6: `g1` must be > 0"), "{e}");
    assert!(e.contains("stdin line 7: not valid JSON"), "{e}");
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(
        (lines[0]["line"].as_u64(), lines[1]["line"].as_u64()),
        (Some(1), Some(8))
    );
}

/// `gtt law` on `input`, written from a thread so that a large input
/// cannot deadlock against a full stdout pipe.
fn law_bytes(input: &[u8]) -> std::process::Output {
    law_args(&[], input)
}

/// `gtt law ARGS…` on `input`.
fn law_args(args: &[&str], input: &[u8]) -> std::process::Output {
    let mut child = gtt()
        .arg("law")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || stdin.write_all(&input));
    let o = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    o
}

const NOMINAL: &str = r#"{"x_m":-500,"y_m":0,"course_rad":0,"airspeed_mps":18,"wind_n_mps":0,"wind_e_mps":0,"target_n_m":0,"target_e_m":0,"target_vn_mps":0,"target_ve_mps":0,"target_accel_mps2":0,"target_course_rate_rps":0,"radius_m":200,"direction":"cw","g1":0.25,"g2":3e-5,"bank_limit_rad":0.4363}"#;

#[test]
fn a_line_that_is_not_utf8_fails_alone() {
    let mut input = Vec::new();
    for bad in [&b"\xff\xfe{}"[..], b"{\"x_m\":\xc3\x28}"] {
        input.extend_from_slice(NOMINAL.as_bytes());
        input.push(b'\n');
        input.extend_from_slice(bad);
        input.push(b'\n');
    }
    input.extend_from_slice(NOMINAL.as_bytes());
    input.push(b'\n');
    let o = law_bytes(&input);
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 3, "{out}");
    for (k, n) in [1, 3, 5].iter().enumerate() {
        assert!(lines[k].starts_with(&format!("{{\"line\":{n},")), "{out}");
    }
    let e = stderr(&o);
    assert!(
        e.contains("stdin line 2: not UTF-8") && e.contains("stdin line 4: not UTF-8"),
        "{e}"
    );
}

#[test]
fn extreme_finite_inputs_never_give_a_non_finite_output() {
    // 10 000 lines, each with a few fields set to extreme finite values.
    let fields = [
        "x_m",
        "y_m",
        "course_rad",
        "airspeed_mps",
        "wind_n_mps",
        "wind_e_mps",
        "target_n_m",
        "target_e_m",
        "target_vn_mps",
        "target_ve_mps",
        "target_accel_mps2",
        "target_course_rate_rps",
        "radius_m",
        "g1",
        "g2",
    ];
    let extremes = [
        "1.7e308", "-1.7e308", "1e300", "1e154", "-1e154", "1e-300", "5e-324", "1e9", "-1e9",
        // Large but inside the domain.
        "1e4", "-1e4", "1e6", "-1e7", "1e-8", "0.0",
    ];
    let base: serde_json::Map<String, serde_json::Value> = serde_json::from_str(NOMINAL).unwrap();
    let mut text = String::new();
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = |n: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n as u64) as usize
    };
    for _ in 0..10_000 {
        let mut line = base.clone();
        for _ in 0..1 + next(3) {
            let f = fields[next(fields.len())];
            let v: serde_json::Value =
                serde_json::from_str(extremes[next(extremes.len())]).unwrap();
            line.insert(f.to_owned(), v);
        }
        text.push_str(&serde_json::to_string(&line).unwrap());
        text.push('\n');
    }
    let o = law_bytes(text.as_bytes());
    let out = stdout(&o);
    let e = stderr(&o);
    let answered = out.lines().count();
    let refused = e.lines().count();
    assert_eq!(answered + refused, 10_000, "every line answered once");
    assert!(
        answered > 1_000 && refused > 1_000,
        "{answered} / {refused}"
    );
    for l in out.lines() {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        for (k, x) in v.as_object().unwrap() {
            assert!(
                x.is_string() || x.as_f64().is_some_and(f64::is_finite),
                "{k} = {x} in {l}"
            );
        }
    }
    for l in e.lines() {
        assert!(
            l.contains("outside the law's numeric domain: `") || l.contains("must be > 0"),
            "{l}"
        );
    }
}

/// The state fields of [`BASE`] and [`NOMINAL`], without the law's.
const STATE: &str = r#""course_rad":1.5707963267948966,"airspeed_mps":18,"wind_n_mps":0,"wind_e_mps":0,"target_n_m":0,"target_e_m":0,"target_vn_mps":0,"target_ve_mps":0,"target_accel_mps2":0,"target_course_rate_rps":0"#;

/// `gtt law --law NAME` on `input`.
fn named(name: &str, input: &str) -> std::process::Output {
    law_args(&["--law", name], input.as_bytes())
}

#[test]
fn every_registered_law_commands_a_bank_within_its_limit() {
    let limit = 25f64.to_radians();
    // The external law is a process flown in a flight, not a pure law
    // `gtt law` evaluates (tests/cli/external_law.rs flies it).
    let pure = |n: &&&str| **n != gtt_sim::ground::laws::external::NAME;
    for name in gtt_sim::ground::laws::LawSpec::NAMES.iter().filter(pure) {
        let input = format!(
            "{{\"x_m\":200,\"y_m\":0,{STATE},\"radius_m\":200,\"direction\":\"cw\",\"bank_limit_deg\":25}}\n\
             {{\"x_m\":-500,\"y_m\":30,{STATE},\"radius_m\":200,\"bank_limit_deg\":25}}\n"
        );
        let o = named(name, &input);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let lines: Vec<serde_json::Value> = stdout(&o)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(lines.len(), 2, "{name}");
        for (k, v) in lines.iter().enumerate() {
            let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
            keys.sort_unstable();
            assert_eq!(
                keys,
                [
                    "bank_cmd_rad",
                    "bank_saturated",
                    "guard",
                    "line",
                    "psidot_cmd_rps"
                ],
                "{name}"
            );
            assert_eq!(v["line"].as_u64(), Some(k as u64 + 1));
            assert!(v["psidot_cmd_rps"].as_f64().unwrap().is_finite(), "{name}");
            let bank = v["bank_cmd_rad"].as_f64().unwrap();
            assert!(bank.abs() <= limit + 1e-12, "{name}: {bank}");
            assert!(v["bank_saturated"].is_boolean() && v["guard"].is_string());
        }
    }
}

#[test]
fn the_orbit_follower_takes_its_own_gains() {
    let line = |k: f64| {
        let o = named(
            "orbit",
            &format!(
                "{{\"x_m\":-300,\"y_m\":0,{STATE},\"radius_m\":200,\"k_orbit\":{k},\"k_course_rps\":0.3}}\n"
            ),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
        v["psidot_cmd_rps"].as_f64().unwrap()
    };
    assert!((line(0.5) - line(5.0)).abs() > 1e-6);
}

#[test]
fn moving_path_through_the_registry_banks_as_the_terms_do() {
    let states = [
        (200.0, 0.0, "\"wind_n_mps\":0,\"wind_e_mps\":0"),
        (-500.0, 30.0, "\"wind_n_mps\":4,\"wind_e_mps\":-3"),
        (120.0, -90.0, "\"wind_n_mps\":-5,\"wind_e_mps\":2"),
    ];
    let rad = serde_json::to_string(&25f64.to_radians()).unwrap();
    for model in [
        "\"ground_speed\":\"seed\",\"turn\":\"seed\"",
        "\"ground_speed\":\"wind-triangle\",\"turn\":\"heading-rate\"",
    ] {
        let mut terms = String::new();
        let mut by_name = String::new();
        for (x, y, wind) in states {
            let state = STATE.replace("\"wind_n_mps\":0,\"wind_e_mps\":0", wind);
            terms.push_str(&format!(
                "{{\"x_m\":{x},\"y_m\":{y},{state},\"radius_m\":200,\"direction\":\"ccw\",\"g1\":0.3,\"g2\":4e-5,\"bank_limit_rad\":{rad},{model}}}\n"
            ));
            by_name.push_str(&format!(
                "{{\"x_m\":{x},\"y_m\":{y},{state},\"radius_m\":200,\"direction\":\"ccw\",\"g1\":0.3,\"g2\":4e-5,\"bank_limit_deg\":25,{model}}}\n"
            ));
        }
        let (a, b) = (law(&terms), named("moving-path", &by_name));
        assert!(
            a.status.success() && b.status.success(),
            "{}{}",
            stderr(&a),
            stderr(&b)
        );
        let (a, b) = (stdout(&a), stdout(&b));
        assert_eq!(a.lines().count(), states.len());
        let mut saturated = false;
        for (t, n) in a.lines().zip(b.lines()) {
            let t: serde_json::Value = serde_json::from_str(t).unwrap();
            let n: serde_json::Value = serde_json::from_str(n).unwrap();
            for key in ["line", "psidot_cmd_rps", "bank_cmd_rad", "guard"] {
                assert_eq!(t[key], n[key], "{key}: {t} / {n}");
            }
            saturated |= n["bank_saturated"] == true;
        }
        assert!(saturated, "a state where the bank limit clips: {b}");
    }
}

#[test]
fn a_field_of_another_law_is_refused_with_the_scripts_message() {
    let input = format!(
        "{{\"x_m\":-300,\"y_m\":0,{STATE},\"radius_m\":200,\"k_orbit\":2}}\n\
         {{\"x_m\":-300,\"y_m\":0,{STATE},\"radius_m\":200}}\n"
    );
    let o = named("moving-path", &input);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        stderr(&o),
        "stdin line 1: field `k_orbit`: unknown field `k_orbit`: law = \"moving-path\" takes g1, g2, ground_speed, turn; every law takes radius_m, direction, bank_limit_deg, latency_compensation, placement, turn_commitment\n"
    );
    assert_eq!(stdout(&o).lines().count(), 1);
    assert!(stdout(&o).starts_with("{\"line\":2,"));
    let o = named(
        "orbit",
        &format!("{{\"x_m\":-300,\"y_m\":0,{STATE},\"radius_m\":200,\"k_orbt\":2}}\n"),
    );
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        stderr(&o),
        "stdin line 1: field `k_orbt`: unknown field `k_orbt` (did you mean `k_orbit`?): law = \"orbit\" takes k_course_rps, k_orbit; every law takes radius_m, direction, bank_limit_deg, latency_compensation, placement, turn_commitment\n"
    );
}

#[test]
fn named_mode_bad_lines_name_line_and_field_and_the_rest_still_run() {
    let input = format!(
        "{{\"x_m\":-300,\"y_m\":0,{STATE},\"radius_m\":200}}\n\
         {{\"y_m\":0,{STATE},\"radius_m\":200}}\n\
         {{\"x_m\":-300,\"y_m\":0,{STATE},\"radius_m\":10}}\n\
         {{\"x_m\":-300,\"y_m\":0,\"x_m\":1,{STATE},\"radius_m\":200}}\n\
         {{\"x_m\":-300,\"y_m\":0,{STATE},\"radius_m\":200,\"k_course_rps\":null}}\n\
         {{\"x_m\":-300,\"y_m\":0,{STATE}}}\n\
         [1]\n\
         {{\"x_m\":-300,\"y_m\":0,{}\"radius_m\":200}}\n\
         {{\"x_m\":-300,\"y_m\":0,{STATE},\"radius_m\":200}}\n",
        STATE
            .replace("\"airspeed_mps\":18,", "\"airspeed_mps\":-1,")
            .to_owned()
            + ","
    );
    let o = named("lgvf", &input);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    for want in [
        "stdin line 2: field `x_m`: missing (a value is required)",
        "stdin line 3: field `radius_m`: = 10: must be in [20, 5000] m",
        "stdin line 4: field `x_m`: given twice",
        "stdin line 5: field `k_course_rps`: expected a number, a string or a boolean, got null",
        "stdin line 6: field `radius_m`: missing field `radius_m`",
        "stdin line 7: expected a JSON object",
        "stdin line 8: `airspeed_mps` must be > 0, got -1",
    ] {
        assert!(e.contains(want), "{want} in {e}");
    }
    assert_eq!(e.lines().count(), 7, "{e}");
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2);
    assert!(lines[0].starts_with("{\"line\":1,") && lines[1].starts_with("{\"line\":9,"));
}

#[test]
fn an_unknown_law_name_is_a_usage_error() {
    let o = named("orbt", "");
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "error: --law: unknown law `orbt` (did you mean \"orbit\"?); the laws are moving-path, lgvf, orbit, npfg, npfg-moving, l1, l1-moving, external\n"
    );
}
