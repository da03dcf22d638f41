//! The flight script: one TOML file describes the aircraft and its initial
//! state, the wind, the target, the link, the guidance law and the run.
//!
//! Files use the units in their field names (`_deg`, `_mps`, `_s`, …);
//! models convert to SI radians when they are built. Unknown fields are
//! rejected, and every error names the file, line, column, field and the
//! accepted range ([`load`]).

pub mod bounds;
mod camera;
pub mod feasible;
mod guidance;
mod load;
pub(crate) mod validate;

use std::path::PathBuf;

use gtt_guidance::Direction;
use serde::Deserialize;

pub use crate::located::{
    Issues, LoadError, ScriptError, locate_field, locate_issues, parse_located,
};
pub use camera::{Camera, Gimbal as CameraGimbal, Navigation as CameraNavigation};
pub(crate) use guidance::from_table;
pub use guidance::{Guidance, Placement};
pub use load::{load, parse_str, with_duration};

use crate::aircraft::adaptor::Vehicle;

/// A whole flight script.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used in reports (defaults to the file's stem).
    #[serde(default)]
    pub name: Option<String>,
    /// Free text for people reading reports.
    #[serde(default)]
    pub description: Option<String>,
    /// Length of the flight, s, in (0, 86400].
    pub duration_s: f64,
    /// Seed of every random process (noise, jitter, loss). Same seed, same
    /// log, byte for byte.
    #[serde(default)]
    pub seed: u64,
    /// Log rows per second, in (0, 1000]; default 10. The plant's step
    /// rate must be a whole multiple of it (so that every row falls on a
    /// plant step): on a 120 Hz model 5, 10, 20, 40, 60 and 120 Hz are
    /// allowed, 50 Hz is not. Logging never changes the flight.
    #[serde(default = "defaults::log_rate_hz")]
    pub log_rate_hz: f64,
    /// Plant: the name of a registered plant (`gtt fly --help` lists them);
    /// absent, the registry's default (`jsbsim`). `gtt fly --plant`
    /// overrides it.
    #[serde(default)]
    pub plant: Option<String>,
    /// Fly a script its aircraft cannot fly ([`feasible`]: a circle
    /// tighter than the bank limit allows, an airspeed outside the model's
    /// flyable range), on purpose; default false, which refuses it with
    /// the arithmetic. The summary's `regime.infeasible` then lists what was
    /// infeasible.
    #[serde(default)]
    pub allow_infeasible: bool,
    /// Geodetic origin of the local NED frame (the ground station).
    #[serde(default, deserialize_with = "crate::located::table")]
    pub origin: Origin,
    /// The UAV.
    #[serde(deserialize_with = "crate::located::table")]
    pub aircraft: Aircraft,
    /// The air mass.
    #[serde(default, deserialize_with = "crate::located::table")]
    pub wind: Wind,
    /// The ground target, its GPS and the ground station's estimator.
    #[serde(deserialize_with = "crate::located::table")]
    pub target: Target,
    /// Telemetry link and the onboard watchdog.
    #[serde(default, deserialize_with = "crate::located::table")]
    pub link: Link,
    /// The tracking law and its gains.
    pub guidance: Guidance,
    /// How the summary judges convergence.
    #[serde(default, deserialize_with = "crate::located::table")]
    pub metrics: Metrics,
    /// An onboard camera on a gimbal (none unless the section is there).
    #[serde(default, deserialize_with = "crate::located::table_opt")]
    pub camera: Option<Camera>,
    /// The aircraft model resolved from `aircraft.model`: its folder and
    /// its adaptor file (`aircraft/<model>/gtt.toml`). Filled by [`load`]
    /// and [`parse_str`], not read from the script.
    #[serde(skip)]
    pub vehicle: Option<Vehicle>,
}

/// Geodetic origin of the local frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Origin {
    /// Latitude, deg, in [−89, 89].
    pub lat_deg: f64,
    /// Longitude, deg, in [−180, 180].
    pub lon_deg: f64,
    /// Ground elevation above mean sea level, m, in [−400, 8000].
    #[serde(default)]
    pub ground_elevation_m: f64,
}

impl Origin {
    /// The local NED frame at the origin, on its ground.
    pub fn frame(&self) -> crate::world::geo::LocalFrame {
        crate::world::geo::LocalFrame::new(self.lat_deg, self.lon_deg, self.ground_elevation_m)
    }
}

