//! Validation of `aircraft/antex_x02` and its Piccolo-like autopilot,
//! flown through the bridge: trim, stall and maximum speed, a bank step, a
//! held orbit and an airspeed step — calm, in a 3 m/s wind, and in light
//! Milspec turbulence. Each bound is stated and justified where it is
//! checked; every figure is printed (`--nocapture`) for aircraft/README.md.

#![allow(clippy::unwrap_used, missing_docs)]

use gtt_jsbsim::aircraft::{StartOptions, Started, start};
use gtt_jsbsim::fdm::{InitialConditions, Property};
use gtt_jsbsim::wind::{Turbulence, WindControl};
use gtt_sim::adaptor::Vehicle;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Condition {
    Calm,
    /// 3 m/s from 200° (the paper flight's wind).
    Wind,
    /// MIL-F-8785C light turbulence below 1000 ft: 15 kt at 20 ft, index 3.
    LightTurbulence,
}

const CONDITIONS: [Condition; 3] = [Condition::Calm, Condition::Wind, Condition::LightTurbulence];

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

fn fly_start(airspeed_mps: f64, c: Condition) -> Flight {
    let wind = match c {
        Condition::Wind => {
            let from = 200f64.to_radians();
            [-3.0 * from.cos(), -3.0 * from.sin(), 0.0]
        }
        _ => [0.0; 3],
    };
    let s = start(
        &Vehicle::resolve("antex_x02").unwrap(),
        &StartOptions {
            ic: InitialConditions {
                latitude_rad: 38.83f64.to_radians(),
                longitude_rad: -9.34f64.to_radians(),
                terrain_elevation_m: 0.0,
                altitude_msl_m: 200.0,
                calibrated_airspeed_mps: airspeed_mps,
                heading_rad: 0.0,
            },
            wind_ned_mps: wind,
        },
    )
    .unwrap();
    if c == Condition::Wind {
        // The wind is really there: ground speed differs from airspeed.
        let vt = s.fdm.property("velocities/vt-fps").unwrap().get().unwrap();
        let vg = s.fdm.property("velocities/vg-fps").unwrap().get().unwrap();
        assert!((vt - vg).abs() > 1.0, "no wind: vt {vt:.2}, vg {vg:.2} m/s");
    }
    if c == Condition::LightTurbulence {
        WindControl::new(&s.fdm)
            .unwrap()
            .set_turbulence(Some(Turbulence {
                severity: 3,
                wind_at_20ft_mps: 15.0 * 1852.0 / 3600.0,
                seed: 11,
            }))
            .unwrap();
    }
    let p = |n: &str| s.fdm.property(n).unwrap();
    Flight {
        h: p("position/h-agl-ft"),
        v: p("velocities/vc-kts"),
        phi: p("attitude/phi-rad"),
        beta: p("aero/beta-rad"),
        alpha: p("aero/alpha-rad"),
        surfaces: [
            p("fcs/left-aileron-pos-rad"),
            p("fcs/elevator-pos-rad"),
            p("fcs/rudder-pos-rad"),
        ],
        throttle: p("fcs/throttle-pos-norm"),
        dt: s.fdm.dt().unwrap(),
        s,
    }
}

impl Flight {
    /// Flies `seconds`, sampling at 10 Hz; `each` runs before every sample.
    fn record(&self, seconds: f64, mut each: impl FnMut(&Self, f64)) -> Vec<Sample> {
        let t0 = self.s.fdm.sim_time();
        let per = (0.1 / self.dt).round() as u32;
        let mut out = Vec::new();
        for _ in 0..(seconds * 10.0) as usize {
            let t = self.s.fdm.sim_time() - t0;
            each(self, t);
            self.s.fdm.step(per).unwrap();
            out.push(Sample {
                t: t + 0.1,
                h: self.h.get().unwrap(),
                v: self.v.get().unwrap(),
                phi: self.phi.get().unwrap(),
                beta: self.beta.get().unwrap(),
                alpha: self.alpha.get().unwrap(),
                surfaces: [
                    self.surfaces[0].get().unwrap(),
                    self.surfaces[1].get().unwrap(),
                    self.surfaces[2].get().unwrap(),
                ],
            });
        }
        out
    }
}

