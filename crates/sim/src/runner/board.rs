//! What the stages publish: one output per stage, each written by that
//! stage alone and read by the others through the inputs the scheduler
//! builds for them ([`super::wiring`]).
//!
//! The board plays the part of the models' getters in JSBSim's
//! `FGFDMExec::LoadInputs`: a stage never reaches into another; it is
//! handed a read-only view of exactly what it needs, and a mutable
//! reference to its own output. The types say who writes what: a stage's
//! `step` takes `&mut` of its own output and `&` of everything else.
//!
//! Values that pass from one stage to the next on one tick (packets
//! delivered, fixes arrived, a frame's detection) travel in a
//! [`Mailbox`], stamped with the tick they were posted at: the reader
//! sees them on that tick only, and the writer alone empties it.

use std::collections::BTreeMap;

use gtt_guidance::{Guard, GuidanceError, TargetKinematics, TurnCommand};

use super::clock::Tick;
use crate::aircraft::camera::geometry::{GimbalAngles, View};
use crate::aircraft::plant::{AutopilotCommand, PlantState};
use crate::aircraft::watchdog::WatchdogState;
use crate::ground::geolocation::{Detection, GeoCounts, Geolocation};
use crate::ground::road::Road;
use crate::ground::sensing::{Fix, TargetEstimator};
use crate::link::ChannelStats;
use crate::scenario::EstimateSource;
use crate::world::target::TargetState;
use crate::world::wind::WindNed;

/// Items posted by one stage at one tick for the stages after it on the
/// same tick.
#[derive(Debug, Clone)]
pub struct Mailbox<T> {
    posted: Option<Tick>,
    items: Vec<T>,
}

impl<T> Default for Mailbox<T> {
    fn default() -> Self {
        Self {
            posted: None,
            items: Vec::new(),
        }
    }
}

impl<T> Mailbox<T> {
    /// What was posted at `now` (nothing if the mailbox was last filled
    /// at another tick).
    pub fn at(&self, now: Tick) -> &[T] {
        if self.posted == Some(now) {
            &self.items
        } else {
            &[]
        }
    }

    /// Posts `item` at `now`, dropping what an earlier tick left.
    pub fn post(&mut self, now: Tick, item: T) {
        if self.posted != Some(now) {
            self.posted = Some(now);
            self.items.clear();
        }
        self.items.push(item);
    }
}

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
    pub target: Option<TargetKinematics>,
    /// The law's command (the last good one if this evaluation failed).
    pub cmd: TurnCommand,
    /// The airspeed reference the law last asked for, m/s (only a law
    /// that is not built in asks: [`super::law::LawCommand`]).
    pub airspeed_mps: Option<f64>,
}

/// The books of one place the law is evaluated at (the ground station,
/// the onboard computer).
#[derive(Debug, Clone)]
pub struct LawBook {
    /// The latest command and when it was computed, s.
    pub latest: Option<(f64, TurnCommand)>,
    /// Successful evaluations so far.
    pub evaluations: u64,
    /// How many evaluations each guard acted in (every guard listed, and
    /// `law-error` for evaluations that failed).
    pub guards: BTreeMap<String, u64>,
}

