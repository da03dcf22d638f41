//! `kind = "imm-turn"`: the straight-or-manoeuvring IMM of
//! [`crate::ground::estimators`] with its manoeuvre a coordinated turn
//! that changes speed (the turn rate and the speed's rate states), where
//! `imm`'s is a white-jerk acceleration on each axis.
//!
//! Why: on the paper flight the law onboard, on the true target, leaves
//! y₁ at 2.8 m RMS and on `imm` at 9 m, and noise-free, undelayed fixes
//! still leave `imm` at 5.8 m (README, "Where the law runs"): the error
//! is `imm`'s lag in a turn's onset. A white-jerk model must learn two
//! accelerations from 1 Hz, 2 m fixes and holds them fixed in space while
//! the velocity turns; a car in a bend turns its velocity at a rate it
//! holds, one number, which three fixes of the bend pin down, and the
//! prediction across the GPS's delay and the link follows the arc. The
//! turn rate and the speed's rate are what the law's feed-forward takes
//! (Bar-Shalom, Li and Kirubarajan, 2001, §11.7: the coordinated-turn
//! model; the mixing as in `estimators.rs`).
//!
//! State, one vector for both models so that they mix: north, east (m),
//! north and east velocity (m/s), turn rate (rad/s), speed rate (m/s²).
//! The straight model holds the last two at zero; the turning one lets
//! each wander as a random walk. The turn is nonlinear: each model is an
//! extended Kalman filter, its transition's Jacobian taken by central
//! differences of the motion itself, so the two can never disagree.

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

use super::estimators::{TwoModes, central_jacobian, mixing_weights, reweighed};

type State = SVector<f64, 6>;
type Cov = SMatrix<f64, 6, 6>;

/// The two models' noises and how long each lasts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnSettings {
    /// Straight: white-acceleration PSD on each axis, m²/s³.
    pub straight_psd: f64,
    /// Turning: white-acceleration PSD on each axis beside the turn, m²/s³.
    pub turn_accel_psd: f64,
    /// Turning: the turn rate's random-walk PSD, rad²/s³.
    pub turn_rate_psd: f64,
    /// Turning: the speed rate's random-walk PSD, m²/s⁵.
    pub speed_rate_psd: f64,
    /// Mean time between manoeuvres, s.
    pub straight_s: f64,
    /// Mean length of a manoeuvre, s.
    pub manoeuvre_s: f64,
}

/// Below this speed, m/s, the speed rate has no direction to act along.
const MIN_SPEED_MPS: f64 = 0.5;

/// The longest integration step of the turn, s.
const STEP_S: f64 = 0.05;

/// The time derivative of `x` in the turning model.
fn derivative(x: &State) -> State {
    let (vn, ve, w, a) = (x[2], x[3], x[4], x[5]);
    let v = vn.hypot(ve);
    let (un, ue) = if v > MIN_SPEED_MPS {
        (vn / v, ve / v)
    } else {
        (0.0, 0.0)
    };
    State::new(vn, ve, a * un - w * ve, a * ue + w * vn, 0.0, 0.0)
}

