//! A model's adaptor file, `aircraft/<model>/gtt.toml`: everything gtt must
//! know about an aircraft that is not in the JSBSim model itself — the
//! names of its autopilot's reference properties, the surfaces to log and
//! their travel and linear range, how to start it, and the onboard
//! computer's rate. No aircraft numbers live in Rust code: they live here,
//! beside the model, where a user edits them.
//!
//! ```toml
//! [autopilot]                # the reference properties (docs/design.md, "The autopilot contract")
//! bank_cmd = "ap/bank-cmd-rad"
//! airspeed_cmd = "ap/airspeed-cmd-mps"
//! altitude_cmd = "ap/altitude-cmd-m"
//! engage = "ap/engage"
//!
//! [surfaces]                 # logged, and judged by `gtt compare`
//! aileron = { property = "fcs/left-aileron-pos-rad", travel_deg = 20, linear_deg = 15 }
//! elevator = { property = "fcs/elevator-pos-rad", travel_deg = 26, linear_deg = 15 }
//! rudder = { property = "fcs/rudder-pos-rad", travel_deg = 20, linear_deg = 15 }
//! throttle = { property = "fcs/throttle-pos-norm" }
//!
//! [start]
//! trim = "longitudinal"
//! spin_up_throttle = 0.4
//!
//! [onboard]
//! rate_hz = 10
//! wind_estimate_tau_s = 5
//! ```
//!
//! Property names carry their unit in their suffix (`-rad`, `-deg`, `-ft`,
//! `-kts`, `-mps`, `-norm`); the bridge converts to SI.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::catalog::{Bundle, FindError, Found, Origin};
use crate::located::{End, Issues, LoadError, locate_issues, parse_located};

/// The file name of an adaptor, in the model's folder.
pub const FILE_NAME: &str = "gtt.toml";

/// A model's adaptor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Adaptor {
    /// The autopilot's reference properties.
    pub autopilot: AutopilotProperties,
    /// The surfaces and the throttle.
    pub surfaces: SurfaceSet,
    /// How gtt starts the model in flight.
    pub start: Start,
    /// The onboard computer (watchdog, lost-comm loiter, wind estimator).
    pub onboard: Onboard,
    /// The model's design figures `gtt aircraft check` judges it by; a
    /// model without them cannot be checked.
    #[serde(default)]
    pub validation: Option<Validation>,
    /// Where the JSBSim model is, and what gtt attaches to it.
    #[serde(default)]
    pub model: ModelSource,
}

/// Where an adaptor's JSBSim model comes from, and the system files gtt
/// attaches to it. By default the model is the one beside the adaptor
/// (`<folder>/<folder>.xml`) and nothing is attached.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSource {
    /// A model of the pinned jsbsim package's own aircraft folder, by name
    /// (`c172x`), flown without editing the package's files.
    #[serde(default)]
    pub jsbsim_package: Option<String>,
    /// System files beside the adaptor (JSBSim `<system>` XML) to attach
    /// to the model: gtt flies a composed copy of the model with a
    /// `<system file=…/>` line for each (an inner loop for a model whose
    /// own autopilot takes no bank reference). Each is a plain file name
    /// (no separator, so nothing outside the adaptor's folder) of a
    /// regular file, not a symbolic link.
    #[serde(default)]
    pub attach: Vec<String>,
}

/// A model's design figures, for its validation flights (`gtt aircraft
/// check`): what the flights are flown at, and the model-specific bounds.
/// The bounds every model shares (a bank step's rise and overshoot, an
/// orbit's altitude and airspeed, an airspeed step's settling) are the
/// check's own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Validation {
    /// The indicated airspeed the flights start at, m/s (its cruise).
    pub cruise_mps: f64,
    /// Height above the ground they are flown at, m.
    pub altitude_m: f64,
    /// The bank of the bank step and the orbit, deg.
    pub orbit_bank_deg: f64,
    /// The airspeed the airspeed step goes to, m/s.
    pub step_to_mps: f64,
    /// The design stall speed, m/s: measured within ±10 %.
    pub stall_mps: f64,
    /// The angle of attack the stall break must have reached, deg (its
    /// CLmax's, less the 10 Hz sampling's margin): a stall, not the
    /// autopilot running out of pitch.
    pub stall_alpha_deg: f64,
    /// The design maximum level speed, m/s: measured within ±10 %.
    pub max_level_mps: f64,
    /// The trim's angle of attack at cruise, deg, [min, max].
    #[serde(deserialize_with = "crate::located::exactly")]
    pub trim_alpha_deg: [f64; 2],
    /// The largest trim elevator at cruise, |deg|.
    pub trim_elevator_deg: f64,
    /// The trim throttle at cruise, [min, max] in [0, 1].
    #[serde(deserialize_with = "crate::located::exactly")]
    pub trim_throttle: [f64; 2],
}

