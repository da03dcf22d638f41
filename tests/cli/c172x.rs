//! A model nobody here wrote: JSBSim's own c172x (from the pinned jsbsim
//! package, through `aircraft/c172x/gtt.toml` and the inner loop it
//! attaches) tracking a car with `scripts/c172x_tracking.toml`, in 6-DOF.
//! y₁ and ψ̃ after convergence are bounded per leg by bounds derived here
//! from the aircraft's speed, the radius, the wind, the gains and the bank
//! limit: the linear loop of `tests/cli/paper_flight.rs`,
//! ÿ₁ + g₁ẏ₁ + ω_n²y₁ = V δ, ω_n² = V²g₂, with V = 50 m/s.
//!
//! - **Wind through the seed's Eq. 46** (`turn = "bank"`): at the orbit
//!   frequency ω = V/R the course-rate error swings with amplitude
//!   ω·W/V, through the loop's gain V/|ω_n² − ω² + j g₁ω|: A_w.
//! - **The target estimate**: a velocity error Δ shifts y₁ by g₁Δ/(g₂V_t²)
//!   (V_t = V − W, the slowest relative speed), ≈ 1 m/s (1σ) for 2 m fixes,
//!   0.45 of it passed by the slow pole (`paper_flight.rs`): σ_e.
//! - **The fast leg's entry**: the target turns 90° at 6°/s onto 20 m/s;
//!   the estimate's velocity lags the truth by the turn's rate of change of
//!   velocity (V_T ω_T) times the filter's ≈ 5 s, a transient Δ_t through
//!   the same gain, about half of it passed within the 15 s turn against
//!   the loop's 25 s slow pole: its peak, and its RMS over the 300 s leg
//!   as it decays with that pole.
//!
//! Steady tracking needs at most atan(V (V + W + V_T) / (g R)) of bank
//! (18.3° on the slow legs, 20.9° on the fast one): under the 25° limit,
//! which is reached only in transients.

use gtt_jsbsim::plant::JsbsimPlant;
use gtt_sim::records::summary::ErrorStats;
use gtt_sim::runner::{RunOptions, Stop, run};
use gtt_sim::scenario::load;

use crate::support::{MemLog, script};

fn number(doc: &toml_edit::DocumentMut, table: &str, key: &str) -> f64 {
    let v = &doc[table][key];
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .unwrap_or_else(|| panic!("{table}.{key}"))
}