impl Default for Origin {
    fn default() -> Self {
        // The Portuguese Air Force Academy, Sintra: the seed's home field.
        Self {
            lat_deg: 38.8306,
            lon_deg: -9.3394,
            ground_elevation_m: 0.0,
        }
    }
}

/// The UAV: model, initial state, commanded airspeed and altitude, and the
/// kinematic plants' response constants.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Aircraft {
    /// JSBSim model under `aircraft/` (the `jsbsim` plant only); default
    /// `antex_x02`.
    #[serde(default = "defaults::model")]
    pub model: String,
    /// Commanded (and initial) calibrated airspeed, m/s, in [5, 80]: what
    /// the autopilot holds. Every plant flies the true airspeed this gives
    /// at its altitude (ISA), and the law is told the measured true
    /// airspeed.
    pub airspeed_mps: f64,
    /// Commanded (and initial) altitude above the origin's ground, m, in
    /// [10, 5000].
    pub altitude_m: f64,
    /// Initial north position, m.
    #[serde(default)]
    pub north_m: f64,
    /// Initial east position, m.
    #[serde(default)]
    pub east_m: f64,
    /// Initial heading, deg (any value; wrapped).
    #[serde(default)]
    pub heading_deg: f64,
    /// Kinematic plant: bank response time constant, s, in (0, 10];
    /// default 0.8.
    #[serde(default = "defaults::bank_time_constant_s")]
    pub bank_time_constant_s: f64,
    /// Kinematic plant: maximum roll rate, deg/s, in (0, 360]; default 45.
    #[serde(default = "defaults::max_roll_rate_deg_s")]
    pub max_roll_rate_deg_s: f64,
    /// Kinematic plant: airspeed response time constant, s, in (0, 60];
    /// default 4.
    #[serde(default = "defaults::airspeed_time_constant_s")]
    pub airspeed_time_constant_s: f64,
    /// The onboard wind estimate the telemetry carries: `air-data`
    /// (default: ground velocity minus true airspeed along the heading,
    /// low-passed, as a Piccolo-class autopilot without flow vanes does)
    /// or `truth` (the true wind, to isolate other effects).
    #[serde(default)]
    pub wind_estimator: WindEstimatorKind,
}

/// How the onboard computer knows the wind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WindEstimatorKind {
    /// Ground velocity minus the air velocity the air data give (true
    /// airspeed along the heading), low-passed with the adaptor's
    /// `onboard.wind_estimate_tau_s`. In a turn the air velocity points
    /// α·sin φ + β·cos φ off the heading (0.66° in antex_x02's 9.5° orbit),
    /// which this estimate reads as a wind rotating with the aircraft.
    #[default]
    AirData,
    /// The true wind.
    Truth,
}

/// Steady wind plus gust steps. Directions are meteorological: the
/// direction the wind blows *from*, deg from North toward East.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wind {
    /// Steady wind speed, m/s, in [0, 40].
    #[serde(default)]
    pub speed_mps: f64,
    /// Direction the steady wind blows from, deg.
    #[serde(default)]
    pub from_deg: f64,
    /// Gust steps added to the steady wind.
    #[serde(default)]
    pub gust: Vec<Gust>,
    /// Milspec (Dryden) turbulence; the `jsbsim` plant only.
    #[serde(default, deserialize_with = "crate::located::table_opt")]
    pub turbulence: Option<TurbulenceSpec>,
}

/// MIL-F-8785C turbulence as JSBSim models it. Below 1000 ft the intensity
/// follows the wind at 20 ft (light, moderate and severe are 15, 30 and
/// 45 kt: 7.7, 15.4 and 23.2 m/s); above 2000 ft the severity index does.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceSpec {
    /// Probability-of-exceedance index, 0–7 (3 light, 4 moderate, 6
    /// severe).
    pub severity: u8,
    /// Wind speed at 20 ft above ground, m/s, in [0, 40].
    pub wind_at_20ft_mps: f64,
    /// Turbulence seed; default: the run's `seed`.
    #[serde(default)]
    pub seed: Option<u32>,
}

/// A step change of wind added from `start_s` for `duration_s` (or to the
/// end of the run).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gust {
    /// When the step starts, s, ≥ 0.
    pub start_s: f64,
    /// How long it lasts, s, > 0; absent: to the end of the run.
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Added wind speed, m/s, in [0, 40].
    pub speed_mps: f64,
    /// Direction the added wind blows from, deg.
    pub from_deg: f64,
    /// Added vertical wind, m/s, positive down, in [−20, 20].
    #[serde(default)]
    pub down_mps: f64,
}

