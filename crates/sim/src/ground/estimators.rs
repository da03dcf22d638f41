//! The target filters behind `[target.estimator]`: a Kalman filter per
//! axis on (position, velocity, acceleration), and the interacting
//! multiple model (IMM) of a driving target that goes straight or
//! manoeuvres.
//!
//! Why an IMM: the law's feed-forward takes the target's speed rate and
//! course rate, both from its acceleration. A single constant-acceleration
//! filter on 1 Hz, 2 m fixes must choose one process noise: small, and it
//! lags every turn; large, and on the straights its acceleration is noise
//! that the law turns into bank. A ground vehicle does one thing at a
//! time: it drives straight (nearly constant velocity) or it turns or
//! changes speed (an acceleration that builds up over a second or two).
//! The IMM runs one filter for each and weighs them by how well each has
//! explained the recent fixes, so on a straight road the acceleration is
//! the straight model's zero (weighted by the small probability of a
//! manoeuvre), and in a turn it is the manoeuvre model's. That weight is
//! how the law uses an uncertain derivative: scaled by the probability
//! that it is there at all (Bar-Shalom, Li and Kirubarajan, *Estimation
//! with Applications to Tracking and Navigation*, 2001, §11.6: the
//! mixing, mode-matched filtering and combination steps used here).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// A Kalman filter on one axis: state (p, v, a), position measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AxisFilter {
    pub(crate) x: Vector3<f64>,
    pub(crate) p: Matrix3<f64>,
}

/// How an axis filter's state moves between fixes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Motion {
    /// Constant acceleration, driven by white jerk of PSD q (m²/s⁵).
    Acceleration,
    /// Constant velocity, driven by white acceleration of PSD q (m²/s³);
    /// the acceleration state is held at zero.
    Velocity,
}

impl AxisFilter {
    /// At `position`, with broad priors on speed (10 m/s) and acceleration
    /// (1 m/s²).
    pub(crate) fn new(position: f64) -> Self {
        Self {
            x: Vector3::new(position, 0.0, 0.0),
            p: Matrix3::from_diagonal(&Vector3::new(25.0, 100.0, 1.0)),
        }
    }

    pub(crate) fn transition(dt: f64, m: Motion) -> Matrix3<f64> {
        match m {
            Motion::Acceleration => {
                Matrix3::new(1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0)
            }
            Motion::Velocity => Matrix3::new(1.0, dt, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0),
        }
    }

    /// The discrete process noise over `dt` (van Loan), for unit PSD.
    pub(crate) fn noise(dt: f64, m: Motion) -> Matrix3<f64> {
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        match m {
            Motion::Acceleration => {
                let (dt4, dt5) = (dt3 * dt, dt3 * dt2);
                Matrix3::new(
                    dt5 / 20.0,
                    dt4 / 8.0,
                    dt3 / 6.0,
                    dt4 / 8.0,
                    dt3 / 3.0,
                    dt2 / 2.0,
                    dt3 / 6.0,
                    dt2 / 2.0,
                    dt,
                )
            }
            Motion::Velocity => {
                Matrix3::new(dt3 / 3.0, dt2 / 2.0, 0.0, dt2 / 2.0, dt, 0.0, 0.0, 0.0, 0.0)
            }
        }
    }

    /// The state predicted `dt` ahead (no covariance).
    pub(crate) fn predicted(&self, dt: f64, m: Motion) -> Vector3<f64> {
        Self::transition(dt, m) * self.x
    }

    pub(crate) fn predict(&mut self, dt: f64, q: f64, m: Motion) {
        let f = Self::transition(dt, m);
        self.p = f * self.p * f.transpose() + Self::noise(dt, m) * q;
        self.x = f * self.x;
    }

    /// Folds in a position measurement `z` of variance `r`; returns the
    /// innovation and its variance.
    pub(crate) fn update(&mut self, z: f64, r: f64) -> (f64, f64) {
        // H = [1 0 0]: the innovation variance is P₀₀ + r, the gain P's
        // first column over it.
        let s = self.p[(0, 0)] + r;
        let k: Vector3<f64> = self.p.column(0) / s;
        let nu = z - self.x[0];
        self.x += k * nu;
        self.p -= k * self.p.row(0);
        (nu, s)
    }
}

