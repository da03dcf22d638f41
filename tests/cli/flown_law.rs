//! A law brought by the caller (`RunOptions::law`), flown in place of the
//! script's: the seam a Python law and an external process both use.
//!
//! - the seed's law, wrapped as a caller's law, flies the paper flight
//!   row for row as the built-in law does, on the ground and onboard;
//! - its error stops the flight, naming the law, the time and the text,
//!   and what was logged is kept;
//! - a command that is not a number, or out of range, is refused with the
//!   time and the value;
//! - an airspeed command reaches the inner loop.

use gtt_guidance::{MovingPathLaw, TrackingInput, TrackingLaw};
use gtt_sim::aircraft::plant::KinematicPlant;
use gtt_sim::records::log::LogRow;
use gtt_sim::runner::{FlownLaw, LawCommand, LawFailure, RunFailure, RunOptions, Stop, run};
use gtt_sim::scenario::{Placement, Scenario, load};

use crate::support::{MemLog, script};

/// What a test does to a law's answer.
type Spoil = fn(&mut LawCommand) -> Result<(), String>;

/// The seed's law as a caller's law, with something done to its answer
/// from `from_s` on.
struct Wrapped {
    law: MovingPathLaw,
    calls: Vec<f64>,
    from_s: f64,
    spoil: fn(&mut LawCommand) -> Result<(), String>,
}

impl FlownLaw for Wrapped {
    fn name(&self) -> &str {
        "my-law"
    }

    fn command(&mut self, t_s: f64, input: &TrackingInput) -> Result<LawCommand, String> {
        self.calls.push(t_s);
        let turn = self.law.command(input).map_err(|e| e.to_string())?;
        let mut cmd = LawCommand {
            turn,
            airspeed_mps: None,
        };
        if t_s >= self.from_s {
            (self.spoil)(&mut cmd)?;
        }
        Ok(cmd)
    }
}

fn seed_law(
    s: &Scenario,
    from_s: f64,
    spoil: fn(&mut LawCommand) -> Result<(), String>,
) -> Wrapped {
    let gtt_sim::ground::laws::LawSpec::MovingPath(spec) = &s.guidance.law else {
        panic!("the paper flight flies the moving-path law");
    };
    Wrapped {
        law: MovingPathLaw::new(spec.params(&s.guidance)).unwrap(),
        calls: Vec::new(),
        from_s,
        spoil,
    }
}

fn fly(s: &Scenario, law: Option<Wrapped>) -> (Vec<LogRow>, Stop) {
    let mut plant = KinematicPlant::new(s);
    let mut log = MemLog::default();
    let opts = RunOptions {
        law: law.map(|l| Box::new(l) as Box<dyn FlownLaw>),
        ..RunOptions::default()
    };
    let report = run(s, &mut plant, &mut log, opts).unwrap();
    (log.0, report.stop)
}

fn paper(placement: Placement) -> Scenario {
    let mut s = load(&script("paper_flight_test.toml")).unwrap();
    s.guidance.placement = placement;
    s
}

fn untouched(_: &mut LawCommand) -> Result<(), String> {
    Ok(())
}

#[test]
fn the_seed_s_law_as_a_caller_s_law_flies_the_built_in_s_flight_row_for_row() {
    for placement in [Placement::Ground, Placement::Onboard] {
        let s = paper(placement);
        let (built_in, stop) = fly(&s, None);
        assert!(matches!(stop, Stop::Completed), "{stop:?}");
        let (flown, stop) = fly(&s, Some(seed_law(&s, f64::INFINITY, untouched)));
        assert!(matches!(stop, Stop::Completed), "{stop:?}");
        assert_eq!(flown.len(), built_in.len());
        assert!(
            flown == built_in,
            "{placement:?}: the caller's law flew differently"
        );
    }
}

/// The failure of a spoiled law at 30 s: the run stopped there, with the
/// rows logged before it kept.
fn failure_of(spoil: fn(&mut LawCommand) -> Result<(), String>) -> (LawFailure, Vec<LogRow>) {
    let s = paper(Placement::Ground);
    let (rows, stop) = fly(&s, Some(seed_law(&s, 30.0, spoil)));
    let Stop::Failed {
        t_s,
        error: RunFailure::Law(f),
    } = stop
    else {
        panic!("the run did not stop on the law: {stop:?}");
    };
    assert_eq!(t_s.to_bits(), f.t_s.to_bits());
    assert!(f.t_s >= 30.0 && f.t_s < 31.5, "{f:?}");
    assert_eq!(f.law, "my-law");
    assert!(
        rows.len() > 100 && rows.iter().all(|r| r.t_s <= f.t_s),
        "{}",
        rows.len()
    );
    (f, rows)
}

#[test]
fn a_caller_s_law_that_fails_stops_the_flight_naming_it_and_keeps_the_log() {
    let (f, _) =
        failure_of(|_| Err("Traceback (most recent call last):\n  ZeroDivisionError".into()));
    assert!(f.message.contains("ZeroDivisionError"), "{f}");
    let text = f.to_string();
    assert!(
        text.starts_with("the law `my-law` failed at t = 30"),
        "{text}"
    );
}

#[test]
fn commands_that_are_not_numbers_in_range_are_refused_with_the_time_and_the_value() {
    let cases: [(Spoil, &str); 5] = [
        (
            |c| {
                c.turn.bank_cmd_rad = f64::NAN;
                Ok(())
            },
            "bank command NaN rad refused",
        ),
        (
            |c| {
                c.turn.bank_cmd_rad = f64::INFINITY;
                Ok(())
            },
            "bank command inf rad refused",
        ),
        (
            |c| {
                c.turn.bank_cmd_rad = -1.5;
                Ok(())
            },
            "bank command -1.5 rad refused",
        ),
        (
            |c| {
                c.turn.psidot_cmd_rps = f64::NAN;
                Ok(())
            },
            "course-rate command NaN rad/s refused",
        ),
        (
            |c| {
                c.airspeed_mps = Some(120.25);
                Ok(())
            },
            "airspeed command 120.25 m/s refused",
        ),
    ];
    for (spoil, expected) in cases {
        let (f, _) = failure_of(spoil);
        assert!(f.message.starts_with(expected), "{f}");
    }
}

#[test]
fn a_caller_s_airspeed_command_reaches_the_inner_loop() {
    let s = paper(Placement::Onboard);
    let (rows, stop) = fly(
        &s,
        Some(seed_law(&s, 20.0, |c| {
            c.airspeed_mps = Some(21.5);
            Ok(())
        })),
    );
    assert!(matches!(stop, Stop::Completed), "{stop:?}");
    let before = rows.iter().find(|r| r.t_s >= 10.0).unwrap();
    let after = rows.iter().find(|r| r.t_s >= 25.0).unwrap();
    assert_eq!(
        before.airspeed_cmd_mps.to_bits(),
        s.aircraft.airspeed_mps.to_bits()
    );
    assert_eq!(after.airspeed_cmd_mps.to_bits(), 21.5f64.to_bits());
}
