//! Starting a model in flight: trimmed, with its autopilot engaged without
//! a bump, as its adaptor file (`gtt.toml`, [`gtt_sim::aircraft::adaptor`]) says.
//!
//! The start has four steps, every duration and throttle from the adaptor:
//!
//! 1. **Spin the propeller up.** JSBSim's propeller starts at rest, and its
//!    first step divides the motor's power by a 1 rad/s floor on ω: a
//!    torque spike that tumbles a light airframe. The throttle is ramped
//!    from zero instead (`start.spin_up_s`, then held
//!    `start.spin_up_hold_s`).
//! 2. **Re-apply the initial conditions** (`run_ic` keeps the propeller's
//!    speed) and **trim** (`start.trim`): JSBSim's trim marches the engines
//!    to steady state from there.
//! 3. **Engage** the autopilot: write the current altitude and airspeed
//!    into the references, then the engage property; the model's FCS
//!    samples its own trims on that edge (bumpless engagement is the
//!    model's, so a plain JSBSim user engages it the same way).
//! 4. **Bring the wind in**, if any: the trim is done in still air (JSBSim
//!    resets the wind at `run_ic` and trim, see
//!    [`WindControl`](crate::wind::WindControl)); the wind then ramps in
//!    over `start.wind_ramp_s` and the autopilot settles for
//!    `start.wind_settle_s` more, holding the initial heading through its
//!    bank reference ([`HEADING_HOLD_GAIN`]) so that the wind does not
//!    turn it away.

use std::path::{Path, PathBuf};

use gtt_sim::aircraft::adaptor::{Adaptor, TrimKind, Vehicle};

use crate::error::BridgeError;
use crate::fdm::{Fdm, FdmPaths, InitialConditions, Property, TrimMode};

/// The paths of a model whose folder is `dir` (`…/<model>/`): JSBSim finds
/// the model's engines and systems in its own `Engines/` and `Systems/`.
pub fn model_paths(dir: &Path, model: &str) -> FdmPaths {
    let root = dir.parent().unwrap_or(Path::new(".")).to_owned();
    FdmPaths {
        root_dir: root,
        aircraft: ".".into(),
        engine: Path::new(model).join("Engines"),
        systems: Path::new(model).join("Systems"),
    }
}

/// Where JSBSim finds `vehicle`'s model: its own folder, or (a package
/// model, or a model with system files to attach) a composed copy.
pub fn vehicle_paths(vehicle: &Vehicle) -> Result<FdmPaths, BridgeError> {
    let m = &vehicle.adaptor.model;
    if m.jsbsim_package.is_none() && m.attach.is_empty() {
        return Ok(model_paths(&vehicle.dir, &vehicle.model));
    }
    compose(vehicle)
}

/// A JSBSim root holding the model with `<system file=…/>` lines for the
/// adaptor's attached systems, and the model's engines and systems
/// reachable from it, in `$TMPDIR/gtt-models/<model>-<digest>/`: the
/// digest is of every input, so a composition is made once and a changed
/// input makes a new one. The model's own files (the package's) are never
/// edited. The root stays, so that a run's `replay.json` can point at it.
fn compose(vehicle: &Vehicle) -> Result<FdmPaths, BridgeError> {
    let model = &vehicle.model;
    let sources = Sources::of(vehicle)?;
    let xml_path = sources.model.join(format!("{model}.xml"));
    let xml = std::fs::read_to_string(&xml_path).map_err(|_| BridgeError::ModelNotFound {
        model: model.clone(),
        tried: vec![xml_path.clone()],
        log: Vec::new(),
    })?;
    let attached = read_attached(vehicle)?;
    let root = std::env::temp_dir().join("gtt-models").join(format!(
        "{model}-{:016x}",
        digest(&xml, &attached, &sources)
    ));
    let paths = FdmPaths::standard(&root);
    if paths.model_file(model).is_file() {
        return Ok(paths);
    }
    let composed = with_systems(&xml, &xml_path, &attached, vehicle)?;
    write_root(&root, &paths, model, &sources, &composed, &attached).map_err(|e| {
        BridgeError::Start(format!("composing {} in {}: {e}", model, root.display()))
    })?;
    Ok(paths)
}

