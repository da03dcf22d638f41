//! A sensor added to the loop from outside the crates, in this one file:
//! a barometric altimeter (a first-order static-pressure lag on the true
//! altitude, then white noise on each reading) with its own section of
//! settings, its own state and random stream, wired in by one line
//! (`RunOptions::sensors`), its figures landing in the summary's
//! `sensors`. What it shows:
//!
//! - the loop takes a new stage with no change to gtt (the stage, its
//!   settings, its wiring and its summary figures are all here);
//! - the added stage is passive: the flight's log and summary are the same
//!   with it as without;
//! - its readings are what its model says: the count its rate gives over
//!   the script's duration, the noise it was given, the lag's step
//!   response.

use gtt_sim::aircraft::plant::KinematicPlant;
use gtt_sim::records::log::LogRow;
use gtt_sim::records::summary::Summary;
use gtt_sim::rng::Rng;
use gtt_sim::runner::board::Board;
use gtt_sim::runner::clock::{Clock, Tick, Timer};
use gtt_sim::runner::stage::Observer;
use gtt_sim::runner::{RunFailure, RunOptions, Stop, run};
use gtt_sim::scenario::{Scenario, load};

use crate::support::{MemLog, script};

/// The altimeter's settings, as a script section would give them.
#[derive(Debug, Clone, Copy, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct AltimeterSpec {
    /// Readings per second.
    rate_hz: f64,
    /// Standard deviation of each reading's noise, m.
    noise_m: f64,
    /// Time constant of the static-pressure lag, s.
    lag_s: f64,
}

const SECTION: &str = "
rate_hz = 10.0
noise_m = 1.5
lag_s = 0.8
";

/// The first-order lag, exact over a sample of `dt_s`.
#[derive(Debug, Clone, Copy)]
struct Lag {
    tau_s: f64,
    state: Option<f64>,
}

impl Lag {
    fn step(&mut self, input: f64, dt_s: f64) -> f64 {
        let k = 1.0 - (-dt_s / self.tau_s).exp();
        let y = self.state.map_or(input, |y| y + k * (input - y));
        self.state = Some(y);
        y
    }
}

/// The altimeter: it samples the aircraft's true altitude and keeps the
/// statistics of its error.
struct Altimeter {
    spec: AltimeterSpec,
    tick: Timer,
    lag: Lag,
    rng: Rng,
    samples: u64,
    sum_sq_error: f64,
}

impl Altimeter {
    fn new(spec: AltimeterSpec, seed: u64, clock: Clock) -> Self {
        Self {
            spec,
            tick: Timer::at_rate(clock, spec.rate_hz),
            lag: Lag {
                tau_s: spec.lag_s,
                state: None,
            },
            rng: Rng::stream(seed, "barometric-altimeter"),
            samples: 0,
            sum_sq_error: 0.0,
        }
    }
}

impl Observer for Altimeter {
    fn due(&self, now: Tick) -> bool {
        self.tick.due(now)
    }

    fn observe(&mut self, _now: Tick, board: &Board) -> Result<(), RunFailure> {
        self.tick.fire();
        let truth = board.aircraft.alt_m;
        let reading =
            self.lag.step(truth, 1.0 / self.spec.rate_hz) + self.spec.noise_m * self.rng.normal();
        self.samples += 1;
        self.sum_sq_error += (reading - truth).powi(2);
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        self.tick.next_after(now)
    }

    fn summarize(&self, _board: &Board, summary: &mut Summary) {
        let rms = (self.sum_sq_error / self.samples.max(1) as f64).sqrt();
        summary.sensors.insert(
            "barometric_altimeter".into(),
            [
                ("samples".to_owned(), self.samples as f64),
                ("error_rms_m".to_owned(), rms),
            ]
            .into(),
        );
    }
}

/// Flies `s` on the kinematic plant, with the altimeter or without.
fn fly(s: &Scenario, altimeter: Option<AltimeterSpec>) -> (Vec<LogRow>, Summary) {
    let mut plant = KinematicPlant::new(s);
    let clock = Clock::new(gtt_sim::aircraft::plant::Plant::step_s(&plant));
    let mut log = MemLog::default();
    let opts = RunOptions {
        sensors: altimeter
            .map(|a| Box::new(Altimeter::new(a, s.seed, clock)) as Box<dyn Observer>)
            .into_iter()
            .collect(),
        ..RunOptions::default()
    };
    let report = run(s, &mut plant, &mut log, opts).unwrap();
    assert!(matches!(report.stop, Stop::Completed), "{:?}", report.stop);
    (log.0, report.summary)
}

#[test]
fn an_added_altimeter_is_passive_and_reads_as_its_model_says() {
    let spec: AltimeterSpec = toml::from_str(SECTION).unwrap();
    let s = load(&script("paper_flight_test.toml")).unwrap();
    let (bare_log, bare) = fly(&s, None);
    let (log, with) = fly(&s, Some(spec));
    // Passive: the same flight, row for row; the summary differs only by
    // the altimeter's figures.
    assert_eq!(log, bare_log, "the altimeter changed the flight");
    let mut without = with.clone();
    let figures = without.sensors.remove("barometric_altimeter").unwrap();
    assert!(without.sensors.is_empty() && bare.sensors.is_empty());
    assert_eq!(without, bare, "the altimeter changed the summary");
    // One reading at t = 0 and one every 1/rate_hz to the end, inclusive.
    let expected = (s.duration_s * spec.rate_hz).round() + 1.0;
    assert!(
        (figures["samples"] - expected).abs() < 0.5,
        "{} readings, expected {expected}",
        figures["samples"]
    );
    // The kinematic plant holds its altitude exactly, so the lag adds no
    // error and the readings' error is the noise alone: its RMS over n
    // readings has a relative standard error of 1/√(2n) (1.1 % for the
    // paper flight's 8 201); 5 % is more than four of them.
    let rms = figures["error_rms_m"];
    assert!(
        (rms / spec.noise_m - 1.0).abs() < 0.05,
        "error RMS {rms:.3} m against noise {} m",
        spec.noise_m
    );
}

/// The lag's step response is 1 − e^(−t/τ) at every sample, whatever the
/// sample period: 63.2 % after one time constant.
#[test]
fn the_altimeter_lag_follows_a_step_as_a_first_order_system() {
    for dt in [0.01, 0.1, 0.4] {
        let mut lag = Lag {
            tau_s: 0.8,
            state: Some(0.0),
        };
        let mut t = 0.0;
        while t < 4.0 - 1e-9 {
            let y = lag.step(10.0, dt);
            t += dt;
            let want = 10.0 * (1.0 - (-t / 0.8f64).exp());
            assert!(
                (y - want).abs() < 1e-9,
                "dt {dt}: {y} at {t} s, want {want}"
            );
        }
    }
    let mut fresh = Lag {
        tau_s: 0.8,
        state: None,
    };
    assert!((fresh.step(200.0, 0.1) - 200.0).abs() < 1e-12);
}