/// The ground target: start, motion (exactly one of `leg`, `waypoint`,
/// `track_csv`), GPS and estimator.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Start north position, m (ignored by `track_csv`).
    #[serde(default)]
    pub north_m: f64,
    /// Start east position, m (ignored by `track_csv`).
    #[serde(default)]
    pub east_m: f64,
    /// Start course, deg (ignored by `track_csv`).
    #[serde(default)]
    pub course_deg: f64,
    /// Start speed, m/s, in [0, 60] (ignored by `track_csv`).
    #[serde(default)]
    pub speed_mps: f64,
    /// Turn rate between legs and toward waypoints, deg/s, in (0, 90];
    /// default 6 (a car's 90° turn in 15 s).
    #[serde(default = "defaults::turn_rate_deg_s")]
    pub turn_rate_deg_s: f64,
    /// Acceleration and deceleration between speeds, m/s², in (0, 10];
    /// default 0.5.
    #[serde(default = "defaults::accel_mps2")]
    pub accel_mps2: f64,
    /// Legs flown in order; after the last the target keeps its last course
    /// and speed.
    #[serde(default)]
    pub leg: Vec<Leg>,
    /// Waypoints driven to in order; after the last the target stops.
    #[serde(default)]
    pub waypoint: Vec<Waypoint>,
    /// Distance at which a waypoint counts as reached, m, in (0, 1000];
    /// default 15.
    #[serde(default = "defaults::capture_radius_m")]
    pub capture_radius_m: f64,
    /// A recorded track (`t_s,north_m,east_m`, optional `leg`), relative to
    /// the script's folder.
    #[serde(default)]
    pub track_csv: Option<PathBuf>,
    /// The target's GPS as the ground station receives it.
    #[serde(default, deserialize_with = "crate::located::table")]
    pub gps: Gps,
    /// How the ground station estimates the target's velocity, speed rate
    /// and course rate.
    #[serde(default, deserialize_with = "crate::located::table")]
    pub estimator: Estimator,
}

/// Which way a leg's turn goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TurnSense {
    /// The smaller of the two turns.
    #[default]
    Shortest,
    /// Turn left (course decreasing).
    Left,
    /// Turn right (course increasing).
    Right,
}

/// One leg: turn to `course_deg` and change to `speed_mps` at the target's
/// finite rates, then hold; `duration_s` counts from the leg's start.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Leg {
    /// Course of the leg, deg.
    pub course_deg: f64,
    /// Speed of the leg, m/s, in [0, 60].
    pub speed_mps: f64,
    /// Duration including the turn and speed change, s, > 0.
    pub duration_s: f64,
    /// Turn direction into the leg; default `shortest`.
    #[serde(default)]
    pub turn: TurnSense,
}

/// A waypoint and the speed to drive toward it.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// North, m.
    pub north_m: f64,
    /// East, m.
    pub east_m: f64,
    /// Speed toward this waypoint, m/s, in (0, 60].
    pub speed_mps: f64,
}

/// The target's GPS fixes as they reach the ground station.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gps {
    /// Fix rate, Hz, in (0, 100]; default 1.
    #[serde(default = "defaults::one")]
    pub rate_hz: f64,
    /// Delay from fix to the ground station, s, in [0, 30]; default 0.
    #[serde(default)]
    pub delay_s: f64,
    /// Horizontal noise, 1σ per axis, m, in [0, 100]; default 0.
    #[serde(default)]
    pub noise_m: f64,
}

impl Default for Gps {
    fn default() -> Self {
        Self {
            rate_hz: 1.0,
            delay_s: 0.0,
            noise_m: 0.0,
        }
    }
}

/// Which estimate of the target the law gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EstimatorKind {
    /// The true target state at the law's evaluation time.
    Truth,
    /// The interacting multiple model of a target that drives straight or
    /// manoeuvres ([`crate::ground::estimators`]), predicted to the evaluation
    /// time: the default.
    #[default]
    Imm,
    /// A constant-acceleration Kalman filter on the GPS fixes, predicted to
    /// the evaluation time: the estimator before the IMM (the figures
    /// published before it were flown with it).
    Kalman,
    /// The interacting multiple model of a road vehicle: cruising,
    /// changing speed (a Singer acceleration) and turning (the turn rate a
    /// state), every estimate held within a car's acceleration, braking
    /// and lateral limits ([`crate::ground::car`]).
    Car,
    /// `imm` with its manoeuvre a coordinated turn that changes speed (the
    /// turn rate and the speed's rate states, where `imm`'s manoeuvre is a
    /// white-jerk acceleration), predicted along the arc
    /// ([`crate::ground::turning`]).
    #[serde(rename = "imm-turn")]
    ImmTurn,
}