/// The Jacobian of `motion` at `x` by central differences, each state's
/// step a millionth of its size (at least 10⁻⁶): how the nonlinear
/// estimators (`car`'s models, crates/sim/src/ground/car.rs; `imm-turn`'s
/// turn, crates/sim/src/ground/turning.rs) carry their covariance through
/// their own transition.
pub(crate) fn central_jacobian<const D: usize>(
    x: &SVector<f64, D>,
    motion: impl Fn(&SVector<f64, D>) -> SVector<f64, D>,
) -> SMatrix<f64, D, D> {
    let mut f = SMatrix::<f64, D, D>::zeros();
    for j in 0..D {
        let h = 1e-6 * x[j].abs().max(1.0);
        let (mut hi, mut lo) = (*x, *x);
        hi[j] += h;
        lo[j] -= h;
        f.set_column(j, &((motion(&hi) - motion(&lo)) / (2.0 * h)));
    }
    f
}

/// The straight-or-manoeuvre Markov chain of the two-model IMMs (`Imm`
/// here, `TurnImm` in crates/sim/src/ground/turning.rs): each model left
/// at the rate its mean duration says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TwoModes {
    /// Mean time in the straight model, s.
    pub(crate) straight_s: f64,
    /// Mean time in the manoeuvre, s.
    pub(crate) manoeuvre_s: f64,
}

impl TwoModes {
    /// Each model's long-run probability: where a filter starts.
    pub(crate) fn long_run(self) -> [f64; 2] {
        let straight = self.straight_s / (self.straight_s + self.manoeuvre_s);
        [straight, 1.0 - straight]
    }

    /// The model-switching probabilities over `dt`: `p[i][j]` from i to j.
    pub(crate) fn switching(self, dt: f64) -> [[f64; 2]; 2] {
        let leave_straight = 1.0 - (-dt / self.straight_s).exp();
        let leave_manoeuvre = 1.0 - (-dt / self.manoeuvre_s).exp();
        [
            [1.0 - leave_straight, leave_straight],
            [leave_manoeuvre, 1.0 - leave_manoeuvre],
        ]
    }

    /// The switching over `dt`, and the models' probabilities `mu` carried
    /// across it.
    pub(crate) fn predicted(self, mu: [f64; 2], dt: f64) -> ([[f64; 2]; 2], [f64; 2]) {
        let pi = self.switching(dt);
        let c = [
            pi[0][0] * mu[0] + pi[1][0] * mu[1],
            pi[0][1] * mu[0] + pi[1][1] * mu[1],
        ];
        (pi, c)
    }
}

/// The weights model `j` starts from: the probability that the target was
/// in each model given that it is now in `j` (`pi` and `c` from
/// [`TwoModes::predicted`] of `mu`); even where `j` has no weight left.
pub(crate) fn mixing_weights(pi: &[[f64; 2]; 2], mu: [f64; 2], c: [f64; 2], j: usize) -> [f64; 2] {
    if c[j] > 0.0 {
        [pi[0][j] * mu[0] / c[j], pi[1][j] * mu[1] / c[j]]
    } else {
        [0.5, 0.5]
    }
}

/// The models' probabilities after a fix each explained with `likelihood`,
/// from their predicted `c`. A fix so far off that neither model explains
/// it (both likelihoods underflow) keeps the prior weights.
pub(crate) fn reweighed(likelihood: [f64; 2], c: [f64; 2]) -> [f64; 2] {
    let weighted = [likelihood[0] * c[0], likelihood[1] * c[1]];
    let total = weighted[0] + weighted[1];
    if total > 0.0 && total.is_finite() {
        [weighted[0] / total, weighted[1] / total]
    } else {
        c
    }
}

/// The IMM's two models and how long each lasts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImmSettings {
    /// Straight: white-acceleration PSD, m²/s³.
    pub straight_psd: f64,
    /// Manoeuvre: white-jerk PSD, m²/s⁵.
    pub manoeuvre_psd: f64,
    /// Mean time between manoeuvres, s.
    pub straight_s: f64,
    /// Mean length of a manoeuvre, s.
    pub manoeuvre_s: f64,
}

/// The two models, straight first.
const MODES: [Motion; 2] = [Motion::Velocity, Motion::Acceleration];