#[test]
fn c172x_tracks_within_the_bounds_its_speed_and_bank_limit_allow() {
    let path = script("c172x_tracking.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let doc: toml_edit::DocumentMut = text.parse().unwrap();
    let v = number(&doc, "aircraft", "airspeed_mps");
    let r = number(&doc, "guidance", "radius_m");
    let (g1, g2) = (
        number(&doc, "guidance", "g1"),
        number(&doc, "guidance", "g2"),
    );
    let w = number(&doc, "wind", "speed_mps");
    let bank_limit = number(&doc, "guidance", "bank_limit_deg").to_radians();
    let turn_rate = number(&doc, "target", "turn_rate_deg_s").to_radians();
    let legs = doc["target"]["leg"].as_array_of_tables().unwrap();
    let speeds: Vec<f64> = legs
        .iter()
        .map(|l| l["speed_mps"].as_float().unwrap())
        .collect();
    let g = 9.80665;

    // The derivation (module docs).
    let wn2 = v * v * g2;
    let om = v / r;
    let gain = v / (wn2 - om * om).hypot(g1 * om);
    let a_w = gain * om * w / v;
    let vt = v - w;
    let per_mps = g1 / (g2 * vt * vt);
    let sigma_e = per_mps * 1.0 * 0.45;
    let steady_rms = (a_w * a_w / 2.0 + sigma_e * sigma_e).sqrt();
    let steady_max = a_w + 3.0 * sigma_e;
    let fast = speeds.iter().copied().fold(0.0, f64::max);
    let delta_t = fast * turn_rate * 5.0;
    let t_peak = per_mps * delta_t * 0.5;
    let slow_pole_s = g1 / wn2;
    let t_rms = t_peak * (slow_pole_s / (2.0 * 300.0)).sqrt();
    let psi_rms = 3.0 * ((a_w * om / v).powi(2) / 2.0 + (1.0 / vt).powi(2)).sqrt();
    for vt_leg in &speeds {
        let phi = (v * (v + w + vt_leg) / (g * r)).atan();
        assert!(
            phi < bank_limit,
            "the script needs {:.1}° steady",
            phi.to_degrees()
        );
    }
    eprintln!(
        "derived: A_w {a_w:.1} m, sigma_e {sigma_e:.1} m -> slow legs RMS {steady_rms:.1}, \
         max {steady_max:.1} m; fast leg transient {t_peak:.0} m peak, {t_rms:.1} m RMS; \
         psi~ RMS {:.2} deg",
        psi_rms.to_degrees()
    );

    let s = load(&path).unwrap();
    assert_eq!(s.vehicle().model, "c172x");
    let mut plant = JsbsimPlant::new(&s).unwrap();
    let mut log = MemLog::default();
    let report = run(&s, &mut plant, &mut log, RunOptions::default()).unwrap();
    assert!(matches!(report.stop, Stop::Completed), "{:?}", report.stop);
    let summary = report.summary;
    assert!(summary.convergence.converged, "{:?}", summary.convergence);
    let leg = |k: usize| -> ErrorStats {
        summary.legs[k]
            .after_convergence
            .unwrap_or_else(|| panic!("leg {k}"))
    };
    let mut failures = Vec::new();
    let mut check = |ok: bool, what: String| {
        eprintln!("{} {what}", if ok { "  ok  " } else { "FAILED" });
        if !ok {
            failures.push(what);
        }
    };
    for (k, vt_leg) in speeds.iter().enumerate() {
        let st = leg(k);
        let is_fast = (vt_leg - fast).abs() < 1e-9;
        let (rms, max) = if is_fast {
            (steady_rms.hypot(t_rms), steady_max + t_peak)
        } else {
            (steady_rms, steady_max)
        };
        check(
            st.y1_rms_m <= rms,
            format!(
                "leg {k} ({vt_leg} m/s): y1 RMS {:.1} m <= {rms:.1} m",
                st.y1_rms_m
            ),
        );
        check(
            st.y1_max_m <= max,
            format!("leg {k}: y1 max {:.1} m <= {max:.1} m", st.y1_max_m),
        );
        check(
            st.psi_tilde_rms_rad <= psi_rms,
            format!(
                "leg {k}: psi~ RMS {:.2} deg <= {:.2} deg",
                st.psi_tilde_rms_rad.to_degrees(),
                psi_rms.to_degrees()
            ),
        );
        if !is_fast {
            check(
                st.bank_saturation_fraction <= 0.05,
                format!(
                    "leg {k}: bank saturated {:.1} % <= 5 % (steady bank under the limit)",
                    100.0 * st.bank_saturation_fraction
                ),
            );
        }
    }
    // The surfaces the c172x's inner loop uses stay realistic: inside
    // their linear range except for a bounded fraction of the time.
    for (name, f) in [
        ("aileron", summary.surfaces.whole_run.aileron),
        ("elevator", summary.surfaces.whole_run.elevator),
    ] {
        let f = f.unwrap();
        check(
            f.beyond_linear_fraction.unwrap() <= 0.01,
            format!(
                "{name}: beyond its linear range {:.2} % <= 1 %",
                100.0 * f.beyond_linear_fraction.unwrap()
            ),
        );
    }
    assert!(
        failures.is_empty(),
        "{} failed:\n  {}",
        failures.len(),
        failures.join("\n  ")
    );
}
