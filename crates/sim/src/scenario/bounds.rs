//! The physical bounds of a scenario: what its aircraft and law can do,
//! derived from the script's radius, airspeed, wind, target speeds, gains,
//! GPS noise, turbulence and the model's limits. One derivation, used by
//! every run's report (kept in `summary.json`'s `physical`) and checked
//! against the `[case.physical]` bounds of tests/fidelity/nightly.toml,
//! whose comments walk through the same arithmetic by hand.
//!
//! The linear loop (tests/cli/paper_flight.rs) is
//! ÿ₁ + g₁ẏ₁ + ω_n²y₁ = V_a δ with ω_n² = V_a² g₂, driven by two sources:
//!
//! - the wind through the seed's Eq. 46 (`turn = "seed"` only): at the
//!   orbit frequency ω = V_a/R, a y₁ oscillation of amplitude
//!   A_w = V_a/|ω_n² − ω² + j g₁ω| · ω · W/V_a;
//! - the target estimate: σ_e = 16.7 m for the paper's 2 m GPS noise and
//!   gains (37 m per m/s of velocity error, 1 m/s, 0.45 passed by the slow
//!   pole), scaled by noise/2 m and by (g₁/g₂)/(0.25/3e-5); none for the
//!   `truth` estimator, and the paper's for noiseless fixes (the filter's
//!   lag in the target's manoeuvres is left).
//!
//! y₁ RMS ≤ √(A_w²/2 + σ_e²), max ≤ A_w + 3σ_e, ψ̃ RMS ≤
//! 3√((A_w ω/V_a)²/2 + (0.067·noise/2)²) (3× for the turns between legs).
//! The derivation holds while the UAV can fly round the target,
//! V_T + W < V_a; where it cannot, or where an outage drops the loop, the
//! geometric bound |y₁| ≤ R/2 is used instead.

use serde::{Deserialize, Serialize};

use crate::ground::laws::LawSpec;
use crate::records::frame::Frame;
use crate::records::surfaces::BANK_LIMIT_TOLERANCE_DEG;
use crate::scenario::{EstimatorKind, Scenario};
use crate::world::atmosphere::G0;

/// One physical bound: the summary figure at `path` is at most `max`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhysicalBound {
    /// The figure, as a dotted path into `summary.json`
    /// (`legs[0].after_convergence.y1_rms_m`).
    pub path: String,
    /// Its largest value this scenario admits (every bound's minimum is 0).
    pub max: f64,
    /// Where the bound comes from, in words.
    pub why: String,
}

/// The paper's GPS noise, m, and gains g₁, g₂, at which σ_e = 16.7 m.
const PAPER_NOISE_M: f64 = 2.0;
const PAPER_G1_OVER_G2: f64 = 0.25 / 3e-5;
/// y₁ per m/s of the target's velocity error at the paper's gains
/// (g₁/(g₂ V_t²) at V_t = 15 m/s), m, times the 1 m/s error and the 0.45
/// the slow pole passes.
const PAPER_SIGMA_E_M: f64 = PAPER_G1_OVER_G2 / (15.0 * 15.0) * 0.45;
/// ψ̃ from the estimate at the paper's noise: Δ/V_t = 1/15 rad.
const PAPER_PSI_E_RAD: f64 = 1.0 / 15.0;
/// The altitude bound without turbulence, m: the model's own validation
/// bound for the height lost in a 25° orbit (aircraft/README.md).
const ALTITUDE_STILL_M: f64 = 10.0;

/// The linear loop's two terms for a scenario flown by the moving-path
/// law: A_w (m), σ_e (m), the orbit frequency ω (rad/s) and V_a.
#[derive(Debug, Clone, Copy)]
struct Loop {
    a_w: f64,
    sigma_e: f64,
    omega: f64,
    v_a: f64,
    noise_m: f64,
}

impl Loop {
    fn of(s: &Scenario) -> Option<Self> {
        let LawSpec::MovingPath(law) = &s.guidance.law else {
            return None;
        };
        let (v_a, r, w) = (
            s.aircraft.airspeed_mps,
            s.guidance.radius_m,
            s.wind.speed_mps,
        );
        let wn2 = v_a * v_a * law.g2;
        let omega = v_a / r;
        let a_w = match law.turn {
            gtt_guidance::TurnConversion::Paper => {
                v_a / (wn2 - omega * omega).hypot(law.g1 * omega) * omega * w / v_a
            }
            _ => 0.0,
        };
        // Noiseless fixes still leave the filter its lag in the target's
        // manoeuvres, which scaling by the noise would drop: they are
        // taken as the paper's 2 m (as tests/fidelity/nightly.toml takes
        // them for scripts/waypoints.toml).
        let noise_m = match s.target.estimator.kind {
            EstimatorKind::Truth => 0.0,
            _ if s.target.gps.noise_m == 0.0 => PAPER_NOISE_M,
            _ => s.target.gps.noise_m,
        };
        let sigma_e =
            PAPER_SIGMA_E_M * noise_m / PAPER_NOISE_M * (law.g1 / law.g2) / PAPER_G1_OVER_G2;
        Some(Self {
            a_w,
            sigma_e,
            omega,
            v_a,
            noise_m,
        })
    }