/// What the ground station locates the target with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EstimateSource {
    /// The target's own GPS fixes over the 3G network (the seed's): the
    /// default.
    #[default]
    Gps,
    /// The onboard camera's detections, downlinked with the telemetry,
    /// into the geolocation filter (needs `[camera]`).
    Camera,
    /// Both, into the geolocation filter (needs `[camera]`).
    Fused,
}

/// The target estimator.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Estimator {
    /// `imm` (default), `imm-turn`, `kalman`, `car` or `truth`.
    #[serde(default)]
    pub kind: EstimatorKind,
    /// `gps` (default), `camera` or `fused`: what the law's estimate is
    /// made of. `camera` and `fused` fly on the geolocation filter, whose
    /// model `kind` names (`imm`: the IMM on each pixel's ground point;
    /// `kalman`: one constant-acceleration EKF on the pixels; `truth` is
    /// refused); with `gps` and a `[camera]`, the geolocation filter
    /// still runs, on the camera alone, for its figures.
    #[serde(default)]
    pub source: EstimateSource,
    /// `kalman`: white-jerk power spectral density, m²/s⁵, in (0, 100];
    /// default 0.05. Larger follows manoeuvres faster and passes more GPS
    /// noise into the speed and course rates.
    #[serde(default = "defaults::jerk_psd")]
    pub jerk_psd: f64,
    /// `imm`, the straight model: white-acceleration PSD, m²/s³, in
    /// (0, 10]; default 0.05: a car holding its speed and lane, its
    /// acceleration wandering by σ ≈ 0.05 m/s² with a correlation time of
    /// ~10 s (2σ²τ).
    #[serde(default = "defaults::straight_accel_psd")]
    pub straight_accel_psd: f64,
    /// `imm`, the manoeuvre model: white-jerk PSD, m²/s⁵, in (0, 100];
    /// default 0.5: a turn's centripetal acceleration (v·ω: 0.84 m/s² at
    /// 8 m/s and 6°/s) or a 0.5 m/s² speed change builds up within ~1.5 s,
    /// a jerk random walk of a²/T ≈ 0.5.
    #[serde(default = "defaults::manoeuvre_jerk_psd")]
    pub manoeuvre_jerk_psd: f64,
    /// `imm`: mean time between manoeuvres, s, in (0, 3600]; default 15
    /// (a winding road's bends; over the nightly scripts 15 s tracked best
    /// of 10, 15 and 30 s, and 30 s wore the aileron least: README, the
    /// target estimate).
    #[serde(default = "defaults::straight_s")]
    pub straight_s: f64,
    /// `imm`: mean length of a manoeuvre, s, in (0, 600]; default 10 (a
    /// 90° turn at 6°/s takes 15 s, a 4 m/s speed change at 0.5 m/s² 8 s).
    #[serde(default = "defaults::manoeuvre_s")]
    pub manoeuvre_s: f64,
    /// `car`, the speed-change model: PSD of the white noise driving its
    /// Singer acceleration, m²/s⁵, in (0, 100]; default 2: a steady
    /// spread of √(PSD·τ/2) = 1.2 m/s² at τ = 1.5 s, so a 2–3 m/s²
    /// pull-away is a 2σ event, not a surprise.
    #[serde(default = "defaults::accel_psd")]
    pub accel_psd: f64,
    /// `car`, the speed-change model: the acceleration's correlation
    /// time, s, in (0, 60]; default 2: how long the acceleration it
    /// sees is expected to last beyond the last fix. A pull-away to
    /// 14 m/s at 2.5 m/s² lasts 5.6 s, but predicted across a 1 s GPS
    /// delay and a 1 Hz link a held acceleration overshoots the speed
    /// reached (8.8 % at 2 s, 10.0 % at 2.5 s: `crates/sim/src/ground/car.rs`,
    /// the tests against the truth), and one that dies out too soon lags
    /// every pull-away and stop: 1.5 s left `scripts/stop_and_go.toml`
    /// (kinematic, seeds 1–4) at y₁ 41.1 m RMS after settling, 2 s at
    /// 36.9 m (`crates/sim/tests/car_estimator.rs`).
    #[serde(default = "defaults::accel_tau_s")]
    pub accel_tau_s: f64,
    /// `car`, the turning model: white turn-acceleration PSD, rad²/s³, in
    /// (0, 1]; default 0.005: a turn rate of 0.1 rad/s (6°/s) taken up
    /// within 2 s (0.1²/2).
    #[serde(default = "defaults::turn_rate_psd")]
    pub turn_rate_psd: f64,
    /// `car`, the turning model: mean length of a turn, s, in (0, 600];
    /// default 30: longer than a 90° bend at 6°/s (15 s), so that the
    /// turning model, once believed, holds through one (10 s lost a third
    /// of a steady turn's rate to the switching: `crates/sim/src/ground/car.rs`,
    /// the tests against the truth). Its speed change lasts `manoeuvre_s`.
    #[serde(default = "defaults::turn_s")]
    pub turn_s: f64,
    /// `car`: the largest forward acceleration, m/s², in (0, 20]; default
    /// 3: a family car's 0–100 km/h in 9–10 s is 2.8–3.1 m/s² on average,
    /// and traffic pulls away at 1.5–3 m/s² (Bokare and Maurya,
    /// "Acceleration-deceleration behaviour of various vehicle types",
    /// Transportation Research Procedia 25, 2017).
    #[serde(default = "defaults::accel_limit_mps2")]
    pub accel_limit_mps2: f64,
    /// `car`: the largest braking deceleration, m/s², in (0, 20]; default
    /// 8: an emergency stop on dry asphalt, 0.8 g (AASHTO's design
    /// deceleration, 3.4 m/s², is what most drivers choose, not the
    /// limit).
    #[serde(default = "defaults::brake_limit_mps2")]
    pub brake_limit_mps2: f64,
    /// `car`: the largest lateral acceleration, m/s², in (0, 20]; default
    /// 4: about 0.4 g, above the side friction AASHTO's Green Book
    /// designs a low-speed curve for (0.3 g at 30 km/h) and below a
    /// tyre's grip (0.8–0.9 g).
    #[serde(default = "defaults::lateral_limit_mps2")]
    pub lateral_limit_mps2: f64,
    /// `car`: the smallest turning radius, m, in (0, 100]; default 5 (a
    /// car's 10–11 m turning circle): bounds the turn rate at low speed.
    #[serde(default = "defaults::min_turn_radius_m")]
    pub min_turn_radius_m: f64,
    /// `imm-turn`, the turn: the turn rate's random-walk PSD, rad²/s³, in
    /// (0, 1]; default 0.004: a 6°/s (0.1 rad/s) turn's rate taken up
    /// within 2–3 s (0.1²/2.5). On the paper flight in 6-DOF (seeds 1–4)
    /// 0.005 tracks best as scripted and 0.002 compensated: 0.004 is the
    /// largest that meets the compensated flight's goal (README, "Where
    /// the law runs"), and 0.003 takes a turn's rate up in 6 s, not 5.
    #[serde(default = "defaults::turning_rate_psd")]
    pub turning_rate_psd: f64,
    /// `imm-turn`, the turn: the speed rate's random-walk PSD, m²/s⁵, in
    /// (0, 100]; default 0.003: a 0.5 m/s² speed change taken up over
    /// about a minute and a half of manoeuvre (0.5²/80); a larger one lets
    /// the fixes' noise into the speed rate (0.1 left the paper flight
    /// onboard at y₁ 8.9 m against 5.4 m, kinematic), and a target that
    /// pulls away at 2–3 m/s² is lagged (`scripts/stop_and_go.toml`:
    /// README, "Where the law runs").
    #[serde(default = "defaults::turning_speed_psd")]
    pub turning_speed_psd: f64,
    /// `imm-turn`, the turn: white-acceleration PSD on each axis beside
    /// the turn, m²/s³, in (0, 10]; default 0.2: what the turn and the
    /// speed rate leave out (0.05 and 0.2 track within 0.3 m).
    #[serde(default = "defaults::turning_accel_psd")]
    pub turning_accel_psd: f64,
    /// `imm-turn`: mean length of a turn, s, in (0, 600]; default 30:
    /// longer than a 90° bend at 6°/s (15 s), so a turn once believed is
    /// held through it (10 s left the paper flight onboard at y₁ 7.4 m
    /// against 5.4 m, kinematic).
    #[serde(default = "defaults::turning_s")]
    pub turning_s: f64,
    /// Whether the target keeps to a road: the estimate's position is put
    /// on the nearest point of the road and its velocity along it. The
    /// road is the target's `track_csv` or its waypoints (from its start);
    /// refused with `[[target.leg]]`s (they have no road) and with
    /// `source = "camera"` or `"fused"`. Default false.
    #[serde(default)]
    pub road: bool,
}

