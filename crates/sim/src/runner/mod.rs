//! The closed loop: the only place where the law and the plant meet.
//!
//! Time runs on the plant's step grid ([`clock`]). The loop is a scheduler
//! over stages that own their state, each at its own rate, in the spirit of
//! JSBSim's `FGFDMExec::Run` over its models. In order at a tick:
//!
//! | stage | does | at |
//! |---|---|---|
//! | wind | the true air mass | its gust steps |
//! | target sensing | GPS fixes of the target; the estimator (and the geolocation filter, fused) | the fix rate, fix arrivals |
//! | camera (with a `[camera]`) | the gimbal pointed, the frame seen, a detection kept for the downlink | the frame rate |
//! | downlink | telemetry (and the detections) sampled, sent, delivered | the link rate, arrivals |
//! | ground station | the detections into the geolocation filter; the law, for each telemetry packet | arrivals |
//! | uplink | commands sent, delivered | with the station, arrivals |
//! | onboard | commands applied; watchdog, hold, lost-comm; wind estimate; references | its own rate, arrivals |
//!
//! then the observers sample (the summary's statistics at
//! `metrics.rate_hz`, the camera's frames at its frame rate, the log at
//! `log_rate_hz`: they read, never write),
//! and the continuous parts — the target's motion and the plant — advance
//! to the next tick at which anything is due. A costly plant does no work
//! it need not; a plant advanced in two calls flies as if in one, so the
//! observers' ticks change nothing.
//!
//! Adding a stage is a file in [`stages`] and a line in [`run`]'s list.

pub mod bus;
pub mod clock;
mod queue;
pub mod stages;

use std::sync::atomic::{AtomicBool, Ordering};

use gtt_guidance::law::STANDARD_GRAVITY_MPS2;
use gtt_guidance::{GuidanceError, MovingPathLaw, MovingPathParams, TurnConversion};

use bus::Bus;
use clock::{Clock, Tick};
use stages::{Continuous, Observer, Stage};

use crate::commitment::TurnCommitment;
use crate::link::{Channel, read_latency_trace};
use crate::log::LogSink;
use crate::plant::{Plant, PlantError};
use crate::scenario::{Placement, Scenario};
use crate::sensing::TargetGps;
use crate::stats::TrackingStats;
use crate::summary::{Frame, LinkSummary, Summary, SurfaceLimits};
use crate::target::{self, TargetError};
use crate::wind::WindField;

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
    /// The command file could not be written at the start.
    #[error("writing the commands: {0}")]
    Commands(String),
    /// A rate does not fit the plant's step.
    #[error("{field} = {rate_hz} Hz: {message}")]
    Rate {
        /// The field (`log_rate_hz`, `metrics.rate_hz`, or the adaptor's
        /// `onboard.rate_hz`).
        field: &'static str,
        /// Its value.
        rate_hz: f64,
        /// What is allowed.
        message: String,
    },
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
    /// The plant's state left what an aircraft can do.
    #[error("{0}")]
    Envelope(String),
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
    /// Called at every event with the simulation time.
    pub progress: Option<&'a mut dyn FnMut(f64)>,
    /// Where every change of the references given to the plant goes
    /// (`commands.csv`).
    pub commands: Option<&'a mut dyn crate::log::CommandSink>,
}

/// The moving-path parameters of the yardstick every law's y₁ and ψ̃ are
/// measured with.
pub fn metric_params(s: &Scenario) -> MovingPathParams {
    let g = &s.guidance;
    MovingPathParams {
        radius_m: g.radius_m,
        direction: g.direction,
        g1: MovingPathParams::DEFAULT_G1,
        g2: MovingPathParams::DEFAULT_G2,
        bank_limit_rad: g.bank_limit_deg.to_radians(),
        ground_speed: g.factory().yardstick_ground_speed(),
        turn: TurnConversion::Seed,
        gravity_mps2: STANDARD_GRAVITY_MPS2,
    }
}

