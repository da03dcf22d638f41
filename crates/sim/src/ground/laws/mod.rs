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

mod lgvf;
mod moving_path;
mod orbit;

pub use lgvf::LgvfSpec;
pub use moving_path::MovingPathSpec;
pub use orbit::OrbitSpec;

use gtt_guidance::{GroundSpeedModel, GuidanceError, TrackingLaw};
use serde::Deserialize;

use crate::located::{Quote, did_you_mean};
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
}

/// The message for a law nobody registered.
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

fn unknown_law(name: &str) -> String {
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
