//! The 6-DOF plant: a JSBSim model flown with its FCS autopilot, behind
//! gtt-sim's [`Plant`] trait.
//!
//! - Start: the script's initial state, trimmed, autopilot engaged
//!   ([`aircraft::start`](crate::aircraft::start), as the model's adaptor
//!   says). A starting wind is brought in after the trim during a pre-roll
//!   that holds the script's heading; the pre-roll is flown from a point
//!   chosen so that it ends at the script's position (a first pre-roll
//!   measures how far it carries the aircraft; the second starts that far
//!   back): at t = 0 the UAV is where and as the script says, within
//!   [`START_TOLERANCE_M`] and [`START_TOLERANCE_RAD`], in the frame in
//!   which JSBSim itself flies.
//! - Position: geodetic latitude, longitude and height from JSBSim, in the
//!   origin's local NED frame through [`gtt_sim::world::geo`] (valid across the
//!   antimeridian and near the poles).
//! - Commands: bank, airspeed and altitude references are written to the
//!   adaptor's reference properties only when they change.
//! - State: read once per advance (one interpreter entry for the whole
//!   advance), cached for the runner's several reads at an event; bank,
//!   surfaces and throttle after every step, for the surface figures (the
//!   state takes them from the last step's reading rather than reading
//!   them twice); positions from geodetic latitude
//!   and longitude about the script's origin (WGS-84 radii at the origin);
//!   the surfaces and throttle the adaptor names.
//! - Wind: the script's steady wind and gust steps are written when they
//!   change; Milspec turbulence as the script sets it.
//! - Air data for the onboard wind estimator: heading and true airspeed.

use gtt_guidance::angle::wrap_pi;
use gtt_sim::aircraft::plant::{
    AutopilotCommand, Environment, Plant, PlantEntry, PlantError, PlantState, StepSample, Surfaces,
};
use gtt_sim::scenario::Scenario;
use gtt_sim::world::geo::LocalFrame;
use gtt_sim::world::wind::WindField;
use pyo3::prelude::*;

use crate::BridgeError;
use crate::aircraft::{Autopilot, StartOptions, start};
use crate::fdm::{Fdm, InitialConditions, Property};
use crate::wind::{Turbulence, WindControl};

/// The registry entry of the 6-DOF plant.
pub const PLANT: PlantEntry = PlantEntry {
    name: "jsbsim",
    about: "the 6-DOF JSBSim model of aircraft.model with its FCS autopilot (the default)",
    turbulence: true,
    build: |s| {
        JsbsimPlant::new(s)
            .map(|p| Box::new(p) as Box<dyn Plant>)
            .map_err(|e| PlantError::Start {
                plant: "jsbsim",
                field: input_at_fault(&e),
                source: Box::new(e),
            })
    },
};

/// The script field whose value makes a start fail this way, if one does:
/// a trim that does not converge is the airspeed (or the altitude it is
/// flown at) the airframe cannot hold; a model that is missing or does not
/// load is `aircraft.model`. Anything else (no Python, a broken install)
/// is not the script's fault.
fn input_at_fault(e: &BridgeError) -> Option<&'static str> {
    match e {
        BridgeError::TrimFailed { .. } => Some("aircraft.airspeed_mps"),
        BridgeError::ModelNotFound { .. } | BridgeError::ModelInvalid { .. } => {
            Some("aircraft.model")
        }
        BridgeError::UnknownProperty { .. } => Some("aircraft.model"),
        BridgeError::Start(_) => Some("wind"),
        // A model file gtt will not fly (a `<child>`, a link in its
        // folder): the model the script names. The cache is the machine's,
        // not the script's.
        BridgeError::Compose { .. } => Some("aircraft.model"),
        _ => None,
    }
}

/// How close to the script's position the start must put the aircraft, m.
pub const START_TOLERANCE_M: f64 = 0.5;
/// How close to the script's heading, rad (0.5°).
pub const START_TOLERANCE_RAD: f64 = 0.008_726_646_259_971_648;

/// State properties every JSBSim model has, then the adaptor's surfaces.
const STATE: [&str; 12] = [
    "position/lat-geod-rad",
    "position/long-gc-rad",
    "position/h-agl-ft",
    "velocities/v-north-fps",
    "velocities/v-east-fps",
    "attitude/psi-rad",
    "attitude/phi-rad",
    "velocities/vc-kts",
    "velocities/vt-fps",
    "attitude/theta-rad",
    // The air mass's velocity with the turbulence JSBSim adds to the
    // steady wind: the log's true wind.
    "atmosphere/total-wind-north-fps",
    "atmosphere/total-wind-east-fps",
];
const N_PROPS: usize = STATE.len() + 4;

