//! The schedule: every stage of the loop built in order, and the one place
//! where each stage's inputs are made from the others' outputs (JSBSim's
//! `FGFDMExec::LoadInputs`, as a function per tick). No stage sees
//! another; each is handed views of the [`Board`] and its own output.
//!
//! In order at a tick:
//!
//! | stage | reads | writes |
//! |---|---|---|
//! | wind | — | the true wind |
//! | target sensing | the true target | the fixes arrived |
//! | camera (with a `[camera]`) | aircraft, target, the onboard target cue | the frame, its detection |
//! | downlink | aircraft, onboard (wind estimate, uplink latency), the detection | telemetry delivered, counters |
//! | ground station | telemetry, fixes, the true target (the `truth` estimator) | the target track, law books, commands sent |
//! | uplink | commands sent | commands delivered, counters |
//! | onboard | commands delivered, aircraft, the true wind (`truth` wind estimator) | watchdog, references, wind estimate, target cue, law books |
//!
//! then the observers sample the whole board (they read, never write),
//! and the continuous parts — the target's motion, then the plant on the
//! onboard references in the wind — advance to the next tick at which
//! anything is due.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::atomic::{AtomicBool, Ordering};

use super::board::{Board, LinkOut};
use super::clock::{Clock, Tick};
use super::failure::{RunFailure, SetupError, Stop};
use super::law::{FlownLaw, SharedLaw, StationLaw};
use super::stage::{Continuous, Observer, Stage, step_if_due};
use super::stages::camera::{CameraInput, CameraObserver, CameraStage};
use super::stages::downlink::{Downlink, DownlinkInput};
use super::stages::ground::{GroundInput, GroundStation, Predictor};
use super::stages::metrics::MetricsObserver;
use super::stages::onboard::{Onboard, OnboardInput};
use super::stages::plant::{PlantInput, PlantStage};
use super::stages::recorder::Recorder;
use super::stages::sensing::{SensingInput, TargetSensing};
use super::stages::target::TargetTruth;
use super::stages::uplink::{Uplink, UplinkInput};
use super::stages::wind::WindStage;
use super::yardstick::Yardstick;
use crate::aircraft::plant::Plant;
use crate::ground::commitment::TurnCommitment;
use crate::ground::geolocation;
use crate::ground::road::Road;
use crate::ground::sensing::{TargetEstimator, TargetGps};
use crate::link::{Channel, read_latency_trace};
use crate::records::frame::Frame;
use crate::records::log::{CommandSink, LogSink};
use crate::records::stats::TrackingStats;
use crate::records::summary::{LinkSummary, Summary};
use crate::runner::board::{CameraOut, Mailbox, TargetTrack};
use crate::scenario::{Placement, Scenario};
use crate::world::target;
use crate::world::wind::WindField;
use gtt_guidance::law::STANDARD_GRAVITY_MPS2;

/// The loop's parts and what they publish.
pub(super) struct Schedule<'a> {
    clock: Clock,
    board: Board,
    wind: WindStage,
    sensing: TargetSensing,
    camera: Option<CameraStage>,
    downlink: Downlink,
    ground: GroundStation<'a>,
    uplink: Uplink,
    onboard: Onboard<'a>,
    target: TargetTruth,
    plant: PlantStage<'a>,
    /// In the order they sample and summarize.
    observers: Vec<Box<dyn Observer + 'a>>,
}

impl<'a> Schedule<'a> {
    /// Every stage of the loop for `s`, each with its own state, and the
    /// board as it stands before the first tick; `law`, when given, flies
    /// in place of the script's law wherever the script evaluates it.
    pub(super) fn build(
        s: &Scenario,
        clock: Clock,
        plant: &'a mut dyn Plant,
        commands: Option<&'a mut dyn CommandSink>,
        log: &'a mut dyn LogSink,
        sensors: Vec<Box<dyn Observer + 'a>>,
        law: Option<Box<dyn FlownLaw + 'a>>,
    ) -> Result<Self, SetupError> {
        let law: Option<SharedLaw<'a>> = law.map(|l| Rc::new(RefCell::new(l)));
        let trace = s
            .link
            .latency_csv
            .as_deref()
            .map(read_latency_trace)
            .transpose()?;
        let target = TargetTruth::new(target::build(&s.target)?, clock.dt_s());
        let target_out = target.start();
        let wind = WindField::new(&s.wind);
        let wind_now = wind.at(0.0);
        let limits = crate::records::surfaces::limits_of(&Frame::of(s));
        let (plant, aircraft) = PlantStage::new(
            plant,
            commands,
            limits,
            s.duration_s,
            target_out.state.leg,
            &Onboard::nominal(s),
        )
        .map_err(|e| SetupError::Commands(e.to_string()))?;
        let start = OnboardInput {
            commands: &[],
            aircraft: &aircraft,
            wind: &wind_now,
        };
        let (onboard, onboard_out) = Onboard::for_scenario(s, clock, &start, law.clone())?;
        let (ground, ground_out) = ground_station(s, law)?;
        let launch = [target_out.state.n_m, target_out.state.e_m];
        Ok(Self {
            clock,
            board: Board {
                t_s: 0.0,
                wind: wind_now,
                target: target_out,
                aircraft,
                fixes: Mailbox::default(),
                camera: CameraOut::default(),
                downlink: LinkOut::default(),
                ground: ground_out,
                uplink: LinkOut::default(),
                onboard: onboard_out,
            },
            wind: WindStage::new(wind, clock),
            sensing: TargetSensing::new(TargetGps::new(&s.target, s.seed), clock),
            camera: s
                .camera
                .as_ref()
                .map(|c| CameraStage::new(c, s.seed, launch, clock)),
            downlink: Downlink::new(
                Channel::new(&s.link, trace.clone(), s.seed, "downlink"),
                1.0 / s.link.rate_hz,
                clock,
            ),
            ground,
            uplink: Uplink::new(Channel::new(&s.link, trace, s.seed, "uplink"), clock),
            onboard,
            target,
            plant,
            observers: observers(s, clock, log)?
                .into_iter()
                .chain(sensors)
                .collect(),
        })
    }

