//! A model's validation flights (`gtt aircraft check MODEL`): what a user
//! flies before trusting an airframe and its inner loop with gtt. Any model
//! with an adaptor and its `[validation]` design figures
//! ([`gtt_sim::aircraft::adaptor::Validation`]) is flown, through the same start as
//! `gtt fly`, calm, in a 3 m/s wind (from 200°, brought in after the trim)
//! and in light Milspec turbulence (MIL-F-8785C below 1000 ft: 15 kt at
//! 20 ft, index 3, seed 11; a design altitude above 1000 ft is refused,
//! [`TURBULENCE_CEILING_M`]), and judged:
//!
//! - **Trim** at the cruise airspeed: α, elevator and throttle within the
//!   model's design ranges.
//! - **Stall**: the autopilot slows down at 0.25 m/s² holding altitude
//!   until it cannot; as in flight test (FAR 23.49's slow deceleration) the
//!   stall speed is the minimum airspeed before the stall break, taken as
//!   the aircraft sinking 5 m below its reference. Within ±10 % of the
//!   design stall speed, and α at the break at least the design's (an
//!   aerodynamic stall, not the autopilot running out of pitch).
//! - **Maximum level speed**: full throttle (an unreachable airspeed
//!   reference) with altitude hold for 150 s, the mean of the last 20 s;
//!   within ±10 % of the design value.
//! - **Bank step** 0 → the orbit bank at cruise: 10–90 % rise < 2.5 s,
//!   overshoot < 15 %, and over the 30 s after it |Δh| < 10 m,
//!   |Δv| < 1.5 m/s, |β| < 5°.
//! - **Orbit** at that bank held 120 s (after 20 s to settle): altitude
//!   within ±5 m, airspeed within ±1 m/s (in turbulence on the 2 s centred
//!   average, since the gust is itself airspeed; the raw airspeed then
//!   within 1 + 3σ_u), the mean bank within 1°, and every surface within
//!   two thirds of its linear range (the aerodynamics of a JSBSim model are
//!   usually linear in the surfaces; "well inside" is two thirds).
//! - **Airspeed step** cruise → `step_to_mps`: within ±0.5 m/s of it (a
//!   small UAV's pitot resolution) to 30 s from at most 10 s after the
//!   time the airframe's own full thrust takes to get there (measured in a
//!   full-throttle flight from the same state: the hold cannot beat its
//!   engine); an altitude loss under 10 m. In turbulence the same gusts are flown
//!   twice, with and without the step, and the response is their
//!   difference (the gusts move the airspeed as much as the settling).

use gtt_sim::aircraft::adaptor::{Validation, Vehicle};
use serde::Serialize;

use crate::BridgeError;
use crate::aircraft::{StartOptions, Started, start};
use crate::fdm::{InitialConditions, Property};
use crate::wind::{Turbulence, WindControl};

/// A condition the flights are flown in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Condition {
    /// Still air.
    Calm,
    /// 3 m/s from 200° (the paper flight's wind).
    Wind,
    /// MIL-F-8785C light turbulence below 1000 ft: 15 kt at 20 ft, index 3.
    LightTurbulence,
}

impl Condition {
    /// Every condition, in report order.
    pub const ALL: [Condition; 3] = [Condition::Calm, Condition::Wind, Condition::LightTurbulence];

    /// Name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Calm => "calm",
            Condition::Wind => "wind",
            Condition::LightTurbulence => "light turbulence",
        }
    }
}

/// The highest the flights are flown, m above the ground: 1000 ft. The
/// light turbulence is MIL-F-8785C's low-altitude model, and the bound on
/// the raw airspeed in it, 1 + 3σ_u, takes σ_u from that model; above
/// 1000 ft JSBSim blends into the medium-altitude model, whose gusts at
/// 500 m measured 1.42–1.63 m/s RMS against the 0.77 m/s the bound
/// assumes, so a model flown there would be judged against a turbulence
/// it is not flown in.
pub const TURBULENCE_CEILING_M: f64 = 304.8;

/// The wind at 20 ft of light turbulence, m/s (15 kt).
const LIGHT_W20_MPS: f64 = 15.0 * 1852.0 / 3600.0;