/// Checks that `rate_hz` divides the plant's step rate.
fn check_rate(clock: &Clock, field: &'static str, rate_hz: f64) -> Result<(), SetupError> {
    if clock.steps_per(rate_hz).is_some() {
        return Ok(());
    }
    let plant_hz = 1.0 / clock.dt_s();
    let allowed: Vec<String> = (1..=12)
        .filter_map(|n| {
            let r = plant_hz / f64::from(n);
            (clock.steps_per(r).is_some()).then(|| format!("{}", (r * 1000.0).round() / 1000.0))
        })
        .collect();
    Err(SetupError::Rate {
        field,
        rate_hz,
        message: format!(
            "must divide the plant's {} Hz step rate (one sample every whole number of steps): {} Hz, …",
            (plant_hz * 1000.0).round() / 1000.0,
            allowed.join(", ")
        ),
    })
}

/// Reads and checks everything a run reads besides the plant (the track
/// and latency files, the law's and the yardstick's parameters), so that
/// a bad input is refused before a plant starts or a file is written.
pub fn preflight(s: &Scenario) -> Result<(), SetupError> {
    MovingPathLaw::new(metric_params(s))?;
    if let Some(path) = s.link.latency_csv.as_deref() {
        read_latency_trace(path)?;
    }
    target::build(&s.target)?;
    s.guidance.factory().build(&s.guidance)?;
    Ok(())
}

/// Runs a scenario on a plant, writing rows to `log`.
///
/// Setup problems (bad law parameters, unreadable track or latency files,
/// rates that do not fit the plant's step) are errors; everything after
/// that — completion, interruption, plant failure — is a [`RunReport`]
/// whose summary covers what was simulated.
pub fn run<'a>(
    s: &Scenario,
    plant: &'a mut dyn Plant,
    log: &'a mut dyn LogSink,
    opts: RunOptions<'a>,
) -> Result<RunReport, SetupError> {
    let clock = Clock::new(plant.step_s());
    check_rate(&clock, "log_rate_hz", s.log_rate_hz)?;
    check_rate(&clock, "metrics.rate_hz", s.metrics.rate_hz)?;
    if let Some(c) = &s.camera {
        check_rate(&clock, "camera.frame_rate_hz", c.frame_rate_hz)?;
    }
    check_rate(
        &clock,
        "onboard.rate_hz",
        s.vehicle().adaptor.onboard.rate_hz,
    )?;
    let mut bus = Bus::new(s);
    let mut opts = opts;
    let commands = opts.commands.take();
    let mut schedule = Schedule::build(s, clock, plant, commands, log, &mut bus)?;
    let (stop, end) = schedule.fly(clock.tick_at(s.duration_s), &mut bus, opts);
    let flushed = schedule
        .recorder
        .flush()
        .and_then(|()| schedule.plant.flush());
    let stop = match (stop, flushed) {
        (Stop::Completed, Err(e)) => Stop::Failed {
            t_s: clock.time(end),
            error: e.into(),
        },
        (stop, _) => stop,
    };
    Ok(RunReport {
        summary: schedule.summary(s, &bus, clock.time(end), &stop),
        stop,
        rows: schedule.recorder.rows,
    })
}

/// The loop's parts: the continuous ones, the discrete stages in the order
/// they run at a tick, and the observers.
struct Schedule<'a> {
    target: stages::target::TargetTruth,
    plant: stages::plant::PlantStage<'a>,
    stages: Vec<Box<dyn Stage>>,
    metrics: stages::metrics::MetricsObserver,
    recorder: stages::recorder::Recorder<'a>,
    camera: Option<stages::camera::CameraObserver>,
    clock: Clock,
}

