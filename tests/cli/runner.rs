//! The runner end to end: the watchdog's hold → lost-comm → recovery
//! around a scripted outage, and a plant failure that keeps the log.

use gtt_sim::aircraft::plant::{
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
fn kinematic_outage_goes_hold_lost_comm_recovery() {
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
    // The first telemetry after the outage is sent at 310 s and reaches
    // the ground 0.4 ± 0.1 s later; its command arrives 0.4 ± 0.1 s after
    // that: 310.6–311.0 s, the first of the two packets recovery needs.
    // The window adds 0.2 s each side for the log's 0.1 s rows and the
    // step the watchdog acts on.
    assert!(
        recovering.is_some_and(|t| (310.2..=311.2).contains(&t) && t < normal),
        "recovering at {recovering:?}"
    );
    // Before the outage (300 s, less the last packet's 1 s period) and
    // after the first 10 s of start-up, the watchdog only ever holds
    // briefly for a late packet: never lost-comm or recovering.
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
    // The plant fails on the first advance past fail_at_s: within one of
    // the runner's advances (at most a log period, 1/log_rate_hz) of it.
    let period = 1.0 / s.log_rate_hz;
    let fail_at_s = plant.fail_at_s;
    assert!(
        (fail_at_s..fail_at_s + 2.0 * period).contains(t_s),
        "failed at {t_s}"
    );
    assert!(error.to_string().contains("test failure"));
    // Rows up to the failure were logged: one per log period from t = 0,
    // fail_at_s · log_rate_hz of them, plus t = 0 and the row of the
    // failing advance at most.
    assert_eq!(log.0.len(), report.rows);
    let rows = (fail_at_s * s.log_rate_hz).round() as usize;
    assert!(
        (rows..=rows + 2).contains(&report.rows),
        "{} rows",
        report.rows
    );
    assert!(!report.summary.complete);
    assert!(
        report
            .summary
            .stop_reason
            .as_deref()
            .unwrap()
            .contains(&format!("failed at t = {fail_at_s}"))
    );
}
