//! The plant: whatever turns bank, airspeed and altitude references into a
//! flight. The runner drives every plant through [`Plant`]; a plant never
//! sees the law.

mod ideal;
mod kinematic;

pub use ideal::IdealPlant;
pub use kinematic::KinematicPlant;

use crate::scenario::{PlantKind, Scenario};
use crate::wind::WindNed;

/// References for the inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotCommand {
    /// Bank reference, rad.
    pub bank_rad: f64,
    /// Indicated airspeed reference, m/s.
    pub airspeed_mps: f64,
    /// Altitude reference above the origin's ground, m.
    pub altitude_m: f64,
}

/// Control-surface positions and throttle, where the plant has them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Surfaces {
    /// Aileron, rad.
    pub aileron_rad: f64,
    /// Elevator, rad.
    pub elevator_rad: f64,
    /// Rudder, rad.
    pub rudder_rad: f64,
    /// Throttle, 0–1.
    pub throttle: f64,
}

/// The aircraft's state as sensors report it (truth, for these plants).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantState {
    /// North, m.
    pub n_m: f64,
    /// East, m.
    pub e_m: f64,
    /// Altitude above the origin's ground, m.
    pub alt_m: f64,
    /// Course over ground, rad.
    pub course_rad: f64,
    /// Heading (air-relative direction of the nose), rad.
    pub heading_rad: f64,
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Ground speed (horizontal), m/s.
    pub ground_speed_mps: f64,
    /// Bank, rad.
    pub bank_rad: f64,
    /// The onboard wind estimate, north and east, m/s.
    pub wind_est_ne_mps: [f64; 2],
    /// Surfaces, if the plant models them.
    pub surfaces: Option<Surfaces>,
}

/// The wind the plant flies in over the next advance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Environment {
    /// Wind, NED m/s.
    pub wind_ned_mps: WindNed,
}

/// Why a plant failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// The simulation diverged or crashed.
    #[error("the {plant} plant failed at t = {t_s:.3} s: {reason}")]
    Diverged {
        /// Plant name.
        plant: &'static str,
        /// Simulation time, s.
        t_s: f64,
        /// What happened, with the state.
        reason: String,
    },
    /// The requested plant is not available in this build.
    #[error("{0}")]
    Unavailable(String),
}

/// A simulated aircraft with its inner loop.
pub trait Plant {
    /// Short name (`"ideal"`, `"kinematic"`, `"jsbsim"`).
    fn name(&self) -> &'static str;
    /// Its native integration step, s. The runner's events fall on
    /// multiples of it.
    fn step_s(&self) -> f64;
    /// The current state.
    fn state(&self) -> PlantState;
    /// Sets the inner loop's references, held until changed.
    fn command(&mut self, cmd: &AutopilotCommand);
    /// Advances `steps` native steps in the given environment.
    fn advance(&mut self, steps: u32, env: &Environment) -> Result<(), PlantError>;
}

/// Builds a kinematic plant (`ideal` or `kinematic`) for a scenario. The
/// `jsbsim` plant lives in its own crate; asking for it here is an error.
pub fn build_kinematic(kind: PlantKind, scenario: &Scenario) -> Result<Box<dyn Plant>, PlantError> {
    match kind {
        PlantKind::Ideal => Ok(Box::new(IdealPlant::new(scenario))),
        PlantKind::Kinematic => Ok(Box::new(KinematicPlant::new(scenario))),
        PlantKind::Jsbsim => Err(PlantError::Unavailable(
            "the jsbsim plant is not built into this module: use the gtt binary's `--plant jsbsim`"
                .into(),
        )),
    }
}

/// A finite-state check shared by the plants.
pub(crate) fn check_finite(
    plant: &'static str,
    t_s: f64,
    values: &[(&str, f64)],
) -> Result<(), PlantError> {
    match values.iter().find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((name, v)) => Err(PlantError::Diverged {
            plant,
            t_s,
            reason: format!("{name} became {v}; state: {values:?}"),
        }),
    }
}