impl<'a> Schedule<'a> {
    /// Every stage of the loop for `s`, each with its own state; publishes
    /// the initial state on `bus`.
    fn build(
        s: &Scenario,
        clock: Clock,
        plant: &'a mut dyn Plant,
        commands: Option<&'a mut dyn crate::log::CommandSink>,
        log: &'a mut dyn LogSink,
        bus: &mut Bus,
    ) -> Result<Self, SetupError> {
        let metric = stages::metrics::Yardstick::new(MovingPathLaw::new(metric_params(s))?);
        let trace = s
            .link
            .latency_csv
            .as_deref()
            .map(read_latency_trace)
            .transpose()?;
        let target = stages::target::TargetTruth::new(target::build(&s.target)?, clock.dt_s(), bus);
        let limits = crate::surfaces::limits_of(&frame(s));
        let plant = stages::plant::PlantStage::new(plant, commands, limits, bus)
            .map_err(|e| SetupError::Commands(e.to_string()))?;
        let onboard = stages::onboard::Onboard::for_scenario(s, clock, bus)?;
        let camera = s.camera.as_ref().map(|c| {
            let launch = [bus.target.n_m, bus.target.e_m];
            (
                stages::camera::CameraStage::new(c, s.seed, launch, clock),
                stages::camera::CameraObserver::new(c, clock),
            )
        });
        let (camera_stage, camera_observer) = camera.unzip();
        let mut stages: Vec<Box<dyn Stage>> = vec![
            Box::new(stages::wind::WindStage::new(WindField::new(&s.wind), clock)),
            Box::new(stages::sensing::TargetSensing::new(
                TargetGps::new(&s.target, s.seed),
                clock,
            )),
            Box::new(stages::downlink::Downlink::new(
                Channel::new(&s.link, trace.clone(), s.seed, "downlink"),
                1.0 / s.link.rate_hz,
                clock,
            )),
            Box::new(stages::ground::GroundStation::new(
                (s.guidance.placement == Placement::Ground)
                    .then(|| s.guidance.factory().build(&s.guidance))
                    .transpose()?,
                s.guidance.latency_compensation.then(|| {
                    stages::ground::Predictor::new(
                        STANDARD_GRAVITY_MPS2,
                        s.aircraft.bank_time_constant_s,
                    )
                }),
                s.guidance
                    .turn_commitment
                    .then(|| MovingPathLaw::new(metric_params(s)).map(TurnCommitment::new))
                    .transpose()?,
            )),
            Box::new(stages::uplink::Uplink::new(
                Channel::new(&s.link, trace, s.seed, "uplink"),
                clock,
            )),
            Box::new(onboard),
        ];
        if let Some(c) = camera_stage {
            // After sensing, before the downlink takes its detections.
            stages.insert(2, Box::new(c));
        }
        Ok(Self {
            target,
            plant,
            stages,
            camera: camera_observer,
            metrics: stages::metrics::MetricsObserver::new(
                metric.clone(),
                s.metrics.rate_hz,
                clock,
                TrackingStats::new(&s.metrics),
            ),
            recorder: stages::recorder::Recorder::new(log, metric, s.log_rate_hz, clock),
            clock,
        })
    }

    /// The loop, to tick `end`: at each event the stages that are due, then
    /// the observers; then the continuous parts advance to the next event.
    /// Returns how it stopped and the tick it reached.
    fn fly(&mut self, end: Tick, bus: &mut Bus, mut opts: RunOptions<'_>) -> (Stop, Tick) {
        let mut k: Tick = 0;
        let stop = loop {
            bus.t_s = self.clock.time(k);
            let stepped =
                step_stages(k, &mut self.stages, bus).and_then(|()| match &mut self.camera {
                    Some(c) => observe(k, &mut [&mut self.metrics, c, &mut self.recorder], bus),
                    None => observe(k, &mut [&mut self.metrics, &mut self.recorder], bus),
                });
            if let Err(error) = stepped {
                break Stop::Failed {
                    t_s: bus.t_s,
                    error,
                };
            }
            if let Some(progress) = opts.progress.as_deref_mut() {
                progress(bus.t_s);
            }
            if k >= end {
                break Stop::Completed;
            }
            if opts.interrupt.is_some_and(|f| f.load(Ordering::Relaxed)) {
                break Stop::Interrupted { t_s: bus.t_s };
            }
            let steps = u32::try_from(self.next_event(k, end) - k).unwrap_or(u32::MAX);
            let advanced = self
                .target
                .advance(k, steps, bus)
                .and_then(|()| self.plant.advance(k, steps, bus));
            if advanced.is_ok() {
                self.plant.measure(k, self.target.step_legs());
            }
            k += u64::from(steps);
            if let Err(error) = advanced {
                break Stop::Failed {
                    t_s: self.clock.time(k),
                    error,
                };
            }
        };
        for st in &mut self.stages {
            st.finish(k, bus);
        }
        (stop, k)
    }