/// North and east filters of one model.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ModeFilters {
    n: AxisFilter,
    e: AxisFilter,
}

/// The IMM estimator's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Imm {
    settings: ImmSettings,
    /// Measurement variance, m².
    r: f64,
    modes: [ModeFilters; 2],
    /// The models' probabilities.
    mu: [f64; 2],
    /// Time of the last fix, s.
    t_s: f64,
}

impl Imm {
    /// Started at the first fix, with each model's long-run probability.
    pub fn new(settings: ImmSettings, r: f64, t_s: f64, n_m: f64, e_m: f64) -> Self {
        let f = ModeFilters {
            n: AxisFilter::new(n_m),
            e: AxisFilter::new(e_m),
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
    fn chain(settings: &ImmSettings) -> TwoModes {
        TwoModes {
            straight_s: settings.straight_s,
            manoeuvre_s: settings.manoeuvre_s,
        }
    }

    fn q(&self, k: usize) -> f64 {
        match MODES[k] {
            Motion::Velocity => self.settings.straight_psd,
            Motion::Acceleration => self.settings.manoeuvre_psd,
        }
    }

    /// One fix at `t_s` (in time order): mix, predict, update, reweigh.
    pub fn update(&mut self, t_s: f64, n_m: f64, e_m: f64) {
        self.update_with(t_s, [n_m, e_m], [self.r, self.r]);
    }

    /// The time of the last fix, s.
    pub fn last_fix_s(&self) -> f64 {
        self.t_s
    }

    /// One position measurement `z` (north, east) at `t_s` with its own
    /// variances on each axis, m² (in time order).
    pub fn update_with(&mut self, t_s: f64, z: [f64; 2], r: [f64; 2]) {
        let [n_m, e_m] = z;
        let dt = t_s - self.t_s;
        // Mixing: each model starts from the blend of both, weighted by
        // the probability that the target was in each given it is now in
        // this one.
        let (pi, c) = Self::chain(&self.settings).predicted(self.mu, dt.max(0.0));
        let old = self.modes;
        let mix_axis = |j: usize, pick: fn(&ModeFilters) -> &AxisFilter| -> AxisFilter {
            let w = mixing_weights(&pi, self.mu, c, j);
            let x = pick(&old[0]).x * w[0] + pick(&old[1]).x * w[1];
            let mut p = Matrix3::zeros();
            for (i, wi) in w.iter().enumerate() {
                let d = pick(&old[i]).x - x;
                p += (pick(&old[i]).p + d * d.transpose()) * *wi;
            }
            AxisFilter { x, p }
        };
        let mut likelihood = [0.0; 2];
        for (j, slot) in likelihood.iter_mut().enumerate() {
            let mut f = ModeFilters {
                n: mix_axis(j, |m| &m.n),
                e: mix_axis(j, |m| &m.e),
            };
            if dt > 0.0 {
                f.n.predict(dt, self.q(j), MODES[j]);
                f.e.predict(dt, self.q(j), MODES[j]);
            }
            let (nu_n, s_n) = f.n.update(n_m, r[0]);
            let (nu_e, s_e) = f.e.update(e_m, r[1]);
            // The axes are independent given the model.
            *slot = (-0.5 * (nu_n * nu_n / s_n + nu_e * nu_e / s_e)).exp()
                / (2.0 * std::f64::consts::PI * (s_n * s_e).sqrt());
            self.modes[j] = f;
        }
        self.mu = reweighed(likelihood, c);
        self.t_s = self.t_s.max(t_s);
    }

    /// The probability that the target is manoeuvring, at its last fix.
    pub fn manoeuvre_probability(&self) -> f64 {
        self.mu[1]
    }

    /// The combined north and east (p, v, a) predicted to `t_s`.
    pub fn predicted(&self, t_s: f64) -> (Vector3<f64>, Vector3<f64>) {
        let dt = (t_s - self.t_s).max(0.0);
        let (_, mu) = Self::chain(&self.settings).predicted(self.mu, dt);
        let mut n = Vector3::zeros();
        let mut e = Vector3::zeros();
        for (k, m) in self.modes.iter().enumerate() {
            n += m.n.predicted(dt, MODES[k]) * mu[k];
            e += m.e.predicted(dt, MODES[k]) * mu[k];
        }
        (n, e)
    }
}
