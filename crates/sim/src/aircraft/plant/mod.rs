//! The plant: whatever turns bank, airspeed and altitude references into a
//! flight. The runner drives every plant through [`Plant`]; a plant never
//! sees the law.
//!
//! Plants are registered by name ([`PlantEntry`]): this crate provides
//! [`IDEAL`] and [`KINEMATIC`], `gtt-jsbsim` the 6-DOF one, and the `gtt`
//! binary lists them in one place.

mod held;
mod ideal;
mod kinematic;

pub use ideal::IdealPlant;
pub use kinematic::KinematicPlant;

pub use crate::records::surfaces::StepSample;
use crate::scenario::Scenario;
use crate::world::wind::WindNed;

/// References for the inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotCommand {
    /// Bank reference, rad.
    pub bank_rad: f64,
    /// Calibrated (indicated) airspeed reference, m/s.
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

/// The aircraft's state as its sensors report it (truth, for these
/// plants).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantState {
    /// North of the origin in its local frame, m.
    pub n_m: f64,
    /// East, m.
    pub e_m: f64,
    /// Geodetic latitude, deg (the 6-DOF model's own; the kinematic
    /// plants' from their local position).
    pub lat_deg: f64,
    /// Longitude, deg, in (−180, 180].
    pub lon_deg: f64,
    /// Altitude above the origin's ground, m.
    pub alt_m: f64,
    /// Course over ground, rad, in (−π, π].
    pub course_rad: f64,
    /// Heading (air-relative direction of the nose), rad, in (−π, π].
    pub heading_rad: f64,
    /// Calibrated airspeed (what the autopilot holds), m/s.
    pub cas_mps: f64,
    /// True airspeed, m/s.
    pub tas_mps: f64,
    /// Ground speed (horizontal), m/s.
    pub ground_speed_mps: f64,
    /// Bank (roll), rad.
    pub bank_rad: f64,
    /// Pitch, rad (the 6-DOF model's; the kinematic plants fly level, 0).
    pub pitch_rad: f64,
    /// The air-relative velocity the onboard air data give (heading and
    /// true airspeed), north and east, m/s: the onboard wind estimator
    /// subtracts it from the ground velocity.
    pub air_velocity_ne_mps: [f64; 2],
    /// The velocity of the air mass the aircraft flew in, north and east,
    /// m/s, where the plant makes its own (a 6-DOF model's turbulence on
    /// top of the scripted wind); `None` where it flies exactly the
    /// environment's wind. What the log's true wind is.
    pub air_mass_ne_mps: Option<[f64; 2]>,
    /// Surfaces, if the plant models them.
    pub surfaces: Option<Surfaces>,
}

impl PlantState {
    /// The ground velocity, north and east, m/s.
    pub fn ground_velocity_ne_mps(&self) -> [f64; 2] {
        [
            self.ground_speed_mps * self.course_rad.cos(),
            self.ground_speed_mps * self.course_rad.sin(),
        ]
    }

    /// A law's input from this state, a wind (north, east, m/s) and a
    /// target. The airspeed is the true airspeed, floored at 1 m/s so that
    /// a plant momentarily reporting ~0 (a 6-DOF start transient) never
    /// makes a law refuse its input.
    pub fn tracking_input(
        &self,
        wind_ne_mps: [f64; 2],
        target: gtt_guidance::TargetKinematics,
    ) -> gtt_guidance::TrackingInput {
        gtt_guidance::TrackingInput {
            uav_n_m: self.n_m,
            uav_e_m: self.e_m,
            course_rad: self.course_rad,
            airspeed_mps: self.tas_mps.max(1.0),
            wind_n_mps: wind_ne_mps[0],
            wind_e_mps: wind_ne_mps[1],
            target,
        }
    }
}

/// The wind the plant flies in over the next advance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Environment {
    /// Wind, NED m/s.
    pub wind_ned_mps: WindNed,
}

/// Why a plant failed.
#[derive(Debug, thiserror::Error)]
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
    /// The plant could not be started.
    #[error("starting the {plant} plant: {source}")]
    Start {
        /// Plant name.
        plant: &'static str,
        /// The script field whose value caused it (`aircraft.airspeed_mps`
        /// for a trim that fails, `aircraft.model` for a model that does
        /// not load), if an input caused it; `None` for a fault of the
        /// installation or the plant itself.
        field: Option<&'static str>,
        /// Why.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// A simulated aircraft with its inner loop.
///
/// Contract: advancing `n` steps and then `m` is the same as advancing
/// `n + m` in one call (same references and environment). The runner
/// splits advances wherever an observer samples the state, and relies on
/// this for an observer never to change the flight. An advance of `n`
/// steps appends exactly `n` [`StepSample`]s, one after each step: the
/// runner's surface figures are measured from them, at the plant's own
/// rate whatever the log's.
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
    /// Advances `steps` native steps in the given environment, appending
    /// the bank and surfaces after each step to `trace`.
    fn advance(
        &mut self,
        steps: u32,
        env: &Environment,
        trace: &mut Vec<StepSample>,
    ) -> Result<(), PlantError>;
    /// Files about the run only the plant can write, as (file name,
    /// contents): the 6-DOF plant's recipe to replay the flight in plain
    /// JSBSim. None by default.
    fn files(&self) -> Vec<(&'static str, Vec<u8>)> {
        Vec::new()
    }
}

/// A plant a script can name (`plant = "kinematic"`), for the registry in
/// the `gtt` binary.
#[derive(Clone, Copy)]
pub struct PlantEntry {
    /// The name scripts and `--plant` use.
    pub name: &'static str,
    /// One line for `--help`.
    pub about: &'static str,
    /// Whether it models `[wind.turbulence]`.
    pub turbulence: bool,
    /// Starts the plant at the script's initial state.
    pub build: fn(&Scenario) -> Result<Box<dyn Plant>, PlantError>,
}

/// The seed's own kinematics.
pub const IDEAL: PlantEntry = PlantEntry {
    name: "ideal",
    about: "the seed's kinematics (instant bank, the law's ground-speed model): for proofs",
    turbulence: false,
    build: |s| Ok(Box::new(IdealPlant::new(s))),
};

/// The kinematic plant.
pub const KINEMATIC: PlantEntry = PlantEntry {
    name: "kinematic",
    about: "wind triangle, coordinated turn, first-order bank and airspeed: fast, for sweeps",
    turbulence: false,
    build: |s| Ok(Box::new(KinematicPlant::new(s))),
};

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
