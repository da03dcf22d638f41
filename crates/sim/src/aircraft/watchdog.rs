//! The onboard watchdog of a Piccolo-like autopilot: on a link loss it
//! holds the last command for `hold_s`, then flies a lost-comm loiter, and
//! returns to the ground station's commands once packets come back.

use serde::{Deserialize, Serialize};

/// What the autopilot is flying.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WatchdogState {
    /// Commands arrive on time.
    #[default]
    Normal,
    /// A packet is overdue: the last command is held.
    Hold,
    /// No packet for `hold_s`: the lost-comm loiter flies.
    LostComm,
    /// Packets are back, but fewer than `recovery_packets` in a row: the
    /// loiter still flies.
    Recovering,
}

impl WatchdogState {
    /// Stable name for logs.
    pub fn as_str(self) -> &'static str {
        match self {
            WatchdogState::Normal => "normal",
            WatchdogState::Hold => "hold",
            WatchdogState::LostComm => "lost-comm",
            WatchdogState::Recovering => "recovering",
        }
    }

    /// Whether the ground station's commands are applied.
    pub fn follows_ground(self) -> bool {
        matches!(self, WatchdogState::Normal | WatchdogState::Hold)
    }
}

/// The watchdog.
#[derive(Debug, Clone)]
pub struct Watchdog {
    overdue_s: f64,
    hold_s: f64,
    recovery_packets: u32,
    last_rx_s: f64,
    streak: u32,
    state: WatchdogState,
}

impl Watchdog {
    /// A packet is overdue after 1.5 link periods; lost-comm after `hold_s`
    /// without packets. The run starts in `Normal` as if a command had just
    /// arrived.
    pub fn new(link_period_s: f64, hold_s: f64, recovery_packets: u32) -> Self {
        Self {
            overdue_s: 1.5 * link_period_s,
            hold_s,
            recovery_packets: recovery_packets.max(1),
            last_rx_s: 0.0,
            streak: 0,
            state: WatchdogState::Normal,
        }
    }

    /// A command packet arrived at `t_s`.
    pub fn on_packet(&mut self, t_s: f64) {
        let on_time = t_s - self.last_rx_s <= self.overdue_s;
        self.last_rx_s = t_s;
        self.state = match self.state {
            WatchdogState::Normal | WatchdogState::Hold => WatchdogState::Normal,
            WatchdogState::LostComm | WatchdogState::Recovering => {
                self.streak = if self.state == WatchdogState::Recovering && on_time {
                    self.streak + 1
                } else {
                    1
                };
                if self.streak >= self.recovery_packets {
                    WatchdogState::Normal
                } else {
                    WatchdogState::Recovering
                }
            }
        };
    }

    /// Advances the timers to `t_s` and returns the state.
    pub fn update(&mut self, t_s: f64) -> WatchdogState {
        let gap = t_s - self.last_rx_s;
        self.state = match self.state {
            WatchdogState::Normal if gap > self.overdue_s => WatchdogState::Hold,
            WatchdogState::Hold if gap > self.hold_s => WatchdogState::LostComm,
            WatchdogState::Recovering if gap > self.overdue_s => WatchdogState::LostComm,
            s => s,
        };
        // A long gap seen only now (coarse updates) goes straight through.
        if self.state == WatchdogState::Hold && gap > self.hold_s {
            self.state = WatchdogState::LostComm;
        }
        self.state
    }

    /// The current state.
    pub fn state(&self) -> WatchdogState {
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hold_then_lost_comm_then_recovery() {
        let mut w = Watchdog::new(1.0, 5.0, 2);
        for k in 1..=10 {
            w.on_packet(f64::from(k));
            assert_eq!(w.update(f64::from(k) + 0.5), WatchdogState::Normal);
        }
        // Link drops after t = 10.
        assert_eq!(w.update(11.4), WatchdogState::Normal);
        assert_eq!(w.update(11.6), WatchdogState::Hold);
        assert_eq!(w.update(14.9), WatchdogState::Hold);
        assert_eq!(w.update(15.1), WatchdogState::LostComm);
        // One packet is not enough with recovery_packets = 2.
        w.on_packet(20.0);
        assert_eq!(w.update(20.1), WatchdogState::Recovering);
        w.on_packet(21.0);
        assert_eq!(w.update(21.1), WatchdogState::Normal);
        // A recovery streak broken by a gap falls back to lost-comm.
        let mut w = Watchdog::new(1.0, 5.0, 3);
        w.update(7.0);
        w.on_packet(8.0);
        assert_eq!(w.state(), WatchdogState::Recovering);
        assert_eq!(w.update(9.6), WatchdogState::LostComm);
    }

    /// Hysteresis on recovery: with three packets in a row required, a
    /// lone good packet in a burst of losses leaves the autopilot in its
    /// lost-comm behaviour (recovering, then lost-comm again when the next
    /// packet is overdue); three on time bring the ground back.
    #[test]
    fn one_good_packet_in_a_burst_does_not_end_lost_comm() {
        let mut w = Watchdog::new(1.0, 5.0, 3);
        w.on_packet(1.0);
        assert_eq!(w.update(10.0), WatchdogState::LostComm);
        w.on_packet(10.2);
        assert_eq!(w.update(10.3), WatchdogState::Recovering);
        assert_eq!(w.update(12.0), WatchdogState::LostComm);
        w.on_packet(13.0);
        w.on_packet(14.0);
        assert_eq!(w.update(14.1), WatchdogState::Recovering);
        w.on_packet(15.0);
        assert_eq!(w.update(15.1), WatchdogState::Normal);
    }
}
