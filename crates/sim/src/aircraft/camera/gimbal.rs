//! A two-axis gimbal: pan and tilt, each a first-order servo toward its
//! command with a rate limit, inside its travel.

use super::geometry::GimbalAngles;

/// The gimbal's limits and servo.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GimbalLimits {
    /// Pan travel, ± rad from forward.
    pub pan_travel_rad: f64,
    /// Tilt travel, rad: [min, max] below the airframe's horizon.
    pub tilt_range_rad: [f64; 2],
    /// Slew rate limit of each axis, rad/s.
    pub rate_rps: f64,
    /// Servo time constant, s (0: it reaches a command within its rate).
    pub time_constant_s: f64,
}

impl GimbalLimits {
    /// `wanted` inside the travel, and whether either axis had to be
    /// clamped (the target is outside the travel).
    pub fn clamp(&self, wanted: &GimbalAngles) -> (GimbalAngles, bool) {
        let pan = wanted
            .pan_rad
            .clamp(-self.pan_travel_rad, self.pan_travel_rad);
        let tilt = wanted
            .tilt_rad
            .clamp(self.tilt_range_rad[0], self.tilt_range_rad[1]);
        // Clamping returns the value itself when it is inside: any change
        // is the stop.
        let clamped = pan.to_bits() != wanted.pan_rad.to_bits()
            || tilt.to_bits() != wanted.tilt_rad.to_bits();
        (
            GimbalAngles {
                pan_rad: pan,
                tilt_rad: tilt,
            },
            clamped,
        )
    }
}

/// The gimbal's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gimbal {
    limits: GimbalLimits,
    angles: GimbalAngles,
}

impl Gimbal {
    /// At `start` (clamped into the travel).
    pub fn new(limits: GimbalLimits, start: GimbalAngles) -> Self {
        Self {
            limits,
            angles: limits.clamp(&start).0,
        }
    }

    /// Where it points now.
    pub fn angles(&self) -> GimbalAngles {
        self.angles
    }

    /// Its limits.
    pub fn limits(&self) -> &GimbalLimits {
        &self.limits
    }

    /// Moves `dt_s` toward `wanted` (clamped into the travel: pan does not
    /// pass its stops, the short way round through ±180° included): each
    /// axis closes `1 − e^(−dt/τ)` of its error, at most `rate·dt`.
    /// Returns whether `wanted` was outside the travel.
    pub fn step(&mut self, dt_s: f64, wanted: &GimbalAngles) -> bool {
        let (cmd, clamped) = self.limits.clamp(wanted);
        let gain = if self.limits.time_constant_s > 0.0 {
            1.0 - (-dt_s / self.limits.time_constant_s).exp()
        } else {
            1.0
        };
        let max_step = self.limits.rate_rps * dt_s;
        let axis = |now: f64, to: f64| now + (gain * (to - now)).clamp(-max_step, max_step);
        self.angles = GimbalAngles {
            pan_rad: axis(self.angles.pan_rad, cmd.pan_rad),
            tilt_rad: axis(self.angles.tilt_rad, cmd.tilt_rad),
        };
        clamped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> GimbalLimits {
        GimbalLimits {
            pan_travel_rad: 180f64.to_radians(),
            tilt_range_rad: [0.0, 90f64.to_radians()],
            rate_rps: 60f64.to_radians(),
            time_constant_s: 0.1,
        }
    }

    #[test]
    fn it_slews_at_its_rate_then_settles_as_a_first_order_servo() {
        let mut g = Gimbal::new(limits(), GimbalAngles::default());
        let wanted = GimbalAngles {
            pan_rad: 90f64.to_radians(),
            tilt_rad: 45f64.to_radians(),
        };
        // 1 s at 60°/s: pan has moved 60°, rate-limited all the way.
        for _ in 0..100 {
            assert!(!g.step(0.01, &wanted));
        }
        assert!((g.angles().pan_rad.to_degrees() - 60.0).abs() < 1e-6);
        // Tilt (45°) arrived in its rate-limited part and then its
        // exponential tail.
        assert!((g.angles().tilt_rad.to_degrees() - 45.0).abs() < 0.3);
        for _ in 0..200 {
            g.step(0.01, &wanted);
        }
        assert!((g.angles().pan_rad - wanted.pan_rad).abs() < 1e-4);
    }

    /// A target above the airframe's horizon (tilt < 0) or behind a
    /// narrower pan stop is outside the travel: reported, and the gimbal
    /// waits at its stop.
    #[test]
    fn a_command_outside_the_travel_is_clamped_and_reported() {
        let mut l = limits();
        l.pan_travel_rad = 100f64.to_radians();
        let mut g = Gimbal::new(l, GimbalAngles::default());
        let wanted = GimbalAngles {
            pan_rad: 150f64.to_radians(),
            tilt_rad: -10f64.to_radians(),
        };
        for _ in 0..1000 {
            assert!(g.step(0.01, &wanted));
        }
        assert!((g.angles().pan_rad.to_degrees() - 100.0).abs() < 1e-6);
        assert!(g.angles().tilt_rad.abs() < 1e-9);
    }
}
