//! Packets in flight, ordered by arrival (then by sequence number, so that
//! packets arriving on the same tick are delivered in the order sent).

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

use super::clock::Tick;

/// A packet in flight.
#[derive(Debug, Clone)]
struct InFlight<T> {
    arrival: Tick,
    seq: u64,
    packet: T,
}

impl<T> PartialEq for InFlight<T> {
    fn eq(&self, other: &Self) -> bool {
        (self.arrival, self.seq) == (other.arrival, other.seq)
    }
}

impl<T> Eq for InFlight<T> {}

impl<T> PartialOrd for InFlight<T> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl<T> Ord for InFlight<T> {
    fn cmp(&self, other: &Self) -> Ordering {
        (self.arrival, self.seq).cmp(&(other.arrival, other.seq))
    }
}

/// A priority queue of packets by arrival tick.
#[derive(Debug, Clone)]
pub struct PacketQueue<T> {
    heap: BinaryHeap<Reverse<InFlight<T>>>,
}

impl<T> Default for PacketQueue<T> {
    fn default() -> Self {
        Self {
            heap: BinaryHeap::new(),
        }
    }
}

impl<T> PacketQueue<T> {
    /// Puts a packet in flight.
    pub fn push(&mut self, arrival: Tick, seq: u64, packet: T) {
        self.heap.push(Reverse(InFlight {
            arrival,
            seq,
            packet,
        }));
    }

    /// The earliest arrival tick in flight.
    pub fn next_arrival(&self) -> Option<Tick> {
        self.heap.peek().map(|p| p.0.arrival)
    }

    /// The next packet that has arrived by `now`, with its sequence number.
    pub fn pop_arrived(&mut self, now: Tick) -> Option<(u64, T)> {
        if self.next_arrival()? <= now {
            self.heap.pop().map(|p| (p.0.seq, p.0.packet))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delivers_by_arrival_then_sequence() {
        let mut q = PacketQueue::default();
        q.push(10, 1, "a");
        q.push(5, 3, "c");
        q.push(5, 2, "b");
        assert_eq!(q.next_arrival(), Some(5));
        assert_eq!(q.pop_arrived(4), None);
        assert_eq!(q.pop_arrived(5), Some((2, "b")));
        assert_eq!(q.pop_arrived(5), Some((3, "c")));
        assert_eq!(q.pop_arrived(9), None);
        assert_eq!(q.pop_arrived(12), Some((1, "a")));
        assert_eq!(q.next_arrival(), None);
    }
}
