//! Commands up: through the channel's latency and loss, delivered onboard
//! in arrival order.

use crate::link::Channel;
use crate::runner::board::{CommandPacket, LinkOut};
use crate::runner::clock::{Clock, Tick};
use crate::runner::failure::RunFailure;
use crate::runner::queue::PacketQueue;
use crate::runner::stage::Stage;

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

/// What the uplink reads.
pub struct UplinkInput<'a> {
    /// The commands the ground station sent this tick.
    pub sent: &'a [CommandPacket],
}

impl Stage for Uplink {
    type Input<'a> = UplinkInput<'a>;
    type Output = LinkOut<CommandPacket>;

    fn due(&self, now: Tick, input: &UplinkInput<'_>) -> bool {
        !input.sent.is_empty() || self.in_flight.next_arrival().is_some_and(|a| a <= now)
    }

    fn step(
        &mut self,
        now: Tick,
        input: &UplinkInput<'_>,
        out: &mut LinkOut<CommandPacket>,
    ) -> Result<(), RunFailure> {
        let t = self.clock.time(now);
        for pkt in input.sent {
            if let Some(arrival) = self.channel.send(t) {
                self.in_flight
                    .push(self.clock.tick_at(arrival), pkt.seq, *pkt);
            }
        }
        out.stats = self.channel.stats();
        while let Some((_, pkt)) = self.in_flight.pop_arrived(now) {
            out.delivered.post(now, pkt);
        }
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        self.in_flight.next_arrival().filter(|k| *k > now)
    }
}
