//! `gtt law`: the moving-path law on JSON lines, every intermediate term
//! out. Golden vectors for anyone porting the law.

use std::io::{BufRead, Write};

use gtt_guidance::law::STANDARD_GRAVITY_MPS2;
use gtt_guidance::{
    Direction, GroundSpeedModel, MovingPathLaw, MovingPathParams, TargetKinematics, TrackingInput,
    TurnConversion,
};
use serde::Serialize;
use serde_json::{Map, Value};

use crate::exit;

pub const HELP: &str = "Input: one JSON object per line with the numeric fields
  x_m y_m course_rad airspeed_mps wind_n_mps wind_e_mps
  target_n_m target_e_m target_vn_mps target_ve_mps target_accel_mps2 target_course_rate_rps
  radius_m g1 g2 bank_limit_rad
and direction (\"cw\" | \"ccw\"); optional ground_speed (\"seed\" | \"wind-triangle\", default \"seed\")
and turn (\"seed\" | \"heading-rate\", default \"seed\").
x_m and y_m are the UAV's north and east position.

Output: one JSON object per good line, with its input line number and
  psi_sf_rad y1_m psibar_rad psibar_d_rad psi_tilde_rad sdot_mps p gamma
  psidot_cmd_rps bank_cmd_rad ground_speed_mps guard
A bad line gets an error on stderr naming its line and field; the other lines
still run, and the exit code is 1 if any line failed.

Example:
  echo '{\"x_m\":-500,\"y_m\":0,\"course_rad\":0,\"airspeed_mps\":18,\"wind_n_mps\":0,\"wind_e_mps\":0,\"target_n_m\":0,\"target_e_m\":0,\"target_vn_mps\":0,\"target_ve_mps\":0,\"target_accel_mps2\":0,\"target_course_rate_rps\":0,\"radius_m\":200,\"direction\":\"cw\",\"g1\":0.25,\"g2\":3e-5,\"bank_limit_rad\":0.4363}' | gtt law";

const NUMERIC: [&str; 16] = [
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
    "bank_limit_rad",
];

#[derive(Serialize)]
struct Output {
    line: usize,
    psi_sf_rad: f64,
    y1_m: f64,
    psibar_rad: f64,
    psibar_d_rad: f64,
    psi_tilde_rad: f64,
    sdot_mps: f64,
    p: f64,
    gamma: f64,
    psidot_cmd_rps: f64,
    bank_cmd_rad: f64,
    ground_speed_mps: f64,
    guard: String,
}

fn number(obj: &Map<String, Value>, field: &str) -> Result<f64, String> {
    match obj.get(field) {
        None => Err(format!("field `{field}`: missing (a number is required)")),
        Some(Value::Number(n)) => n
            .as_f64()
            .ok_or_else(|| format!("field `{field}`: {n} is not representable as f64")),
        Some(other) => Err(format!("field `{field}`: expected a number, got {other}")),
    }
}

fn choice<'a>(
    obj: &'a Map<String, Value>,
    field: &str,
    allowed: &[&str],
    default: Option<&'a str>,
) -> Result<&'a str, String> {
    match obj.get(field) {
        None => default
            .ok_or_else(|| format!("field `{field}`: missing (one of {})", allowed.join(", "))),
        Some(Value::String(s)) if allowed.contains(&s.as_str()) => Ok(s),
        Some(other) => Err(format!(
            "field `{field}`: {other} is not one of {}",
            allowed.join(", ")
        )),
    }
}

/// Evaluates one line; the error names the field.
fn evaluate(line_no: usize, text: &str) -> Result<Output, String> {
    let value: Value = serde_json::from_str(text).map_err(|e| format!("not valid JSON: {e}"))?;
    let Value::Object(obj) = value else {
        return Err("expected a JSON object".into());
    };
    for key in obj.keys() {
        if !NUMERIC.contains(&key.as_str())
            && !["direction", "ground_speed", "turn"].contains(&key.as_str())
        {
            return Err(format!(
                "field `{key}`: unknown (see `gtt law --help` for the fields)"
            ));
        }
    }
    let mut v = [0.0; 16];
    for (slot, field) in v.iter_mut().zip(NUMERIC) {
        *slot = number(&obj, field)?;
    }
    let direction = match choice(&obj, "direction", &["cw", "ccw"], None)? {
        "cw" => Direction::Cw,
        _ => Direction::Ccw,
    };
    let ground_speed = match choice(
        &obj,
        "ground_speed",
        &["seed", "wind-triangle"],
        Some("seed"),
    )? {
        "seed" => GroundSpeedModel::Seed,
        _ => GroundSpeedModel::WindTriangle,
    };
    let turn = match choice(&obj, "turn", &["seed", "heading-rate"], Some("seed"))? {
        "seed" => TurnConversion::Seed,
        _ => TurnConversion::HeadingRate,
    };
    let law = MovingPathLaw::new(MovingPathParams {
        radius_m: v[12],
        direction,
        g1: v[13],
        g2: v[14],
        bank_limit_rad: v[15],
        ground_speed,
        turn,
        gravity_mps2: STANDARD_GRAVITY_MPS2,
    })
    .map_err(|e| e.to_string())?;
    let input = TrackingInput {
        uav_n_m: v[0],
        uav_e_m: v[1],
        course_rad: v[2],
        airspeed_mps: v[3],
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
    let t = law.evaluate(&input).map_err(|e| e.to_string())?;
    Ok(Output {
        line: line_no,
        psi_sf_rad: t.psi_sf_rad,
        y1_m: t.y1_m,
        psibar_rad: t.psibar_rad,
        psibar_d_rad: t.psibar_d_rad,
        psi_tilde_rad: t.psi_tilde_rad,
        sdot_mps: t.sdot_mps,
        p: t.p,
        gamma: t.gamma,
        psidot_cmd_rps: t.psidot_cmd_rps,
        bank_cmd_rad: t.bank_cmd_rad,
        ground_speed_mps: t.ground_speed_mps,
        guard: t.guards.to_string(),
    })
}

pub fn run() -> u8 {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut failed = 0usize;
    for (i, line) in stdin.lock().lines().enumerate() {
        let line_no = i + 1;
        let text = match line {
            Ok(t) => t,
            Err(e) => {
                eprintln!("stdin line {line_no}: cannot read: {e}");
                return exit::FAILED;
            }
        };
        if text.trim().is_empty() {
            continue;
        }
        match evaluate(line_no, &text) {
            Ok(o) => {
                let json = serde_json::to_string(&o).unwrap_or_default();
                if writeln!(out, "{json}").is_err() {
                    return exit::FAILED;
                }
            }
            Err(e) => {
                failed += 1;
                eprintln!("stdin line {line_no}: {e}");
            }
        }
    }
    if out.flush().is_err() {
        return exit::FAILED;
    }
    if failed > 0 { exit::FAILED } else { exit::OK }
}
