//! The recorder is passive (regression: logging the 6-DOF paper flight at
//! 20 Hz instead of 10 Hz moved the UAV's track by up to 0.45 m and changed
//! the time in `hold` from 22.56 to 23.99 s, because the plant's wind
//! estimator and the watchdog were updated at every log tick).
//!
//! The same script and seed flown at several log rates gives the same
//! values at the instants the logs share and the same summary. A log rate
//! the plant's step rate is not a whole multiple of is refused, located in
//! the script.

use gtt_analysis::RunLog;
use gtt_jsbsim::plant::JsbsimPlant;
use gtt_sim::aircraft::plant::{KinematicPlant, Plant};
use gtt_sim::records::log::LogRow;
use gtt_sim::records::summary::Summary;
use gtt_sim::runner::{RunOptions, SetupError, Stop, run};
use gtt_sim::scenario::{Scenario, load};

use crate::support::{MemLog, TempDir, run as gtt, script, stderr};

fn fly(s: &Scenario, plant: &mut dyn Plant) -> (Vec<LogRow>, Summary) {
    let (rows, summary, _) = fly_with_envelope(s, plant);
    (rows, summary)
}

/// [`fly`], with the surfaces' envelope (`surfaces.csv`) as a run writes
/// it.
fn fly_with_envelope(s: &Scenario, plant: &mut dyn Plant) -> (Vec<LogRow>, Summary, String) {
    let mut log = MemLog::default();
    let report = run(s, plant, &mut log, RunOptions::default()).unwrap();
    assert!(matches!(report.stop, Stop::Completed), "{:?}", report.stop);
    let envelope = report.envelope.to_csv().unwrap_or_default();
    (log.0, report.summary, envelope)
}

/// Flies `s` at each log rate and checks every log against the first at
/// the instants they share (every 1/rates[0] s), and every summary against
/// the first (but for the log rate it records).
fn check_passive(s: &Scenario, rates: &[f64], mut plant: impl FnMut(&Scenario) -> Box<dyn Plant>) {
    let runs: Vec<(f64, Vec<LogRow>, Summary)> = rates
        .iter()
        .map(|&r| {
            let mut s = s.clone();
            s.log_rate_hz = r;
            let mut p = plant(&s);
            let (rows, summary) = fly(&s, p.as_mut());
            (r, rows, summary)
        })
        .collect();
    let (base_rate, base, base_summary) = &runs[0];
    // The common instants: the slowest log's rows, one per 1/rate over
    // the flight, both ends included (was `> 100`).
    assert_eq!(
        base.len(),
        (s.duration_s * base_rate).round() as usize + 1,
        "{} rows",
        base.len()
    );
    for (rate, rows, summary) in &runs[1..] {
        let every = (rate / base_rate).round() as usize;
        assert_eq!(
            rows.len(),
            (base.len() - 1) * every + 1,
            "{rate} Hz: row count"
        );
        for (k, want) in base.iter().enumerate() {
            let got = &rows[k * every];
            assert_eq!(
                got, want,
                "{rate} Hz differs from {base_rate} Hz at t = {} s",
                want.t_s
            );
        }
        let mut same = summary.clone();
        same.log_rate_hz = *base_rate;
        assert_eq!(
            &same, base_summary,
            "{rate} Hz: the summary changed with the log rate"
        );
    }
}

/// The kinematic plant steps at 50 Hz: 5, 10, 25 and 50 Hz logs.
#[test]
fn kinematic_log_rate_changes_nothing() {
    let s = load(&script("paper_flight_test.toml")).unwrap();
    check_passive(&s, &[5.0, 10.0, 25.0, 50.0], |s| {
        Box::new(KinematicPlant::new(s))
    });
}

/// The 6-DOF plant steps at 120 Hz: 5, 10, 20 and 60 Hz logs, the paper
/// flight in full (its link loss, jitter and GPS noise all drawn).
#[test]
fn six_dof_log_rate_changes_nothing() {
    let s = load(&script("paper_flight_test.toml")).unwrap();
    check_passive(&s, &[5.0, 10.0, 20.0, 60.0], |s| {
        Box::new(JsbsimPlant::new(s).unwrap())
    });
}

