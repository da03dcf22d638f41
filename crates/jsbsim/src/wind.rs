//! Wind and turbulence through JSBSim's atmosphere properties
//! (docs/design.md, 'The JSBSim bridge'):
//! the steady wind written directly in NED, Milspec turbulence by severity,
//! wind at 20 ft and seed.

use crate::error::BridgeError;
use crate::fdm::{Fdm, Property};

/// Milspec (Dryden) turbulence settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turbulence {
    /// Probability-of-exceedance index of MIL-F-8785C's Fig. 7, 0 to 7; in
    /// JSBSim's words 3 is light, 4 moderate, 6 severe. It sets the
    /// intensity above 2000 ft.
    pub severity: u8,
    /// Wind speed at 20 ft above ground, m/s. Below 1000 ft it sets the
    /// intensity (σ_w = 0.1 W₂₀): MIL-F-8785C's light, moderate and severe
    /// are 15, 30 and 45 kt (7.7, 15.4, 23.2 m/s).
    pub wind_at_20ft_mps: f64,
    /// Random seed of the turbulence.
    pub seed: u32,
}

/// Handles on the wind properties of a loaded model.
///
/// Two traps of JSBSim 1.3.3: `run_ic` and the trim reset the steady wind
/// to the initial conditions' wind, and an initial-conditions wind
/// (`ic/vw-mag-fps`) is taken out of the airspeed (the initial ground
/// velocity is kept), so a wind there starts the aircraft slow. Start in
/// still air, trim, then bring the wind in here in flight
/// ([`aircraft::start`](crate::aircraft::start) ramps it in).
pub struct WindControl {
    north: Property,
    east: Property,
    down: Property,
    turb_type: Property,
    severity: Property,
    wind_20ft: Property,
    seed: Property,
}

impl WindControl {
    /// Looks up the properties.
    pub fn new(fdm: &Fdm) -> Result<Self, BridgeError> {
        Ok(Self {
            north: fdm.property("atmosphere/wind-north-fps")?,
            east: fdm.property("atmosphere/wind-east-fps")?,
            down: fdm.property("atmosphere/wind-down-fps")?,
            turb_type: fdm.property("atmosphere/turb-type")?,
            severity: fdm.property("atmosphere/turbulence/milspec/severity")?,
            wind_20ft: fdm.property("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps")?,
            seed: fdm.property("atmosphere/randomseed")?,
        })
    }

    /// The steady wind, NED m/s (the direction the air moves toward).
    pub fn set_steady(&self, ned_mps: [f64; 3]) -> Result<(), BridgeError> {
        self.north.set(ned_mps[0])?;
        self.east.set(ned_mps[1])?;
        self.down.set(ned_mps[2])
    }

    /// Milspec turbulence on, or off with `None`.
    pub fn set_turbulence(&self, t: Option<Turbulence>) -> Result<(), BridgeError> {
        match t {
            None => self.turb_type.set(0.0),
            Some(t) => {
                self.seed.set(f64::from(t.seed))?;
                self.turb_type.set(3.0)?;
                self.severity.set(f64::from(t.severity.min(7)))?;
                // The property is in fps; the handle converts from m/s.
                self.wind_20ft.set(t.wind_at_20ft_mps)
            }
        }
    }

    /// The steady wind's properties: north, east, down (fps).
    pub fn property_names(&self) -> [&str; 3] {
        [self.north.name(), self.east.name(), self.down.name()]
    }

    /// The steady wind as JSBSim has it, NED m/s.
    pub fn steady(&self) -> Result<[f64; 3], BridgeError> {
        Ok([self.north.get()?, self.east.get()?, self.down.get()?])
    }
}