/// The properties read after every step, as indices into the plant's
/// properties: bank, then aileron, elevator, rudder and throttle.
const PER_STEP: [usize; 5] = [6, 12, 13, 14, 15];

/// The properties read once at the end of an advance, as indices: every
/// one not in [`PER_STEP`] (those the last step's reading gives).
const PER_ADVANCE: [usize; N_PROPS - PER_STEP.len()] = [0, 1, 2, 3, 4, 5, 7, 8, 9, 10, 11];

/// The JSBSim plant.
pub struct JsbsimPlant {
    fdm: Fdm,
    ap: Autopilot,
    wind: WindControl,
    names: Vec<String>,
    props: Vec<Property>,
    raw: [f64; N_PROPS],
    frame: LocalFrame,
    ground_elevation_m: f64,
    state: PlantState,
    last_cmd: Option<AutopilotCommand>,
    last_wind: [f64; 3],
    dt: f64,
    t_s: f64,
    /// Journal entries of the start (before t = 0 of the flight).
    start_entries: usize,
    /// The steady wind written during the flight: (t, NED m/s).
    wind_writes: Vec<(f64, [f64; 3])>,
    model: String,
    paths: crate::fdm::FdmPaths,
    /// Values read after each step of an advance ([`PER_STEP`]).
    per_step: Vec<f64>,
}

fn failed(t_s: f64, e: BridgeError) -> PlantError {
    PlantError::Diverged {
        plant: "jsbsim",
        t_s,
        reason: e.to_string(),
    }
}

impl JsbsimPlant {
    /// Starts the script's aircraft at its initial state in its wind at
    /// t = 0.
    pub fn new(s: &Scenario) -> Result<Self, BridgeError> {
        let a = &s.aircraft;
        let vehicle = s.vehicle();
        let wind_at_0 = WindField::new(&s.wind).at(0.0);
        let frame = s.origin.frame();
        let heading = a.heading_deg.to_radians();
        // Where the pre-roll starts, in the local frame; moved back by what
        // it carried the aircraft, until it ends where the script says.
        let mut from = (a.north_m, a.east_m);
        let mut attempt = 0;
        let plant = loop {
            attempt += 1;
            let (lat, lon, _) = frame.to_geodetic(from.0, from.1, -a.altitude_m);
            let ic = InitialConditions {
                latitude_rad: lat,
                longitude_rad: lon,
                terrain_elevation_m: s.origin.ground_elevation_m,
                altitude_msl_m: s.origin.ground_elevation_m + a.altitude_m,
                calibrated_airspeed_mps: a.airspeed_mps,
                heading_rad: heading,
            };
            let started = start(
                vehicle,
                &StartOptions {
                    ic,
                    wind_ned_mps: wind_at_0,
                },
            )?;
            let plant = Self::wrap(s, started, frame, wind_at_0)?;
            let st = plant.state;
            let off = (a.north_m - st.n_m, a.east_m - st.e_m);
            let heading_err = wrap_pi(heading - st.heading_rad).abs();
            if off.0.hypot(off.1) <= START_TOLERANCE_M && heading_err <= START_TOLERANCE_RAD {
                break plant;
            }
            if attempt == 3 {
                return Err(BridgeError::Start(format!(
                    "after three pre-rolls the aircraft starts {:.2} m from the script's \
                     position and {:.2} deg from its heading (tolerances {START_TOLERANCE_M} m, \
                     0.5 deg): the wind at t = 0 ({:.1} m/s) or the autopilot keeps it from \
                     holding its heading while the wind comes in",
                    off.0.hypot(off.1),
                    heading_err.to_degrees(),
                    wind_at_0[0].hypot(wind_at_0[1])
                )));
            }
            from = (from.0 + off.0, from.1 + off.1);
        };
        plant
            .check()
            .map_err(|e| BridgeError::Start(e.to_string()))?;
        Ok(plant)
    }