/// The property names of the reference contract.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutopilotProperties {
    /// Bank reference.
    pub bank_cmd: String,
    /// Indicated airspeed reference.
    pub airspeed_cmd: String,
    /// Altitude reference above the origin's ground.
    pub altitude_cmd: String,
    /// 1: the autopilot flies the aircraft.
    pub engage: String,
    /// How the model's inner loop shapes each new bank command, where its
    /// FCS has a shaper: written into it at the start. None: the model's
    /// own values (or none) stand.
    #[serde(default)]
    pub bank_ref: Option<BankRefShaping>,
}

/// The shaping of each new bank command onboard, as a Piccolo-class
/// autopilot shapes the references it takes from the ground (a 1 Hz
/// command otherwise arrives as a step, and reaches the aileron at the
/// servo's rate): the parameters of the model's own shaper, each with the
/// FCS property gtt writes it into at the start (its unit from its
/// suffix, as every property here). The shaper itself is the model's
/// (antex_x02: `Systems/piccolo_autopilot.xml`, channel "Bank hold").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BankRefShaping {
    /// The reference's rate limit, deg/s, in (0, 180]: no fixed-wing
    /// airframe of this class rolls faster (antex_x02 rolls about
    /// 110 deg/s at full aileron), so a larger one shapes nothing.
    pub rate_limit_dps: f64,
    /// The property the rate limit is written into.
    pub rate_limit_property: String,
    /// The shaper's time constant, s, in [0, 2]: 0 passes the command
    /// through; beyond 2 s the reference lags as much as the heading's
    /// own ≈ 4 s response to bank that the guidance steers by.
    pub tau_s: f64,
    /// The property the time constant is written into.
    pub tau_property: String,
}

/// One control surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    /// Its position property.
    pub property: String,
    /// Travel limit |δ|, deg, in (0, 90].
    pub travel_deg: f64,
    /// Where its aerodynamic effect stops being linear, deg, in (0,
    /// travel]: a plain flap's is about 15°.
    pub linear_deg: f64,
    /// Its servo's slew-rate limit, deg/s, if the model has one: the
    /// surface figures count the time it slews at it (a servo at its rate
    /// limit most of the time is in a limit cycle, wearing its gears).
    #[serde(default)]
    pub rate_deg_s: Option<f64>,
}

/// The throttle.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrottleSpec {
    /// Its position property (0–1).
    pub property: String,
}

/// The surfaces gtt logs and compares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSet {
    /// Aileron (the left one, or the differential deflection).
    pub aileron: SurfaceSpec,
    /// Elevator.
    pub elevator: SurfaceSpec,
    /// Rudder.
    pub rudder: SurfaceSpec,
    /// Throttle.
    pub throttle: ThrottleSpec,
}

/// JSBSim trim modes gtt can start with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TrimKind {
    /// `simulation/do_simple_trim` 0.
    Longitudinal,
    /// `simulation/do_simple_trim` 1.
    Full,
}

/// How the model is started: spin the propeller up, trim, engage, bring
/// the wind in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// Trim mode.
    pub trim: TrimKind,
    /// Throttle the propeller is spun up to before the trim, in [0, 1]
    /// (near the level-flight throttle; the trim finds the exact one).
    pub spin_up_throttle: f64,
    /// How long the spin-up ramp lasts, s, in (0, 60]; default 2.
    #[serde(default = "defaults::spin_up_s")]
    pub spin_up_s: f64,
    /// How long the throttle is then held before the trim, s, in [0, 60];
    /// default 0.5.
    #[serde(default = "defaults::spin_up_hold_s")]
    pub spin_up_hold_s: f64,
    /// Over how long a starting wind is ramped in after the still-air
    /// trim, s, in (0, 600]; default 10.
    #[serde(default = "defaults::wind_ramp_s")]
    pub wind_ramp_s: f64,
    /// How long the autopilot then settles in the wind, s, in [0, 600];
    /// default 20.
    #[serde(default = "defaults::wind_settle_s")]
    pub wind_settle_s: f64,
}