impl Default for Estimator {
    fn default() -> Self {
        Self {
            kind: EstimatorKind::default(),
            source: EstimateSource::default(),
            jerk_psd: defaults::jerk_psd(),
            straight_accel_psd: defaults::straight_accel_psd(),
            manoeuvre_jerk_psd: defaults::manoeuvre_jerk_psd(),
            straight_s: defaults::straight_s(),
            manoeuvre_s: defaults::manoeuvre_s(),
            accel_psd: defaults::accel_psd(),
            accel_tau_s: defaults::accel_tau_s(),
            turn_rate_psd: defaults::turn_rate_psd(),
            turn_s: defaults::turn_s(),
            accel_limit_mps2: defaults::accel_limit_mps2(),
            brake_limit_mps2: defaults::brake_limit_mps2(),
            lateral_limit_mps2: defaults::lateral_limit_mps2(),
            min_turn_radius_m: defaults::min_turn_radius_m(),
            turning_rate_psd: defaults::turning_rate_psd(),
            turning_speed_psd: defaults::turning_speed_psd(),
            turning_accel_psd: defaults::turning_accel_psd(),
            turning_s: defaults::turning_s(),
            road: false,
        }
    }
}

/// The telemetry link (down: UAV state to the ground station; up: commands
/// to the UAV) and the onboard watchdog.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// Telemetry and command rate, Hz, in (0, 50]; default 1 (the seed's).
    #[serde(default = "defaults::one")]
    pub rate_hz: f64,
    /// One-way latency, each direction, s, in [0, 30]; default 0.2.
    #[serde(default = "defaults::latency_s")]
    pub latency_s: f64,
    /// Gaussian jitter added to the latency, 1σ, s, in [0, 10]; the
    /// latency is kept ≥ 0. Default 0.05.
    #[serde(default = "defaults::jitter_s")]
    pub jitter_s: f64,
    /// A latency trace (`t_s,latency_s`, by send time, held between rows and
    /// after the last), relative to the script's folder. Replaces
    /// `latency_s` and `jitter_s`.
    #[serde(default)]
    pub latency_csv: Option<PathBuf>,
    /// Packet loss, each direction.
    #[serde(default, deserialize_with = "crate::located::table")]
    pub loss: Loss,
    /// Windows in which every packet is lost, both directions.
    #[serde(default)]
    pub outage: Vec<Outage>,
    /// Onboard: how long the last command is held after the link drops, s,
    /// in (0, 600]; default 5 (the seed's Piccolo).
    #[serde(default = "defaults::hold_s")]
    pub hold_s: f64,
    /// Onboard: consecutive packets needed to leave lost-comm, in [1, 100];
    /// default 1.
    #[serde(default = "defaults::recovery_packets")]
    pub recovery_packets: u32,
    /// Onboard: where the lost-comm loiter flies.
    #[serde(default, deserialize_with = "crate::located::table")]
    pub lost_comm: LostComm,
}

