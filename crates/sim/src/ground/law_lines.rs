//! JSON lines through a tracking law, for `gtt law`: golden vectors for
//! anyone porting a law. Each line is one JSON object, the aircraft and
//! target state beside the law's parameters; each result is one JSON
//! object, or an error that names the field at fault.
//!
//! - [`terms_line`]: the moving-path law with its parameters in the guidance
//!   crate's units, every intermediate term of the paper's law out;
//! - [`named_line`]: any registered law ([`crate::ground::laws`]) from the fields a
//!   script's `[guidance]` would hold, its turn command out.

use gtt_guidance::law::STANDARD_GRAVITY_MPS2;
use gtt_guidance::{
    Direction, GroundSpeedModel, GuidanceError, MovingPathLaw, MovingPathParams, TargetKinematics,
    TrackingInput, TurnConversion,
};
use serde::{Deserialize, Serialize};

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

/// The moving-path law's every term for one line (the fields of
/// `gtt law --help`), as one JSON object; the error names the field.
pub fn terms_line(line_no: usize, text: &str) -> Result<String, String> {
    terms(line_no, text).map(|o| serde_json::to_string(&o).unwrap_or_default())
}

fn terms(line_no: usize, text: &str) -> Result<Output, String> {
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

/// The state fields of a line: the aircraft's, the wind's, the target's.
#[derive(Deserialize)]
struct State {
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
}

/// The state fields of a line (`x_m`, `y_m`: the aircraft's north and
/// east position; its course and airspeed, the wind, the target's
/// kinematics), from their schema.
pub fn state_fields() -> &'static [&'static str] {
    crate::located::fields_of::<State>()
}

impl State {
    fn input(&self) -> TrackingInput {
        TrackingInput {
            uav_n_m: self.x_m.0,
            uav_e_m: self.y_m.0,
            course_rad: self.course_rad.0,
            airspeed_mps: self.airspeed_mps.0,
            wind_n_mps: self.wind_n_mps.0,
            wind_e_mps: self.wind_e_mps.0,
            target: TargetKinematics {
                n_m: self.target_n_m.0,
                e_m: self.target_e_m.0,
                vn_mps: self.target_vn_mps.0,
                ve_mps: self.target_ve_mps.0,
                speed_rate_mps2: self.target_accel_mps2.0,
                course_rate_rps: self.target_course_rate_rps.0,
            },
        }
    }
}

/// A registered law's turn command for one line.
#[derive(Serialize)]
struct Command {
    line: usize,
    psidot_cmd_rps: f64,
    bank_cmd_rad: f64,
    bank_saturated: bool,
    guard: String,
}

/// A JSON object's members in order, duplicates kept.
struct Members(Vec<(String, serde_json::Value)>);

impl<'de> Deserialize<'de> for Members {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Members;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut m: A,
            ) -> Result<Members, A::Error> {
                let mut out = Vec::new();
                while let Some(kv) = m.next_entry()? {
                    out.push(kv);
                }
                Ok(Members(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// Whether `name` is a registered law; the error lists the laws and the
/// nearest.
pub fn known_law(name: &str) -> Result<(), String> {
    match crate::ground::laws::LawSpec::fields(name) {
        Some(_) => Ok(()),
        None => Err(crate::ground::laws::unknown_law(name)
            .trim_start_matches("at `law`: ")
            .to_owned()),
    }
}

/// The turn command of the law a script names `law`, for one line: the
/// [`state_fields`] beside the law's script fields (`radius_m`,
/// `direction`, `bank_limit_deg`, the law's own), read and checked as a
/// script's `[guidance]` ([`crate::ground::laws::build_named`]). One JSON object
/// (`line`, `psidot_cmd_rps`, `bank_cmd_rad`, `bank_saturated`, `guard`);
/// the error names the field.
pub fn named_line(law: &str, line_no: usize, text: &str) -> Result<String, String> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("not valid JSON: {e}"))?;
    if !value.is_object() {
        return Err("expected a JSON object".into());
    }
    let Members(members) = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let mut state = serde_json::Map::new();
    let mut fields = toml::Table::new();
    for (key, v) in members {
        if state.contains_key(&key) || fields.contains_key(&key) {
            return Err(format!("field `{key}`: given twice"));
        }
        if state_fields().contains(&key.as_str()) {
            state.insert(key, v);
        } else {
            let v = toml::Value::try_from(&v).map_err(|_| {
                format!("field `{key}`: expected a number, a string or a boolean, got {v}")
            })?;
            fields.insert(key, v);
        }
    }
    let s: State = serde_path_to_error::deserialize(serde_json::Value::Object(state))
        .map_err(|e| field_error(&e.path().to_string(), e.inner()))?;
    let law = crate::ground::laws::build_named(law, fields).map_err(|e| e.to_string())?;
    let c = law.command(&s.input()).map_err(|e| e.to_string())?;
    let out = Command {
        line: line_no,
        psidot_cmd_rps: c.psidot_cmd_rps,
        bank_cmd_rad: c.bank_cmd_rad,
        bank_saturated: c.bank_saturated,
        guard: c.guards.to_string(),
    };
    Ok(serde_json::to_string(&out).unwrap_or_default())
}