    fn y1_rms(&self) -> f64 {
        (self.a_w * self.a_w / 2.0 + self.sigma_e * self.sigma_e).sqrt()
    }

    fn y1_max(&self) -> f64 {
        self.a_w + 3.0 * self.sigma_e
    }

    fn psi_rms(&self) -> f64 {
        let wind = self.a_w * self.omega / self.v_a;
        let est = PAPER_PSI_E_RAD * self.noise_m / PAPER_NOISE_M;
        3.0 * (wind * wind / 2.0 + est * est).sqrt()
    }

    fn words(&self) -> String {
        format!(
            "the linear loop: A_w {:.1} m from the wind, sigma_e {:.1} m from the target estimate",
            self.a_w, self.sigma_e
        )
    }
}

/// The physical bounds of a flight of `s` (see the module's docs).
pub fn physical(s: &Scenario) -> Vec<PhysicalBound> {
    let mut out = Vec::new();
    let mut push = |path: String, max: f64, why: String| out.push(PhysicalBound { path, max, why });
    let (v_a, w, r) = (
        s.aircraft.airspeed_mps,
        s.wind.speed_mps,
        s.guidance.radius_m,
    );
    let leg_speeds: Vec<f64> = s.target.leg.iter().map(|l| l.speed_mps).collect();
    let v_t = crate::scenario::feasible::Envelope::of(s)
        .map(|e| e.target_speed_max_mps)
        .unwrap_or_else(|| {
            leg_speeds
                .iter()
                .copied()
                .fold(s.target.speed_mps, f64::max)
        });
    let link = LinkRegime::of(s);
    altitude(s, link, &mut push);
    surfaces(&Frame::of(s), &mut push);
    if link == LinkRegime::NeverConverges {
        return out;
    }
    bank(s, v_t, &mut push);
    let lp = Loop::of(s);
    let geometric = format!("the UAV stays within half the {r} m radius of the circle");
    let round = |vt: f64| lp.is_some() && vt + w < v_a;
    // A leg is derived when the UAV can fly round the target on it and on
    // the leg before (whose transient it starts with).
    let derived_legs: Vec<bool> = (0..leg_speeds.len())
        .map(|k| round(leg_speeds[k]) && (k == 0 || round(leg_speeds[k - 1])))
        .collect();
    let outage = !s.link.outage.is_empty();
    let all = round(v_t) && derived_legs.iter().all(|d| *d);
    if link == LinkRegime::Bursty {
        push(
            "after_convergence.y1_max_m".into(),
            r / 2.0,
            format!("bursty loss on top of outages is outside the linear derivation: {geometric}"),
        );
        return out;
    }
    if let (Some(lp), true) = (lp, all) {
        push("after_convergence.y1_rms_m".into(), lp.y1_rms(), lp.words());
    }
    match lp {
        Some(lp) if all && !outage => {
            push("after_convergence.y1_max_m".into(), lp.y1_max(), lp.words())
        }
        _ => push(
            "after_convergence.y1_max_m".into(),
            r / 2.0,
            if outage {
                format!("an outage drops the loop: {geometric}")
            } else {
                format!("V_T + W reaches V_a {v_a} m/s somewhere: {geometric}")
            },
        ),
    }
    if leg_speeds.len() > 1 {
        legs(lp, &derived_legs, r / 2.0, &geometric, &mut push);
    }
    if let Some(lp) = lp.filter(|_| round(v_t) || derived_legs.iter().any(|d| *d)) {
        push(
            "after_convergence.psi_tilde_rms_rad".into(),
            lp.psi_rms(),
            format!("{}; 3x for the turns between legs", lp.words()),
        );
    }
    out
}