/// The onboard computer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Onboard {
    /// Its loop rate, Hz, in (0, 1000]: the watchdog, the lost-comm loiter
    /// and the wind estimator run at it. It must divide the plant's step
    /// rate.
    pub rate_hz: f64,
    /// Time constant of the wind estimator's low-pass filter, s, in (0,
    /// 600]: ground velocity minus air velocity (heading and true
    /// airspeed), filtered.
    pub wind_estimate_tau_s: f64,
}

mod defaults {
    pub fn spin_up_s() -> f64 {
        2.0
    }
    pub fn spin_up_hold_s() -> f64 {
        0.5
    }
    pub fn wind_ramp_s() -> f64 {
        10.0
    }
    pub fn wind_settle_s() -> f64 {
        20.0
    }
}

impl Adaptor {
    /// Reads and validates `path`, every error located.
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
            file: path.to_owned(),
            source,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::parse(&text, path, |a| attach_problem(&dir.join(a)))
    }

    /// Validates the adaptor `text` (named `path` in errors), every error
    /// located; `attach_problem` says what is wrong with an attached file's
    /// name, if anything (beside the adaptor on disk, or in a bundle).
    pub fn parse(
        text: &str,
        path: &Path,
        attach_problem: impl Fn(&str) -> Option<String>,
    ) -> Result<Self, LoadError> {
        let adaptor: Adaptor = parse_located(text, path)?;
        let mut issues = adaptor.issues();
        for (i, a) in adaptor.model.attach.iter().enumerate() {
            if let Some(problem) = attach_problem(a) {
                issues.push((format!("model.attach[{i}]"), format!("{a:?}: {problem}")));
            }
        }
        if issues.is_empty() {
            Ok(adaptor)
        } else {
            Err(locate_issues(text, path, issues))
        }
    }

    fn issues(&self) -> Vec<(String, String)> {
        let mut v = Issues::default();
        self.reference_issues(&mut v);
        self.model_issues(&mut v);
        if let Some(c) = &self.validation {
            c.issues(&mut v);
        }
        let (s, o) = (&self.start, &self.onboard);
        type Range = (&'static str, f64, End, End, &'static str);
        let ranges: [Range; 7] = [
            (
                "start.spin_up_throttle",
                s.spin_up_throttle,
                End::Closed(0.0),
                End::Closed(1.0),
                "",
            ),
            (
                "start.spin_up_s",
                s.spin_up_s,
                End::Open(0.0),
                End::Closed(60.0),
                "s",
            ),
            (
                "start.spin_up_hold_s",
                s.spin_up_hold_s,
                End::Closed(0.0),
                End::Closed(60.0),
                "s",
            ),
            (
                "start.wind_ramp_s",
                s.wind_ramp_s,
                End::Open(0.0),
                End::Closed(600.0),
                "s",
            ),
            (
                "start.wind_settle_s",
                s.wind_settle_s,
                End::Closed(0.0),
                End::Closed(600.0),
                "s",
            ),
            (
                "onboard.rate_hz",
                o.rate_hz,
                End::Open(0.0),
                End::Closed(1000.0),
                "Hz",
            ),
            (
                "onboard.wind_estimate_tau_s",
                o.wind_estimate_tau_s,
                End::Open(0.0),
                End::Closed(600.0),
                "s",
            ),
        ];
        for (name, value, lo, hi, unit) in ranges {
            v.range(name, value, lo, hi, unit);
        }
        v.into_inner()
    }

    /// The reference properties, surfaces and throttle.
    fn reference_issues(&self, v: &mut Issues) {
        let a = &self.autopilot;
        let refs = [
            ("bank_cmd", &a.bank_cmd),
            ("airspeed_cmd", &a.airspeed_cmd),
            ("altitude_cmd", &a.altitude_cmd),
            ("engage", &a.engage),
        ];
        for (i, (name, p)) in refs.iter().enumerate() {
            v.property(format!("autopilot.{name}"), p);
            // Four references, four properties: one property for two would
            // have gtt write both references into it, the later winning.
            if let Some((first, _)) = refs[..i].iter().find(|(_, q)| q == p) {
                v.push(
                    format!("autopilot.{name}"),
                    format!(
                        "= {p:?} is also autopilot.{first}: each reference needs its own property"
                    ),
                );
            }
        }
        for (name, s) in self.surfaces.named() {
            let p = format!("surfaces.{name}");
            v.property(format!("{p}.property"), &s.property);
            v.range(
                format!("{p}.travel_deg"),
                s.travel_deg,
                End::Open(0.0),
                End::Closed(90.0),
                "deg",
            );
            v.range(
                format!("{p}.linear_deg"),
                s.linear_deg,
                End::Open(0.0),
                End::Closed(s.travel_deg.max(f64::MIN_POSITIVE)),
                "deg (at most the travel)",
            );
            if let Some(r) = s.rate_deg_s {
                v.range(
                    format!("{p}.rate_deg_s"),
                    r,
                    End::Open(0.0),
                    End::Closed(10_000.0),
                    "deg/s",
                );
            }
        }
        v.property(
            "surfaces.throttle.property",
            &self.surfaces.throttle.property,
        );
        if let Some(b) = &a.bank_ref {
            let p = "autopilot.bank_ref";
            v.range(
                format!("{p}.rate_limit_dps"),
                b.rate_limit_dps,
                End::Open(0.0),
                End::Closed(180.0),
                "deg/s",
            );
            v.range(
                format!("{p}.tau_s"),
                b.tau_s,
                End::Closed(0.0),
                End::Closed(2.0),
                "s",
            );
            v.property(format!("{p}.rate_limit_property"), &b.rate_limit_property);
            v.property(format!("{p}.tau_property"), &b.tau_property);
        }
    }

    /// `[model]`: a package model's name, the attached files' names.
    fn model_issues(&self, v: &mut Issues) {
        if let Some(p) = &self.model.jsbsim_package
            && (p.is_empty()
                || !p
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-'))
        {
            v.push(
                "model.jsbsim_package",
                format!("= {p:?}: a model name of the jsbsim package (letters, digits, '_', '-')"),
            );
        }
        for (i, a) in self.model.attach.iter().enumerate() {
            if a.is_empty() || a.contains('/') || a.contains('\\') || !a.ends_with(".xml") {
                v.push(
                    format!("model.attach[{i}]"),
                    format!("= {a:?}: a system file's name beside this adaptor (`my_loop.xml`)"),
                );
            }
        }
    }
}

