//! `gtt law`: golden vectors on JSON lines, errors naming line and field.

use std::io::Write;
use std::process::Stdio;

use crate::support::{gtt, stderr, stdout};

const BASE: &str = r#""course_rad":1.5707963267948966,"airspeed_mps":18,"wind_n_mps":0,"wind_e_mps":0,"target_n_m":0,"target_e_m":0,"target_vn_mps":0,"target_ve_mps":0,"target_accel_mps2":0,"target_course_rate_rps":0,"radius_m":200,"direction":"cw","g1":0.25,"g2":3e-5,"bank_limit_rad":0.4363323129985824"#;

fn law(input: &str) -> std::process::Output {
    let mut child = gtt()
        .arg("law")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn on_the_circle_gives_the_circle_turn_rate() {
    // North of a still target at R, flying East (cw tangent): y₁ = 0,
    // ψ̃ = 0, ψ̇ = V/R = 0.09 rad/s, φ = atan(V²/(gR)) = 9.38°.
    let o = law(&format!("{{\"x_m\":200,\"y_m\":0,{BASE}}}\n"));
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(v["line"], 1);
    assert!(v["y1_m"].as_f64().unwrap().abs() < 1e-9);
    assert!(v["psi_tilde_rad"].as_f64().unwrap().abs() < 1e-12);
    assert!((v["psidot_cmd_rps"].as_f64().unwrap() - 0.09).abs() < 1e-12);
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