/// MIL-F-8785C's longitudinal gust intensity for light turbulence at
/// 200 m (656 ft < 1000 ft): σ_w = 0.1 W₂₀ = 0.1 · 7.72 = 0.77 m/s,
/// σ_u = σ_w / (0.177 + 0.000823 h)^0.4 = 0.77 / 0.717^0.4 = 0.88 m/s.
const SIGMA_U_LIGHT_MPS: f64 = 0.88;

/// The airspeed an airspeed hold is judged on. In turbulence the gust is
/// itself airspeed (σ_u = 0.88 m/s in light turbulence: a ±1 m/s bound on
/// the instantaneous airspeed is broken by the air, whatever the
/// autopilot does), so there the hold is judged on the 2 s centred moving
/// average, the band the throttle loop (≈ 0.5 rad/s) can act in; the raw
/// airspeed is checked separately against 3σ_u beyond the bound.
fn airspeed_held(c: Condition, s: &[Sample]) -> Vec<f64> {
    if c != Condition::LightTurbulence {
        return s.iter().map(|x| x.v).collect();
    }
    let half = 10; // 1 s each side at 10 Hz
    (0..s.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(s.len()));
            s[a..b].iter().map(|x| x.v).sum::<f64>() / (b - a) as f64
        })
        .collect()
}

fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, |m, x| m.max(x.abs()))
}

/// Collects failed checks so every condition is reported before the test
/// fails.
#[derive(Default)]
struct Report(Vec<String>);

impl Report {
    fn check(&mut self, ok: bool, what: String) {
        eprintln!("{} {what}", if ok { "  ok  " } else { "FAILED" });
        if !ok {
            self.0.push(what);
        }
    }
    fn finish(self) {
        assert!(
            self.0.is_empty(),
            "{} check(s) failed:\n  {}",
            self.0.len(),
            self.0.join("\n  ")
        );
    }
}

/// Trim at 18 m/s level. The design (aircraft/README.md) gives CL = 0.533,
/// α = 3.1° on the linear lift curve; the bound asks for positive α well
/// below the 10.9° of CLmax: [1°, 6°]. The tail incidence (Cm0) was chosen
/// for a neutral cruise elevator: |δe| < 5° leaves over 80 % of the 26°
/// travel for manoeuvres. Throttle: the 30–60 %.
#[test]
fn trim_at_18_mps_level() {
    let mut r = Report::default();
    for c in CONDITIONS {
        let f = fly_start(18.0, c);
        let a = f.alpha.get().unwrap().to_degrees();
        let e = f.surfaces[1].get().unwrap().to_degrees();
        let t = f.throttle.get().unwrap();
        r.check(
            (1.0..=6.0).contains(&a),
            format!("{c:?}: trim alpha {a:.2}° in [1, 6]"),
        );
        r.check(
            e.abs() < 5.0,
            format!("{c:?}: trim elevator {e:.2}° within ±5°"),
        );
        r.check(
            (0.30..=0.60).contains(&t),
            format!("{c:?}: trim throttle {:.1} % in [30, 60] %", 100.0 * t),
        );
    }
    r.finish();
}

