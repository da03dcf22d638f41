//! The tracking laws a script can name, registered in one place.
//!
//! Each law has a file here with its script parameters (a serde struct that
//! rejects unknown fields, with the units and ranges of a script) and how
//! it is built from them ([`LawFactory`]); the `register_laws!` list in
//! this file names them, one line each, and generates [`LawSpec`]: the
//! serde enum tagged on `guidance.law`. A script's `[guidance]` table holds
//! the fields every law shares ([`crate::scenario::Guidance`]: radius,
//! direction, bank limit) beside the chosen law's own:
//!
//! ```toml
//! [guidance]
//! law = "orbit"        # a registered name; default "moving-path"
//! radius_m = 200.0
//! k_orbit = 2.0        # the orbit follower's own: rejected for another law
//! ```
//!
//! Adding a law: its math in `gtt-guidance` (a [`TrackingLaw`]), a file
//! here with its parameters and factory, and one line in the list.
//!
//! Outside a script, [`build_named`] builds any registered law from its
//! name and the fields its `[guidance]` table would hold, read and checked
//! as the script's would be.

pub mod external;
mod l1;
mod lgvf;
mod moving_path;
mod npfg;
mod orbit;

pub use external::ExternalSpec;
pub use l1::L1Spec;
pub use lgvf::LgvfSpec;
pub use moving_path::MovingPathSpec;
pub use npfg::NpfgSpec;
pub use orbit::OrbitSpec;

use gtt_guidance::{GroundSpeedModel, GuidanceError, TrackingLaw};
use serde::Deserialize;

use crate::located::{Quote, did_you_mean};
use crate::runner::law::FlownLaw;
use crate::scenario::Guidance as GuidanceTable;
use crate::scenario::{Guidance, Issues};

/// What the registry needs of a law's script parameters.
pub trait LawFactory {
    /// Range checks of the law's own fields; paths are relative to
    /// `guidance` (`"g1"` is reported as `guidance.g1`).
    fn check(&self, issues: &mut Issues);
    /// Builds the law from its fields and the shared ones.
    fn build(&self, shared: &Guidance) -> Result<Box<dyn TrackingLaw>, GuidanceError>;
    /// The ground-speed model of the moving-path yardstick that judges
    /// every law (y₁ and ψ̃ in the log and the summary). The seed's, unless
    /// the law itself says otherwise.
    fn yardstick_ground_speed(&self) -> GroundSpeedModel {
        GroundSpeedModel::Paper
    }
    /// A law that is not a pure [`TrackingLaw`] (a process gtt talks to)
    /// flies as this in the script's flights, in place of [`Self::build`].
    fn flown(&self, _shared: &Guidance) -> Option<Box<dyn FlownLaw>> {
        None
    }
}

/// Generates [`LawSpec`] from the list of laws: one variant per law,
/// tagged on `law` with the law's script name.
macro_rules! register_laws {
    ($( $name:literal => $variant:ident($spec:ty) ),* $(,)?) => {
        /// The chosen law and its own parameters (`guidance.law` and the
        /// law's fields of `[guidance]`).
        #[derive(Debug, Clone, PartialEq, Deserialize)]
        #[serde(tag = "law")]
        pub enum LawSpec {
            $(
                #[doc = concat!("`law = \"", $name, "\"`.")]
                #[serde(rename = $name)]
                $variant($spec),
            )*
        }

        impl LawSpec {
            /// Every registered law's script name, in registry order.
            pub const NAMES: &'static [&'static str] = &[$($name),*];

            /// The law's script name.
            pub fn name(&self) -> &'static str {
                match self { $(LawSpec::$variant(_) => $name,)* }
            }

            /// The law's factory.
            pub fn factory(&self) -> &dyn LawFactory {
                match self { $(LawSpec::$variant(s) => s,)* }
            }

            /// The fields of the law called `name` (none for a name
            /// nobody registered), from its parameters' schema.
            pub fn fields(name: &str) -> Option<&'static [&'static str]> {
                match name {
                    $($name => Some(crate::located::fields_of::<$spec>()),)*
                    _ => None,
                }
            }

            /// The law called `name` from its fields (the rest of
            /// `[guidance]`): an error names the field at fault as
            /// "at `field`: …".
            pub(crate) fn from_table<E: serde::de::Error>(
                name: &str,
                table: toml::Table,
            ) -> Result<Self, E> {
                match name {
                    $($name => crate::scenario::from_table::<$spec, E>(table).map(LawSpec::$variant),)*
                    other => Err(E::custom(unknown_law(other))),
                }
            }
        }
    };
}