    /// The loop, to tick `end`: at each event the stages that are due, then
    /// the observers; then the continuous parts advance to the next event.
    /// Stops early when `interrupt` is raised; tells `progress` the time
    /// at every event. Returns how it stopped and the tick it reached.
    pub(super) fn fly(
        &mut self,
        end: Tick,
        interrupt: Option<&AtomicBool>,
        mut progress: Option<&mut dyn FnMut(f64)>,
    ) -> (Stop, Tick) {
        let mut k: Tick = 0;
        let stop = loop {
            self.board.t_s = self.clock.time(k);
            if let Err(error) = self.tick(k).and_then(|()| self.observe(k)) {
                break Stop::Failed {
                    t_s: self.board.t_s,
                    error,
                };
            }
            if let Some(progress) = progress.as_deref_mut() {
                progress(self.board.t_s);
            }
            if k >= end {
                break Stop::Completed;
            }
            if interrupt.is_some_and(|f| f.load(Ordering::Relaxed)) {
                break Stop::Interrupted {
                    t_s: self.board.t_s,
                };
            }
            let steps = u32::try_from(self.next_event(k, end) - k).unwrap_or(u32::MAX);
            let advanced = self.advance(k, steps);
            k += u64::from(steps);
            if let Err(error) = advanced {
                break Stop::Failed {
                    t_s: self.clock.time(k),
                    error,
                };
            }
        };
        self.finish(k);
        (stop, k)
    }

    /// The discrete stages that have work at `k`, in order, each handed
    /// its inputs from the board.
    fn tick(&mut self, k: Tick) -> Result<(), RunFailure> {
        let b = &mut self.board;
        let t_s = b.t_s;
        step_if_due(&mut self.wind, k, &(), &mut b.wind)?;
        let sensing = SensingInput {
            target: &b.target.state,
        };
        step_if_due(&mut self.sensing, k, &sensing, &mut b.fixes)?;
        if let Some(camera) = &mut self.camera {
            let input = CameraInput {
                t_s,
                aircraft: &b.aircraft,
                target: &b.target.state,
                cue: b.onboard.target_cue,
            };
            step_if_due(camera, k, &input, &mut b.camera)?;
        }
        let downlink = DownlinkInput {
            aircraft: &b.aircraft,
            onboard: &b.onboard,
            detections: b.camera.detection.at(k),
        };
        step_if_due(&mut self.downlink, k, &downlink, &mut b.downlink)?;
        let ground = GroundInput {
            t_s,
            telemetry: b.downlink.delivered.at(k),
            fixes: b.fixes.at(k),
            truth: &b.target.state,
        };
        step_if_due(&mut self.ground, k, &ground, &mut b.ground)?;
        let uplink = UplinkInput {
            sent: b.ground.sent.at(k),
        };
        step_if_due(&mut self.uplink, k, &uplink, &mut b.uplink)?;
        let onboard = OnboardInput {
            commands: b.uplink.delivered.at(k),
            aircraft: &b.aircraft,
            wind: &b.wind,
        };
        step_if_due(&mut self.onboard, k, &onboard, &mut b.onboard)
    }

    /// Every observer that samples at `k` reads the board.
    fn observe(&mut self, k: Tick) -> Result<(), RunFailure> {
        for o in &mut self.observers {
            if o.due(k) {
                o.observe(k, &self.board)?;
            }
        }
        Ok(())
    }

    /// The target's motion, then the plant on the onboard references in
    /// the wind, `steps` grid steps from `k`.
    fn advance(&mut self, k: Tick, steps: u32) -> Result<(), RunFailure> {
        let b = &mut self.board;
        self.target.advance(k, steps, &(), &mut b.target)?;
        let input = PlantInput {
            reference: &b.onboard.reference,
            wind: &b.wind,
            step_legs: &b.target.step_legs,
        };
        self.plant.advance(k, steps, &input, &mut b.aircraft)
    }