/// The bank bound: where steady tracking of the fastest target in the wind
/// needs less than the bank limit, the limit is reached in transients only.
fn bank(s: &Scenario, v_t: f64, push: &mut impl FnMut(String, f64, String)) {
    let (v_a, w, r) = (
        s.aircraft.airspeed_mps,
        s.wind.speed_mps,
        s.guidance.radius_m,
    );
    let bank_limit = s.guidance.bank_limit_deg;
    let steady = (v_a * (v_a + w + v_t) / (G0 * r)).atan().to_degrees();
    if steady < bank_limit {
        push(
            "after_convergence.bank_saturation_fraction".into(),
            0.05,
            format!(
                "steady tracking needs {steady:.1} deg of bank, under the {bank_limit} deg \
                 limit: the limit is reached only in transients"
            ),
        );
    }
}

/// Each leg's y₁ bounds: the linear loop's where it is `derived`, else
/// the `geometric` one, `half_radius`.
fn legs(
    lp: Option<Loop>,
    derived: &[bool],
    half_radius: f64,
    geometric: &str,
    push: &mut impl FnMut(String, f64, String),
) {
    for (k, d) in derived.iter().enumerate() {
        let at = |f: &str| format!("legs[{k}].after_convergence.{f}");
        match lp {
            Some(lp) if *d => {
                push(at("y1_rms_m"), lp.y1_rms(), lp.words());
                push(at("y1_max_m"), lp.y1_max(), lp.words());
            }
            _ => push(
                at("y1_max_m"),
                half_radius,
                format!("V_T + W reaches V_a here or on the leg before: {geometric}"),
            ),
        }
    }
}

/// What the link does to the loop: nothing the derivation misses, bursty
/// loss with outages (outside it: only the geometric bound holds), or
/// command gaps longer than the hold (the flight cannot converge).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LinkRegime {
    Linear,
    Bursty,
    NeverConverges,
}

impl LinkRegime {
    /// Where a Gilbert-Elliott link's latency plus its mean burst
    /// (1/p_bad_to_good packets at the link's rate) outlasts the hold, the
    /// autopilot drops the law again and again; bursts on top of scripted
    /// outages leave the linear loop; short bursts alone are within it.
    fn of(s: &Scenario) -> Self {
        let l = &s.link;
        if l.loss.model != crate::scenario::LossModel::GilbertElliott {
            return Self::Linear;
        }
        let burst_s = l
            .loss
            .p_bad_to_good
            .map_or(f64::INFINITY, |p| 1.0 / (p * l.rate_hz));
        if l.latency_s + burst_s >= l.hold_s {
            Self::NeverConverges
        } else if l.outage.is_empty() {
            Self::Linear
        } else {
            Self::Bursty
        }
    }
}

/// The altitude bound after convergence: the model's 10 m, or in
/// turbulence 4 σ_w τ (Milspec σ_w = 0.1 W20; the hold's τ =
/// (1 + 0.05 V)/(0.025 V), its pitch and climb-rate gains).
fn altitude(s: &Scenario, link: LinkRegime, push: &mut impl FnMut(String, f64, String)) {
    // A flight that cannot converge is judged over the whole run.
    let path = if link == LinkRegime::NeverConverges {
        "whole_run.altitude_error_max_m"
    } else {
        "after_convergence.altitude_error_max_m"
    }
    .to_owned();
    match &s.wind.turbulence {
        Some(t) => {
            let v = s.aircraft.airspeed_mps;
            let tau = (1.0 + 0.05 * v) / (0.025 * v);
            let sigma_w = 0.1 * t.wind_at_20ft_mps;
            let b = (4.0 * sigma_w * tau).max(ALTITUDE_STILL_M);
            push(
                path,
                b,
                format!(
                    "turbulence: 4 sigma_w tau, sigma_w {sigma_w:.2} m/s, the altitude hold's \
                     tau {tau:.1} s"
                ),
            );
        }
        None => push(
            path,
            ALTITUDE_STILL_M,
            "the model's validation bound for the height lost in a 25 deg orbit".into(),
        ),
    }
}