register_laws! {
    "moving-path" => MovingPath(MovingPathSpec),
    "lgvf" => Lgvf(LgvfSpec),
    "orbit" => Orbit(OrbitSpec),
    "npfg" => Npfg(NpfgSpec<false>),
    "npfg-moving" => NpfgMoving(NpfgSpec<true>),
    "l1" => L1(L1Spec<false>),
    "l1-moving" => L1Moving(L1Spec<true>),
    "external" => External(ExternalSpec),
}

/// The bound every course-steering law's course-error gain is held to:
/// (0, 5] 1/s.
fn check_k_course(v: &mut Issues, k_course_rps: f64) {
    v.range(
        "k_course_rps",
        k_course_rps,
        crate::located::End::Open(0.0),
        crate::located::End::Closed(5.0),
        "1/s",
    );
}

/// The message for a law nobody registered.
pub(crate) fn unknown_law(name: &str) -> String {
    let nearest = did_you_mean(name, LawSpec::NAMES.iter().copied(), Quote::Value);
    format!(
        "at `law`: unknown law `{name}`{nearest}; the laws are {}",
        LawSpec::NAMES.join(", ")
    )
}

impl Default for LawSpec {
    /// The seed's law with its default gains.
    fn default() -> Self {
        LawSpec::MovingPath(MovingPathSpec::default())
    }
}

/// Why [`build_named`] built no law.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LawFieldsError {
    /// Fields a script's `[guidance]` would refuse: each its path relative
    /// to `guidance` (`""` for the table as a whole) and the script's
    /// message.
    #[error("{}", describe(.0))]
    Fields(Vec<(String, String)>),
    /// The law refused its checked parameters.
    #[error(transparent)]
    Build(#[from] GuidanceError),
}

impl LawFieldsError {
    /// One field's problem.
    pub(crate) fn at(field: &str, message: &str) -> Self {
        Self::Fields(vec![(field.to_owned(), message.to_owned())])
    }

    /// A reading error of the table: "at `field`: …" names its field, as
    /// does serde's "missing field `x`".
    pub(crate) fn from_message(message: &str) -> Self {
        if let Some((field, rest)) = message
            .strip_prefix("at `")
            .and_then(|r| r.split_once("`: "))
        {
            return Self::at(field, rest);
        }
        let missing = message
            .strip_prefix("missing field `")
            .and_then(|r| r.split('`').next())
            .unwrap_or_default();
        Self::at(missing, message)
    }
}

/// "field `a`: …; field `b`: …" (a whole-table problem without a field).
fn describe(fields: &[(String, String)]) -> String {
    let one = |(f, m): &(String, String)| {
        if f.is_empty() {
            m.clone()
        } else {
            format!("field `{f}`: {m}")
        }
    };
    fields.iter().map(one).collect::<Vec<_>>().join("; ")
}

/// Builds the law a script names `name` with `fields`, the rest of its
/// `[guidance]` table (the shared fields, `radius_m` required, beside the
/// law's own): read with the script's messages and did-you-mean, checked
/// with its ranges ([`crate::scenario::Guidance::from_fields`]), then built.
///
/// ```
/// # use gtt_sim::ground::laws::build_named;
/// let fields: toml::Table = toml::from_str("radius_m = 200.0\nk_orbit = 2.0").unwrap();
/// let law = build_named("orbit", fields).unwrap();
/// assert_eq!(law.name(), "orbit");
///
/// let typo: toml::Table = toml::from_str("radius_m = 200.0\nk_orbt = 2.0").unwrap();
/// let e = build_named("orbit", typo).err().unwrap().to_string();
/// assert!(e.starts_with("field `k_orbt`: unknown field `k_orbt` (did you mean `k_orbit`?)"));
/// ```
pub fn build_named(
    name: &str,
    fields: toml::Table,
) -> Result<Box<dyn TrackingLaw>, LawFieldsError> {
    let g = GuidanceTable::from_fields(name, fields)?;
    Ok(g.factory().build(&g)?)
}

#[cfg(test)]
mod tests;