/// Stall and maximum level speed, each within ±10 % of the design values.
///
/// Stall: the wing is sized for Vs = 12 m/s at CLmax = 1.2 (10 kg). The
/// autopilot slows down at 0.25 m/s² holding altitude until it cannot; as
/// in flight test (FAR 23.49's slow deceleration), the stall speed is the
/// minimum airspeed reached before the stall break, here taken as the
/// aircraft sinking 5 m below its reference (after the break the nose drops
/// and the speed rises again). Expected ≈ 12.0–12.3 m/s (at CLmax the
/// elevator's −0.4 rad costs CLδe·δe ≈ −0.05 of CL). Bound [10.8, 13.2] m/s.
///
/// Maximum level speed: the seed's 100 km/h = 27.8 m/s; full throttle (an
/// unreachable airspeed reference) with altitude hold for 150 s. Bound
/// [25.0, 30.6] m/s.
#[test]
fn stall_and_maximum_level_speed() {
    let mut r = Report::default();
    for c in CONDITIONS {
        let f = fly_start(18.0, c);
        let h_ref = f.h.get().unwrap();
        let samples = f.record(60.0, |f, t| {
            f.s.autopilot
                .airspeed_cmd
                .set((18.0 - 0.25 * t).max(8.0))
                .unwrap();
        });
        let brk = samples.iter().position(|s| s.h < h_ref - 5.0);
        let stall = brk.map(|i| {
            samples[..=i]
                .iter()
                .map(|s| s.v)
                .fold(f64::INFINITY, f64::min)
        });
        // An aerodynamic stall, not the autopilot running out of pitch: α
        // reaches CLmax's 10.9° (10° at the 10 Hz sampling) before the break.
        if let Some(i) = brk {
            let a = samples[..=i]
                .iter()
                .map(|s| s.alpha)
                .fold(f64::NEG_INFINITY, f64::max)
                .to_degrees();
            r.check(
                a >= 10.0,
                format!("{c:?}: α at the stall break {a:.1}° ≥ 10°"),
            );
        }
        match stall {
            Some(v) => r.check(
                (10.8..=13.2).contains(&v),
                format!("{c:?}: stall speed {v:.2} m/s in [10.8, 13.2]"),
            ),
            None => r.check(false, format!("{c:?}: never stalled down to 8 m/s")),
        }
        let f = fly_start(18.0, c);
        f.s.autopilot.airspeed_cmd.set(40.0).unwrap();
        let s = f.record(150.0, |_, _| {});
        let tail: Vec<&Sample> = s.iter().filter(|x| x.t > 130.0).collect();
        let v_max = tail.iter().map(|x| x.v).sum::<f64>() / tail.len() as f64;
        r.check(
            (25.0..=30.6).contains(&v_max),
            format!("{c:?}: maximum level speed {v_max:.2} m/s in [25.0, 30.6]"),
        );
    }
    r.finish();
}

/// Bank step 0 → 25° at 18 m/s. The bounds: 10–90 % rise < 2.5 s,
/// overshoot < 15 %, |Δh| < 10 m, |Δv| < 1.5 m/s, |β| < 5°, over the 30 s
/// after the step.
#[test]
fn bank_step_0_to_25_degrees() {
    let mut r = Report::default();
    for c in CONDITIONS {
        let f = fly_start(18.0, c);
        f.record(5.0, |_, _| {});
        let (h0, v0) = (f.h.get().unwrap(), f.v.get().unwrap());
        f.s.autopilot.bank_cmd.set(25f64.to_radians()).unwrap();
        let s = f.record(30.0, |_, _| {});
        let target = 25f64.to_radians();
        let t10 = s.iter().find(|x| x.phi >= 0.1 * target).map(|x| x.t);
        let t90 = s.iter().find(|x| x.phi >= 0.9 * target).map(|x| x.t);
        let rise = match (t10, t90) {
            (Some(a), Some(b)) => b - a,
            _ => f64::INFINITY,
        };
        let peak = s.iter().map(|x| x.phi).fold(f64::NEG_INFINITY, f64::max);
        let overshoot = 100.0 * (peak - target) / target;
        let dh = max_abs(s.iter().map(|x| x.h - h0));
        let dv = max_abs(s.iter().map(|x| x.v - v0));
        let beta = max_abs(s.iter().map(|x| x.beta)).to_degrees();
        r.check(
            rise < 2.5,
            format!("{c:?}: bank 10–90 % rise {rise:.2} s < 2.5 s"),
        );
        r.check(
            overshoot < 15.0,
            format!("{c:?}: bank overshoot {overshoot:.1} % < 15 %"),
        );
        r.check(dh < 10.0, format!("{c:?}: bank step |Δh| {dh:.2} m < 10 m"));
        r.check(
            dv < 1.5,
            format!("{c:?}: bank step |Δv| {dv:.2} m/s < 1.5 m/s"),
        );
        r.check(beta < 5.0, format!("{c:?}: bank step |β| {beta:.2}° < 5°"));
    }
    r.finish();
}

