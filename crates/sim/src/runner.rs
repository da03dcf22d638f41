//! The closed loop: the only place where the law and the plant meet.
//!
//! Time runs on the plant's step grid. At each event — a log tick, a
//! telemetry send, a target GPS fix or its arrival, a packet arrival, an
//! onboard control tick, a wind change — the runner does what is due in
//! this order: sample the target's GPS and feed arrived fixes to the
//! estimator; send telemetry; run the law at the ground station for every
//! telemetry packet that arrived and send its command up; deliver command
//! packets to the onboard watchdog; choose the inner loop's references;
//! log. Between events the plant advances in one call, so a costly plant
//! does no work it need not.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};

use gtt_guidance::law::STANDARD_GRAVITY_MPS2;
use gtt_guidance::{
    GuidanceError, LgvfLaw, LgvfParams, MovingPathLaw, MovingPathParams, OrbitFollower,
    OrbitParams, TargetKinematics, TrackingInput, TrackingLaw, TurnCommand,
};

use crate::link::{Channel, read_latency_trace};
use crate::log::{LogRow, LogSink};
use crate::plant::{AutopilotCommand, Environment, Plant, PlantError, PlantState};
use crate::scenario::{LawKind, Scenario};
use crate::sensing::{TargetEstimator, TargetGps};
use crate::summary::{
    Convergence, ErrorStats, LinkSummary, Sample, Summary, convergence_time, legs,
};
use crate::target::{self, TargetError, TargetMotion, TargetState};
use crate::watchdog::{Watchdog, WatchdogState};
use crate::wind::WindField;

/// Onboard control rate (watchdog and lost-comm loiter), Hz.
const ONBOARD_RATE_HZ: f64 = 10.0;

