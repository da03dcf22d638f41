//! The runner end to end: the watchdog's hold → lost-comm → recovery
//! around a scripted outage, and a plant failure that keeps the log.

use gtt_sim::plant::{
    AutopilotCommand, Environment, KinematicPlant, Plant, PlantError, PlantState, StepSample,
};
use gtt_sim::runner::{RunOptions, Stop, run};
use gtt_sim::scenario::load;

use crate::support::{MemLog, check_outage_sequence, script};

/// `link_outage.toml` on the kinematic plant: hold → lost-comm →
/// recovery (the windows are derived in `support::check_outage_sequence`),
/// with a `recovering` state between lost-comm and normal (two packets are
/// needed).
#[test]
fn outage_goes_hold_lost_comm_recovery() {
    let s = load(&script("link_outage.toml")).unwrap();
    let mut plant = KinematicPlant::new(&s);
    let mut log = MemLog::default();
    let report = run(&s, &mut plant, &mut log, RunOptions::default()).unwrap();
    assert!(matches!(report.stop, Stop::Completed));
    let (_, lost, normal) = check_outage_sequence(&log.0);
    let recovering = log
        .0
        .iter()
        .find(|r| r.t_s >= lost && r.watchdog_state.as_str() == "recovering")
        .map(|r| r.t_s);
    assert!(
        recovering.is_some_and(|t| (310.2..=311.2).contains(&t) && t < normal),
        "recovering at {recovering:?}"
    );
    assert!(
        log.0
            .iter()
            .filter(|r| r.t_s < 299.0 && r.t_s > 10.0)
            .all(|r| r.watchdog_state.as_str() == "normal" || r.watchdog_state.as_str() == "hold")
    );
    assert_eq!(report.summary.link.lost_comm_entries, 1);
}

/// A plant that fails at a given time, for the runner's error path.
struct FailingPlant {
    inner: KinematicPlant,
    t_s: f64,
    fail_at_s: f64,
}

impl Plant for FailingPlant {
    fn name(&self) -> &'static str {
        "failing"
    }
    fn step_s(&self) -> f64 {
        self.inner.step_s()
    }
    fn state(&self) -> PlantState {
        self.inner.state()
    }
    fn command(&mut self, cmd: &AutopilotCommand) {
        self.inner.command(cmd);
    }
    fn advance(
        &mut self,
        steps: u32,
        env: &Environment,
        trace: &mut Vec<StepSample>,
    ) -> Result<(), PlantError> {
        self.t_s += f64::from(steps) * self.step_s();
        if self.t_s > self.fail_at_s {
            return Err(PlantError::Diverged {
                plant: "failing",
                t_s: self.t_s,
                reason: "test failure".into(),
            });
        }
        self.inner.advance(steps, env, trace)
    }
}

#[test]
fn a_plant_failure_keeps_the_log_and_a_partial_summary() {
    let s = load(&script("still_target.toml")).unwrap();
    let mut plant = FailingPlant {
        inner: KinematicPlant::new(&s),
        t_s: 0.0,
        fail_at_s: 42.0,
    };
    let mut log = MemLog::default();
    let report = run(&s, &mut plant, &mut log, RunOptions::default()).unwrap();
    let Stop::Failed { t_s, error } = &report.stop else {
        panic!("expected a failure, got {:?}", report.stop)
    };
    assert!((42.0..42.2).contains(t_s), "failed at {t_s}");
    assert!(error.to_string().contains("test failure"));
    // Rows up to the failure were logged (10 Hz from t = 0).
    assert_eq!(log.0.len(), report.rows);
    assert!((420..=422).contains(&report.rows), "{} rows", report.rows);
    assert!(!report.summary.complete);
    assert!(
        report
            .summary
            .stop_reason
            .as_deref()
            .unwrap()
            .contains("failed at t = 42")
    );
}