/// MIL-F-8785C's longitudinal gust intensity of light turbulence at
/// `h_m` (below 1000 ft): σ_w = 0.1 W₂₀, σ_u = σ_w / (0.177 + 0.000823 h)^0.4
/// with h in ft (0.88 m/s at 200 m).
pub fn sigma_u_light_mps(h_m: f64) -> f64 {
    let h_ft = (h_m / 0.3048).clamp(10.0, 1000.0);
    0.1 * LIGHT_W20_MPS / (0.177 + 0.000_823 * h_ft).powf(0.4)
}

/// One check of one flight in one condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// What is measured, with its unit (the report's row).
    pub metric: String,
    /// The bound, as the report prints it.
    pub bound: String,
    /// The condition.
    pub condition: Condition,
    /// The measured value (`None` where the flight never got there: a
    /// stall that never came).
    pub value: Option<f64>,
    /// Whether the bound is met.
    pub pass: bool,
    /// The bound's value in this condition, where it is measured per
    /// condition (the airspeed step's full-thrust time).
    pub limit: Option<f64>,
}

impl Check {
    /// The cell of the table: the value, its own bound where it has one,
    /// and a failure marked.
    pub fn cell(&self, failed: &str) -> String {
        let mut v = self.value.map_or("never".into(), |v| format!("{v:.2}"));
        if let Some(l) = self.limit {
            v.push_str(&format!(" (≤ {l:.1})"));
        }
        if self.pass {
            v
        } else {
            failed.replace("{}", &v)
        }
    }
}

/// The outcome of a model's validation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The model.
    pub model: String,
    /// Every check, in flight order then condition order.
    pub checks: Vec<Check>,
}

impl Report {
    /// The checks not met.
    pub fn failed(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| !c.pass)
    }

    /// The rows of the table: each metric with its bound, in order.
    pub fn rows(&self) -> Vec<(&str, &str)> {
        let mut rows: Vec<(&str, &str)> = Vec::new();
        for c in &self.checks {
            let row = (c.metric.as_str(), c.bound.as_str());
            if !rows.contains(&row) {
                rows.push(row);
            }
        }
        rows
    }

    /// The check of `metric` in `condition`.
    pub fn get(&self, metric: &str, condition: Condition) -> Option<&Check> {
        self.checks
            .iter()
            .find(|c| c.metric == metric && c.condition == condition)
    }

    /// The table as Markdown: a row per metric, a column per condition,
    /// a failed cell in bold with "(FAILED)".
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "| check | bound | {} |\n|---|---|{}\n",
            Condition::ALL.map(Condition::name).join(" | "),
            "---|".repeat(Condition::ALL.len())
        );
        for (metric, bound) in self.rows() {
            let cells: Vec<String> = Condition::ALL
                .iter()
                .map(|c| match self.get(metric, *c) {
                    None => "–".into(),
                    Some(ch) => ch.cell("**{} (FAILED)**"),
                })
                .collect();
            // A metric's |x| is text, not a cell boundary.
            let metric = metric.replace('|', "\\|");
            out.push_str(&format!("| {metric} | {bound} | {} |\n", cells.join(" | ")));
        }
        out
    }
}

/// Why a model could not be validated.
#[derive(Debug, thiserror::Error)]
pub enum ValidationError {
    /// The adaptor has no design figures.
    #[error(
        "{}: no [validation] section: give the model's cruise_mps, altitude_m, orbit_bank_deg, \
         step_to_mps, stall_mps, stall_alpha_deg, max_level_mps, trim_alpha_deg, \
         trim_elevator_deg and trim_throttle (see aircraft/antex_x02/gtt.toml)",
        file.display()
    )]
    NoDesign {
        /// The adaptor file.
        file: std::path::PathBuf,
    },
    /// The design altitude is above the light turbulence's model.
    #[error(
        "{}: validation.altitude_m = {altitude_m} m: at most {TURBULENCE_CEILING_M} m \
         (1000 ft), the ceiling of the check's light turbulence (MIL-F-8785C's \
         low-altitude model, which its airspeed bound assumes)",
        file.display()
    )]
    AboveTurbulenceCeiling {
        /// The adaptor file.
        file: std::path::PathBuf,
        /// The altitude it asks for, m.
        altitude_m: f64,
    },
    /// A flight could not be started or flown.
    #[error("{flight} ({condition}): {source}")]
    Flight {
        /// Which flight.
        flight: &'static str,
        /// In which condition.
        condition: &'static str,
        /// Why.
        source: Box<BridgeError>,
    },
}