/// Where a model's files come from: its own folder, or the jsbsim
/// package's, with the engines and systems folders it uses.
#[derive(Hash)]
struct Sources {
    model: PathBuf,
    engine: PathBuf,
    systems: PathBuf,
}

impl Sources {
    fn of(vehicle: &Vehicle) -> Result<Self, BridgeError> {
        Ok(match &vehicle.adaptor.model.jsbsim_package {
            Some(name) => {
                let root = crate::runtime::runtime()?.stock_root_dir()?;
                Self {
                    model: root.join("aircraft").join(name),
                    engine: root.join("engine"),
                    systems: root.join("systems"),
                }
            }
            None => Self {
                model: vehicle.dir.clone(),
                engine: vehicle.dir.join("Engines"),
                systems: vehicle.dir.join("Systems"),
            },
        })
    }
}

/// The adaptor's attached systems: (file name, text).
fn read_attached(vehicle: &Vehicle) -> Result<Vec<(String, String)>, BridgeError> {
    vehicle
        .adaptor
        .model
        .attach
        .iter()
        .map(|a| {
            let file = vehicle.dir.join(a);
            std::fs::read_to_string(&file)
                .map(|t| (a.clone(), t))
                .map_err(|e| BridgeError::Start(format!("reading {}: {e}", file.display())))
        })
        .collect()
}

/// The digest of every input of a composition.
fn digest(xml: &str, attached: &[(String, String)], sources: &Sources) -> u64 {
    use std::hash::{Hash, Hasher};
    // Stable across runs of one build (SipHash with fixed keys): the
    // folder is a cache, not a security boundary.
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (
        xml,
        attached,
        &sources.model,
        &sources.engine,
        &sources.systems,
    )
        .hash(&mut h);
    h.finish()
}

/// The model's text with a `<system file=…/>` line for each attached
/// system before its closing tag.
fn with_systems(
    xml: &str,
    xml_path: &Path,
    attached: &[(String, String)],
    vehicle: &Vehicle,
) -> Result<String, BridgeError> {
    let Some(end) = xml.rfind("</fdm_config>") else {
        return Err(BridgeError::Start(format!(
            "{}: no </fdm_config>: not a JSBSim model file",
            xml_path.display()
        )));
    };
    let lines: String = attached
        .iter()
        .map(|(a, _)| {
            format!(
                "  <!-- attached by gtt ({}) -->\n  <system file=\"{}\"/>\n",
                vehicle.adaptor_path.display(),
                a.trim_end_matches(".xml")
            )
        })
        .collect();
    Ok(format!("{}{lines}{}", &xml[..end], &xml[end..]))
}