impl Default for LawBook {
    fn default() -> Self {
        Self {
            latest: None,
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

impl LawBook {
    /// Counts one evaluation at `t_s`: a command becomes the latest, and
    /// each guard that acted is counted; an error keeps the last command
    /// and counts as `law-error`.
    pub fn count(&mut self, t_s: f64, result: Result<TurnCommand, GuidanceError>) {
        match result {
            Ok(c) => {
                self.latest = Some((t_s, c));
                self.evaluations += 1;
                for guard in c.guards.iter() {
                    *self.guards.entry(guard.name().to_owned()).or_default() += 1;
                }
            }
            Err(_) => *self.guards.entry("law-error".to_owned()).or_default() += 1,
        }
    }

    /// The latest command of two books (the second's on a tie: onboard
    /// runs after the ground station within a tick).
    pub fn latest_of(a: &Self, b: &Self) -> Option<TurnCommand> {
        match (a.latest, b.latest) {
            (Some((ta, ca)), Some((tb, cb))) => Some(if ta > tb { ca } else { cb }),
            (x, y) => y.or(x).map(|(_, c)| c),
        }
    }

    /// Both books' counts added.
    pub fn merged(&self, other: &Self) -> (u64, BTreeMap<String, u64>) {
        let mut guards = self.guards.clone();
        for (name, n) in &other.guards {
            *guards.entry(name.clone()).or_default() += n;
        }
        (self.evaluations + other.evaluations, guards)
    }
}

/// The ground station's target estimate: the estimator on the GPS fixes,
/// and with a camera the geolocation filter on the detections (and on
/// the fixes too, fused).
#[derive(Debug, Clone)]
pub struct TargetTrack {
    /// The estimator on the GPS fixes.
    pub estimator: TargetEstimator,
    /// The geolocation filter, with a camera.
    pub geolocation: Option<Geolocation>,
    /// Which of the two the law flies on.
    pub source: EstimateSource,
    /// The road the GPS estimate is put on (`[target.estimator] road`).
    pub road: Option<Road>,
}

impl TargetTrack {
    /// The estimate the law flies on at `t_s` (`truth`: the target as it
    /// is, for the `truth` estimator).
    pub fn law_target(&self, t_s: f64, truth: &TargetState) -> Option<TargetKinematics> {
        match self.source {
            EstimateSource::Gps => {
                let k = self.estimator.estimate(t_s, truth)?;
                Some(self.road.as_ref().map_or(k, |r| r.project(k)))
            }
            EstimateSource::Camera | EstimateSource::Fused => self.located(t_s),
        }
    }

    /// The geolocation filter's estimate at `t_s`.
    pub fn located(&self, t_s: f64) -> Option<TargetKinematics> {
        self.geolocation.as_ref()?.estimate(t_s)
    }

    /// The geolocation filter's counts (zero without a camera).
    pub fn located_counts(&self) -> GeoCounts {
        self.geolocation
            .as_ref()
            .map(Geolocation::counts)
            .unwrap_or_default()
    }
}

/// The ground station's output.
#[derive(Debug, Clone)]
pub struct GroundOut {
    /// The target estimate.
    pub track: TargetTrack,
    /// The law's books here.
    pub law: LawBook,
    /// Commands sent this tick (to the uplink).
    pub sent: Mailbox<CommandPacket>,
}

/// A link's output.
#[derive(Debug, Clone)]
pub struct LinkOut<T> {
    /// Packets delivered this tick.
    pub delivered: Mailbox<T>,
    /// The channel's counters.
    pub stats: ChannelStats,
}

impl<T> Default for LinkOut<T> {
    fn default() -> Self {
        Self {
            delivered: Mailbox::default(),
            stats: ChannelStats::default(),
        }
    }
}

/// What the last frame showed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameView {
    /// What the camera showed of the target.
    pub view: View,
    /// The gimbal's angles.
    pub gimbal: GimbalAngles,
    /// Whether the gimbal was held at a stop short of where it was sent.
    pub at_limit: bool,
}

/// The camera's output.
#[derive(Debug, Clone, Default)]
pub struct CameraOut {
    /// The last frame.
    pub frame: Option<FrameView>,
    /// The frame's detection, posted at its tick (to the downlink, which
    /// keeps it for its next packet).
    pub detection: Mailbox<Detection>,
    /// Detections made so far.
    pub detections: u64,
}

/// The onboard computer's output.
#[derive(Debug, Clone)]
pub struct OnboardOut {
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
    pub target_cue: Option<(f64, TargetKinematics)>,
    /// The law's books here (placement onboard, or the predicted-target
    /// fallback).
    pub law: LawBook,
}

impl OnboardOut {
    /// Before the first run: flying `nominal`, nothing received.
    pub fn new(nominal: AutopilotCommand) -> Self {
        Self {
            watchdog: WatchdogState::Normal,
            reference: nominal,
            applied_saturated: false,
            applied_latency_s: None,
            uplink_latency_s: None,
            wind_est_ne_mps: [0.0; 2],
            hold_s: 0.0,
            lost_comm_s: 0.0,
            recovering_s: 0.0,
            lost_comm_entries: 0,
            target_cue: None,
            law: LawBook::default(),
        }
    }

    /// Whether the applied bank reference is the ground's and at its limit.
    pub fn saturated(&self) -> bool {
        self.watchdog.follows_ground() && self.applied_saturated
    }
}

/// The target's truth after the last advance.
#[derive(Debug, Clone, Default)]
pub struct TargetOut {
    /// Its state.
    pub state: TargetState,
    /// The leg after each plant step of the last advance (what the
    /// per-step surface figures are split by).
    pub step_legs: Vec<usize>,
}

/// Every stage's output. The writer of each field is named in its doc.
#[derive(Debug, Clone)]
pub struct Board {
    /// The current time, s (the scheduler).
    pub t_s: f64,
    /// The true wind (the wind stage).
    pub wind: WindNed,
    /// The true target (the target's motion).
    pub target: TargetOut,
    /// The aircraft's state (the plant).
    pub aircraft: PlantState,
    /// GPS fixes of the target arrived this tick (target sensing).
    pub fixes: Mailbox<Fix>,
    /// The camera (the camera stage).
    pub camera: CameraOut,
    /// Telemetry delivered to the ground station (the downlink).
    pub downlink: LinkOut<Telemetry>,
    /// The ground station.
    pub ground: GroundOut,
    /// Commands delivered onboard (the uplink).
    pub uplink: LinkOut<CommandPacket>,
    /// The onboard computer.
    pub onboard: OnboardOut,
}

impl Board {
    /// The latest law command, wherever the law ran.
    pub fn latest_command(&self) -> Option<TurnCommand> {
        LawBook::latest_of(&self.ground.law, &self.onboard.law)
    }

    /// The estimate the law flies on now.
    pub fn law_target(&self) -> Option<TargetKinematics> {
        self.ground.track.law_target(self.t_s, &self.target.state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mailbox_shows_its_items_on_their_tick_only() {
        let mut m = Mailbox::default();
        m.post(3, 'a');
        m.post(3, 'b');
        assert_eq!(m.at(3), &['a', 'b']);
        assert!(m.at(4).is_empty() && m.at(2).is_empty());
        m.post(5, 'c');
        assert_eq!(m.at(5), &['c']);
        assert!(m.at(3).is_empty());
    }

    fn cmd(bank: f64) -> TurnCommand {
        TurnCommand {
            psidot_cmd_rps: 0.0,
            bank_cmd_rad: bank,
            bank_saturated: false,
            guards: Default::default(),
        }
    }

    /// The latest of two books is the later command, the onboard one on a
    /// tie; counts add, every guard listed once.
    #[test]
    fn two_books_merge_by_time() {
        let (mut ground, mut onboard) = (LawBook::default(), LawBook::default());
        assert!(LawBook::latest_of(&ground, &onboard).is_none());
        ground.count(1.0, Ok(cmd(0.1)));
        assert_eq!(
            LawBook::latest_of(&ground, &onboard).map(|c| c.bank_cmd_rad),
            Some(0.1)
        );
        onboard.count(1.0, Ok(cmd(0.2)));
        assert_eq!(
            LawBook::latest_of(&ground, &onboard).map(|c| c.bank_cmd_rad),
            Some(0.2)
        );
        ground.count(2.0, Ok(cmd(0.3)));
        onboard.count(
            2.5,
            Err(GuidanceError::NonFinite {
                field: "uav_n_m",
                value: f64::NAN,
            }),
        );
        assert_eq!(
            LawBook::latest_of(&ground, &onboard).map(|c| c.bank_cmd_rad),
            Some(0.3)
        );
        let (n, guards) = ground.merged(&onboard);
        assert_eq!(n, 3);
        assert_eq!(guards["law-error"], 1);
        assert_eq!(guards.len(), ground.guards.len() + 1);
    }
}
