//! Whether the aircraft can fly what a script asks of it, checked before
//! the flight; and the regimes a flyable script puts the law in.
//!
//! Two settings cannot fly, and a script that has them is refused with the
//! arithmetic (unless it sets `allow_infeasible = true`, to fly one on
//! purpose; the summary then lists what was infeasible):
//!
//! - **a circle tighter than the tightest turn** (the law's, or the
//!   lost-comm loiter's, flown at the same bank limit): in still air a
//!   level turn at true airspeed V and bank φ has radius V²/(g·tan φ), so
//!   the bank limit φ_max allows nothing tighter than V²/(g·tan φ_max)
//!   (71 m at 18 m/s and 25°);
//! - **an airspeed outside the model's flyable range**: below the stall
//!   speed at the bank limit (the level stall speed V_s of the adaptor's
//!   `[validation]`, times 1/√cos φ_max: a level turn's load factor is
//!   1/cos φ) or above its maximum level speed.
//!
//! Other regimes are hard by design, and the law has guards for them (a
//! target nearly as fast as the UAV, a wind that makes the downwind side of
//! the circle need more bank than the limit): they fly, and the summary's
//! `regime` says which the script is in, with the figures.

use serde::{Deserialize, Serialize};

use super::Scenario;
use crate::world::atmosphere::{G0, tas_from_cas};

/// A target at least this fraction of the true airspeed is reported: near
/// 1 the UAV cannot keep up with it on the circle's far side.
pub const FAST_TARGET_FRACTION: f64 = 0.8;

/// The arithmetic behind a script's feasibility and regime.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// The commanded calibrated airspeed, m/s.
    pub airspeed_mps: f64,
    /// The true airspeed it gives at the commanded altitude (ISA), m/s.
    pub true_airspeed_mps: f64,
    /// The bank limit, rad.
    pub bank_limit_rad: f64,
    /// The tightest still-air turn at that airspeed and bank, m.
    pub tightest_radius_m: f64,
    /// The fastest the target moves over the flight, m/s.
    pub target_speed_max_mps: f64,
    /// The strongest horizontal wind (steady plus gusts), m/s.
    pub wind_max_mps: f64,
}

impl Envelope {
    /// The envelope of `s`; `None` when its target's motion cannot be
    /// built (a track file that does not read: the flight reports that).
    pub fn of(s: &Scenario) -> Option<Self> {
        let tas = true_airspeed_mps(s);
        let bank = s.guidance.bank_limit_deg.to_radians();
        Some(Self {
            airspeed_mps: s.aircraft.airspeed_mps,
            true_airspeed_mps: tas,
            bank_limit_rad: bank,
            tightest_radius_m: turn_radius_m(tas, bank),
            target_speed_max_mps: target_speed_max_mps(s)?,
            wind_max_mps: wind_max_mps(s),
        })
    }

    /// The bank a level turn of radius `radius_m` at speed `speed_mps`
    /// needs, deg.
    fn bank_for_deg(speed_mps: f64, radius_m: f64) -> f64 {
        (speed_mps * speed_mps / (G0 * radius_m))
            .atan()
            .to_degrees()
    }
}

/// The altitude `s` flies at above mean sea level, m.
fn altitude_msl_m(s: &Scenario) -> f64 {
    s.origin.ground_elevation_m + s.aircraft.altitude_m
}

/// The true airspeed the commanded airspeed of `s` gives at its altitude
/// (ISA), m/s: what every plant flies.
fn true_airspeed_mps(s: &Scenario) -> f64 {
    tas_from_cas(s.aircraft.airspeed_mps, altitude_msl_m(s))
}

/// The radius of a level turn at speed `v_mps` and bank `bank_rad`, m.
pub fn turn_radius_m(v_mps: f64, bank_rad: f64) -> f64 {
    v_mps * v_mps / (G0 * bank_rad.tan())
}