    /// The plant around a started FDM: turbulence on, properties looked up,
    /// the state read.
    fn wrap(
        s: &Scenario,
        started: crate::aircraft::Started,
        frame: LocalFrame,
        wind_at_0: [f64; 3],
    ) -> Result<Self, BridgeError> {
        let fdm = started.fdm;
        let fdm_paths = fdm.paths().clone();
        let wind = WindControl::new(&fdm)?;
        if let Some(t) = &s.wind.turbulence {
            wind.set_turbulence(Some(Turbulence {
                severity: t.severity,
                wind_at_20ft_mps: t.wind_at_20ft_mps,
                seed: t.seed.unwrap_or((s.seed & 0x7fff_ffff) as u32),
            }))?;
        }
        let sf = &s.vehicle().adaptor.surfaces;
        let names: Vec<String> = STATE
            .iter()
            .map(|n| (*n).to_owned())
            .chain(
                [
                    &sf.aileron.property,
                    &sf.elevator.property,
                    &sf.rudder.property,
                    &sf.throttle.property,
                ]
                .map(String::clone),
            )
            .collect();
        let props = names
            .iter()
            .map(|n| fdm.property(n))
            .collect::<Result<Vec<_>, _>>()?;
        let dt = fdm.dt()?;
        let mut plant = Self {
            fdm,
            ap: started.autopilot,
            wind,
            names,
            props,
            raw: [0.0; N_PROPS],
            frame,
            ground_elevation_m: s.origin.ground_elevation_m,
            state: PlantState::default(),
            last_cmd: None,
            last_wind: wind_at_0,
            dt,
            t_s: 0.0,
            start_entries: 0,
            wind_writes: Vec::new(),
            model: s.vehicle().model.clone(),
            // The root the FDM was made with (composed once per start).
            paths: fdm_paths,
            per_step: Vec::new(),
        };
        plant.read()?;
        plant.start_entries = plant.fdm.journal().len();
        Ok(plant)
    }

    /// The recipe to fly this run again in plain jsbsim (`replay.json`):
    /// the FDM's paths and model, every write, `run_ic` and step of the
    /// start in order, the step at which the flight's t = 0 falls, the
    /// reference properties with their units, and the wind written during
    /// the flight. The references themselves are in `commands.csv`.
    /// `scripts/replay_jsbsim.py` flies it; aircraft/README.md says how.
    pub fn replay(&self) -> serde_json::Value {
        let journal = self.fdm.journal().entries();
        let start = &journal[..self.start_entries.min(journal.len())];
        let start_steps: u64 = start
            .iter()
            .map(|e| match e {
                crate::fdm::JournalEntry::Run { steps } => *steps,
                _ => 0,
            })
            .sum();
        let prop = |p: &Property| serde_json::json!({ "property": p.name(), "to_si": p.to_si() });
        serde_json::json!({
            "format": "gtt-jsbsim-replay-1",
            "jsbsim": crate::env::JSBSIM_VERSION,
            "root_dir": self.paths.root_dir,
            "aircraft_path": self.paths.aircraft,
            "engine_path": self.paths.engine,
            "systems_path": self.paths.systems,
            "model": self.model,
            "dt_s": self.dt,
            "start": start,
            "flight_start_step": start_steps,
            "flight_start_s": start_steps as f64 * self.dt,
            "references": {
                "bank_cmd_rad": prop(&self.ap.bank_cmd),
                "airspeed_cmd_mps": prop(&self.ap.airspeed_cmd),
                "altitude_cmd_m": prop(&self.ap.altitude_cmd),
            },
            "wind": {
                "properties": self.wind.property_names(),
                "to_si": 0.3048,
                "writes": self.wind_writes.iter().map(|(t, w)| serde_json::json!({
                    "t_s": t, "north_mps": w[0], "east_mps": w[1], "down_mps": w[2]
                })).collect::<Vec<_>>(),
            },
            "position": {
                "latitude": "position/lat-geod-rad",
                "longitude": "position/long-gc-rad",
            },
        })
    }

    /// Reads every property once and rebuilds the cached state.
    fn read(&mut self) -> Result<(), BridgeError> {
        Python::attach(|py| {
            for (p, v) in self.props.iter().zip(self.raw.iter_mut()) {
                *v = p.get_with(py)?;
            }
            Ok::<_, BridgeError>(())
        })?;
        self.rebuild();
        Ok(())
    }

    /// Rebuilds the cached state after an advance whose last step's
    /// reading of [`PER_STEP`] is `last`: reads only the other properties
    /// (nothing has run since `last` was read, so it is what a second
    /// read would give, bit for bit).
    fn read_after(&mut self, last: &[f64]) -> Result<(), BridgeError> {
        for (&i, &v) in PER_STEP.iter().zip(last) {
            self.raw[i] = v;
        }
        Python::attach(|py| {
            for i in PER_ADVANCE {
                self.raw[i] = self.props[i].get_with(py)?;
            }
            Ok::<_, BridgeError>(())
        })?;
        self.rebuild();
        Ok(())
    }

    /// The cached state from the raw property values.
    fn rebuild(&mut self) {
        let [
            lat,
            lon,
            h,
            vn,
            ve,
            psi,
            phi,
            vc,
            vt,
            theta,
            wind_n,
            wind_e,
            ail,
            elev,
            rud,
            thr,
        ] = self.raw;
        let [n, e, _] = self.frame.to_ned(lat, lon, self.ground_elevation_m + h);
        self.state = PlantState {
            n_m: n,
            e_m: e,
            lat_deg: lat.to_degrees(),
            lon_deg: wrap_pi(lon).to_degrees(),
            alt_m: h,
            course_rad: ve.atan2(vn),
            heading_rad: wrap_pi(psi),
            cas_mps: vc,
            tas_mps: vt,
            ground_speed_mps: vn.hypot(ve),
            bank_rad: phi,
            pitch_rad: theta,
            air_velocity_ne_mps: [vt * psi.cos(), vt * psi.sin()],
            air_mass_ne_mps: Some([wind_n, wind_e]),
            surfaces: Some(Surfaces {
                aileron_rad: ail,
                elevator_rad: elev,
                rudder_rad: rud,
                throttle: thr,
            }),
        };
    }

