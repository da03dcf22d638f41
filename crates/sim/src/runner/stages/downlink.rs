//! Telemetry down: the aircraft's state sampled at the link rate, through
//! the channel's latency and loss, delivered to the ground station in order
//! (a packet older than one already delivered is dropped). The camera's
//! detections wait here for the next packet and are lost with it.

use crate::aircraft::plant::PlantState;
use crate::ground::geolocation::Detection;
use crate::link::Channel;
use crate::runner::board::{LinkOut, OnboardOut, Telemetry};
use crate::runner::clock::{Clock, Tick, Timer};
use crate::runner::failure::RunFailure;
use crate::runner::queue::PacketQueue;
use crate::runner::stage::Stage;

/// The telemetry link.
pub struct Downlink {
    channel: Channel,
    send: Timer,
    clock: Clock,
    in_flight: PacketQueue<Telemetry>,
    seq: u64,
    last_delivered: u64,
    /// Detections since the last packet.
    waiting: Vec<Detection>,
}

impl Downlink {
    /// A channel sending every `period_s`.
    pub fn new(channel: Channel, period_s: f64, clock: Clock) -> Self {
        Self {
            channel,
            send: Timer::new(clock, period_s),
            clock,
            in_flight: PacketQueue::default(),
            seq: 0,
            last_delivered: 0,
            waiting: Vec::new(),
        }
    }
}

/// What the downlink reads.
pub struct DownlinkInput<'a> {
    /// The aircraft's state, as its sensors give it.
    pub aircraft: &'a PlantState,
    /// The onboard computer (its wind estimate and the uplink latency it
    /// measured ride in each packet).
    pub onboard: &'a OnboardOut,
    /// The camera's detection of this tick.
    pub detections: &'a [Detection],
}

impl Stage for Downlink {
    type Input<'a> = DownlinkInput<'a>;
    type Output = LinkOut<Telemetry>;

    fn due(&self, now: Tick, input: &DownlinkInput<'_>) -> bool {
        self.send.due(now)
            || self.in_flight.next_arrival().is_some_and(|a| a <= now)
            || !input.detections.is_empty()
    }

    fn step(
        &mut self,
        now: Tick,
        input: &DownlinkInput<'_>,
        out: &mut LinkOut<Telemetry>,
    ) -> Result<(), RunFailure> {
        let t = self.clock.time(now);
        self.waiting.extend_from_slice(input.detections);
        if self.send.due(now) {
            self.send.fire();
            self.seq += 1;
            // The detections ride in this packet, lost with it if it is.
            let detections = std::mem::take(&mut self.waiting);
            if let Some(arrival) = self.channel.send(t) {
                self.in_flight.push(
                    self.clock.tick_at(arrival),
                    self.seq,
                    Telemetry {
                        seq: self.seq,
                        sample_s: t,
                        state: *input.aircraft,
                        wind_est_ne_mps: input.onboard.wind_est_ne_mps,
                        uplink_latency_s: input.onboard.uplink_latency_s,
                        detections,
                    },
                );
            }
            out.stats = self.channel.stats();
        }
        while let Some((seq, pkt)) = self.in_flight.pop_arrived(now) {
            // Out of order: older than what the station already has.
            if seq > self.last_delivered {
                self.last_delivered = seq;
                out.delivered.post(now, pkt);
            }
        }
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        [self.send.next_after(now), self.in_flight.next_arrival()]
            .into_iter()
            .flatten()
            .filter(|k| *k > now)
            .min()
    }
}