impl Default for Link {
    fn default() -> Self {
        Self {
            rate_hz: 1.0,
            latency_s: defaults::latency_s(),
            jitter_s: defaults::jitter_s(),
            latency_csv: None,
            loss: Loss::default(),
            outage: Vec::new(),
            hold_s: defaults::hold_s(),
            recovery_packets: defaults::recovery_packets(),
            lost_comm: LostComm::default(),
        }
    }
}

/// Loss model of one link direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LossModel {
    /// No loss.
    #[default]
    None,
    /// Each packet lost with `probability`.
    Independent,
    /// Two-state bursty loss (Gilbert–Elliott).
    GilbertElliott,
}

/// Packet loss. `independent` uses `probability`; `gilbert-elliott` uses
/// the four transition and loss probabilities. The stationary loss of
/// Gilbert–Elliott is π_B·loss_bad + (1 − π_B)·loss_good with
/// π_B = p_good_to_bad/(p_good_to_bad + p_bad_to_good); its mean burst
/// length in the bad state is 1/p_bad_to_good packets.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Loss {
    /// `none` (default), `independent` or `gilbert-elliott`.
    #[serde(default)]
    pub model: LossModel,
    /// Independent loss probability, in [0, 1].
    #[serde(default)]
    pub probability: Option<f64>,
    /// Gilbert–Elliott: probability per packet of going from good to bad,
    /// in [0, 1].
    #[serde(default)]
    pub p_good_to_bad: Option<f64>,
    /// Gilbert–Elliott: probability per packet of going from bad to good,
    /// in (0, 1].
    #[serde(default)]
    pub p_bad_to_good: Option<f64>,
    /// Gilbert–Elliott: loss probability in the good state, in [0, 1];
    /// default 0.
    #[serde(default)]
    pub loss_good: Option<f64>,
    /// Gilbert–Elliott: loss probability in the bad state, in [0, 1];
    /// default 1.
    #[serde(default)]
    pub loss_bad: Option<f64>,
}