    fn check(&self) -> Result<(), PlantError> {
        let state = || {
            self.names
                .iter()
                .zip(self.raw)
                .map(|(n, v)| format!("{n} = {v:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        if let Some((n, v)) = self
            .names
            .iter()
            .zip(self.raw)
            .find(|(_, v)| !v.is_finite())
        {
            return Err(PlantError::Diverged {
                plant: "jsbsim",
                t_s: self.t_s,
                reason: format!("{n} became {v}; {}", state()),
            });
        }
        if self.raw[2] <= 0.0 {
            return Err(PlantError::Diverged {
                plant: "jsbsim",
                t_s: self.t_s,
                reason: format!("hit the ground; {}", state()),
            });
        }
        Ok(())
    }
}

impl Plant for JsbsimPlant {
    fn name(&self) -> &'static str {
        "jsbsim"
    }

    fn step_s(&self) -> f64 {
        self.dt
    }

    fn state(&self) -> PlantState {
        self.state
    }

    fn command(&mut self, cmd: &AutopilotCommand) {
        if self.last_cmd.as_ref() == Some(cmd) {
            return;
        }
        let write = || -> Result<(), BridgeError> {
            self.ap.bank_cmd.set(cmd.bank_rad)?;
            self.ap.airspeed_cmd.set(cmd.airspeed_mps)?;
            self.ap.altitude_cmd.set(cmd.altitude_m)
        };
        // A failed write leaves last_cmd unset, so the next call retries;
        // the next advance reports the bridge's state if it is broken.
        if write().is_ok() {
            self.last_cmd = Some(*cmd);
        }
    }

    fn files(&self) -> Vec<(&'static str, Vec<u8>)> {
        let text = serde_json::to_string_pretty(&self.replay()).unwrap_or_default();
        vec![("replay.json", text.into_bytes())]
    }

    fn advance(
        &mut self,
        steps: u32,
        env: &Environment,
        trace: &mut Vec<StepSample>,
    ) -> Result<(), PlantError> {
        // One attachment to the interpreter for the whole advance: the
        // bridge's own calls inside it find the thread attached.
        Python::attach(|_| self.advance_attached(steps, env, trace))?;
        self.check()
    }
}

impl JsbsimPlant {
    /// [`Plant::advance`] up to the state's check, the thread attached.
    fn advance_attached(
        &mut self,
        steps: u32,
        env: &Environment,
        trace: &mut Vec<StepSample>,
    ) -> Result<(), PlantError> {
        // Exact comparison on purpose: any change of the wind is written.
        if env.wind_ned_mps.map(f64::to_bits) != self.last_wind.map(f64::to_bits) {
            self.wind
                .set_steady(env.wind_ned_mps)
                .map_err(|e| failed(self.t_s, e))?;
            self.last_wind = env.wind_ned_mps;
            self.wind_writes.push((self.t_s, env.wind_ned_mps));
        }
        let sample = PER_STEP.map(|i| &self.props[i]);
        self.per_step.clear();
        self.fdm
            .step_sampling(steps, &sample, &mut self.per_step)
            .map_err(|e| failed(self.t_s, e))?;
        trace.extend(
            self.per_step
                .chunks_exact(PER_STEP.len())
                .map(|v| StepSample {
                    bank_rad: v[0],
                    surfaces: Some(Surfaces {
                        aileron_rad: v[1],
                        elevator_rad: v[2],
                        rudder_rad: v[3],
                        throttle: v[4],
                    }),
                }),
        );
        self.t_s += f64::from(steps) * self.dt;
        // The last step's reading, if the advance stepped at all.
        let mut last = [0.0; PER_STEP.len()];
        let read = match self.per_step.rchunks_exact(PER_STEP.len()).next() {
            Some(l) => {
                last.copy_from_slice(l);
                self.read_after(&last)
            }
            None => self.read(),
        };
        read.map_err(|e| failed(self.t_s, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_property_is_read_per_step_or_per_advance_exactly_once() {
        let mut all: Vec<usize> = PER_STEP.iter().chain(&PER_ADVANCE).copied().collect();
        all.sort_unstable();
        assert_eq!(all, (0..N_PROPS).collect::<Vec<_>>());
    }
}
