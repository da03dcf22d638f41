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
use gtt_sim::aircraft::catalog::Bundle;

use crate::cache::Tree;
use crate::error::BridgeError;
use crate::fdm::{Fdm, FdmPaths, InitialConditions, Property, TrimMode};

/// Where JSBSim finds `vehicle`'s model: always a composed copy in gtt's
/// private cache ([`crate::cache`]), so that what JSBSim reads is what gtt
/// checked: the model with its file outputs and sockets removed and the
/// adaptor's attached systems added.
pub fn vehicle_paths(vehicle: &Vehicle) -> Result<FdmPaths, BridgeError> {
    compose(vehicle)
}

/// A JSBSim root holding the model (its `<output>` and `<input>` elements
/// removed, a `<system file=…/>` line for each attached system added),
/// every file of its folder, and the engines and systems it finds outside
/// it (a package model's), copied into the cache entry
/// `<model>-<digest of every file>`: made once, and a changed input makes
/// a new one. The model's own files (the package's) are never edited. The
/// root stays, so that a run's `replay.json` can point at it.
fn compose(vehicle: &Vehicle) -> Result<FdmPaths, BridgeError> {
    let model = &vehicle.model;
    let sources = Sources::of(vehicle)?;
    let xml_name = format!("{model}.xml");
    let xml_path = sources.model.join(&xml_name);
    let not_found = || BridgeError::ModelNotFound {
        model: model.clone(),
        tried: vec![xml_path.clone()],
        log: Vec::new(),
    };
    let xml = match sources.bundle {
        Some(b) => String::from_utf8(b.file(&xml_name).ok_or_else(not_found)?.to_vec())
            .map_err(|_| not_found())?,
        None => std::fs::read_to_string(&xml_path).map_err(|_| not_found())?,
    };
    let attached = read_attached(vehicle)?;
    for (a, text) in &attached {
        crate::model_io::refuse_unsafe(text.as_bytes(), &vehicle.dir.join(a))?;
    }
    let composed = with_systems(&xml, &xml_path, &attached, vehicle)?;
    let own = Path::new("aircraft").join(model);
    let mut tree = Tree::default();
    match sources.bundle {
        Some(b) => copy_bundle(&mut tree, b, &sources.model, &own)?,
        None => copy_into(&mut tree, &sources.model, &own)?,
    }
    tree.file(own.join(xml_name), composed.into_bytes());
    for (a, text) in attached {
        tree.file(own.join("Systems").join(a), text.into_bytes());
    }
    for (rel, from) in [("engine", &sources.engine), ("systems", &sources.systems)] {
        match from {
            Some(dir) => copy_into(&mut tree, dir, Path::new(rel))?,
            None => tree.dir(Path::new(rel)),
        }
    }
    let name = format!("{model}-{:016x}", tree.digest());
    let root = crate::cache::install(&crate::cache::root()?, &name, &tree)?;
    Ok(FdmPaths::standard(root))
}

/// Where a model's files come from: its own folder (which holds its
/// `Engines/` and `Systems/`) or, for a model built into gtt, its bundle;
/// for a package model the jsbsim package's aircraft, engines and systems
/// folders.
struct Sources {
    model: PathBuf,
    bundle: Option<&'static Bundle>,
    engine: Option<PathBuf>,
    systems: Option<PathBuf>,
}

impl Sources {
    fn of(vehicle: &Vehicle) -> Result<Self, BridgeError> {
        Ok(match &vehicle.adaptor.model.jsbsim_package {
            Some(name) => {
                let root = crate::runtime::runtime()?.stock_root_dir()?;
                Self {
                    model: root.join("aircraft").join(name),
                    bundle: None,
                    engine: Some(root.join("engine")),
                    systems: Some(root.join("systems")),
                }
            }
            None => Self {
                model: vehicle.dir.clone(),
                bundle: vehicle.bundle,
                engine: None,
                systems: None,
            },
        })
    }
}