/// The surface bounds of the model's limits in `frame`: 1 % of the time
/// beyond the linear range, 0.1 % at the travel stop, 1 % at the servo's
/// rate limit; and none of it with the bank more than
/// [`BANK_LIMIT_TOLERANCE_DEG`] past its limit (tests/fidelity/nightly.toml
/// says why each).
fn surfaces(frame: &Frame, push: &mut impl FnMut(String, f64, String)) {
    if !frame.surfaces.is_empty() {
        let why = format!(
            "the reference is clipped at the {} deg limit: the inner loop holds the bank \
             within {BANK_LIMIT_TOLERANCE_DEG} deg of it",
            frame.bank_limit_deg
        );
        for f in ["beyond_limit_fraction", "beyond_limit_longest_s"] {
            push(format!("surfaces.whole_run.bank.{f}"), 0.0, why.clone());
        }
    }
    for (name, l) in &frame.surfaces {
        let at = |f: &str| format!("surfaces.whole_run.{name}.{f}");
        push(
            at("beyond_linear_fraction"),
            0.01,
            format!(
                "the model is linear in the surface up to {} deg only",
                l.linear_deg
            ),
        );
        push(
            at("at_limit_fraction"),
            0.001,
            format!(
                "at the {} deg stop the loop has no authority left",
                l.travel_deg
            ),
        );
        if let Some(rate) = l.rate_deg_s {
            push(
                at("at_rate_limit_fraction"),
                0.01,
                format!("a servo kept at its {rate} deg/s rate limit is a limit cycle"),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::{Path, PathBuf};

    fn repo() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    /// The fidelity suites' hand-derived `[case.physical]` bounds are this
    /// derivation's, rounded up: each suite bound has a derived bound on
    /// the same figure, is not below it (beyond the suites' three
    /// significant figures) and not above it by more than the rounding
    /// (a metre or 3 %). A suite bound nobody derived here, or a
    /// derivation that drifted from the suites', fails.
    #[test]
    fn the_suites_physical_bounds_are_the_derived_ones() {
        let mut compared = 0;
        for suite in ["tests/fidelity/nightly.toml", "tests/fidelity/smoke.toml"] {
            let path = repo().join(suite);
            let doc: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
            for case in doc["case"].as_array().unwrap() {
                let script = path
                    .parent()
                    .unwrap()
                    .join(case["script"].as_str().unwrap());
                let mut s = crate::scenario::load(&script).unwrap();
                if let Some(d) = case.get("duration_s").and_then(toml::Value::as_float) {
                    s.duration_s = d;
                }
                let derived = physical(&s);
                let name = case["name"].as_str().unwrap();
                let Some(bounds) = case.get("physical").and_then(toml::Value::as_table) else {
                    continue;
                };
                for (key, v) in bounds {
                    // Not derived here: the goals set in docs/design.md
                    // ('Tracking goals': the camera's and the p95 ones) and
                    // the link's timing of a scripted outage.
                    if key.starts_with("camera.")
                        || key.starts_with("link.")
                        || key.ends_with("_p95_m")
                    {
                        continue;
                    }
                    let hi = v.as_array().unwrap()[1]
                        .as_float()
                        .or_else(|| v.as_array().unwrap()[1].as_integer().map(|i| i as f64))
                        .unwrap();
                    let d = derived.iter().find(|b| &b.path == key).unwrap_or_else(|| {
                        panic!("{suite} {name}: {key} is not derived: {derived:?}")
                    });
                    assert!(
                        hi >= d.max * (1.0 - 5e-3) && hi <= d.max * 1.03 + 1.0,
                        "{suite} {name}: {key} = {hi}, derived {:.4} ({})",
                        d.max,
                        d.why
                    );
                    compared += 1;
                }
            }
        }
        assert!(compared > 100, "{compared} bounds compared");
    }

    /// Without wind through the seed's conversion and with the target
    /// known, nothing is left for the linear loop: no y₁ RMS bound above
    /// zero, while a target as fast as the UAV gets the geometric one.
    #[test]
    fn the_bounds_follow_the_script() {
        let mut s = crate::scenario::load(&repo().join("scripts/paper_flight_test.toml")).unwrap();
        let get = |b: &[PhysicalBound], p: &str| b.iter().find(|b| b.path == p).map(|b| b.max);
        let paper = physical(&s);
        assert_eq!(
            get(&paper, "legs[2].after_convergence.y1_max_m"),
            Some(100.0)
        );
        assert_eq!(get(&paper, "legs[3].after_convergence.y1_rms_m"), None);
        let leg0 = get(&paper, "legs[0].after_convergence.y1_rms_m").unwrap();
        assert!((leg0 - 18.7).abs() < 0.05, "{leg0}");
        s.target.estimator.kind = EstimatorKind::Truth;
        s.wind.speed_mps = 0.0;
        let quiet = physical(&s);
        assert_eq!(get(&quiet, "legs[0].after_convergence.y1_rms_m"), Some(0.0));
        s.guidance.radius_m = 20.0;
        let tight = physical(&s);
        assert_eq!(
            get(&tight, "after_convergence.bank_saturation_fraction"),
            None,
            "a 20 m circle needs more bank than the limit"
        );
    }
}