impl Default for Loss {
    fn default() -> Self {
        Self {
            model: LossModel::None,
            probability: None,
            p_good_to_bad: None,
            p_bad_to_good: None,
            loss_good: None,
            loss_bad: None,
        }
    }
}

/// A window in which the link carries nothing.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outage {
    /// Start, s, ≥ 0.
    pub start_s: f64,
    /// Length, s, > 0.
    pub duration_s: f64,
}

/// The onboard lost-comm loiter.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LostComm {
    /// Loiter centre north, m; default 0 (the ground station).
    #[serde(default)]
    pub north_m: f64,
    /// Loiter centre east, m; default 0.
    #[serde(default)]
    pub east_m: f64,
    /// Loiter radius, m, in [50, 5000]; default 150.
    #[serde(default = "defaults::lost_comm_radius_m")]
    pub radius_m: f64,
    /// Loiter direction; default `cw`.
    #[serde(default = "defaults::cw")]
    pub direction: Direction,
    /// What the aircraft flies while it hears nothing: `fixed-point`
    /// (default, the seed's Piccolo: the loiter above) or
    /// `predicted-target` (it keeps flying the law onboard on the target
    /// dead-reckoned from the last estimate it received, for at most
    /// `horizon_s`, then the loiter).
    #[serde(default)]
    pub mode: LostCommMode,
    /// `predicted-target`: how long after the last target estimate the
    /// aircraft keeps dead-reckoning it, s, in (0, 3600]; default 60 (a
    /// car at 8 m/s covers 480 m, two orbits' radii, in that time).
    #[serde(default = "defaults::horizon_s")]
    pub horizon_s: f64,
}

impl Default for LostComm {
    fn default() -> Self {
        Self {
            north_m: 0.0,
            east_m: 0.0,
            radius_m: defaults::lost_comm_radius_m(),
            direction: Direction::Cw,
            mode: LostCommMode::default(),
            horizon_s: defaults::horizon_s(),
        }
    }
}

/// What the lost-comm autopilot flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LostCommMode {
    /// The loiter at the fixed point.
    #[default]
    FixedPoint,
    /// The law onboard on the dead-reckoned target, within the horizon.
    PredictedTarget,
}

/// Convergence criteria of the summary: converged from the first time both
/// |y₁| and |ψ̃| stay within bounds for `hold_s`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metrics {
    /// |y₁| bound, m, > 0; default 10.
    #[serde(default = "defaults::converge_y1_m")]
    pub converge_y1_m: f64,
    /// |ψ̃| bound, deg, > 0; default 10.
    #[serde(default = "defaults::converge_psi_deg")]
    pub converge_psi_deg: f64,
    /// How long both must hold, s, ≥ 0; default 20.
    #[serde(default = "defaults::converge_hold_s")]
    pub converge_hold_s: f64,
    /// Start of the summary's fixed "after settling" window, s, ≥ 0;
    /// default 150. Sweeps compare runs on it: unlike the convergence time
    /// it is the same for every run.
    #[serde(default = "defaults::settle_s")]
    pub settle_s: f64,
    /// How often the summary samples y₁ and ψ̃, Hz, in (0, 1000]; default
    /// 10. Like `log_rate_hz` it must divide the plant's step rate, and it
    /// is independent of the log: the summary is the same whatever the log
    /// rate.
    #[serde(default = "defaults::metrics_rate_hz")]
    pub rate_hz: f64,
}

impl Default for Metrics {
    fn default() -> Self {
        Self {
            converge_y1_m: defaults::converge_y1_m(),
            converge_psi_deg: defaults::converge_psi_deg(),
            converge_hold_s: defaults::converge_hold_s(),
            settle_s: defaults::settle_s(),
            rate_hz: defaults::metrics_rate_hz(),
        }
    }
}

impl Scenario {
    /// The name for reports: `name`, or `"scenario"`.
    pub fn display_name(&self) -> &str {
        self.name.as_deref().unwrap_or("scenario")
    }

