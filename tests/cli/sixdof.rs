//! The 6-DOF plant in the closed loop: a 300 s slice of the paper flight,
//! the outage sequence, and the plant's own reporting.

use gtt_jsbsim::plant::JsbsimPlant;
use gtt_sim::records::log::CsvLog;
use gtt_sim::records::summary::Summary;
use gtt_sim::runner::{RunOptions, Stop, run};
use gtt_sim::scenario::{Scenario, load};

use crate::support::{MemLog, check_outage_sequence, script};

fn plant(s: &Scenario) -> JsbsimPlant {
    JsbsimPlant::new(s).unwrap()
}

fn fly(s: &Scenario) -> (Summary, MemLog) {
    let mut p = plant(s);
    let mut log = MemLog::default();
    let report = run(s, &mut p, &mut log, RunOptions::default()).unwrap();
    assert!(matches!(report.stop, Stop::Completed), "{:?}", report.stop);
    (report.summary, log)
}

/// The first 300 s of the paper flight in 6-DOF: the approach, the
/// northbound leg and the westbound leg (the 15 m/s leg starts at 300 s).
///
/// Bounds: the kinematic derivation of `paper_flight.rs` carries over — the
/// inner loop is faster here (bank time constant ≈ 0.5 s against the
/// kinematic plant's 0.8 s) and coordinated, so the same three error
/// sources remain: the seed's Eq. 46 in wind (≈ 12 m), the target estimate
/// (≈ 17 m 1σ) and the link (≈ 1 m). After convergence on these two legs:
/// max |y₁| ≤ 63 m, y₁ RMS ≤ 19 m, ψ̃ RMS ≤ 14°. Surfaces inside their
/// linear range (15°: antex_x02's surfaces are linear to there) throughout; the bank reference at
/// its limit under 5 % of the time (the seed's Fig. 12 shows brief
/// saturation); no guard on these legs (the target is at 8 m/s, half the
/// UAV's slowest ground speed).
#[test]
fn six_dof_tracks_the_paper_flight_s_first_two_legs_within_bounds() {
    let mut s = load(&script("paper_flight_test.toml")).unwrap();
    // The first two legs (northbound, westbound): 150 + 150 = 300 s.
    s.duration_s = s.target.leg[..2].iter().map(|l| l.duration_s).sum();
    let (summary, log) = fly(&s);
    // Converged within the first leg (150 s), so that both legs are
    // judged after convergence.
    let t_conv = summary.convergence.time_s.expect("converges");
    let first_leg = s.target.leg[0].duration_s;
    assert!(t_conv < first_leg, "converged at {t_conv} s");
    for leg in summary.legs.iter().filter(|l| l.leg <= 1) {
        let st = leg.after_convergence.unwrap();
        assert!(
            st.y1_max_m <= 63.0,
            "leg {}: max |y1| {:.1} m > 63 m",
            leg.leg,
            st.y1_max_m
        );
        assert!(
            st.y1_rms_m <= 19.0,
            "leg {}: y1 RMS {:.1} m > 19 m",
            leg.leg,
            st.y1_rms_m
        );
        assert!(
            st.psi_tilde_rms_rad <= 14f64.to_radians(),
            "leg {}: ψ̃ RMS {:.1}°",
            leg.leg,
            st.psi_tilde_rms_rad.to_degrees()
        );
        eprintln!(
            "leg {}: y1 RMS {:.1} m, max {:.1} m, ψ̃ RMS {:.1}°",
            leg.leg,
            st.y1_rms_m,
            st.y1_max_m,
            st.psi_tilde_rms_rad.to_degrees()
        );
    }
    let after = summary.after_convergence.unwrap();
    assert!(
        after.bank_saturation_fraction < 0.05,
        "bank saturated {:.1} %",
        100.0 * after.bank_saturation_fraction
    );
    let linear = 15f64.to_radians();
    for row in &log.0 {
        let sf = row.surfaces().expect("the jsbsim plant reports surfaces");
        for (name, v) in [
            ("aileron", sf.aileron_rad),
            ("elevator", sf.elevator_rad),
            ("rudder", sf.rudder_rad),
        ] {
            assert!(
                v.abs() <= linear,
                "t = {:.1} s: {name} {:.1}° beyond the linear range",
                row.t_s,
                v.to_degrees()
            );
        }
        assert!((0.0..=1.0).contains(&sf.throttle));
        assert_eq!(
            row.guard.to_string(),
            "none",
            "unexpected guard at t = {:.1} s",
            row.t_s
        );
    }
    // The onboard wind estimate converges on the true 3 m/s wind: within
    // 1 m/s after the first minute (heading-and-airspeed dead reckoning
    // ignores sideslip and α, a few tenths of a m/s at 18 m/s).
    for row in log.0.iter().filter(|r| r.t_s > 60.0) {
        let err = (row.wind_est_n_mps - row.wind_n_mps).hypot(row.wind_est_e_mps - row.wind_e_mps);
        assert!(
            err < 1.0,
            "t = {:.1} s: wind estimate off by {err:.2} m/s",
            row.t_s
        );
    }
}

