//! What the stages hand each other. Each field is written by one stage
//! (named in its doc) and read by those after it; mailboxes are filled by
//! one stage and emptied by the next on the same tick.

use std::collections::BTreeMap;

use gtt_guidance::{Guard, TurnCommand};

use crate::camera::geolocation::{Detection, Geolocation};
use crate::link::ChannelStats;
use crate::plant::{AutopilotCommand, PlantState};
use crate::scenario::{EstimateSource, Scenario};
use crate::sensing::TargetEstimator;
use crate::target::TargetState;
use crate::watchdog::WatchdogState;
use crate::wind::WindNed;

/// A telemetry packet: the aircraft's state as sent down.
#[derive(Debug, Clone)]
pub struct Telemetry {
    /// Sequence number.
    pub seq: u64,
    /// When the state was sampled, s.
    pub sample_s: f64,
    /// The state.
    pub state: PlantState,
    /// The onboard wind estimate at that time, north and east, m/s.
    pub wind_est_ne_mps: [f64; 2],
    /// The uplink latency the aircraft measured on the last command it
    /// received (its arrival less its send time stamp, on GPS-synchronised
    /// clocks), s.
    pub uplink_latency_s: Option<f64>,
    /// The camera's detections since the previous packet.
    pub detections: Vec<Detection>,
}

/// A command packet: the ground station's answer to a telemetry packet.
#[derive(Debug, Clone, Copy)]
pub struct CommandPacket {
    /// Sequence number.
    pub seq: u64,
    /// The sample time of the telemetry it answers, s.
    pub telemetry_sample_s: f64,
    /// When the ground station sent it, s (its time stamp).
    pub sent_s: f64,
    /// The ground station's target estimate at `sent_s`, once it has one
    /// (what a law onboard flies on).
    pub target: Option<gtt_guidance::TargetKinematics>,
    /// The law's command (the last good one if this evaluation failed).
    pub cmd: TurnCommand,
}

/// The ground station's published state.
#[derive(Debug, Clone)]
pub struct GroundStatus {
    /// The latest command, once the law has been evaluated.
    pub command: Option<TurnCommand>,
    /// Law evaluations so far.
    pub evaluations: u64,
    /// How many evaluations each guard acted in (every guard listed, and
    /// `law-error` for evaluations that failed).
    pub guards: BTreeMap<String, u64>,
}

impl GroundStatus {
    /// Counts one evaluation of the law (wherever it runs): a command
    /// becomes the latest, and each guard that acted is counted; an error
    /// keeps the last command and counts as `law-error`.
    pub fn count(&mut self, result: Result<TurnCommand, gtt_guidance::GuidanceError>) {
        match result {
            Ok(c) => {
                self.command = Some(c);
                self.evaluations += 1;
                for guard in c.guards.iter() {
                    *self.guards.entry(guard.name().to_owned()).or_default() += 1;
                }
            }
            Err(_) => *self.guards.entry("law-error".to_owned()).or_default() += 1,
        }
    }
}

impl Default for GroundStatus {
    fn default() -> Self {
        Self {
            command: None,
            evaluations: 0,
            // Every guard kind is listed, zero or not: the summary's schema
            // does not depend on what happened.
            guards: Guard::ALL
                .iter()
                .map(|g| (g.name().to_owned(), 0))
                .collect(),
        }
    }
}

/// The onboard computer's published state.
#[derive(Debug, Clone, Copy)]
pub struct OnboardStatus {
    /// The watchdog's state.
    pub watchdog: WatchdogState,
    /// The references the inner loop flies.
    pub reference: AutopilotCommand,
    /// Whether the ground's command now applied was at the bank limit.
    pub applied_saturated: bool,
    /// Age of the applied command's telemetry when it arrived, s.
    pub applied_latency_s: Option<f64>,
    /// The last command's uplink latency (arrival less its time stamp), s.
    pub uplink_latency_s: Option<f64>,
    /// The wind estimate, north and east, m/s.
    pub wind_est_ne_mps: [f64; 2],
    /// Time in `hold`, `lost-comm` and `recovering`, s.
    pub hold_s: f64,
    /// See `hold_s`.
    pub lost_comm_s: f64,
    /// See `hold_s`.
    pub recovering_s: f64,
    /// Entries into `lost-comm`.
    pub lost_comm_entries: u64,
    /// The latest target estimate from the ground and its time stamp, s
    /// (what a law onboard flies on and the camera is pointed with).
    pub target_cue: Option<(f64, gtt_guidance::TargetKinematics)>,
}