/// Writes the composed root: built beside, then renamed, so that two runs
/// composing at once both end with a whole folder.
fn write_root(
    root: &Path,
    paths: &FdmPaths,
    model: &str,
    sources: &Sources,
    composed: &str,
    attached: &[(String, String)],
) -> std::io::Result<()> {
    let tmp = root.with_extension(format!("partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let dir = tmp.join("aircraft").join(model);
    std::fs::create_dir_all(dir.join("Systems"))?;
    for e in std::fs::read_dir(&sources.model)? {
        let e = e?;
        if e.file_type()?.is_file() {
            std::fs::copy(e.path(), dir.join(e.file_name()))?;
        }
    }
    std::fs::write(dir.join(format!("{model}.xml")), composed)?;
    for (a, text) in attached {
        std::fs::write(dir.join("Systems").join(a), text)?;
    }
    for (link, target) in [("engine", &sources.engine), ("systems", &sources.systems)] {
        if target.is_dir() {
            std::os::unix::fs::symlink(target, tmp.join(link))?;
        } else {
            std::fs::create_dir_all(tmp.join(link))?;
        }
    }
    match std::fs::rename(&tmp, root) {
        Ok(()) => Ok(()),
        // Another run made it first: theirs is the same.
        Err(_) if paths.model_file(model).is_file() => std::fs::remove_dir_all(&tmp),
        Err(e) => Err(e),
    }
}

/// The autopilot's reference properties (docs/design.md, 'The autopilot
/// contract'), SI.
pub struct Autopilot {
    /// Engage.
    pub engage: Property,
    /// Bank reference.
    pub bank_cmd: Property,
    /// Indicated airspeed reference.
    pub airspeed_cmd: Property,
    /// Altitude reference above the ground.
    pub altitude_cmd: Property,
}

impl Autopilot {
    /// The adaptor's reference properties in `fdm`'s model.
    pub fn new(fdm: &Fdm, adaptor: &Adaptor) -> Result<Self, BridgeError> {
        let a = &adaptor.autopilot;
        Ok(Self {
            engage: fdm.property(&a.engage)?,
            bank_cmd: fdm.property(&a.bank_cmd)?,
            airspeed_cmd: fdm.property(&a.airspeed_cmd)?,
            altitude_cmd: fdm.property(&a.altitude_cmd)?,
        })
    }
}

/// How to start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartOptions {
    /// Initial conditions.
    pub ic: InitialConditions,
    /// Steady wind to fly in, NED m/s (toward which the air moves).
    pub wind_ned_mps: [f64; 3],
}

/// Bank reference per radian of heading error while the wind comes in
/// (limited to ±[`HEADING_HOLD_BANK_RAD`]): ψ̇ = g tan φ / V makes the
/// heading a first-order lag of ≈ 4 s at 18 m/s, slow against the bank
/// loop's 0.5 s.
pub const HEADING_HOLD_GAIN: f64 = 0.5;
/// The heading hold's bank limit, rad (10°).
pub const HEADING_HOLD_BANK_RAD: f64 = 0.174_532_925_199_432_95;

/// A trimmed model in flight with its autopilot engaged.
pub struct Started {
    /// The FDM.
    pub fdm: Fdm,
    /// The autopilot's references.
    pub autopilot: Autopilot,
}

/// Loads `vehicle`'s model and starts it as the module docs say.
pub fn start(vehicle: &Vehicle, opts: &StartOptions) -> Result<Started, BridgeError> {
    let a = &vehicle.adaptor;
    let mut fdm = Fdm::new(vehicle_paths(vehicle)?)?;
    fdm.load_model(&vehicle.model)?;
    fdm.set_initial(&opts.ic)?;
    fdm.property("propulsion/set-running")?.set(-1.0)?;
    fdm.run_ic()?;
    let throttle = fdm.property("fcs/throttle-cmd-norm")?;
    let dt = fdm.dt()?;
    let ramp_steps = (a.start.spin_up_s / dt).round().max(1.0) as u32;
    let hold_steps = (a.start.spin_up_hold_s / dt) as u32;
    for k in 0..ramp_steps + hold_steps {
        throttle
            .set(a.start.spin_up_throttle * (f64::from(k + 1) / f64::from(ramp_steps)).min(1.0))?;
        fdm.step(1)?;
    }
    fdm.set_initial(&opts.ic)?;
    fdm.run_ic()?;
    fdm.trim(match a.start.trim {
        TrimKind::Longitudinal => TrimMode::Longitudinal,
        TrimKind::Full => TrimMode::Full,
    })?;
    let ap = Autopilot::new(&fdm, a)?;
    let read = |name: &str| fdm.property(name)?.get();
    let airspeed = read("velocities/vc-kts")?;
    // The references only: the autopilot samples its trims itself on the
    // engage edge (bumpless inside the FCS).
    ap.altitude_cmd.set(read("position/h-agl-ft")?)?;
    ap.airspeed_cmd.set(airspeed)?;
    ap.bank_cmd.set(0.0)?;
    ap.engage.set(1.0)?;
    if opts.wind_ned_mps.iter().any(|w| *w != 0.0) {
        let wind = crate::wind::WindControl::new(&fdm)?;
        let psi = fdm.property("attitude/psi-rad")?;
        let per = (0.1 / dt).round().max(1.0) as u32;
        let ramp = (a.start.wind_ramp_s * 10.0).round().max(1.0) as u32;
        let settle = (a.start.wind_settle_s * 10.0).round() as u32;
        for k in 1..=ramp + settle {
            if k <= ramp {
                let f = f64::from(k) / f64::from(ramp);
                wind.set_steady(opts.wind_ned_mps.map(|w| w * f))?;
            }
            let err = gtt_guidance::angle::wrap_pi(opts.ic.heading_rad - psi.get()?);
            ap.bank_cmd.set(
                (HEADING_HOLD_GAIN * err).clamp(-HEADING_HOLD_BANK_RAD, HEADING_HOLD_BANK_RAD),
            )?;
            fdm.step(per)?;
        }
    }
    Ok(Started { fdm, autopilot: ap })
}
