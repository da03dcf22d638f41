//! `[guidance]`: the fields every law shares, and the chosen law with its
//! own (the registry of [`crate::ground::laws`]).

use gtt_guidance::Direction;
use serde::{Deserialize, Deserializer};

use super::defaults;
use crate::ground::laws::{LawFieldsError, LawSpec};
use crate::located::End::{Closed, Open};
use crate::located::{Issues, Quote, did_you_mean};

/// The tracking law and its gains.
///
/// `law` names a registered law (default `moving-path`); the law's own
/// fields sit beside the shared ones, and a field the chosen law does not
/// have is an error (`k_orbit` with `law = "moving-path"`).
#[derive(Debug, Clone, PartialEq)]
pub struct Guidance {
    /// Circle radius, m, in [20, 5000].
    pub radius_m: f64,
    /// Orbit direction; default `cw`.
    pub direction: Direction,
    /// Bank limit, deg, in (0, 60]; default 25 (the seed's).
    pub bank_limit_deg: f64,
    /// The ground station evaluates the law where the aircraft and the
    /// target will be when the command takes effect (telemetry age plus
    /// the uplink latency the aircraft reports), not where the telemetry
    /// says they were; default false (the seed's).
    pub latency_compensation: bool,
    /// Where the law runs: `ground` (default, the seed's: on the ground
    /// station, its commands sent up) or `onboard` (on the aircraft at the
    /// onboard computer's rate, on its own state; only the target
    /// estimate crosses the link).
    pub placement: Placement,
    /// Keep the turn direction while |ψ̃| is near 180° (committed beyond
    /// 150°, released under 120°: [`crate::ground::commitment`]), so that a noisy
    /// course error never reverses the turn at its wrap; default false
    /// (the seed's).
    pub turn_commitment: bool,
    /// The law and its own parameters.
    pub law: LawSpec,
}

/// Where the law runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Placement {
    /// On the ground station, for each telemetry packet (the seed's).
    #[default]
    Ground,
    /// On the aircraft, at the onboard computer's rate.
    Onboard,
}

/// The shared fields, as the script writes them.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Shared {
    radius_m: f64,
    #[serde(default = "defaults::cw")]
    direction: Direction,
    #[serde(default = "defaults::bank_limit_deg")]
    bank_limit_deg: f64,
    #[serde(default)]
    latency_compensation: bool,
    #[serde(default)]
    placement: Placement,
    #[serde(default)]
    turn_commitment: bool,
}

/// The shared fields' names, from their schema.
fn shared_fields() -> &'static [&'static str] {
    crate::located::fields_of::<Shared>()
}

/// Deserializes `T` from a TOML table. An error inside names its field as
/// `at `path`: …`, which the script loader turns into a located error.
pub(crate) fn from_table<T: serde::de::DeserializeOwned, E: serde::de::Error>(
    table: toml::Table,
) -> Result<T, E> {
    serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let mut path = e.path().to_string();
        let mut inner = e.into_inner().message().to_owned();
        if path == "." {
            path.clear();
        }
        // A table inside a table read this way already names its field
        // (`at `x`: …`): one path for both.
        if let Some((p, rest)) = inner.strip_prefix("at `").and_then(|r| r.split_once("`: ")) {
            path = if path.is_empty() {
                p.to_owned()
            } else {
                format!("{path}.{p}")
            };
            inner = rest.to_owned();
        }
        if path.is_empty() {
            E::custom(inner)
        } else {
            E::custom(format!("at `{path}`: {inner}"))
        }
    })
}

impl<'de> Deserialize<'de> for Guidance {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut rest = toml::Table::deserialize(d)?;
        let mut shared = toml::Table::new();
        for key in shared_fields() {
            if let Some(v) = rest.remove(*key) {
                shared.insert((*key).to_owned(), v);
            }
        }
        let name = match rest.remove("law") {
            None => LawSpec::default().name().to_owned(),
            Some(toml::Value::String(s)) => s,
            Some(other) => {
                return Err(serde::de::Error::custom(format!(
                    "at `law`: expected the name of a law ({}), got {other}",
                    LawSpec::NAMES.join(", ")
                )));
            }
        };
        if let Some(own) = LawSpec::fields(&name)
            && let Some(key) = rest.keys().find(|k| !own.contains(&k.as_str()))
        {
            return Err(unknown_field(key, &name, own));
        }
        // After the unknown keys: `radius_mm = 200` is the typo to name,
        // not the `radius_m` it leaves missing.
        let s: Shared = from_table(shared)?;
        let law = LawSpec::from_table::<D::Error>(&name, rest)?;
        Ok(Self {
            radius_m: s.radius_m,
            direction: s.direction,
            latency_compensation: s.latency_compensation,
            placement: s.placement,
            turn_commitment: s.turn_commitment,
            bank_limit_deg: s.bank_limit_deg,
            law,
        })
    }
}

/// A field neither the chosen law nor every law has: named with the law,
/// the fields it does take and the nearest of them.
fn unknown_field<E: serde::de::Error>(field: &str, law: &str, own: &[&str]) -> E {
    let all = own.iter().chain(shared_fields()).copied();
    E::custom(format!(
        "at `{field}`: unknown field `{field}`{}: law = \"{law}\" takes {}; every law takes {}",
        did_you_mean(field, all, Quote::Key),
        if own.is_empty() {
            "no fields of its own".to_owned()
        } else {
            own.join(", ")
        },
        shared_fields().join(", ")
    ))
}

impl Guidance {
    /// The law's factory.
    pub fn factory(&self) -> &dyn crate::ground::laws::LawFactory {
        self.law.factory()
    }

    /// The range and consistency checks of a script's `[guidance]`: the
    /// shared fields', then the law's own. Paths are relative to
    /// `guidance` (`"radius_m"` is reported as `guidance.radius_m` by a
    /// script).
    pub fn check(&self, v: &mut Issues) {
        v.range("radius_m", self.radius_m, Closed(20.0), Closed(5000.0), "m");
        v.range(
            "bank_limit_deg",
            self.bank_limit_deg,
            Open(0.0),
            Closed(60.0),
            "deg",
        );
        self.factory().check(v);
        if self.latency_compensation && self.placement == Placement::Onboard {
            v.push(
                "latency_compensation",
                "applies to placement = \"ground\" only: onboard the law already flies the aircraft's state as it is (set it false, or placement = \"ground\")",
            );
        }
    }

    /// The `[guidance]` of a script that names `law` and writes `fields`
    /// (the table's other keys, `law` not among them), read and checked
    /// exactly as the script's would be: the same messages, each naming
    /// its field relative to `guidance`.
    pub fn from_fields(law: &str, mut fields: toml::Table) -> Result<Self, LawFieldsError> {
        if fields.contains_key("law") {
            return Err(LawFieldsError::at(
                "law",
                "the law is named apart from its fields",
            ));
        }
        fields.insert("law".to_owned(), toml::Value::String(law.to_owned()));
        let g = Self::deserialize(toml::Value::Table(fields))
            .map_err(|e| LawFieldsError::from_message(e.message()))?;
        let mut issues = Issues::default();
        g.check(&mut issues);
        if issues.is_empty() {
            Ok(g)
        } else {
            Err(LawFieldsError::Fields(issues.into_inner()))
        }
    }
}
