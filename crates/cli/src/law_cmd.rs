//! `gtt law`: the moving-path law on JSON lines, every intermediate term
//! out. Golden vectors for anyone porting the law.

use std::io::{BufRead, Write};

use gtt_guidance::law::STANDARD_GRAVITY_MPS2;
use gtt_guidance::{
    Direction, GroundSpeedModel, GuidanceError, MovingPathLaw, MovingPathParams, TargetKinematics,
    TrackingInput, TurnConversion,
};
use serde::{Deserialize, Serialize};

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
A bad line (not UTF-8, not JSON, a field missing, unknown or given twice, a
value outside the law's numeric domain, which names every such field) gets an
error on stderr naming its line and field; the other lines still run, no
output value is ever non-finite, and the exit code is 1 if any line failed.

Example:
  echo '{\"x_m\":-500,\"y_m\":0,\"course_rad\":0,\"airspeed_mps\":18,\"wind_n_mps\":0,\"wind_e_mps\":0,\"target_n_m\":0,\"target_e_m\":0,\"target_vn_mps\":0,\"target_ve_mps\":0,\"target_accel_mps2\":0,\"target_course_rate_rps\":0,\"radius_m\":200,\"direction\":\"cw\",\"g1\":0.25,\"g2\":3e-5,\"bank_limit_rad\":0.4363}' | gtt law";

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

/// One input line. Every field is required but `ground_speed` and `turn`;
/// unknown and duplicate fields are errors.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    x_m: Num,
    y_m: Num,
    course_rad: Num,
    airspeed_mps: Num,
    wind_n_mps: Num,
    wind_e_mps: Num,
    target_n_m: Num,
    target_e_m: Num,
    target_vn_mps: Num,
    target_ve_mps: Num,
    target_accel_mps2: Num,
    target_course_rate_rps: Num,
    radius_m: Num,
    g1: Num,
    g2: Num,
    bank_limit_rad: Num,
    direction: Direction,
    #[serde(default)]
    ground_speed: GroundSpeedModel,
    #[serde(default)]
    turn: TurnConversion,
}

/// A JSON number as f64, named "a number" in errors.
struct Num(f64);

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Num;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a number")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Num, E> {
                Ok(Num(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Num, E> {
                Ok(Num(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Num, E> {
                Ok(Num(v as f64))
            }
        }
        d.deserialize_f64(V)
    }
}

/// serde_json's message of a field error, as "field `x`: what".
fn field_error(path: &str, inner: &serde_json::Error) -> String {
    let text = inner.to_string();
    // Drop serde_json's " at line 1 column 12": the line is the input's.
    let text = text.split(" at line ").next().unwrap_or(&text).to_owned();
    if let Some(name) = text
        .strip_prefix("unknown field `")
        .and_then(|r| r.split('`').next())
    {
        return format!("field `{name}`: unknown (see `gtt law --help` for the fields)");
    }
    if let Some(name) = text
        .strip_prefix("missing field `")
        .and_then(|r| r.split('`').next())
    {
        return format!("field `{name}`: missing (a value is required)");
    }
    if let Some(name) = text
        .strip_prefix("duplicate field `")
        .and_then(|r| r.split('`').next())
    {
        return format!("field `{name}`: given twice");
    }
    let what = match text
        .strip_prefix("invalid type: ")
        .and_then(|r| r.split_once(", expected "))
    {
        Some((got, expected)) => format!("expected {expected}, got {got}"),
        None => text,
    };
    if path.is_empty() || path == "." {
        what
    } else {
        format!("field `{path}`: {what}")
    }
}

/// Evaluates one line; the error names the field.
fn evaluate(line_no: usize, text: &str) -> Result<Output, String> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("not valid JSON: {e}"))?;
    if !value.is_object() {
        return Err("expected a JSON object".into());
    }
    // Duplicate keys are lost in a Value: parse the text itself.
    let i: Input = serde_path_to_error::deserialize(&mut serde_json::Deserializer::from_str(text))
        .map_err(|e| field_error(&e.path().to_string(), e.inner()))?;
    let input = TrackingInput {
        uav_n_m: i.x_m.0,
        uav_e_m: i.y_m.0,
        course_rad: i.course_rad.0,
        airspeed_mps: i.airspeed_mps.0,
        wind_n_mps: i.wind_n_mps.0,
        wind_e_mps: i.wind_e_mps.0,
        target: TargetKinematics {
            n_m: i.target_n_m.0,
            e_m: i.target_e_m.0,
            vn_mps: i.target_vn_mps.0,
            ve_mps: i.target_ve_mps.0,
            speed_rate_mps2: i.target_accel_mps2.0,
            course_rate_rps: i.target_course_rate_rps.0,
        },
    };
    let law = MovingPathLaw::new(MovingPathParams {
        radius_m: i.radius_m.0,
        direction: i.direction,
        g1: i.g1.0,
        g2: i.g2.0,
        bank_limit_rad: i.bank_limit_rad.0,
        ground_speed: i.ground_speed,
        turn: i.turn,
        gravity_mps2: STANDARD_GRAVITY_MPS2,
    });
    // Name every field outside the numeric domain, the parameters' and the
    // state's together (the state is validated here only when the
    // parameters already failed; otherwise `evaluate` does it).
    let law = law.map_err(|e| {
        match (e, input.validate()) {
            (
                GuidanceError::OutsideDomain { fields: a },
                Err(GuidanceError::OutsideDomain { fields: b }),
            ) => GuidanceError::OutsideDomain { fields: a.union(b) },
            (e, _) => e,
        }
        .to_string()
    })?;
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
    let mut input = stdin.lock();
    let mut bytes = Vec::new();
    let mut line_no = 0usize;
    loop {
        bytes.clear();
        match input.read_until(b'\n', &mut bytes) {
            Ok(0) => break,
            Ok(_) => {}
            Err(e) => {
                eprintln!("stdin line {}: cannot read: {e}", line_no + 1);
                return exit::FAILED;
            }
        }
        line_no += 1;
        // A line that is not UTF-8 is that line's error; the next still run.
        let text = match std::str::from_utf8(&bytes) {
            Ok(t) => t.trim_end_matches(['\n', '\r']),
            Err(e) => {
                failed += 1;
                eprintln!(
                    "stdin line {line_no}: not UTF-8 text (invalid byte at column {})",
                    e.valid_up_to() + 1
                );
                continue;
            }
        };
        if text.trim().is_empty() {
            continue;
        }
        match evaluate(line_no, text) {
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