#[derive(Debug, Clone, Copy)]
struct Sample {
    t: f64,
    h: f64,
    v: f64,
    phi: f64,
    beta: f64,
    alpha: f64,
    surfaces: [f64; 3],
}

/// A started flight with the properties the checks read.
struct Flight {
    s: Started,
    h: Property,
    v: Property,
    phi: Property,
    beta: Property,
    alpha: Property,
    surfaces: [Property; 3],
    throttle: Property,
    dt: f64,
}

impl Flight {
    fn start(vehicle: &Vehicle, d: &Validation, c: Condition) -> Result<Self, BridgeError> {
        let wind = match c {
            Condition::Wind => {
                let from = 200f64.to_radians();
                [-3.0 * from.cos(), -3.0 * from.sin(), 0.0]
            }
            _ => [0.0; 3],
        };
        let s = start(
            vehicle,
            &StartOptions {
                ic: InitialConditions {
                    latitude_rad: 38.83f64.to_radians(),
                    longitude_rad: -9.34f64.to_radians(),
                    terrain_elevation_m: 0.0,
                    altitude_msl_m: d.altitude_m,
                    calibrated_airspeed_mps: d.cruise_mps,
                    heading_rad: 0.0,
                },
                wind_ned_mps: wind,
            },
        )?;
        if c == Condition::LightTurbulence {
            WindControl::new(&s.fdm)?.set_turbulence(Some(Turbulence {
                severity: 3,
                wind_at_20ft_mps: LIGHT_W20_MPS,
                seed: 11,
            }))?;
        }
        let sf = &vehicle.adaptor.surfaces;
        let p = |n: &str| s.fdm.property(n);
        Ok(Self {
            h: p("position/h-agl-ft")?,
            v: p("velocities/vc-kts")?,
            phi: p("attitude/phi-rad")?,
            beta: p("aero/beta-rad")?,
            alpha: p("aero/alpha-rad")?,
            surfaces: [
                p(&sf.aileron.property)?,
                p(&sf.elevator.property)?,
                p(&sf.rudder.property)?,
            ],
            throttle: p(&sf.throttle.property)?,
            dt: s.fdm.dt()?,
            s,
        })
    }

    /// Flies `seconds`, sampling at 10 Hz; `each` runs before every
    /// sample with the time since the call.
    fn record(
        &self,
        seconds: f64,
        mut each: impl FnMut(&Self, f64) -> Result<(), BridgeError>,
    ) -> Result<Vec<Sample>, BridgeError> {
        let t0 = self.s.fdm.sim_time();
        let per = (0.1 / self.dt).round().max(1.0) as u32;
        let mut out = Vec::new();
        for _ in 0..(seconds * 10.0) as usize {
            let t = self.s.fdm.sim_time() - t0;
            each(self, t)?;
            self.s.fdm.step(per)?;
            out.push(Sample {
                t: t + 0.1,
                h: self.h.get()?,
                v: self.v.get()?,
                phi: self.phi.get()?,
                beta: self.beta.get()?,
                alpha: self.alpha.get()?,
                surfaces: [
                    self.surfaces[0].get()?,
                    self.surfaces[1].get()?,
                    self.surfaces[2].get()?,
                ],
            });
        }
        Ok(out)
    }

    fn quiet(&self, seconds: f64) -> Result<Vec<Sample>, BridgeError> {
        self.record(seconds, |_, _| Ok(()))
    }
}

fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, |m, x| m.max(x.abs()))
}

/// The airspeed a hold is judged on: the raw one, or in turbulence its
/// 2 s centred moving average (the band the throttle loop can act in).
fn airspeed_held(c: Condition, s: &[Sample]) -> Vec<f64> {
    if c != Condition::LightTurbulence {
        return s.iter().map(|x| x.v).collect();
    }
    let half = 10;
    (0..s.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(s.len()));
            s[a..b].iter().map(|x| x.v).sum::<f64>() / (b - a) as f64
        })
        .collect()
}