/// What is wrong with an attached file at `path` (its name already a
/// plain file name: no separator, so never `..` nor absolute), if
/// anything: it must be a regular file itself, not a symbolic link, since
/// gtt copies it into its private cache and a link could name any file of
/// the user's (a private key, read and copied under another name).
fn attach_problem(path: &Path) -> Option<String> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => Some(format!(
            "{} is a symbolic link: an attached file must be the file itself, beside the \
             adaptor (gtt copies it and does not follow links)",
            path.display()
        )),
        Ok(m) if m.is_file() => None,
        Ok(_) => Some(format!("{} is not a regular file", path.display())),
        Err(_) => Some(format!(
            "no such file beside the adaptor ({})",
            path.display()
        )),
    }
}

impl Validation {
    /// Each design figure in its range, the trims' ranges well formed, and
    /// the cruise between the stall and the maximum speed.
    fn issues(&self, v: &mut Issues) {
        for (name, value, lo, hi, unit) in [
            ("cruise_mps", self.cruise_mps, 1.0, 300.0, "m/s"),
            ("altitude_m", self.altitude_m, 10.0, 10_000.0, "m"),
            ("orbit_bank_deg", self.orbit_bank_deg, 1.0, 60.0, "deg"),
            ("step_to_mps", self.step_to_mps, 1.0, 300.0, "m/s"),
            ("stall_mps", self.stall_mps, 1.0, 300.0, "m/s"),
            ("stall_alpha_deg", self.stall_alpha_deg, 1.0, 40.0, "deg"),
            ("max_level_mps", self.max_level_mps, 1.0, 300.0, "m/s"),
            (
                "trim_elevator_deg",
                self.trim_elevator_deg,
                0.0,
                90.0,
                "deg",
            ),
        ] {
            v.range(
                format!("validation.{name}"),
                value,
                End::Open(lo),
                End::Closed(hi),
                unit,
            );
        }
        for (name, [lo, hi], max) in [
            ("trim_alpha_deg", self.trim_alpha_deg, 40.0),
            ("trim_throttle", self.trim_throttle, 1.0),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi && -max <= lo && hi <= max) {
                v.push(
                    format!("validation.{name}"),
                    format!("= [{lo}, {hi}]: [min, max] with min ≤ max, within ±{max}"),
                );
            }
        }
        if self.stall_mps >= self.cruise_mps || self.cruise_mps >= self.max_level_mps {
            v.push(
                "validation.cruise_mps",
                format!(
                    "= {}: must lie between stall_mps ({}) and max_level_mps ({})",
                    self.cruise_mps, self.stall_mps, self.max_level_mps
                ),
            );
        }
    }
}