/// `link_outage.toml` in 6-DOF: the same watchdog sequence as on the
/// kinematic plant (`support::check_outage_sequence`), and the lost-comm
/// loiter really flies — the bank reference leaves the last command.
#[test]
fn six_dof_outage_goes_hold_lost_comm_recovery() {
    let s = load(&script("link_outage.toml")).unwrap();
    let (summary, log) = fly(&s);
    check_outage_sequence(&log.0);
    assert_eq!(summary.link.lost_comm_entries, 1);
    let held = log
        .0
        .iter()
        .find(|r| r.watchdog_state.as_str() == "hold")
        .unwrap()
        .bank_cmd_rad;
    let loiter: Vec<f64> = log
        .0
        .iter()
        .filter(|r| r.watchdog_state.as_str() == "lost-comm")
        .map(|r| r.bank_cmd_rad)
        .collect();
    assert!(
        loiter.iter().any(|b| (b - held).abs() > 0.05),
        "the loiter never changed the bank reference"
    );
}

/// Same script and seed: the same 6-DOF log, byte for byte.
#[test]
fn six_dof_runs_are_deterministic() {
    let mut s = load(&script("moderate_turbulence.toml")).unwrap();
    s.duration_s = 120.0;
    let csv = || {
        let mut p = plant(&s);
        let mut log = CsvLog::new(Vec::new()).unwrap();
        run(&s, &mut p, &mut log, RunOptions::default()).unwrap();
        log.into_inner().unwrap()
    };
    let (a, b) = (csv(), csv());
    // A whole log, so that the comparison means something: a header and
    // one row per 1/log_rate_hz over the shortened flight, both ends
    // included (was `> 50_000` bytes).
    let rows = (s.duration_s * s.log_rate_hz).round() as usize + 1;
    let lines = a.iter().filter(|&&b| b == b'\n').count();
    assert_eq!(lines, 1 + rows, "log of {} bytes", a.len());
    assert!(a == b, "two 6-DOF runs of the same script and seed differ");
}

/// The log's true wind is the air mass the aircraft flew in, turbulence
/// included: the ground velocity minus the air-relative velocity (heading
/// × true airspeed, as logged) is the logged wind within what heading ×
/// TAS leaves out of the air-relative velocity: the sideslip β and, in a
/// bank, the angle of attack's share of the velocity's direction, α sin φ,
/// V (|β| + α |sin φ|) = 18 m/s × (2° + 3.7° × sin 25°) = 1.12 m/s with
/// the turn coordinator's 2° of slip in moderate turbulence, the cruise
/// α of 3.7° and the 25° limit, as the RMS bound (twice it for the
/// maximum). The logged wind was the scripted steady wind alone: against
/// it the same flight's residual is the turbulence itself (RMS 2.1 m/s,
/// max 4.4 m/s over these 100 s).
#[test]
fn six_dof_logged_wind_includes_the_turbulence() {
    let mut s = load(&script("moderate_turbulence.toml")).unwrap();
    s.duration_s = 120.0;
    let (_, log) = fly(&s);
    let rows: Vec<_> = log.0.iter().filter(|r| r.t_s >= 20.0).collect();
    let miss: Vec<f64> = rows
        .iter()
        .map(|r| {
            let dn = r.ground_speed_mps * r.course_rad.cos()
                - r.airspeed_tas_mps * r.heading_rad.cos()
                - r.wind_n_mps;
            let de = r.ground_speed_mps * r.course_rad.sin()
                - r.airspeed_tas_mps * r.heading_rad.sin()
                - r.wind_e_mps;
            dn.hypot(de)
        })
        .collect();
    let worst = miss.iter().copied().fold(0.0, f64::max);
    let rms = (miss.iter().map(|m| m * m).sum::<f64>() / miss.len() as f64).sqrt();
    let bound = 18.0 * (2f64.to_radians() + 3.7f64.to_radians() * 25f64.to_radians().sin());
    assert!(
        rms <= bound && worst <= 2.0 * bound,
        "ground − air velocity against the logged wind: RMS {rms:.2} m/s, max {worst:.2} (bound {bound:.2}, 2× for the max)"
    );
    // And it moves with the gusts (Milspec moderate: σ ≈ 1–2 m/s).
    let mean = rows.iter().map(|r| r.wind_n_mps).sum::<f64>() / rows.len() as f64;
    let sd = (rows
        .iter()
        .map(|r| (r.wind_n_mps - mean).powi(2))
        .sum::<f64>()
        / rows.len() as f64)
        .sqrt();
    assert!(
        sd > 0.3,
        "the logged north wind barely moves: σ {sd:.2} m/s"
    );
}