    /// The next tick at which any stage or observer has work (at most
    /// `end`, at least the next one).
    fn next_event(&self, k: Tick, end: Tick) -> Tick {
        self.stages
            .iter()
            .filter_map(|st| st.next(k))
            .chain(
                [
                    self.metrics.next(k),
                    self.recorder.next(k),
                    self.camera.as_ref().and_then(|c| c.next(k)),
                ]
                .into_iter()
                .flatten(),
            )
            .fold(end, Tick::min)
            .max(k + 1)
    }

    /// The summary of what was simulated.
    fn summary(&self, s: &Scenario, bus: &Bus, simulated_s: f64, stop: &Stop) -> Summary {
        let (complete, stop_reason) = match stop {
            Stop::Completed => (true, None),
            Stop::Interrupted { t_s } => (false, Some(format!("interrupted at t = {t_s:.2} s"))),
            Stop::Failed { t_s, error } => {
                (false, Some(format!("failed at t = {t_s:.2} s: {error}")))
            }
        };
        let stats = &self.metrics.stats;
        Summary {
            scenario: s.display_name().to_owned(),
            plant: self.plant.name().to_owned(),
            seed: s.seed,
            generator: crate::rng::GENERATOR.to_owned(),
            duration_s: s.duration_s,
            simulated_s,
            complete,
            stop_reason,
            plant_step_s: self.clock.dt_s(),
            log_rate_hz: s.log_rate_hz,
            metrics_rate_hz: s.metrics.rate_hz,
            convergence: stats.convergence(),
            after_convergence: stats.after_convergence(),
            whole_run: stats.whole_run(),
            after_settling: stats.after_settling(),
            law_evaluations: bus.ground.evaluations,
            guards: bus.ground.guards.clone(),
            link: LinkSummary {
                downlink: bus.downlink,
                uplink: bus.uplink,
                hold_s: bus.onboard.hold_s,
                lost_comm_s: bus.onboard.lost_comm_s,
                recovering_s: bus.onboard.recovering_s,
                lost_comm_entries: bus.onboard.lost_comm_entries,
            },
            legs: stats.legs(),
            surfaces: self.plant.surfaces(),
            camera: self
                .camera
                .as_ref()
                .zip(s.camera.as_ref())
                .map(|(c, spec)| {
                    c.log.summary(
                        spec,
                        (stats.convergence().time_s, s.metrics.settle_s),
                        bus.camera.detections,
                        bus.geolocation
                            .as_ref()
                            .map(|g| g.counts())
                            .unwrap_or_default(),
                    )
                }),
            frame: frame(s),
        }
    }
}

/// The frame and aircraft limits the analysis needs.
fn frame(s: &Scenario) -> Frame {
    let v = s.vehicle();
    Frame {
        origin_lat_deg: s.origin.lat_deg,
        origin_lon_deg: s.origin.lon_deg,
        ground_elevation_m: s.origin.ground_elevation_m,
        radius_m: s.guidance.radius_m,
        bank_limit_deg: s.guidance.bank_limit_deg,
        model: v.model.clone(),
        surfaces: v
            .adaptor
            .surfaces
            .named()
            .iter()
            .map(|(name, sp)| {
                (
                    (*name).to_owned(),
                    SurfaceLimits {
                        travel_deg: sp.travel_deg,
                        linear_deg: sp.linear_deg,
                        rate_deg_s: sp.rate_deg_s,
                    },
                )
            })
            .collect(),
        lost_comm: [
            s.link.lost_comm.north_m,
            s.link.lost_comm.east_m,
            s.link.lost_comm.radius_m,
        ],
    }
}

/// Runs every stage that has work at `k`, in schedule order.
fn step_stages(k: Tick, schedule: &mut [Box<dyn Stage>], bus: &mut Bus) -> Result<(), RunFailure> {
    for st in schedule.iter_mut() {
        if st.due(k, bus) {
            st.run(k, bus)?;
        }
    }
    Ok(())
}

/// Lets every observer that samples at `k` read the bus.
fn observe(k: Tick, observers: &mut [&mut dyn Observer], bus: &Bus) -> Result<(), RunFailure> {
    for o in observers.iter_mut() {
        if o.due(k) {
            o.observe(k, bus)?;
        }
    }
    Ok(())
}
