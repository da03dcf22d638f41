//! Time on the plant's step grid: every event of the loop falls on a tick.

/// A plant step count since t = 0.
pub type Tick = u64;

/// The grid: ticks of the plant's step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    dt_s: f64,
}

impl Clock {
    /// A grid of step `dt_s` (> 0).
    pub fn new(dt_s: f64) -> Self {
        Self { dt_s }
    }

    /// The step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The first tick at or after `t_s` (a nanosecond of slack absorbs
    /// rounding: 0.3 s on a 0.1 s grid is tick 3, not 4).
    pub fn tick_at(&self, t_s: f64) -> Tick {
        (t_s / self.dt_s - 1e-9).ceil().max(0.0) as Tick
    }

    /// The time of tick `k`, s.
    pub fn time(&self, k: Tick) -> f64 {
        k as f64 * self.dt_s
    }

    /// How many steps one period of `rate_hz` spans, if it is a whole
    /// number of them (to 10⁻⁹).
    pub fn steps_per(&self, rate_hz: f64) -> Option<u64> {
        let n = 1.0 / (rate_hz * self.dt_s);
        let r = n.round();
        (r >= 1.0 && (n - r).abs() <= 1e-9 * r).then_some(r as u64)
    }
}

/// A periodic timer on a grid: its n-th firing is at the first tick at or
/// after n·period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timer {
    clock: Clock,
    period_s: f64,
    n: u64,
}

impl Timer {
    /// A timer firing at t = 0 and every `period_s` (> 0) after.
    pub fn new(clock: Clock, period_s: f64) -> Self {
        Self {
            clock,
            period_s,
            n: 0,
        }
    }

    /// A timer firing at `rate_hz` (> 0).
    pub fn at_rate(clock: Clock, rate_hz: f64) -> Self {
        Self::new(clock, 1.0 / rate_hz)
    }

    /// The period, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// The tick of the next firing.
    pub fn next_tick(&self) -> Tick {
        self.clock.tick_at(self.n as f64 * self.period_s)
    }

    /// The tick of the next firing, if it falls after `now`.
    pub fn next_after(&self, now: Tick) -> Option<Tick> {
        Some(self.next_tick()).filter(|k| *k > now)
    }

    /// Whether a firing is due at `now`.
    pub fn due(&self, now: Tick) -> bool {
        now >= self.next_tick()
    }

    /// Marks the due firing done.
    pub fn fire(&mut self) {
        self.n += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_and_rates() {
        let c = Clock::new(1.0 / 120.0);
        assert_eq!(c.tick_at(0.0), 0);
        assert_eq!(c.tick_at(0.1), 12);
        assert_eq!(c.tick_at(0.1001), 13);
        assert_eq!(c.steps_per(10.0), Some(12));
        assert_eq!(c.steps_per(120.0), Some(1));
        assert_eq!(c.steps_per(50.0), None);
        assert_eq!(c.steps_per(240.0), None);
        let k = Clock::new(0.02);
        assert_eq!(k.steps_per(20.0), None);
        assert_eq!(k.steps_per(25.0), Some(2));
        let mut e = Timer::new(k, 1.0 / 3.0);
        assert!(e.due(0));
        assert_eq!(e.next_after(0), None);
        e.fire();
        // 1/3 s on a 0.02 s grid: 16.67 steps, so the next firing is at 17.
        assert_eq!(e.next_tick(), 17);
        assert_eq!(e.next_after(16), Some(17));
        assert_eq!(e.next_after(17), None);
    }
}