/// The surface figures are the plant's, not the log's. The
/// 6-DOF paper flight's first 160 s (two legs) logged at 5, 10 and 120 Hz has the same
/// figures to the bit; measured from the 120 Hz log (every plant step) by
/// `gtt compare`'s meter they are the summary's exactly, and from the
/// 10 Hz log they understate the aileron's wear (why the summary measures
/// at every step): its rate RMS by more than a tenth (2.39 against 3.07
/// °/s), its total variation never overstated (63.7 against 65.7 °/min:
/// with the bank reference shaped onboard the aileron is smooth enough
/// that 10 Hz misses little of its travel; unshaped, the 1 Hz steps made
/// it 2.5 times the 10 Hz figure). The surfaces' envelope, which the surfaces figure
/// draws, is the same at every log rate, peaks at the summary's maximum,
/// and its buckets hold the 120 Hz log's extremes.
#[test]
fn surface_figures_do_not_depend_on_the_log_rate() {
    let mut s = load(&script("paper_flight_test.toml")).unwrap();
    s.duration_s = 160.0;
    let (runs, envelopes): (Vec<(Vec<LogRow>, Summary)>, Vec<String>) = [5.0, 10.0, 120.0]
        .into_iter()
        .map(|rate| {
            let mut s = s.clone();
            s.log_rate_hz = rate;
            let (rows, summary, envelope) =
                fly_with_envelope(&s, &mut JsbsimPlant::new(&s).unwrap());
            ((rows, summary), envelope)
        })
        .unzip();
    check_envelope(&envelopes, &runs[2]);
    let base = &runs[0].1.surfaces;
    assert!(
        (base.sample_rate_hz - 120.0).abs() < 1e-9,
        "{}",
        base.sample_rate_hz
    );
    let aileron = base.whole_run.aileron.expect("6-DOF runs have an aileron");
    // One sample per plant step (the 120 Hz checked above) over the
    // shortened flight, both ends included.
    let steps = (s.duration_s * base.sample_rate_hz).round() as u64;
    assert_eq!(aileron.samples, steps + 1);
    // The legs that start within the flight (the first is 150 s long: two).
    let mut start = 0.0;
    let mut started = 0;
    for leg in &s.target.leg {
        if start < s.duration_s {
            started += 1;
        }
        start += leg.duration_s;
    }
    assert_eq!(base.legs.len(), started, "legs in {} s", s.duration_s);
    for (rows, summary) in &runs[1..] {
        assert_eq!(&summary.surfaces, base, "{} rows", rows.len());
    }
    let limits = gtt_analysis::compare::limits_of(&runs[0].1.frame);
    let full = gtt_analysis::compare::from_log(&RunLog::from_rows(runs[2].0.clone()), &limits);
    assert_eq!(full, base.whole_run, "the 120 Hz log measured by compare");
    let coarse = gtt_analysis::compare::from_log(&RunLog::from_rows(runs[1].0.clone()), &limits)
        .aileron
        .unwrap();
    assert!(
        coarse.tv_per_min <= aileron.tv_per_min && coarse.rate_rms < 0.9 * aileron.rate_rms,
        "10 Hz log: TV {:.1} vs {:.1} deg/min, rate RMS {:.2} vs {:.2} deg/s",
        coarse.tv_per_min,
        aileron.tv_per_min,
        coarse.rate_rms,
        aileron.rate_rms
    );
}

/// The envelopes flown at several log rates are one, and that of `run`
/// (logged at every plant step) peaks at its summary's aileron maximum,
/// each bucket's extremes those of the log's rows in it.
fn check_envelope(envelopes: &[String], (rows, summary): &(Vec<LogRow>, Summary)) {
    assert!(
        envelopes.iter().all(|e| e == &envelopes[0]),
        "the envelope changed with the log rate"
    );
    let dir = TempDir::new("envelope");
    let path = dir.path().join(gtt_sim::records::envelope::FILE);
    std::fs::write(&path, &envelopes[0]).unwrap();
    let buckets = gtt_sim::records::envelope::read(&path).unwrap();
    let deg = |r: f64| r.to_degrees();
    let peak = buckets
        .iter()
        .filter_map(|b| b.range_deg[0])
        .map(|(lo, hi)| lo.abs().max(hi.abs()))
        .fold(0.0, f64::max);
    let max = summary.surfaces.whole_run.aileron.unwrap().max_abs;
    // The same samples, the same arithmetic: equal to the bit.
    assert_eq!(
        peak.to_bits(),
        max.to_bits(),
        "the envelope's aileron peak {peak} against the summary's {max}"
    );
    for b in &buckets {
        let (lo, hi) = rows
            .iter()
            .filter(|r| (b.start_s..=b.end_s).contains(&r.t_s))
            .filter_map(|r| r.aileron_rad.map(deg))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(v), h.max(v))
            });
        let (want_lo, want_hi) = b.range_deg[0].unwrap();
        assert!(
            (lo - want_lo).abs() < 1e-9 && (hi - want_hi).abs() < 1e-9,
            "bucket {}..{} s: log {lo}..{hi}, envelope {want_lo}..{want_hi}",
            b.start_s,
            b.end_s
        );
    }
}

/// 20 Hz on the kinematic plant's 50 Hz and 50 Hz on the 6-DOF plant's
/// 120 Hz do not fall on whole steps; 1000 Hz exceeds both. Each is refused
/// before the flight, naming the script's line and the rates allowed.
#[test]
fn a_log_rate_off_the_plant_step_is_refused() {
    let mut s = load(&script("still_target.toml")).unwrap();
    for rate in [20.0, 1000.0] {
        s.log_rate_hz = rate;
        let mut p = KinematicPlant::new(&s);
        let err = run(&s, &mut p, &mut MemLog::default(), RunOptions::default()).unwrap_err();
        assert!(
            matches!(
                err,
                SetupError::Rate {
                    field: "log_rate_hz",
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("50 Hz step rate"), "{err}");
    }
    let dir = TempDir::new("lograte");
    let bad = dir.path().join("bad_rate.toml");
    let text = std::fs::read_to_string(script("still_target.toml"))
        .unwrap()
        .replacen("duration_s = 600", "duration_s = 600\nlog_rate_hz = 50", 1);
    assert!(text.contains("log_rate_hz = 50"));
    std::fs::write(&bad, &text).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("log_rate_hz"))
        .unwrap()
        + 1;
    let o = gtt(&[
        "fly",
        bad.to_str().unwrap(),
        "--out",
        dir.path().join("out").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains(&format!("bad_rate.toml:{line}:"))
            && e.contains("field `log_rate_hz`")
            && e.contains("120 Hz step rate")
            && e.contains("60"),
        "{e}"
    );
}