/// `x` moved `dt` ahead by model `turning` (the straight model zeroes the
/// turn and speed rates and flies straight on).
fn motion(x: &State, dt: f64, turning: bool) -> State {
    if !turning {
        return State::new(x[0] + x[2] * dt, x[1] + x[3] * dt, x[2], x[3], 0.0, 0.0);
    }
    // Classical Runge-Kutta in steps of at most STEP_S: the arc over a
    // 2 s prediction at 6°/s stays within millimetres of the closed form.
    let n = (dt / STEP_S).ceil().max(1.0);
    let h = dt / n;
    let mut y = *x;
    for _ in 0..n as usize {
        let k1 = derivative(&y);
        let k2 = derivative(&(y + k1 * (h / 2.0)));
        let k3 = derivative(&(y + k2 * (h / 2.0)));
        let k4 = derivative(&(y + k3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    y
}

/// The Jacobian of [`motion`] at `x`, by central differences.
fn jacobian(x: &State, dt: f64, turning: bool) -> Cov {
    central_jacobian(x, |y| motion(y, dt, turning))
}

/// One model's filter.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ModeFilter {
    x: State,
    p: Cov,
}

impl ModeFilter {
    /// The discrete process noise over `dt`: the white accelerations'
    /// (exact for the straight model) plus the rates' random walks carried
    /// through the motion from the interval's midpoint.
    fn noise(&self, s: &TurnSettings, dt: f64, turning: bool) -> Cov {
        let q = if turning {
            s.turn_accel_psd
        } else {
            s.straight_psd
        };
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        let mut out = Cov::zeros();
        for axis in 0..2 {
            out[(axis, axis)] = q * dt3 / 3.0;
            out[(axis, axis + 2)] = q * dt2 / 2.0;
            out[(axis + 2, axis)] = q * dt2 / 2.0;
            out[(axis + 2, axis + 2)] = q * dt;
        }
        if turning {
            let mut qc = Cov::zeros();
            qc[(4, 4)] = s.turn_rate_psd * dt;
            qc[(5, 5)] = s.speed_rate_psd * dt;
            let half = jacobian(&self.x, dt / 2.0, true);
            out += half * qc * half.transpose();
        }
        out
    }

    fn predict(&mut self, s: &TurnSettings, dt: f64, turning: bool) {
        let f = jacobian(&self.x, dt, turning);
        let q = self.noise(s, dt, turning);
        self.x = motion(&self.x, dt, turning);
        self.p = f * self.p * f.transpose() + q;
    }

    /// Folds in a position fix `z` of variance `r` on each axis; returns
    /// the fix's likelihood under this model.
    fn update(&mut self, z: Vector2<f64>, r: [f64; 2]) -> f64 {
        let s = self.p.fixed_view::<2, 2>(0, 0).into_owned() + Matrix2::new(r[0], 0.0, 0.0, r[1]);
        let Some(s_inv) = s.try_inverse() else {
            return 0.0;
        };
        let nu = z - self.x.fixed_rows::<2>(0).into_owned();
        let pht = self.p.fixed_view::<6, 2>(0, 0).into_owned();
        let k = pht * s_inv;
        self.x += k * nu;
        self.p -= k * pht.transpose();
        // Symmetric against rounding.
        self.p = (self.p + self.p.transpose()) * 0.5;
        let d2 = (nu.transpose() * s_inv * nu)[(0, 0)];
        (-0.5 * d2).exp() / (2.0 * std::f64::consts::PI * s.determinant().max(0.0).sqrt())
    }
}

/// The straight-or-turning IMM's state.
#[derive(Debug, Clone, PartialEq)]
pub struct TurnImm {
    settings: TurnSettings,
    /// Measurement variance, m².
    r: f64,
    /// Straight first.
    modes: [ModeFilter; 2],
    /// The models' probabilities.
    mu: [f64; 2],
    /// Time of the last fix, s.
    t_s: f64,
}

/// The models in the order of [`TurnImm::modes`]: whether each turns.
const TURNING: [bool; 2] = [false, true];

impl TurnImm {
    /// Started at the first fix with broad priors (speed 10 m/s, turn rate
    /// 0.1 rad/s, speed rate 1 m/s²) and each model's long-run probability.
    pub fn new(settings: TurnSettings, r: f64, t_s: f64, n_m: f64, e_m: f64) -> Self {
        let p = Cov::from_diagonal(&State::new(25.0, 25.0, 100.0, 100.0, 0.01, 1.0));
        let f = ModeFilter {
            x: State::new(n_m, e_m, 0.0, 0.0, 0.0, 0.0),
            p,
        };
        let mu = Self::chain(&settings).long_run();
        Self {
            settings,
            r,
            modes: [f, f],
            mu,
            t_s,
        }
    }

    /// The models' switching, from their mean durations.
    fn chain(settings: &TurnSettings) -> TwoModes {
        TwoModes {
            straight_s: settings.straight_s,
            manoeuvre_s: settings.manoeuvre_s,
        }
    }

    /// Each model's start: the blend of both, weighted by the probability
    /// that the target was in each given that it is now in this one; and
    /// the models' predicted probabilities. The straight model's zero
    /// rates mix in as zeros: carrying the turning model's rates through
    /// it instead (as `car` does) left the paper flight onboard at y₁
    /// 7.3 m against 5.5 m (kinematic, seeds 1–4).
    fn mixed(&self, dt: f64) -> ([ModeFilter; 2], [f64; 2]) {
        let (pi, c) = Self::chain(&self.settings).predicted(self.mu, dt);
        let mix = |j: usize| {
            let w = mixing_weights(&pi, self.mu, c, j);
            let x = self.modes[0].x * w[0] + self.modes[1].x * w[1];
            let mut p = Cov::zeros();
            for (m, wi) in self.modes.iter().zip(w) {
                let d = m.x - x;
                p += (m.p + d * d.transpose()) * wi;
            }
            ModeFilter { x, p }
        };
        ([mix(0), mix(1)], c)
    }

    /// One position fix `z` (north, east) at `t_s`, in time order: mix,
    /// predict, update, reweigh.
    pub fn update(&mut self, t_s: f64, n_m: f64, e_m: f64) {
        let dt = (t_s - self.t_s).max(0.0);
        let (mut modes, c) = self.mixed(dt);
        let mut likelihood = [0.0; 2];
        for (j, f) in modes.iter_mut().enumerate() {
            if dt > 0.0 {
                f.predict(&self.settings, dt, TURNING[j]);
            }
            likelihood[j] = f.update(Vector2::new(n_m, e_m), [self.r, self.r]);
        }
        self.modes = modes;
        self.mu = reweighed(likelihood, c);
        self.t_s = self.t_s.max(t_s);
    }

    /// The probability that the target is turning or changing speed, at its
    /// last fix.
    pub fn manoeuvre_probability(&self) -> f64 {
        self.mu[1]
    }

    /// The combined state predicted to `t_s`, as north, east, their
    /// velocities and their accelerations (m, m/s, m/s²): each model flown
    /// on by its own motion, weighted by its predicted probability.
    pub fn predicted(&self, t_s: f64) -> [f64; 6] {
        let dt = (t_s - self.t_s).max(0.0);
        let (_, mu) = Self::chain(&self.settings).predicted(self.mu, dt);
        let mut out = [0.0; 6];
        for (k, m) in self.modes.iter().enumerate() {
            let x = motion(&m.x, dt, TURNING[k]);
            let a = derivative(&x);
            for (o, v) in out.iter_mut().zip([x[0], x[1], x[2], x[3], a[2], a[3]]) {
                *o += v * mu[k];
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The turn is flown along its circle: 2 s at 6°/s and 8 m/s from
    /// heading north ends where the closed form puts it, and a speed rate
    /// alone is the straight line's ½at².
    #[test]
    fn the_turn_is_flown_along_its_arc() {
        let (v, w, dt) = (8.0, 6f64.to_radians(), 2.0);
        let x = motion(&State::new(0.0, 0.0, v, 0.0, w, 0.0), dt, true);
        let r = v / w;
        assert!((x[0] - r * (w * dt).sin()).abs() < 1e-6, "north {}", x[0]);
        assert!(
            (x[1] - r * (1.0 - (w * dt).cos())).abs() < 1e-6,
            "east {}",
            x[1]
        );
        assert!((x[2] - v * (w * dt).cos()).abs() < 1e-6);
        assert!((x[3] - v * (w * dt).sin()).abs() < 1e-6);
        let y = motion(&State::new(0.0, 0.0, v, 0.0, 0.0, 0.5), dt, true);
        assert!(
            (y[0] - (v * dt + 0.25 * dt * dt)).abs() < 1e-9,
            "north {}",
            y[0]
        );
        assert!((y[2] - (v + 0.5 * dt)).abs() < 1e-9);
        let z = motion(&State::new(0.0, 0.0, v, 0.0, w, 0.5), dt, false);
        assert_eq!((z[0], z[1], z[4], z[5]), (v * dt, 0.0, 0.0, 0.0));
    }

    /// The Jacobian of the turn is the closed form's: ∂n/∂ω of the arc.
    #[test]
    fn the_jacobian_is_the_arc_s() {
        let (v, w, dt) = (8.0, 0.1, 1.0);
        let f = jacobian(&State::new(0.0, 0.0, v, 0.0, w, 0.0), dt, true);
        // n = (v/ω) sin ωt: ∂n/∂ω = v (t cos ωt / ω − sin ωt / ω²).
        let dn_dw = v * (dt * (w * dt).cos() / w - (w * dt).sin() / (w * w));
        assert!(
            (f[(0, 4)] - dn_dw).abs() < 1e-5,
            "{} against {dn_dw}",
            f[(0, 4)]
        );
        // The position carries itself over; differencing leaves rounding.
        assert!((f[(0, 0)] - 1.0).abs() < 1e-6, "{}", f[(0, 0)]);
    }
}