impl OnboardStatus {
    /// Whether the applied bank reference is the ground's and at its limit.
    pub fn saturated(&self) -> bool {
        self.watchdog.follows_ground() && self.applied_saturated
    }
}

/// The data between stages.
#[derive(Debug, Clone)]
pub struct Bus {
    /// The current time, s (the scheduler).
    pub t_s: f64,
    /// The true wind (the wind stage).
    pub wind: WindNed,
    /// The true target (the target's motion).
    pub target: TargetState,
    /// The aircraft's state (the plant).
    pub aircraft: PlantState,
    /// The ground station's target estimator on the GPS fixes (target
    /// sensing); others only predict from it.
    pub estimator: TargetEstimator,
    /// The ground station's geolocation filter, with a camera (the ground
    /// station takes the detections, target sensing the fixes if fused).
    pub geolocation: Option<Geolocation>,
    /// Which estimate the law flies on.
    pub source: EstimateSource,
    /// The camera (the camera stage).
    pub camera: super::stages::camera::CameraStatus,
    /// Telemetry arrived at the ground station this tick (downlink →
    /// ground station).
    pub ground_inbox: Vec<Telemetry>,
    /// Commands to send up this tick (ground station → uplink).
    pub uplink_outbox: Vec<CommandPacket>,
    /// Commands arrived onboard this tick (uplink → onboard).
    pub onboard_inbox: Vec<CommandPacket>,
    /// The ground station.
    pub ground: GroundStatus,
    /// The onboard computer.
    pub onboard: OnboardStatus,
    /// Telemetry link counters (downlink).
    pub downlink: ChannelStats,
    /// Command link counters (uplink).
    pub uplink: ChannelStats,
}

impl Bus {
    /// The target estimate the law flies on at `t_s`: the GPS estimator's,
    /// or the geolocation filter's (`source = "camera"` or `"fused"`).
    pub fn law_target(&self, t_s: f64) -> Option<gtt_guidance::TargetKinematics> {
        match self.source {
            EstimateSource::Gps => self.estimator.estimate(t_s, &self.target),
            EstimateSource::Camera | EstimateSource::Fused => {
                self.geolocation.as_ref()?.estimate(t_s)
            }
        }
    }

    /// The bus before the first tick: the wind at t = 0, the script's
    /// nominal references, nothing sensed or sent yet (the stages publish their initial state
    /// when they are built).
    pub fn new(s: &Scenario) -> Self {
        Self {
            t_s: 0.0,
            wind: crate::wind::WindField::new(&s.wind).at(0.0),
            target: TargetState::default(),
            aircraft: PlantState::default(),
            estimator: TargetEstimator::new(&s.target),
            geolocation: super::stages::camera::geolocation_for(s),
            source: s.target.estimator.source,
            camera: Default::default(),
            ground_inbox: Vec::new(),
            uplink_outbox: Vec::new(),
            onboard_inbox: Vec::new(),
            ground: GroundStatus::default(),
            onboard: OnboardStatus {
                watchdog: WatchdogState::Normal,
                reference: AutopilotCommand {
                    bank_rad: 0.0,
                    airspeed_mps: s.aircraft.airspeed_mps,
                    altitude_m: s.aircraft.altitude_m,
                },
                applied_saturated: false,
                applied_latency_s: None,
                uplink_latency_s: None,
                wind_est_ne_mps: [0.0; 2],
                hold_s: 0.0,
                lost_comm_s: 0.0,
                recovering_s: 0.0,
                lost_comm_entries: 0,
                target_cue: None,
            },
            downlink: ChannelStats::default(),
            uplink: ChannelStats::default(),
        }
    }
}