/// A 25° bank orbit held 120 s (after 20 s to settle into it): altitude
/// within ±5 m of the reference, airspeed within ±1 m/s of it (in
/// turbulence on the held airspeed, see [`airspeed_held`]), and every
/// surface well inside its linear range: the model's aerodynamics are
/// linear in the surfaces, a real plain flap is linear to about 15°, and
/// "well inside" is taken as two thirds of that, 10°.
#[test]
fn orbit_at_25_degrees_held_120_s() {
    let mut r = Report::default();
    for c in CONDITIONS {
        let f = fly_start(18.0, c);
        let (h_ref, v_ref) = (f.h.get().unwrap(), f.v.get().unwrap());
        f.s.autopilot.bank_cmd.set(25f64.to_radians()).unwrap();
        f.record(20.0, |_, _| {});
        let s = f.record(120.0, |_, _| {});
        let dh = max_abs(s.iter().map(|x| x.h - h_ref));
        let dv = max_abs(airspeed_held(c, &s).into_iter().map(|v| v - v_ref));
        let dv_raw = max_abs(s.iter().map(|x| x.v - v_ref));
        r.check(dh <= 5.0, format!("{c:?}: orbit |Δh| {dh:.2} m ≤ 5 m"));
        r.check(
            dv <= 1.0,
            format!("{c:?}: orbit |Δv| {dv:.2} m/s ≤ 1 m/s (raw {dv_raw:.2})"),
        );
        if c == Condition::LightTurbulence {
            let bound = 1.0 + 3.0 * SIGMA_U_LIGHT_MPS;
            r.check(
                dv_raw <= bound,
                format!("{c:?}: orbit raw |Δv| {dv_raw:.2} m/s ≤ 1 + 3σ_u = {bound:.2} m/s"),
            );
        }
        for (k, name) in ["aileron", "elevator", "rudder"].iter().enumerate() {
            let m = max_abs(s.iter().map(|x| x.surfaces[k])).to_degrees();
            r.check(
                m <= 10.0,
                format!("{c:?}: orbit max |{name}| {m:.2}° ≤ 10°"),
            );
        }
        let phi_mean = s.iter().map(|x| x.phi).sum::<f64>() / s.len() as f64;
        r.check(
            (phi_mean.to_degrees() - 25.0).abs() < 1.0,
            format!(
                "{c:?}: orbit mean bank {:.2}° within 1° of 25°",
                phi_mean.to_degrees()
            ),
        );
    }
    r.finish();
}

/// Airspeed step 18 → 22 m/s: settled within 10 s — within ±0.5 m/s of 22
/// from then to 30 s (0.5 m/s is the resolution of a small UAV's pitot
/// system at these speeds) — and an altitude loss under 10 m.
///
/// In turbulence the gusts (σ_u = 0.88 m/s, scale ≈ 300 m: ≈ 16 s at
/// 18 m/s) move the airspeed as much as the autopilot's settling does, and
/// which gust comes when decides any bound on the raw or averaged airspeed.
/// So the same turbulence (same seed: JSBSim's Dryden gusts are generated
/// in time) is flown twice, with and without the step, and the response to
/// the step is their difference, judged on the same ±0.5 m/s.
#[test]
fn airspeed_step_18_to_22() {
    let mut r = Report::default();
    for c in CONDITIONS {
        let f = fly_start(18.0, c);
        f.record(5.0, |_, _| {});
        let h0 = f.h.get().unwrap();
        f.s.autopilot.airspeed_cmd.set(22.0).unwrap();
        let s = f.record(30.0, |_, _| {});
        let response: Vec<f64> = if c == Condition::LightTurbulence {
            let raw = (0..s.len())
                .find(|&i| s[i..].iter().all(|x| (x.v - 22.0).abs() <= 0.5))
                .map(|i| s[i].t);
            eprintln!(
                "  info {c:?}: raw airspeed within ±0.5 m/s of 22 from {raw:?} s (the gusts, σ_u = {SIGMA_U_LIGHT_MPS} m/s)"
            );
            let g = fly_start(18.0, c);
            g.record(5.0, |_, _| {});
            let base = g.record(30.0, |_, _| {});
            s.iter().zip(&base).map(|(a, b)| 18.0 + a.v - b.v).collect()
        } else {
            s.iter().map(|x| x.v).collect()
        };
        let settled = (0..s.len())
            .find(|&i| response[i..].iter().all(|v| (v - 22.0).abs() <= 0.5))
            .map(|i| s[i].t);
        let loss = s.iter().map(|x| h0 - x.h).fold(0.0, f64::max);
        match settled {
            Some(t) => r.check(
                t <= 10.0,
                format!("{c:?}: airspeed settled (±0.5 m/s) at {t:.1} s ≤ 10 s"),
            ),
            None => r.check(
                false,
                format!("{c:?}: airspeed never settled within ±0.5 m/s in 30 s"),
            ),
        }
        r.check(
            loss < 10.0,
            format!("{c:?}: airspeed step altitude loss {loss:.2} m < 10 m"),
        );
    }
    r.finish();
}