    /// The next tick at which any stage or observer has work (at most
    /// `end`, at least the next one).
    fn next_event(&self, k: Tick, end: Tick) -> Tick {
        [
            self.wind.next(k),
            self.sensing.next(k),
            self.camera.as_ref().and_then(|c| c.next(k)),
            self.downlink.next(k),
            self.ground.next(k),
            self.uplink.next(k),
            self.onboard.next(k),
        ]
        .into_iter()
        .chain(self.observers.iter().map(|o| o.next(k)))
        .flatten()
        .fold(end, Tick::min)
        .max(k + 1)
    }

    /// Every stage closes its books at the tick the run reached.
    fn finish(&mut self, end: Tick) {
        let b = &mut self.board;
        self.wind.finish(end, &mut b.wind);
        self.sensing.finish(end, &mut b.fixes);
        if let Some(camera) = &mut self.camera {
            camera.finish(end, &mut b.camera);
        }
        self.downlink.finish(end, &mut b.downlink);
        self.ground.finish(end, &mut b.ground);
        self.uplink.finish(end, &mut b.uplink);
        self.onboard.finish(end, &mut b.onboard);
    }

    /// Writes out what the observers and the plant's command file
    /// buffered.
    pub(super) fn flush(&mut self) -> std::io::Result<()> {
        for o in &mut self.observers {
            o.flush()?;
        }
        self.plant.flush()
    }

    /// The surfaces' envelope at every plant step (`surfaces.csv`).
    pub(super) fn envelope(&self) -> crate::records::envelope::SurfaceEnvelope {
        self.plant.envelope().clone()
    }

    /// The summary of what was simulated: the run's own figures, the
    /// stages' books, then each observer's part.
    pub(super) fn summary(&self, s: &Scenario, simulated_s: f64, stop: &Stop) -> Summary {
        let b = &self.board;
        let mut summary = Summary::begin(
            s,
            self.plant.name(),
            self.clock.dt_s(),
            simulated_s,
            stop.verdict(),
            self.plant.surfaces(),
        );
        (summary.law_evaluations, summary.guards) = b.ground.law.merged(&b.onboard.law);
        summary.link = LinkSummary {
            downlink: b.downlink.stats,
            uplink: b.uplink.stats,
            hold_s: b.onboard.hold_s,
            lost_comm_s: b.onboard.lost_comm_s,
            recovering_s: b.onboard.recovering_s,
            lost_comm_entries: b.onboard.lost_comm_entries,
        };
        for o in &self.observers {
            o.summarize(b, &mut summary);
        }
        summary
    }
}

/// The ground station of `s`: its law (unless the law is onboard; `flown`
/// in place of the script's when given), its latency compensation and
/// turn commitment, and its target estimators.
fn ground_station<'a>(
    s: &Scenario,
    flown: Option<SharedLaw<'a>>,
) -> Result<(GroundStation<'a>, super::board::GroundOut), SetupError> {
    let g = &s.guidance;
    let law = if g.placement != Placement::Ground {
        None
    } else if let Some(f) = flown {
        Some(StationLaw::Flown(f, g.bank_limit_deg.to_radians()))
    } else {
        Some(StationLaw::Builtin(g.factory().build(g)?))
    };
    let predictor = g
        .latency_compensation
        .then(|| Predictor::new(STANDARD_GRAVITY_MPS2, s.aircraft.bank_time_constant_s));
    let commitment = g
        .turn_commitment
        .then(|| s.yardstick().map(TurnCommitment::new))
        .transpose()?;
    let track = TargetTrack {
        estimator: TargetEstimator::new(&s.target),
        geolocation: geolocation::for_scenario(s),
        source: s.target.estimator.source,
        road: Road::for_target(&s.target)?,
    };
    Ok(GroundStation::new(law, predictor, commitment, track))
}

/// The observers of `s`, in the order they sample and summarize: the
/// summary's statistics (first: the camera's figures read its
/// convergence), the camera's frames, the log.
fn observers<'a>(
    s: &Scenario,
    clock: Clock,
    log: &'a mut dyn LogSink,
) -> Result<Vec<Box<dyn Observer + 'a>>, SetupError> {
    let metric = Yardstick::new(s.yardstick()?);
    let mut list: Vec<Box<dyn Observer + 'a>> = vec![Box::new(MetricsObserver::new(
        metric.clone(),
        s.metrics.rate_hz,
        clock,
        TrackingStats::new(&s.metrics),
    ))];
    if let Some(c) = &s.camera {
        list.push(Box::new(CameraObserver::new(c, s.metrics.settle_s, clock)));
    }
    list.push(Box::new(Recorder::new(log, metric, s.log_rate_hz, clock)));
    Ok(list)
}