    /// The resolved aircraft model. Every scenario made by [`load`] or
    /// [`parse_str`] has one.
    ///
    /// # Panics
    ///
    /// On a scenario built by hand without one: a programming error.
    #[allow(clippy::expect_used)]
    pub fn vehicle(&self) -> &Vehicle {
        self.vehicle
            .as_ref()
            .expect("scenarios are built by scenario::load or parse_str, which resolve the model")
    }

    /// The moving-path parameters of the yardstick every law's y₁ and ψ̃
    /// are measured with: the script's circle and bank limit, the
    /// default gains, the paper's turn conversion, and the ground speed
    /// the law's own factory says it flies with.
    pub fn yardstick_params(&self) -> gtt_guidance::MovingPathParams {
        use gtt_guidance::{MovingPathParams, TurnConversion, law::STANDARD_GRAVITY_MPS2};
        let g = &self.guidance;
        MovingPathParams {
            radius_m: g.radius_m,
            direction: g.direction,
            g1: MovingPathParams::DEFAULT_G1,
            g2: MovingPathParams::DEFAULT_G2,
            bank_limit_rad: g.bank_limit_deg.to_radians(),
            ground_speed: g.factory().yardstick_ground_speed(),
            turn: TurnConversion::Paper,
            gravity_mps2: STANDARD_GRAVITY_MPS2,
        }
    }

    /// The yardstick's law (its error space is what is measured; its
    /// command is never flown).
    pub fn yardstick(&self) -> Result<gtt_guidance::MovingPathLaw, gtt_guidance::GuidanceError> {
        gtt_guidance::MovingPathLaw::new(self.yardstick_params())
    }
}

/// Default values, one function each so serde can call them.
pub(crate) mod defaults {
    use gtt_guidance::Direction;

    pub fn log_rate_hz() -> f64 {
        10.0
    }
    pub fn model() -> String {
        "antex_x02".to_owned()
    }
    pub fn bank_time_constant_s() -> f64 {
        0.8
    }
    pub fn max_roll_rate_deg_s() -> f64 {
        45.0
    }
    pub fn airspeed_time_constant_s() -> f64 {
        4.0
    }
    pub fn turn_rate_deg_s() -> f64 {
        6.0
    }
    pub fn accel_mps2() -> f64 {
        0.5
    }
    pub fn capture_radius_m() -> f64 {
        15.0
    }
    pub fn one() -> f64 {
        1.0
    }
    pub fn jerk_psd() -> f64 {
        0.05
    }
    pub fn straight_accel_psd() -> f64 {
        0.05
    }
    pub fn manoeuvre_jerk_psd() -> f64 {
        0.5
    }
    pub fn horizon_s() -> f64 {
        60.0
    }
    pub fn straight_s() -> f64 {
        15.0
    }
    pub fn manoeuvre_s() -> f64 {
        10.0
    }
    pub fn accel_psd() -> f64 {
        2.0
    }
    pub fn accel_tau_s() -> f64 {
        2.0
    }
    pub fn turn_rate_psd() -> f64 {
        0.005
    }
    pub fn turn_s() -> f64 {
        30.0
    }
    pub fn accel_limit_mps2() -> f64 {
        3.0
    }
    pub fn brake_limit_mps2() -> f64 {
        8.0
    }
    pub fn lateral_limit_mps2() -> f64 {
        4.0
    }
    pub fn min_turn_radius_m() -> f64 {
        5.0
    }
    pub fn turning_rate_psd() -> f64 {
        0.004
    }
    pub fn turning_speed_psd() -> f64 {
        0.003
    }
    pub fn turning_accel_psd() -> f64 {
        0.2
    }
    pub fn turning_s() -> f64 {
        30.0
    }
    pub fn latency_s() -> f64 {
        0.2
    }
    pub fn jitter_s() -> f64 {
        0.05
    }
    pub fn hold_s() -> f64 {
        5.0
    }
    pub fn recovery_packets() -> u32 {
        1
    }
    pub fn lost_comm_radius_m() -> f64 {
        150.0
    }
    pub fn cw() -> Direction {
        Direction::Cw
    }
    pub fn bank_limit_deg() -> f64 {
        25.0
    }
    pub fn converge_y1_m() -> f64 {
        10.0
    }
    pub fn converge_psi_deg() -> f64 {
        10.0
    }
    pub fn converge_hold_s() -> f64 {
        20.0
    }
    pub fn settle_s() -> f64 {
        150.0
    }
    pub fn metrics_rate_hz() -> f64 {
        10.0
    }
}
