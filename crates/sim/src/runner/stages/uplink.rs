//! Commands up: through the channel's latency and loss, delivered onboard
//! in arrival order.

use super::{Bus, RunFailure, Stage, Tick};
use crate::link::Channel;
use crate::runner::bus::CommandPacket;
use crate::runner::clock::Clock;
use crate::runner::queue::PacketQueue;

/// The command link.
pub struct Uplink {
    channel: Channel,
    clock: Clock,
    in_flight: PacketQueue<CommandPacket>,
}

impl Uplink {
    /// Over `channel`.
    pub fn new(channel: Channel, clock: Clock) -> Self {
        Self {
            channel,
            clock,
            in_flight: PacketQueue::default(),
        }
    }
}

impl Stage for Uplink {
    fn due(&self, now: Tick, bus: &Bus) -> bool {
        !bus.uplink_outbox.is_empty() || self.in_flight.next_arrival().is_some_and(|a| a <= now)
    }

    fn run(&mut self, now: Tick, bus: &mut Bus) -> Result<(), RunFailure> {
        let t = self.clock.time(now);
        for pkt in bus.uplink_outbox.drain(..) {
            if let Some(arrival) = self.channel.send(t) {
                self.in_flight
                    .push(self.clock.tick_at(arrival), pkt.seq, pkt);
            }
        }
        bus.uplink = self.channel.stats();
        while let Some((_, pkt)) = self.in_flight.pop_arrived(now) {
            bus.onboard_inbox.push(pkt);
        }
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        self.in_flight.next_arrival().filter(|k| *k > now)
    }
}
