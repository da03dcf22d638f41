//! Telemetry down: the aircraft's state sampled at the link rate, through
//! the channel's latency and loss, delivered to the ground station in order
//! (a packet older than one already delivered is dropped).

use super::{Bus, RunFailure, Stage, Tick};
use crate::link::Channel;
use crate::runner::bus::Telemetry;
use crate::runner::clock::{Clock, Every};
use crate::runner::queue::PacketQueue;

/// The telemetry link.
pub struct Downlink {
    channel: Channel,
    send: Every,
    clock: Clock,
    in_flight: PacketQueue<Telemetry>,
    seq: u64,
    last_delivered: u64,
}

impl Downlink {
    /// A channel sending every `period_s`.
    pub fn new(channel: Channel, period_s: f64, clock: Clock) -> Self {
        Self {
            channel,
            send: Every::new(period_s),
            clock,
            in_flight: PacketQueue::default(),
            seq: 0,
            last_delivered: 0,
        }
    }
}

impl Stage for Downlink {
    fn due(&self, now: Tick, _bus: &Bus) -> bool {
        self.send.due(now, &self.clock) || self.in_flight.next_arrival().is_some_and(|a| a <= now)
    }

    fn run(&mut self, now: Tick, bus: &mut Bus) -> Result<(), RunFailure> {
        let t = self.clock.time(now);
        if self.send.due(now, &self.clock) {
            self.send.fire();
            self.seq += 1;
            // The detections ride in this packet, lost with it if it is.
            let detections = std::mem::take(&mut bus.camera.outbox);
            if let Some(arrival) = self.channel.send(t) {
                self.in_flight.push(
                    self.clock.tick_at(arrival),
                    self.seq,
                    Telemetry {
                        seq: self.seq,
                        sample_s: t,
                        state: bus.aircraft,
                        wind_est_ne_mps: bus.onboard.wind_est_ne_mps,
                        uplink_latency_s: bus.onboard.uplink_latency_s,
                        detections,
                    },
                );
            }
            bus.downlink = self.channel.stats();
        }
        while let Some((seq, pkt)) = self.in_flight.pop_arrived(now) {
            // Out of order: older than what the station already has.
            if seq > self.last_delivered {
                self.last_delivered = seq;
                bus.ground_inbox.push(pkt);
            }
        }
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        let send = self.send.next_tick(&self.clock);
        [Some(send), self.in_flight.next_arrival()]
            .into_iter()
            .flatten()
            .filter(|k| *k > now)
            .min()
    }
}