/// Why a run could not start.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The law's parameters are invalid.
    #[error("guidance: {0}")]
    Law(#[from] GuidanceError),
    /// The target could not be built.
    #[error(transparent)]
    Target(#[from] TargetError),
    /// A latency trace could not be read.
    #[error("link.latency_csv: {0}")]
    LatencyTrace(#[from] crate::csvin::CsvError),
}

/// How a run ended.
#[derive(Debug)]
pub enum Stop {
    /// It reached its duration.
    Completed,
    /// The interrupt flag was raised.
    Interrupted {
        /// Simulation time when it stopped, s.
        t_s: f64,
    },
    /// The plant failed or the log could not be written.
    Failed {
        /// Simulation time when it stopped, s.
        t_s: f64,
        /// What failed.
        error: RunFailure,
    },
}

/// A failure during a run.
#[derive(Debug, thiserror::Error)]
pub enum RunFailure {
    /// The plant diverged or crashed.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// The log could not be written.
    #[error("writing the log: {0}")]
    Log(#[from] std::io::Error),
}

/// A finished (or stopped) run.
#[derive(Debug)]
pub struct RunReport {
    /// Figures of what was simulated; `complete` is false if it stopped
    /// early.
    pub summary: Summary,
    /// How it ended.
    pub stop: Stop,
    /// Log rows written.
    pub rows: usize,
}

/// Options of a run.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Raised (e.g. by Ctrl-C) to stop the run at the next event.
    pub interrupt: Option<&'a AtomicBool>,
    /// Called at every log tick with the simulation time.
    pub progress: Option<&'a mut dyn FnMut(f64)>,
}

/// Builds the law a script selects.
pub fn build_law(s: &Scenario) -> Result<Box<dyn TrackingLaw>, GuidanceError> {
    let g = &s.guidance;
    let bank_limit_rad = g.bank_limit_deg.to_radians();
    match g.law {
        LawKind::MovingPath => Ok(Box::new(MovingPathLaw::new(metric_params(s))?)),
        LawKind::Lgvf => {
            let mut p = LgvfParams::new(g.radius_m, g.direction);
            p.bank_limit_rad = bank_limit_rad;
            p.k_course_rps = g.k_course_rps.unwrap_or(p.k_course_rps);
            Ok(Box::new(LgvfLaw::new(p)?))
        }
        LawKind::Orbit => {
            let mut p = OrbitParams::new(g.radius_m, g.direction);
            p.bank_limit_rad = bank_limit_rad;
            p.k_course_rps = g.k_course_rps.unwrap_or(p.k_course_rps);
            p.k_orbit = g.k_orbit.unwrap_or(p.k_orbit);
            Ok(Box::new(OrbitFollower::new(p)?))
        }
    }
}

/// The moving-path parameters of a script: the law's, and the yardstick
/// every law's y₁ and ψ̃ are measured with.
pub fn metric_params(s: &Scenario) -> MovingPathParams {
    let g = &s.guidance;
    MovingPathParams {
        radius_m: g.radius_m,
        direction: g.direction,
        g1: g.g1,
        g2: g.g2,
        bank_limit_rad: g.bank_limit_deg.to_radians(),
        ground_speed: g.ground_speed,
        turn: g.turn,
        gravity_mps2: STANDARD_GRAVITY_MPS2,
    }
}

struct Telemetry {
    seq: u64,
    sample_s: f64,
    arrival_k: u64,
    state: PlantState,
}

struct CommandPacket {
    seq: u64,
    telemetry_sample_s: f64,
    arrival_k: u64,
    cmd: TurnCommand,
}

/// The truth as the law would see it with perfect knowledge.
fn truth_input(p: &PlantState, wind: [f64; 3], target: &TargetState) -> TrackingInput {
    TrackingInput {
        uav_n_m: p.n_m,
        uav_e_m: p.e_m,
        course_rad: p.course_rad,
        airspeed_mps: p.airspeed_mps.max(1.0),
        wind_n_mps: wind[0],
        wind_e_mps: wind[1],
        target: TargetEstimator::Truth
            .estimate(0.0, target)
            .unwrap_or_default(),
    }
}

/// Runs a scenario on a plant, writing rows to `log`.
///
/// Setup problems (bad law parameters, unreadable track or latency files)
/// are errors; everything after that — completion, interruption, plant
/// failure — is a [`RunReport`] whose summary covers what was simulated.
pub fn run(
    s: &Scenario,
    plant: &mut dyn Plant,
    log: &mut dyn LogSink,
    mut opts: RunOptions<'_>,
) -> Result<RunReport, SetupError> {
    let law = build_law(s)?;
    let metric = MovingPathLaw::new(metric_params(s))?;
    let lost_comm_law = OrbitFollower::new(OrbitParams {
        bank_limit_rad: s.guidance.bank_limit_deg.to_radians(),
        ..OrbitParams::new(s.link.lost_comm.radius_m, s.link.lost_comm.direction)
    })?;
    let lost_comm_centre = TargetKinematics {
        n_m: s.link.lost_comm.north_m,
        e_m: s.link.lost_comm.east_m,
        ..Default::default()
    };
    let mut target: Box<dyn TargetMotion> = target::build(&s.target)?;
    let trace = s
        .link
        .latency_csv
        .as_deref()
        .map(read_latency_trace)
        .transpose()?;
    let mut down = Channel::new(&s.link, trace.clone(), s.seed, "downlink");
    let mut up = Channel::new(&s.link, trace, s.seed, "uplink");
    let mut gps = TargetGps::new(&s.target, s.seed);
    let mut estimator = TargetEstimator::new(&s.target);
    let wind = WindField::new(&s.wind);
    let mut watchdog = Watchdog::new(1.0 / s.link.rate_hz, s.link.hold_s, s.link.recovery_packets);

    let dt = plant.step_s();
    let to_k = |t: f64| (t / dt - 1e-9).ceil().max(0.0) as u64;
    let end_k = to_k(s.duration_s);
    let log_every_s = 1.0 / s.log_rate_hz;
    let link_every_s = 1.0 / s.link.rate_hz;
    let onboard_every_s = 1.0 / ONBOARD_RATE_HZ;
    let wind_changes: Vec<u64> = wind.change_times().into_iter().map(to_k).collect();

    let nominal = AutopilotCommand {
        bank_rad: 0.0,
        airspeed_mps: s.aircraft.airspeed_mps,
        altitude_m: s.aircraft.altitude_m,
    };
    plant.command(&nominal);
    let mut applied = nominal;
    let mut applied_saturated = false;
    let mut applied_latency: Option<f64> = None;
    let mut ground_cmd = TurnCommand {
        psidot_cmd_rps: 0.0,
        bank_cmd_rad: 0.0,
        bank_saturated: false,
        guards: Default::default(),
    };
    let mut ground_evaluated = false;
    let mut loiter_bank = 0.0;

    let mut downq: Vec<Telemetry> = Vec::new();
    let mut upq: Vec<CommandPacket> = Vec::new();
    let (mut tx_seq, mut last_rx_telemetry, mut cmd_seq, mut last_applied_cmd) =
        (0u64, 0u64, 0u64, 0u64);
    let (mut n_log, mut n_tx, mut n_onboard) = (0u64, 0u64, 0u64);
    let mut samples: Vec<Sample> = Vec::with_capacity((s.duration_s * s.log_rate_hz) as usize + 2);
    // Every guard kind is listed, zero or not: the summary's schema does not
    // depend on what happened.
    let mut guard_counts: BTreeMap<String, u64> = gtt_guidance::Guard::ALL
        .iter()
        .map(|g| (g.name().to_owned(), 0))
        .collect();
    let mut evaluations = 0u64;
    let (mut hold_s, mut lost_s, mut recovering_s, mut lost_entries) = (0.0, 0.0, 0.0, 0u64);
    let mut rows = 0usize;

    let mut k = 0u64;
    let stop = loop {
        let t = k as f64 * dt;
        let env = Environment {
            wind_ned_mps: wind.at(t),
        };
        let truth = target.state();

        // Target GPS.
        if k >= to_k(gps.next_sample_s()) {
            gps.sample(t, &truth);
        }
        while let Some(fix) = gps.pop_arrived(t) {
            estimator.update(&fix);
        }

        // Telemetry down.
        if k >= to_k(n_tx as f64 * link_every_s) {
            n_tx += 1;
            tx_seq += 1;
            if let Some(arrival) = down.send(t) {
                downq.push(Telemetry {
                    seq: tx_seq,
                    sample_s: t,
                    arrival_k: to_k(arrival),
                    state: plant.state(),
                });
            }
        }

        // Ground station: the law for each telemetry packet that arrived.
        downq.sort_by_key(|p| (p.arrival_k, p.seq));
        while downq.first().is_some_and(|p| p.arrival_k <= k) {
            let pkt = downq.remove(0);
            if pkt.seq <= last_rx_telemetry {
                continue; // Out of order: older than what the station has.
            }
            last_rx_telemetry = pkt.seq;
            if let Some(tk) = estimator.estimate(t, &truth) {
                let input = TrackingInput {
                    uav_n_m: pkt.state.n_m,
                    uav_e_m: pkt.state.e_m,
                    course_rad: pkt.state.course_rad,
                    airspeed_mps: s.aircraft.airspeed_mps,
                    wind_n_mps: pkt.state.wind_est_ne_mps[0],
                    wind_e_mps: pkt.state.wind_est_ne_mps[1],
                    target: tk,
                };
                // Inputs are finite by construction; an error keeps the last
                // command (and is counted as a guard of its own).
                match law.command(&input) {
                    Ok(c) => {
                        ground_cmd = c;
                        ground_evaluated = true;
                        evaluations += 1;
                        for g in c.guards.iter() {
                            *guard_counts.entry(g.name().to_owned()).or_default() += 1;
                        }
                    }
                    Err(_) => *guard_counts.entry("law-error".to_owned()).or_default() += 1,
                }
            }
            // The station answers every packet, so the link's health is
            // visible onboard even before the target estimate exists.
            cmd_seq += 1;
            if let Some(arrival) = up.send(t) {
                upq.push(CommandPacket {
                    seq: cmd_seq,
                    telemetry_sample_s: pkt.sample_s,
                    arrival_k: to_k(arrival),
                    cmd: ground_cmd,
                });
            }
        }

        // Onboard: deliver commands.
        upq.sort_by_key(|p| (p.arrival_k, p.seq));
        while upq.first().is_some_and(|p| p.arrival_k <= k) {
            let pkt = upq.remove(0);
            watchdog.on_packet(t);
            if pkt.seq > last_applied_cmd {
                last_applied_cmd = pkt.seq;
                applied.bank_rad = pkt.cmd.bank_cmd_rad;
                applied_saturated = pkt.cmd.bank_saturated;
                applied_latency = Some(t - pkt.telemetry_sample_s);
            }
        }

        // Onboard: watchdog and the references.
        let before = watchdog.state();
        let state = watchdog.update(t);
        if state == WatchdogState::LostComm && before != WatchdogState::LostComm {
            lost_entries += 1;
        }
        let onboard_tick = k >= to_k(n_onboard as f64 * onboard_every_s);
        if onboard_tick {
            n_onboard += 1;
            if !state.follows_ground() {
                let p = plant.state();
                let input = TrackingInput {
                    uav_n_m: p.n_m,
                    uav_e_m: p.e_m,
                    course_rad: p.course_rad,
                    airspeed_mps: s.aircraft.airspeed_mps,
                    wind_n_mps: p.wind_est_ne_mps[0],
                    wind_e_mps: p.wind_est_ne_mps[1],
                    target: lost_comm_centre,
                };
                if let Ok(c) = lost_comm_law.command(&input) {
                    loiter_bank = c.bank_cmd_rad;
                }
            }
        }
        let reference = if state.follows_ground() {
            applied
        } else {
            AutopilotCommand {
                bank_rad: loiter_bank,
                ..nominal
            }
        };
        plant.command(&reference);

        // Log.
        if k >= to_k(n_log as f64 * log_every_s) {
            n_log += 1;
            let p = plant.state();
            let terms = metric
                .evaluate(&truth_input(&p, env.wind_ned_mps, &truth))
                .ok();
            let (y1, psi_tilde) = terms.map_or((f64::NAN, f64::NAN), |t| (t.y1_m, t.psi_tilde_rad));
            let saturated = state.follows_ground() && applied_saturated;
            samples.push(Sample {
                t_s: t,
                y1_m: y1,
                psi_tilde_rad: psi_tilde,
                saturated,
                leg: truth.leg,
            });
            let row = LogRow {
                t_s: t,
                uav_n_m: p.n_m,
                uav_e_m: p.e_m,
                alt_m: p.alt_m,
                course_rad: p.course_rad,
                heading_rad: p.heading_rad,
                airspeed_mps: p.airspeed_mps,
                ground_speed_mps: p.ground_speed_mps,
                bank_rad: p.bank_rad,
                bank_cmd_rad: reference.bank_rad,
                airspeed_cmd_mps: reference.airspeed_mps,
                target_n_m: truth.n_m,
                target_e_m: truth.e_m,
                target_speed_mps: truth.speed_mps,
                target_course_rad: truth.course_rad,
                wind_n_mps: env.wind_ned_mps[0],
                wind_e_mps: env.wind_ned_mps[1],
                y1_m: y1,
                psi_tilde_rad: psi_tilde,
                link_latency_s: applied_latency,
                link_up: state == WatchdogState::Normal,
                watchdog_state: state.as_str(),
                guard: ground_cmd.guards.to_string(),
                surfaces: p.surfaces,
                target_leg: truth.leg,
                wind_est_n_mps: p.wind_est_ne_mps[0],
                wind_est_e_mps: p.wind_est_ne_mps[1],
                target_est: estimator.estimate(t, &truth),
                psidot_cmd_rps: ground_evaluated.then_some(ground_cmd.psidot_cmd_rps),
                bank_saturated: saturated,
            };
            if let Err(e) = log.record(&row) {
                break Stop::Failed {
                    t_s: t,
                    error: e.into(),
                };
            }
            rows += 1;
            if let Some(progress) = opts.progress.as_deref_mut() {
                progress(t);
            }
        }

        if k >= end_k {
            break Stop::Completed;
        }
        if opts.interrupt.is_some_and(|f| f.load(Ordering::Relaxed)) {
            break Stop::Interrupted { t_s: t };
        }

        // Next event.
        let mut next = end_k
            .min(to_k(n_log as f64 * log_every_s))
            .min(to_k(n_tx as f64 * link_every_s))
            .min(to_k(n_onboard as f64 * onboard_every_s))
            .min(to_k(gps.next_sample_s()));
        if let Some(a) = gps.next_arrival_s() {
            next = next.min(to_k(a));
        }
        for q in downq
            .iter()
            .map(|p| p.arrival_k)
            .chain(upq.iter().map(|p| p.arrival_k))
        {
            next = next.min(q);
        }
        if let Some(w) = wind_changes.iter().find(|w| **w > k) {
            next = next.min(*w);
        }
        let next = next.max(k + 1);
        let steps = (next - k) as u32;
        let span_s = f64::from(steps) * dt;
        match state {
            WatchdogState::Hold => hold_s += span_s,
            WatchdogState::LostComm => lost_s += span_s,
            WatchdogState::Recovering => recovering_s += span_s,
            WatchdogState::Normal => {}
        }
        if let Err(e) = plant.advance(steps, &env) {
            break Stop::Failed {
                t_s: next as f64 * dt,
                error: e.into(),
            };
        }
        target.advance(span_s);
        k = next;
    };
    let flushed = log.flush();

    let simulated_s = k as f64 * dt;
    let converged_at = convergence_time(&samples, &s.metrics);
    let (complete, stop_reason) = match &stop {
        Stop::Completed => (true, None),
        Stop::Interrupted { t_s } => (false, Some(format!("interrupted at t = {t_s:.2} s"))),
        Stop::Failed { t_s, error } => (false, Some(format!("failed at t = {t_s:.2} s: {error}"))),
    };
    let summary = Summary {
        scenario: s.display_name().to_owned(),
        plant: plant.name().to_owned(),
        seed: s.seed,
        duration_s: s.duration_s,
        simulated_s,
        complete,
        stop_reason,
        convergence: Convergence {
            converged: converged_at.is_some(),
            time_s: converged_at,
            y1_bound_m: s.metrics.converge_y1_m,
            psi_tilde_bound_rad: s.metrics.converge_psi_deg.to_radians(),
            hold_s: s.metrics.converge_hold_s,
        },
        after_convergence: converged_at
            .and_then(|t0| ErrorStats::of(samples.iter().filter(|x| x.t_s >= t0))),
        whole_run: ErrorStats::of(samples.iter()),
        after_settling: ErrorStats::of(samples.iter().filter(|x| x.t_s >= s.metrics.settle_s)),
        law_evaluations: evaluations,
        guards: guard_counts,
        link: LinkSummary {
            downlink: down.stats(),
            uplink: up.stats(),
            hold_s,
            lost_comm_s: lost_s,
            recovering_s,
            lost_comm_entries: lost_entries,
        },
        legs: legs(&samples, converged_at),
        frame: crate::summary::Frame {
            origin_lat_deg: s.origin.lat_deg,
            origin_lon_deg: s.origin.lon_deg,
            ground_elevation_m: s.origin.ground_elevation_m,
            radius_m: s.guidance.radius_m,
            bank_limit_deg: s.guidance.bank_limit_deg,
        },
    };
    let stop = match (stop, flushed) {
        (Stop::Completed, Err(e)) => Stop::Failed {
            t_s: simulated_s,
            error: e.into(),
        },
        (stop, _) => stop,
    };
    Ok(RunReport {
        summary,
        stop,
        rows,
    })
}