/// Collects checks for one condition.
struct Checks<'a> {
    out: &'a mut Vec<Check>,
    condition: Condition,
}

impl Checks<'_> {
    fn push(&mut self, metric: &str, bound: String, value: Option<f64>, pass: bool) {
        self.out.push(Check {
            metric: metric.to_owned(),
            bound,
            condition: self.condition,
            value,
            pass: pass && value.is_some_and(f64::is_finite),
            limit: None,
        });
    }

    fn within(&mut self, metric: &str, value: f64, lo: f64, hi: f64) {
        self.push(
            metric,
            format!("{}–{}", num(lo), num(hi)),
            Some(value),
            (lo..=hi).contains(&value),
        );
    }

    fn below(&mut self, metric: &str, value: f64, max: f64, strict: bool) {
        let pass = if strict { value < max } else { value <= max };
        let op = if strict { "<" } else { "≤" };
        self.push(metric, format!("{op} {}", num(max)), Some(value), pass);
    }
}

/// A bound's number as the table prints it: at most two decimals, no
/// trailing zeros.
fn num(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// Flies `vehicle`'s validation flights and judges them.
pub fn check(vehicle: &Vehicle) -> Result<Report, ValidationError> {
    let d = vehicle
        .adaptor
        .validation
        .as_ref()
        .ok_or_else(|| ValidationError::NoDesign {
            file: vehicle.adaptor_path.clone(),
        })?;
    if d.altitude_m > TURBULENCE_CEILING_M {
        return Err(ValidationError::AboveTurbulenceCeiling {
            file: vehicle.adaptor_path.clone(),
            altitude_m: d.altitude_m,
        });
    }
    let mut checks = Vec::new();
    let flights: [(&'static str, FlightFn); 5] = [
        ("trim", trim),
        ("stall and maximum speed", speeds),
        ("bank step", bank_step),
        ("orbit", orbit),
        ("airspeed step", airspeed_step),
    ];
    for (flight, fly) in flights {
        for condition in Condition::ALL {
            let mut c = Checks {
                out: &mut checks,
                condition,
            };
            fly(vehicle, d, &mut c).map_err(|source| ValidationError::Flight {
                flight,
                condition: condition.name(),
                source: Box::new(source),
            })?;
        }
    }
    Ok(Report {
        model: vehicle.model.clone(),
        checks,
    })
}

type FlightFn = fn(&Vehicle, &Validation, &mut Checks<'_>) -> Result<(), BridgeError>;

fn trim(v: &Vehicle, d: &Validation, c: &mut Checks<'_>) -> Result<(), BridgeError> {
    let f = Flight::start(v, d, c.condition)?;
    let [alo, ahi] = d.trim_alpha_deg;
    c.within("trim: α (deg)", f.alpha.get()?.to_degrees(), alo, ahi);
    c.below(
        "trim: |elevator| (deg)",
        f.surfaces[1].get()?.to_degrees().abs(),
        d.trim_elevator_deg,
        true,
    );
    let [tlo, thi] = d.trim_throttle;
    c.within("trim: throttle (0–1)", f.throttle.get()?, tlo, thi);
    Ok(())
}

fn speeds(v: &Vehicle, d: &Validation, c: &mut Checks<'_>) -> Result<(), BridgeError> {
    let f = Flight::start(v, d, c.condition)?;
    let h_ref = f.h.get()?;
    let floor = 0.6 * d.stall_mps;
    let samples = f.record(60.0 * d.cruise_mps / 18.0, |f, t| {
        f.s.autopilot
            .airspeed_cmd
            .set((d.cruise_mps - 0.25 * t).max(floor))
    })?;
    let brk = samples.iter().position(|s| s.h < h_ref - 5.0);
    let stall = brk.map(|i| {
        samples[..=i]
            .iter()
            .map(|s| s.v)
            .fold(f64::INFINITY, f64::min)
    });
    let (lo, hi) = (0.9 * d.stall_mps, 1.1 * d.stall_mps);
    match stall {
        Some(s) => c.within("stall speed (m/s)", s, lo, hi),
        None => c.push(
            "stall speed (m/s)",
            format!("{}–{}", num(lo), num(hi)),
            None,
            false,
        ),
    }
    let alpha = brk.map(|i| {
        samples[..=i]
            .iter()
            .map(|s| s.alpha)
            .fold(f64::NEG_INFINITY, f64::max)
            .to_degrees()
    });
    c.push(
        "α at the stall break (deg)",
        format!("≥ {}", d.stall_alpha_deg),
        alpha,
        alpha.is_some_and(|a| a >= d.stall_alpha_deg),
    );
    let f = Flight::start(v, d, c.condition)?;
    f.s.autopilot.airspeed_cmd.set(3.0 * d.max_level_mps)?;
    let s = f.quiet(150.0)?;
    let tail: Vec<&Sample> = s.iter().filter(|x| x.t > 130.0).collect();
    let v_max = tail.iter().map(|x| x.v).sum::<f64>() / tail.len().max(1) as f64;
    c.within(
        "maximum level speed (m/s)",
        v_max,
        0.9 * d.max_level_mps,
        1.1 * d.max_level_mps,
    );
    Ok(())
}

fn bank_step(v: &Vehicle, d: &Validation, c: &mut Checks<'_>) -> Result<(), BridgeError> {
    let f = Flight::start(v, d, c.condition)?;
    f.quiet(5.0)?;
    let (h0, v0) = (f.h.get()?, f.v.get()?);
    let target = d.orbit_bank_deg.to_radians();
    f.s.autopilot.bank_cmd.set(target)?;
    let s = f.quiet(30.0)?;
    let t10 = s.iter().find(|x| x.phi >= 0.1 * target).map(|x| x.t);
    let t90 = s.iter().find(|x| x.phi >= 0.9 * target).map(|x| x.t);
    let rise = match (t10, t90) {
        (Some(a), Some(b)) => b - a,
        _ => f64::INFINITY,
    };
    let peak = s.iter().map(|x| x.phi).fold(f64::NEG_INFINITY, f64::max);
    c.below("bank step: 10–90 % rise (s)", rise, 2.5, true);
    c.below(
        "bank step: overshoot (%)",
        100.0 * (peak - target) / target,
        15.0,
        true,
    );
    c.below(
        "bank step: |Δh| (m)",
        max_abs(s.iter().map(|x| x.h - h0)),
        10.0,
        true,
    );
    c.below(
        "bank step: |Δv| (m/s)",
        max_abs(s.iter().map(|x| x.v - v0)),
        1.5,
        true,
    );
    c.below(
        "bank step: |β| (deg)",
        max_abs(s.iter().map(|x| x.beta)).to_degrees(),
        5.0,
        true,
    );
    Ok(())
}

fn orbit(v: &Vehicle, d: &Validation, c: &mut Checks<'_>) -> Result<(), BridgeError> {
    let f = Flight::start(v, d, c.condition)?;
    let (h_ref, v_ref) = (f.h.get()?, f.v.get()?);
    let bank = d.orbit_bank_deg;
    f.s.autopilot.bank_cmd.set(bank.to_radians())?;
    f.quiet(20.0)?;
    let s = f.quiet(120.0)?;
    c.below(
        "orbit: |Δh| (m)",
        max_abs(s.iter().map(|x| x.h - h_ref)),
        5.0,
        false,
    );
    c.below(
        "orbit: |Δv| (m/s; 2 s mean in turbulence)",
        max_abs(
            airspeed_held(c.condition, &s)
                .into_iter()
                .map(|v| v - v_ref),
        ),
        1.0,
        false,
    );
    if c.condition == Condition::LightTurbulence {
        let bound = 1.0 + 3.0 * sigma_u_light_mps(d.altitude_m);
        c.below(
            "orbit: raw |Δv| in turbulence (m/s; 1 + 3σ_u)",
            max_abs(s.iter().map(|x| x.v - v_ref)),
            bound,
            false,
        );
    }
    let mean = s.iter().map(|x| x.phi).sum::<f64>() / s.len().max(1) as f64;
    c.within(
        "orbit: mean bank (deg)",
        mean.to_degrees(),
        bank - 1.0,
        bank + 1.0,
    );
    for (k, (name, spec)) in v.adaptor.surfaces.named().into_iter().enumerate() {
        c.below(
            &format!("orbit: max |{name}| (deg; ⅔ of its linear range)"),
            max_abs(s.iter().map(|x| x.surfaces[k])).to_degrees(),
            2.0 / 3.0 * spec.linear_deg,
            false,
        );
    }
    Ok(())
}

fn airspeed_step(v: &Vehicle, d: &Validation, c: &mut Checks<'_>) -> Result<(), BridgeError> {
    let to = d.step_to_mps;
    let f = Flight::start(v, d, c.condition)?;
    f.quiet(5.0)?;
    let h0 = f.h.get()?;
    f.s.autopilot.airspeed_cmd.set(to)?;
    let s = f.quiet(30.0)?;
    let response: Vec<f64> = if c.condition == Condition::LightTurbulence {
        let g = Flight::start(v, d, c.condition)?;
        g.quiet(5.0)?;
        let base = g.quiet(30.0)?;
        s.iter()
            .zip(&base)
            .map(|(a, b)| d.cruise_mps + a.v - b.v)
            .collect()
    } else {
        s.iter().map(|x| x.v).collect()
    };
    let settled = (0..s.len())
        .find(|&i| response[i..].iter().all(|v| (v - to).abs() <= 0.5))
        .map(|i| s[i].t);
    // What the airframe's own thrust allows: full throttle from the same
    // state, the time to come within 0.5 m/s of the new airspeed (a light
    // UAV ~2 s, a Cessna ~20 s). The hold may take 10 s more.
    let g = Flight::start(v, d, c.condition)?;
    g.quiet(5.0)?;
    g.s.autopilot.airspeed_cmd.set(3.0 * d.max_level_mps)?;
    let full = g.quiet(60.0)?;
    let t_full = full
        .iter()
        .find(|x| x.v >= to - 0.5)
        .map_or(f64::INFINITY, |x| x.t);
    let bound = t_full + 10.0;
    c.push(
        "airspeed step: settled within ±0.5 m/s (s)",
        "≤ full thrust's time + 10".into(),
        settled,
        settled.is_some_and(|t| t <= bound),
    );
    if let Some(last) = c.out.last_mut() {
        last.limit = Some(bound);
    }
    c.below(
        "airspeed step: altitude loss (m)",
        s.iter().map(|x| h0 - x.h).fold(0.0, f64::max),
        10.0,
        true,
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// σ_u of light turbulence at 200 m: 0.1 × 7.72 / 0.717^0.4 = 0.88 m/s
    /// (MIL-F-8785C, the figure aircraft/README.md quotes).
    #[test]
    fn light_turbulence_intensity_at_200_m() {
        assert!(
            (sigma_u_light_mps(200.0) - 0.88).abs() < 0.005,
            "{}",
            sigma_u_light_mps(200.0)
        );
    }

    #[test]
    fn the_table_marks_failures_and_missing_values() {
        let mk = |metric: &str, condition, value, pass| Check {
            metric: metric.into(),
            bound: "< 1".into(),
            condition,
            value,
            pass,
            limit: None,
        };
        let r = Report {
            model: "m".into(),
            checks: vec![
                mk("a (s)", Condition::Calm, Some(0.5), true),
                mk("a (s)", Condition::Wind, Some(1.5), false),
                mk("b (m)", Condition::Calm, None, false),
            ],
        };
        let md = r.markdown();
        assert!(
            md.contains("| a (s) | < 1 | 0.50 | **1.50 (FAILED)** | – |"),
            "{md}"
        );
        assert!(
            md.contains("| b (m) | < 1 | **never (FAILED)** | – | – |"),
            "{md}"
        );
        assert_eq!(r.failed().count(), 2);
        // A |x| in a metric's name is escaped: every row has its 6 cell
        // boundaries, no more.
        let r = Report {
            model: "m".into(),
            checks: vec![mk("max |β| (deg)", Condition::Calm, Some(1.0), false)],
        };
        let md = r.markdown();
        let row = md.lines().nth(2).unwrap();
        assert_eq!(row.replace("\\|", "").matches('|').count(), 6, "{row}");
        assert!(row.starts_with("| max \\|β\\| (deg) |"), "{row}");
    }
}