/// What a script asks that its aircraft cannot fly, as (field path,
/// message with the arithmetic); empty when it can.
pub fn infeasible(s: &Scenario) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let a = &s.aircraft;
    let tas = true_airspeed_mps(s);
    let phi = s.guidance.bank_limit_deg;
    let tightest = turn_radius_m(tas, phi.to_radians());
    let circles = [
        ("guidance.radius_m", s.guidance.radius_m),
        ("link.lost_comm.radius_m", s.link.lost_comm.radius_m),
    ];
    for (field, r) in circles {
        if r < tightest {
            out.push((
                field.to_owned(),
                format!(
                    "= {r}: tighter than the tightest turn the bank limit allows: V²/(g·tan φ_max) \
                     = {tas:.1}²/({G0}·tan {phi}°) = {tightest:.1} m at the commanded {} m/s \
                     ({tas:.1} m/s true at {} m); give radius_m ≥ {:.0}, a larger \
                     guidance.bank_limit_deg or a lower airspeed, or set allow_infeasible = true \
                     to fly it anyway",
                    a.airspeed_mps,
                    altitude_msl_m(s),
                    tightest.ceil()
                ),
            ));
        }
    }
    let Some(v) = s
        .vehicle
        .as_ref()
        .and_then(|v| v.adaptor.validation.as_ref())
    else {
        return out;
    };
    let stall = v.stall_mps / phi.to_radians().cos().sqrt();
    let model = &s.aircraft.model;
    if a.airspeed_mps < stall {
        out.push((
            "aircraft.airspeed_mps".to_owned(),
            format!(
                "= {}: below the stall speed at the bank limit: V_s/√cos φ_max = {}/√cos {phi}° = \
                 {stall:.1} m/s ({model}'s level stall speed V_s from its gtt.toml [validation]); \
                 give airspeed_mps ≥ {:.1} or a smaller bank_limit_deg, or set \
                 allow_infeasible = true to fly it anyway",
                a.airspeed_mps, v.stall_mps, stall
            ),
        ));
    }
    if a.airspeed_mps > v.max_level_mps {
        out.push((
            "aircraft.airspeed_mps".to_owned(),
            format!(
                "= {}: above {model}'s maximum level speed, {} m/s (its gtt.toml [validation] \
                 max_level_mps; the airspeed is calibrated, in m/s: {} km/h would be {:.1} m/s); \
                 give airspeed_mps in [{stall:.1}, {}], or set allow_infeasible = true to fly it \
                 anyway",
                a.airspeed_mps,
                v.max_level_mps,
                a.airspeed_mps,
                a.airspeed_mps / 3.6,
                v.max_level_mps
            ),
        ));
    }
    out
}

/// The regime a script flies in: what was infeasible (flown with
/// `allow_infeasible`) and the hard regimes the law meets by design.
/// Written in the summary when either list has an entry.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Regime {
    /// What the aircraft cannot fly, flown anyway (`allow_infeasible =
    /// true`): the messages that would have refused the script.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub infeasible: Vec<String>,
    /// The hard regimes of this flight, with their figures.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

impl Regime {
    /// The regime of `s`.
    pub fn of(s: &Scenario) -> Self {
        let infeasible = if s.allow_infeasible {
            infeasible(s)
                .into_iter()
                .map(|(field, msg)| format!("{field} {msg}"))
                .collect()
        } else {
            Vec::new()
        };
        Self {
            infeasible,
            notes: Envelope::of(s).map_or_else(Vec::new, |e| notes(s, &e)),
        }
    }

    /// Nothing to report.
    pub fn is_empty(&self) -> bool {
        self.infeasible.is_empty() && self.notes.is_empty()
    }
}

/// The hard regimes `s` flies in.
fn notes(s: &Scenario, e: &Envelope) -> Vec<String> {
    let mut out = Vec::new();
    let tas = e.true_airspeed_mps;
    let vt = e.target_speed_max_mps;
    if vt >= FAST_TARGET_FRACTION * tas {
        out.push(format!(
            "fast target: it reaches {vt:.1} m/s, {:.2} of the true airspeed {tas:.1} m/s \
             (reported from {FAST_TARGET_FRACTION}); {}",
            vt / tas,
            if vt >= tas {
                "faster than the UAV, which cannot keep up on the circle's far side (the law's \
                 target-outruns guard)"
            } else {
                "on the circle's far side the UAV gains on it slowly"
            }
        ));
    }
    let downwind = tas + e.wind_max_mps;
    let r = s.guidance.radius_m;
    let need = Envelope::bank_for_deg(downwind, r);
    if e.wind_max_mps > 0.0 && need > s.guidance.bank_limit_deg {
        out.push(format!(
            "strong wind: downwind the ground speed reaches {tas:.1} + {:.1} = {downwind:.1} m/s, \
             and a {r} m circle there needs about atan(V²/(g·r)) = {need:.1}° of bank, past the \
             {}° limit: the bank saturates on that side by design",
            e.wind_max_mps, s.guidance.bank_limit_deg
        ));
    }
    out
}

/// The fastest the target moves over the flight, sampled at 10 Hz.
fn target_speed_max_mps(s: &Scenario) -> Option<f64> {
    let mut motion = crate::world::target::build(&s.target).ok()?;
    let dt = 0.1;
    let steps = (s.duration_s / dt).ceil() as u64;
    let mut max = motion.state().speed_mps.abs();
    for _ in 0..steps {
        motion.advance(dt);
        max = max.max(motion.state().speed_mps.abs());
    }
    Some(max)
}

/// The strongest horizontal wind of the flight: the steady wind plus the
/// gusts blowing at each of the wind's change times.
fn wind_max_mps(s: &Scenario) -> f64 {
    let field = crate::world::wind::WindField::new(&s.wind);
    std::iter::once(0.0)
        .chain(field.change_times())
        .filter(|t| *t <= s.duration_s)
        .map(|t| {
            let w = field.at(t);
            w[0].hypot(w[1])
        })
        .fold(0.0, f64::max)
}
