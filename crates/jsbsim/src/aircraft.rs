//! Starting a model of the project's `aircraft/` folder in flight:
//! trimmed, with its Piccolo-like autopilot (`Systems/piccolo_autopilot.xml`)
//! engaged without a bump.
//!
//! The start has three steps:
//!
//! 1. **Spin the propeller up.** JSBSim's propeller starts at rest, and its
//!    first step divides the motor's power by a 1 rad/s floor on ω: a
//!    torque spike that tumbles a light airframe. The throttle is ramped
//!    from zero over two seconds instead.
//! 2. **Re-apply the initial conditions** (`run_ic` keeps the propeller's
//!    speed) and **trim**: JSBSim's trim marches the engines to steady state
//!    from there.
//! 3. **Engage** the autopilot: write the trimmed elevator, throttle, pitch
//!    and airspeed into `ap/trim/*`, the current altitude and airspeed into
//!    the references, then `ap/engage = 1`.
//! 4. **Bring the wind in**, if any: the trim is done in still air (JSBSim
//!    resets the wind at `run_ic` and trim, see
//!    [`WindControl`](crate::wind::WindControl)); the wind then ramps in
//!    over 10 s and the autopilot settles for 20 s more. The aircraft has
//!    then flown about 30 s from its initial position.

use std::path::Path;

use crate::error::BridgeError;
use crate::fdm::{Fdm, FdmPaths, InitialConditions, Property, TrimMode};

/// The paths of a model in the project's `aircraft/` folder under `root`.
/// JSBSim finds a model's engines and systems in its own `Engines/` and
/// `Systems/` folders.
pub fn project_paths(root: &Path, model: &str) -> FdmPaths {
    FdmPaths {
        root_dir: root.to_owned(),
        aircraft: "aircraft".into(),
        engine: Path::new("aircraft").join(model).join("Engines"),
        systems: Path::new("aircraft").join(model).join("Systems"),
    }
}

/// The autopilot's reference properties (DESIGN §5), SI.
pub struct Autopilot {
    /// `ap/engage`.
    pub engage: Property,
    /// `ap/bank-cmd-rad`.
    pub bank_cmd: Property,
    /// `ap/airspeed-cmd-mps`.
    pub airspeed_cmd: Property,
    /// `ap/altitude-cmd-m`.
    pub altitude_cmd: Property,
}

/// How to start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartOptions {
    /// Initial conditions.
    pub ic: InitialConditions,
    /// Trim mode.
    pub trim: TrimMode,
    /// Throttle the propeller is spun up to before the trim (near the level
    /// flight throttle; the trim then finds the exact one).
    pub spin_up_throttle: f64,
    /// Steady wind to fly in, NED m/s (toward which the air moves).
    pub wind_ned_mps: [f64; 3],
}

/// Seconds over which [`start`] ramps the wind in.
pub const WIND_RAMP_S: f64 = 10.0;
/// Seconds [`start`] then lets the autopilot settle in the wind.
pub const WIND_SETTLE_S: f64 = 20.0;

/// A trimmed model in flight with its autopilot engaged.
pub struct Started {
    /// The FDM.
    pub fdm: Fdm,
    /// The autopilot's references.
    pub autopilot: Autopilot,
}

/// Loads `model` from the project's `aircraft/` folder under `root` and
/// starts it as the module docs say.
pub fn start(root: &Path, model: &str, opts: &StartOptions) -> Result<Started, BridgeError> {
    let mut fdm = Fdm::new(project_paths(root, model))?;
    fdm.load_model(model)?;
    fdm.set_initial(&opts.ic)?;
    fdm.property("propulsion/set-running")?.set(-1.0)?;
    fdm.run_ic()?;
    let throttle = fdm.property("fcs/throttle-cmd-norm")?;
    let dt = fdm.dt()?;
    let ramp_steps = (2.0 / dt).round().max(1.0) as u32;
    for k in 0..ramp_steps + (0.5 / dt) as u32 {
        throttle
            .set(opts.spin_up_throttle * (f64::from(k + 1) / f64::from(ramp_steps)).min(1.0))?;
        fdm.step(1)?;
    }
    fdm.set_initial(&opts.ic)?;
    fdm.run_ic()?;
    fdm.trim(opts.trim)?;
    let ap = Autopilot {
        engage: fdm.property("ap/engage")?,
        bank_cmd: fdm.property("ap/bank-cmd-rad")?,
        airspeed_cmd: fdm.property("ap/airspeed-cmd-mps")?,
        altitude_cmd: fdm.property("ap/altitude-cmd-m")?,
    };
    let read = |name: &str| fdm.property(name)?.get();
    let airspeed = read("velocities/vc-kts")?;
    for (name, value) in [
        ("ap/trim/elevator-rad", read("fcs/elevator-pos-rad")?),
        ("ap/trim/throttle-norm", read("fcs/throttle-pos-norm")?),
        ("ap/trim/pitch-rad", read("attitude/theta-rad")?),
        ("ap/trim/airspeed-mps", airspeed),
    ] {
        fdm.property(name)?.set(value)?;
    }
    ap.altitude_cmd.set(read("position/h-agl-ft")?)?;
    ap.airspeed_cmd.set(airspeed)?;
    ap.bank_cmd.set(0.0)?;
    ap.engage.set(1.0)?;
    if opts.wind_ned_mps.iter().any(|w| *w != 0.0) {
        let wind = crate::wind::WindControl::new(&fdm)?;
        let per = (0.1 / dt).round().max(1.0) as u32;
        let ticks = (WIND_RAMP_S * 10.0) as u32;
        for k in 1..=ticks {
            let f = f64::from(k) / f64::from(ticks);
            wind.set_steady(opts.wind_ned_mps.map(|w| w * f))?;
            fdm.step(per)?;
        }
        fdm.step((WIND_SETTLE_S / dt).round() as u32)?;
    }
    Ok(Started { fdm, autopilot: ap })
}