/// Adds every file of a model built into gtt to `tree` under `to`, each
/// checked as [`copy_into`] checks a folder's (`label` names the model in
/// errors).
fn copy_bundle(tree: &mut Tree, b: &Bundle, label: &Path, to: &Path) -> Result<(), BridgeError> {
    tree.dir(to);
    for (rel, bytes) in b.files {
        crate::model_io::refuse_unsafe(bytes, &label.join(rel))?;
        tree.file(to.join(rel), bytes.to_vec());
    }
    Ok(())
}

/// Adds every file under `from` (recursively) to `tree` under `to`. A
/// symbolic link is refused: its target could be any file of the user's,
/// and the entry must hold what the folder holds.
fn copy_into(tree: &mut Tree, from: &Path, to: &Path) -> Result<(), BridgeError> {
    let fail = |file: &Path, problem: String| BridgeError::Compose {
        file: file.to_owned(),
        problem,
    };
    tree.dir(to);
    let entries = std::fs::read_dir(from).map_err(|e| fail(from, e.to_string()))?;
    for e in entries {
        let e = e.map_err(|e| fail(from, e.to_string()))?;
        let path = e.path();
        let kind = e.file_type().map_err(|e| fail(&path, e.to_string()))?;
        let dest = to.join(e.file_name());
        if kind.is_dir() {
            copy_into(tree, &path, &dest)?;
        } else if kind.is_file() {
            let bytes =
                crate::cache::read_no_follow(&path).map_err(|e| fail(&path, e.to_string()))?;
            crate::model_io::refuse_unsafe(&bytes, &path)?;
            tree.file(dest, bytes);
        } else {
            return Err(fail(
                &path,
                "is a symbolic link or a special file: gtt copies a model's folder into its \
                 private cache and does not follow links; put the file itself there"
                    .into(),
            ));
        }
    }
    Ok(())
}

/// The adaptor's attached systems: (file name, text), each read without
/// following a link (the adaptor's loading refuses one already, with the
/// entry located; this closes the window after it).
fn read_attached(vehicle: &Vehicle) -> Result<Vec<(String, String)>, BridgeError> {
    vehicle
        .adaptor
        .model
        .attach
        .iter()
        .map(|a| {
            let file = vehicle.dir.join(a);
            match vehicle.bundle {
                Some(b) => b.file(a).map(<[u8]>::to_vec).ok_or_else(|| {
                    std::io::Error::new(std::io::ErrorKind::NotFound, "not built into gtt")
                }),
                None => crate::cache::read_no_follow(&file),
            }
            .and_then(|b| {
                String::from_utf8(b)
                    .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))
            })
            .map(|t| (a.clone(), t))
            .map_err(|e| BridgeError::Compose {
                file: vehicle.adaptor_path.clone(),
                problem: format!("model.attach: {}: {e}", file.display()),
            })
        })
        .collect()
}

/// The model's text without its file outputs and sockets
/// ([`crate::model_io`]), with a `<system file=…/>` line for each attached
/// system before its closing tag.
fn with_systems(
    xml: &str,
    xml_path: &Path,
    attached: &[(String, String)],
    vehicle: &Vehicle,
) -> Result<String, BridgeError> {
    let (text, end) = crate::model_io::without_io(xml, xml_path)?;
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
    Ok(format!("{}{lines}{}", &text[..end], &text[end..]))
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

/// Writes the adaptor's bank-reference shaping, if it has one, into the
/// model's shaper (`autopilot.bank_ref`): before the engagement, so that
/// the first command the autopilot takes is shaped as every later one.
fn write_bank_ref_shaping(fdm: &Fdm, a: &Adaptor) -> Result<(), BridgeError> {
    if let Some(b) = &a.autopilot.bank_ref {
        fdm.property(&b.rate_limit_property)?
            .set(b.rate_limit_dps.to_radians())?;
        fdm.property(&b.tau_property)?.set(b.tau_s)?;
    }
    Ok(())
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
    write_bank_ref_shaping(&fdm, a)?;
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