impl SurfaceSet {
    /// The three surfaces with their names, in report order.
    pub fn named(&self) -> [(&'static str, &SurfaceSpec); 3] {
        [
            ("aileron", &self.aileron),
            ("elevator", &self.elevator),
            ("rudder", &self.rudder),
        ]
    }
}

/// A model resolved: its JSBSim name, its folder and its adaptor.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// The model's name (its folder's and its XML file's stem).
    pub model: String,
    /// The folder holding `<model>.xml`, `gtt.toml`, `Engines/`,
    /// `Systems/` (for a bundled model, [`Bundle::label`]: no folder).
    pub dir: PathBuf,
    /// The adaptor file's path.
    pub adaptor_path: PathBuf,
    /// The adaptor.
    pub adaptor: Adaptor,
    /// Where the model was found.
    pub origin: Origin,
    /// The model's files, for one built into gtt (else they are in `dir`).
    pub bundle: Option<&'static Bundle>,
}

/// Why a model cannot be resolved: not found (or found where another user
/// could change it), or its adaptor is wrong.
#[derive(Debug, thiserror::Error)]
pub enum ResolveError {
    /// The name was not found, or a place on the way was refused.
    #[error(transparent)]
    Find(#[from] FindError),
    /// The adaptor could not be read or is invalid (its errors located).
    #[error(transparent)]
    Load(#[from] LoadError),
}

/// Whether `model` names a model folder by path (it has a path separator
/// or is `.`-relative) rather than by name ([`super::catalog`]).
pub fn is_model_path(model: &str) -> bool {
    model.contains('/') || model.contains(std::path::MAIN_SEPARATOR) || model.starts_with('.')
}

impl Vehicle {
    /// Resolves the model named `model` with no script: in
    /// `GTT_AIRCRAFT_PATH`, then among the models built into gtt.
    pub fn resolve(model: &str) -> Result<Self, ResolveError> {
        Self::found(super::catalog::find(model, None)?)
    }

    /// Resolves `model` as a script in folder `base` names it: a folder
    /// path (absolute, or relative to `base`) if it is one
    /// ([`is_model_path`]), else a name looked up beside the script, in
    /// `GTT_AIRCRAFT_PATH`, then among the models built into gtt
    /// ([`super::catalog`]).
    pub fn resolve_from(model: &str, base: &Path) -> Result<Self, ResolveError> {
        if is_model_path(model) {
            let dir = base.join(model);
            let dir = dir.canonicalize().unwrap_or(dir);
            let name = dir
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            Self::found(Found {
                name,
                origin: Origin::Path,
                dir,
                bundle: None,
            })
        } else {
            Self::found(super::catalog::find(model, Some(base))?)
        }
    }

    /// The model found (`…/<model>/<model>.xml` with its `gtt.toml`, or
    /// the package model its adaptor names).
    fn found(f: Found) -> Result<Self, ResolveError> {
        let adaptor_path = f.dir.join(FILE_NAME);
        let adaptor = match f.bundle {
            Some(b) => {
                let text = String::from_utf8_lossy(b.file(FILE_NAME).unwrap_or_default());
                Adaptor::parse(&text, &adaptor_path, |a| {
                    b.file(a)
                        .is_none()
                        .then(|| "no such file beside the adaptor built into gtt".to_owned())
                })?
            }
            None => Adaptor::load(&adaptor_path)?,
        };
        let model = adaptor.model.jsbsim_package.clone().unwrap_or(f.name);
        Ok(Self {
            model,
            dir: f.dir,
            adaptor_path,
            adaptor,
            origin: f.origin,
            bundle: f.bundle,
        })
    }

    /// The adaptor file's text (from the bundle for a model built into
    /// gtt), for locating an error in it.
    pub fn adaptor_text(&self) -> Option<String> {
        match self.bundle {
            Some(b) => b
                .file(FILE_NAME)
                .map(|t| String::from_utf8_lossy(t).into_owned()),
            None => std::fs::read_to_string(&self.adaptor_path).ok(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_adaptor_loads() {
        let v = Vehicle::resolve("antex_x02").unwrap();
        assert_eq!(v.adaptor.autopilot.bank_cmd, "ap/bank-cmd-rad");
        assert!(v.adaptor.surfaces.elevator.travel_deg > v.adaptor.surfaces.aileron.linear_deg);
        assert_eq!(v.origin, Origin::Bundled);
        assert!(v.bundle.unwrap().file("antex_x02.xml").is_some());
    }

    #[test]
    fn bad_adaptors_get_located_errors() {
        let dir = std::env::temp_dir().join(format!("gtt-adaptor-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let shipped = Vehicle::resolve("antex_x02")
            .unwrap()
            .adaptor_text()
            .unwrap();
        let p = dir.join(FILE_NAME);
        std::fs::write(&p, shipped.replace("rate_hz = 10", "rate_hz = -1")).unwrap();
        let e = Adaptor::load(&p).unwrap_err().to_string();
        assert!(
            e.contains("gtt.toml:") && e.contains("onboard.rate_hz") && e.contains("(0, 1000]"),
            "{e}"
        );
        std::fs::write(&p, shipped.replace("trim = ", "trimm = ")).unwrap();
        let e = Adaptor::load(&p).unwrap_err().to_string();
        assert!(e.contains("unknown field `trimm`"), "{e}");
        // Design figures that contradict each other, and an attached file
        // that is not there.
        std::fs::write(
            &p,
            shipped.replace("cruise_mps = 18.0", "cruise_mps = 30.0")
                + "\n[model]\nattach = [\"nowhere.xml\"]\n",
        )
        .unwrap();
        let e = Adaptor::load(&p).unwrap_err().to_string();
        assert!(
            e.contains("validation.cruise_mps")
                && e.contains("between stall_mps (12) and max_level_mps (27.8)"),
            "{e}"
        );
        assert!(
            e.contains("model.attach[0]") && e.contains("no such file beside the adaptor"),
            "{e}"
        );
        // A bank-reference shaping beyond the airframe's: each field named
        // with what is allowed.
        let shaping = shipped
            .replace("rate_limit_dps = 30.0", "rate_limit_dps = 400.0")
            .replace("tau_s = 0.15", "tau_s = -0.1");
        assert_ne!(shaping, shipped);
        std::fs::write(&p, shaping).unwrap();
        let e = Adaptor::load(&p).unwrap_err().to_string();
        assert!(
            e.contains("autopilot.bank_ref.rate_limit_dps") && e.contains("(0, 180] deg/s"),
            "{e}"
        );
        assert!(
            e.contains("autopilot.bank_ref.tau_s") && e.contains("[0, 2] s"),
            "{e}"
        );
        // One property for two references: refused at the second.
        let twice = shipped.replace(
            "altitude_cmd = \"ap/altitude-cmd-m\"",
            "altitude_cmd = \"ap/bank-cmd-rad\"",
        );
        assert_ne!(twice, shipped);
        std::fs::write(&p, twice).unwrap();
        let e = Adaptor::load(&p).unwrap_err().to_string();
        assert!(
            e.contains("autopilot.altitude_cmd") && e.contains("is also autopilot.bank_cmd"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
