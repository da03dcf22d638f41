//! The `car` estimator: an interacting multiple model of a road vehicle
//! with three models (cruising, changing speed, turning), the turn rate a
//! state of the turning model, and every estimate kept within what a car
//! can do.
//!
//! Why three models and not the two of [`crate::ground::estimators`]: a
//! car that turns does so at a nearly constant rate (the wheel held), so
//! a model whose state is the turn rate locks onto it within a few fixes,
//! where a constant-acceleration model must first grow a centripetal
//! acceleration vector that then has to rotate with the velocity (it
//! cannot: its acceleration is constant), and lags the whole turn. A car
//! that pulls away or brakes does so for a few seconds; the speed-change
//! model's acceleration is a Singer process (Singer, "Estimating optimal
//! tracking filter performance for manned maneuvering targets", IEEE
//! Trans. AES 6(4), 1970) that decays with the time constant of such a
//! manoeuvre, so that a prediction across the GPS's delay does not carry
//! a pull-away's acceleration on after the car has reached its speed
//! (the overshoot a constant-acceleration extrapolation gives).
//!
//! All three share one state, x = (n, e, vₙ, vₑ, aₙ, aₑ, ω): what a model
//! does not move it holds at zero with a prior spread, so that mixing
//! hands a manoeuvre model a turn rate or an acceleration to start from.
//! The turning model is nonlinear (velocity rotated by ω·dt) and filtered
//! as an extended Kalman filter, its Jacobian taken by central
//! differences of the same transition (exact for the linear models).

use std::collections::VecDeque;

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

use super::estimators::central_jacobian;

/// The shared state: north, east, their velocities and accelerations,
/// and the turn rate (rad/s, positive turning right: course increasing).
pub type State = SVector<f64, 7>;
/// Its covariance.
pub type Cov = SMatrix<f64, 7, 7>;

const N: usize = 0;
const E: usize = 1;
const VN: usize = 2;
const VE: usize = 3;
const AN: usize = 4;
const AE: usize = 5;
const W: usize = 6;

/// The spread of an acceleration a cruising car could begin, 1σ, m/s²:
/// what the speed-change model starts from when mixing hands it a cruise
/// (a pull-away's 2–3 m/s² is within 3σ).
const ACCEL_PRIOR_MPS2: f64 = 1.0;
/// The spread of a turn rate a car driving straight could begin, 1σ,
/// rad/s (11°/s: a 6°/s bend is within 1σ, a 90° junction taken in 8 s
/// within 2σ; 0.1 rad/s was slower to take up a 6°/s turn by 3 % of its
/// rate at 5 s).
const TURN_PRIOR_RPS: f64 = 0.2;
/// Below this speed, m/s, a car has no usable direction: its
/// acceleration is bounded by the larger of its limits in any direction,
/// and its turn rate is not estimated (a car turns only as it rolls).
const MIN_SPEED_MPS: f64 = 0.5;
/// How far back the look-back for a turn's onset seeks it, s: at 1 Hz
/// and 2 m a 6°/s turn at 8 m/s has left the straight by 6.7 m at its
/// fourth fix (3σ of a fix) and 10.5 m at its fifth, so an onset the
/// look-back can tell is within the last six seconds.
const LOOK_BACK_S: f64 = 6.0;
/// How long a straight the look-back holds the fixes before an onset to,
/// s: a line through 20 s of 1 Hz, 2 m fixes has its velocity to about
/// 0.1 m/s, and that is what makes a turn's first fixes tell. Measured
/// on the tests against the truth: 12 s took a 6°/s turn's rate to 79.5 %
/// of the truth at 5 s, 20 s to 91 %.
const HISTORY_S: f64 = 20.0;
/// At most this many fixes are kept for it (at a fast GPS, the last ones
/// within [`HISTORY_S`]).
const LOOK_BACK_FIXES: usize = 32;
/// Below this speed, m/s, the look-back does not seek a turn: a still or
/// creeping car's 2 m fixes give it a speed of 1–5 m/s and any course.
const LOOK_BACK_MIN_SPEED_MPS: f64 = 2.0;
/// The noise of the look-back's hypotheses (a straight held exactly, an
/// arc at one rate), m²/s³ and rad²/s³: a billionth, so that the filter's
/// covariance stays positive.
const RIGID_PSD: f64 = 1e-9;

/// What a car can do: bounds every estimate is held within (the
/// estimate's projection onto its constraints: Simon, *Optimal State
/// Estimation*, 2006, §7.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleLimits {
    /// Largest forward acceleration, m/s².
    pub accel_mps2: f64,
    /// Largest braking deceleration, m/s².
    pub brake_mps2: f64,
    /// Largest lateral (centripetal) acceleration, m/s².
    pub lateral_mps2: f64,
    /// Smallest turning radius, m (the steering's lock).
    pub min_turn_radius_m: f64,
}

impl VehicleLimits {
    /// The largest turn rate at `speed`, rad/s: the steering's lock at
    /// low speed, the tyres' grip above.
    pub fn max_turn_rate(&self, speed: f64) -> f64 {
        (speed / self.min_turn_radius_m).min(self.lateral_mps2 / speed.max(MIN_SPEED_MPS))
    }

    /// `x` held within the limits: the turn rate within
    /// [`Self::max_turn_rate`], the acceleration along the velocity
    /// within [−brake, accel] and across it within ±lateral.
    fn clamp(&self, x: &mut State) {
        let v = Vector2::new(x[VN], x[VE]);
        let speed = v.norm();
        let a = Vector2::new(x[AN], x[AE]);
        if speed < MIN_SPEED_MPS {
            x[W] = 0.0;
            let most = self.accel_mps2.max(self.brake_mps2);
            if a.norm() > most {
                let a = a * (most / a.norm());
                x[AN] = a[0];
                x[AE] = a[1];
            }
            return;
        }
        let w_max = self.max_turn_rate(speed);
        x[W] = x[W].clamp(-w_max, w_max);
        let t = v / speed;
        let n = Vector2::new(-t[1], t[0]);
        let along = a.dot(&t).clamp(-self.brake_mps2, self.accel_mps2);
        let across = a.dot(&n).clamp(-self.lateral_mps2, self.lateral_mps2);
        let a = t * along + n * across;
        x[AN] = a[0];
        x[AE] = a[1];
    }
}

/// The `car` estimator's models and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarSettings {
    /// Cruising: white-acceleration PSD, m²/s³.
    pub cruise_psd: f64,
    /// Changing speed: PSD of the white noise driving the Singer
    /// acceleration, m²/s⁵.
    pub accel_psd: f64,
    /// Changing speed: the acceleration's correlation time, s.
    pub accel_tau_s: f64,
    /// Turning: white turn-acceleration PSD, rad²/s³.
    pub turn_rate_psd: f64,
    /// Mean time between manoeuvres, s.
    pub cruise_s: f64,
    /// Mean length of a speed change, s.
    pub speed_change_s: f64,
    /// Mean length of a turn, s.
    pub turn_s: f64,
    /// What the car can do.
    pub limits: VehicleLimits,
}

/// The three models, cruising first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Model {
    Cruise,
    SpeedChange,
    Turn,
}

const MODELS: [Model; 3] = [Model::Cruise, Model::SpeedChange, Model::Turn];

/// One model's filter.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ModelFilter {
    x: State,
    p: Cov,
}

/// The `car` estimator's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Car {
    settings: CarSettings,
    /// Measurement variance, m².
    r: f64,
    filters: [ModelFilter; 3],
    /// The models' probabilities.
    mu: [f64; 3],
    /// Time of the last fix, s.
    t_s: f64,
    /// The last fixes, each with the estimate as it stood just after it:
    /// where the look-back for a turn's onset starts from.
    kept: VecDeque<Kept>,
    /// Since when the IMM has believed a cruise, s: where the look-back's
    /// straight may start.
    straight_from_s: f64,
}

/// One fix the look-back keeps, and the estimate just after it: every
/// model blended, each given the turn model's rate (what the IMM believes
/// of the position, the velocity and the turn rate at `t_s`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Kept {
    t_s: f64,
    z: Vector2<f64>,
    after: ModelFilter,
}

/// One axis of a Singer acceleration over `dt` with rate `alpha` = 1/τ:
/// how (p, v, a) moves, as the coefficients of a in p and v and the
/// factor on a.
fn singer(dt: f64, alpha: f64) -> (f64, f64, f64) {
    let decay = (-alpha * dt).exp();
    let ad = alpha * dt;
    // Small αdt: the series, where the closed form loses its digits.
    if ad < 1e-4 {
        return (0.5 * dt * dt, dt, decay);
    }
    (
        (ad - 1.0 + decay) / (alpha * alpha),
        (1.0 - decay) / alpha,
        decay,
    )
}

/// The velocity (vₙ, vₑ) turned by `w`·`dt`, and the displacement over
/// the arc.
fn arc(vn: f64, ve: f64, w: f64, dt: f64) -> (f64, f64, f64, f64) {
    let th = w * dt;
    let (s, c) = th.sin_cos();
    // sin(θ)/ω and (1 − cos θ)/ω, by their series near a straight line.
    let (sw, cw) = if th.abs() < 1e-6 {
        (dt, 0.5 * w * dt * dt)
    } else {
        (s / w, (1.0 - c) / w)
    };
    (
        vn * sw - ve * cw,
        vn * cw + ve * sw,
        vn * c - ve * s,
        vn * s + ve * c,
    )
}

impl Model {
    /// The state moved over `dt`.
    fn propagate(self, x: &State, dt: f64, settings: &CarSettings) -> State {
        let mut y = State::zeros();
        match self {
            Model::Cruise => {
                y[N] = x[N] + x[VN] * dt;
                y[E] = x[E] + x[VE] * dt;
                y[VN] = x[VN];
                y[VE] = x[VE];
            }
            Model::SpeedChange => {
                let (kp, kv, ka) = singer(dt, 1.0 / settings.accel_tau_s);
                for (p, v, a) in [(N, VN, AN), (E, VE, AE)] {
                    y[p] = x[p] + x[v] * dt + x[a] * kp;
                    y[v] = x[v] + x[a] * kv;
                    y[a] = x[a] * ka;
                }
            }
            Model::Turn => {
                let (dn, de, vn, ve) = arc(x[VN], x[VE], x[W], dt);
                y[N] = x[N] + dn;
                y[E] = x[E] + de;
                y[VN] = vn;
                y[VE] = ve;
                y[W] = x[W];
                // A coordinated turn's acceleration is the velocity turned
                // at ω: centripetal, ω × v.
                y[AN] = -x[W] * ve;
                y[AE] = x[W] * vn;
            }
        }
        y
    }

    /// The transition's Jacobian at `x`, by central differences (exact for
    /// the linear models; for the turn, steps of 1e-6 in each unit keep
    /// the error far below the filter's noise).
    fn jacobian(self, x: &State, dt: f64, settings: &CarSettings) -> Cov {
        central_jacobian(x, |y| self.propagate(y, dt, settings))
    }

    /// The discrete process noise over `dt`.
    fn noise(self, dt: f64, settings: &CarSettings) -> Cov {
        let mut q = Cov::zeros();
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        // White acceleration on (p, v): the cruise's, and the velocity's
        // wander within a turn.
        let white_accel = |q: &mut Cov, psd: f64| {
            for (p, v) in [(N, VN), (E, VE)] {
                q[(p, p)] += psd * dt3 / 3.0;
                q[(p, v)] += psd * dt2 / 2.0;
                q[(v, p)] += psd * dt2 / 2.0;
                q[(v, v)] += psd * dt;
            }
        };
        match self {
            Model::Cruise => {
                white_accel(&mut q, settings.cruise_psd);
                q[(AN, AN)] = ACCEL_PRIOR_MPS2.powi(2);
                q[(AE, AE)] = ACCEL_PRIOR_MPS2.powi(2);
                q[(W, W)] = TURN_PRIOR_RPS.powi(2);
            }
            Model::SpeedChange => {
                let s = singer_noise(dt, settings.accel_tau_s, settings.accel_psd);
                for (i, ai) in [(0, N), (1, VN), (2, AN)] {
                    for (j, aj) in [(0, N), (1, VN), (2, AN)] {
                        q[(ai, aj)] = s[(i, j)];
                        q[(ai + 1, aj + 1)] = s[(i, j)];
                    }
                }
                q[(W, W)] = TURN_PRIOR_RPS.powi(2);
            }
            Model::Turn => {
                white_accel(&mut q, settings.cruise_psd);
                q[(W, W)] = settings.turn_rate_psd * dt;
            }
        }
        q
    }
}

/// The Singer model's discrete noise on one axis's (p, v, a) over `dt`
/// for correlation time `tau` and driving PSD `psd`: ∫ Φ(s) g gᵀ Φ(s)ᵀ ds
/// with g = (0, 0, 1), by the midpoint rule on 32 steps (the closed form's
/// cancellations at small dt/τ cost more digits than this loses).
fn singer_noise(dt: f64, tau: f64, psd: f64) -> nalgebra::Matrix3<f64> {
    let steps = 32;
    let h = dt / f64::from(steps);
    let mut q = nalgebra::Matrix3::zeros();
    for k in 0..steps {
        let s = (f64::from(k) + 0.5) * h;
        let (kp, kv, ka) = singer(s, 1.0 / tau);
        let g = nalgebra::Vector3::new(kp, kv, ka);
        q += g * g.transpose() * (psd * h);
    }
    q
}

impl Car {
    /// Started at the first fix, at rest there with broad priors, each
    /// model at its long-run probability.
    pub fn new(settings: CarSettings, r: f64, t_s: f64, n_m: f64, e_m: f64) -> Self {
        let mut x = State::zeros();
        x[N] = n_m;
        x[E] = e_m;
        let p = Cov::from_diagonal(&State::from([
            r,
            r,
            100.0,
            100.0,
            ACCEL_PRIOR_MPS2.powi(2),
            ACCEL_PRIOR_MPS2.powi(2),
            TURN_PRIOR_RPS.powi(2),
        ]));
        let f = ModelFilter { x, p };
        // The long-run shares: a cruise enters each manoeuvre alike, so
        // each model's share is proportional to how long it lasts.
        let (c, sc, t) = (
            2.0 * settings.cruise_s,
            settings.speed_change_s,
            settings.turn_s,
        );
        let sum = c + sc + t;
        Self {
            settings,
            r,
            filters: [f; 3],
            mu: [c / sum, sc / sum, t / sum],
            t_s,
            kept: VecDeque::from([Kept {
                t_s,
                z: Vector2::new(n_m, e_m),
                after: f,
            }]),
            straight_from_s: t_s,
        }
    }

    /// The time of the last fix, s.
    pub fn last_fix_s(&self) -> f64 {
        self.t_s
    }

    /// The models' probabilities: cruising, changing speed, turning.
    pub fn probabilities(&self) -> [f64; 3] {
        self.mu
    }

    /// The switching probabilities over `dt`: `p[i][j]` from i to j. A
    /// cruise ends in either manoeuvre alike; a manoeuvre ends mostly in a
    /// cruise and a quarter of the time in the other manoeuvre (braking
    /// into a bend, accelerating out of it).
    fn switching(&self, dt: f64) -> [[f64; 3]; 3] {
        let leave = |mean_s: f64| 1.0 - (-dt / mean_s).exp();
        let (c, sc, t) = (
            leave(self.settings.cruise_s),
            leave(self.settings.speed_change_s),
            leave(self.settings.turn_s),
        );
        [
            [1.0 - c, 0.5 * c, 0.5 * c],
            [0.75 * sc, 1.0 - sc, 0.25 * sc],
            [0.75 * t, 0.25 * t, 1.0 - t],
        ]
    }

    /// The models' prior probabilities `dt` after the last fix.
    fn prior(&self, dt: f64) -> [f64; 3] {
        let pi = self.switching(dt);
        std::array::from_fn(|j| (0..3).map(|i| pi[i][j] * self.mu[i]).sum())
    }

    /// One fix at `t_s` (in time order): mix, predict, update, reweigh.
    pub fn update(&mut self, t_s: f64, n_m: f64, e_m: f64) {
        let dt = (t_s - self.t_s).max(0.0);
        let pi = self.switching(dt);
        let c = self.prior(dt);
        let old = self.filters;
        let mut likelihood = [0.0; 3];
        for (j, model) in MODELS.iter().enumerate() {
            let w: [f64; 3] = if c[j] > 0.0 {
                std::array::from_fn(|i| pi[i][j] * self.mu[i] / c[j])
            } else {
                [1.0 / 3.0; 3]
            };
            let mut f = if *model == Model::Turn {
                mix(&lend_turn_rate(&old), &w)
            } else {
                mix(&old, &w)
            };
            likelihood[j] = f
                .step(*model, dt, Vector2::new(n_m, e_m), self.r, &self.settings)
                .exp();
            self.filters[j] = f;
        }
        let weighted: [f64; 3] = std::array::from_fn(|j| likelihood[j] * c[j]);
        let total: f64 = weighted.iter().sum();
        // A fix so far off that no model explains it (every likelihood
        // underflows) keeps the prior weights.
        self.mu = if total > 0.0 && total.is_finite() {
            weighted.map(|w| w / total)
        } else {
            c
        };
        self.t_s = self.t_s.max(t_s);
        self.look_back(t_s, Vector2::new(n_m, e_m));
    }

    /// The look-back for a turn's onset, after the fix `z` at `t_s` is
    /// folded in. A turn's first fixes barely move the IMM's turn
    /// probability: each is a few tenths of a metre off the straight
    /// against 2 m of noise, and the cruise, which lets the velocity wander
    /// (`straight_accel_psd`), knows it only to about 0.6 m/s, enough to
    /// explain most of a bend's first seconds as a drift. Held to one
    /// straight, the fixes of the last [`HISTORY_S`] pin the velocity to
    /// about 0.1 m/s, and then a 6°/s turn at 8 m/s, 6.7 m off that straight
    /// at its fourth fix and 10.5 m at its fifth, leaves no doubt. So the
    /// look-back asks of each fix of the last [`LOOK_BACK_S`] whether a
    /// turn began just after it: the fixes kept are filtered as one
    /// straight at constant velocity, and as that straight up to the fix
    /// and an arc at a constant, fresh rate after it (anything a car can
    /// begin, 0 ± 0.2 rad/s), both from the estimate as it stood at the
    /// first. Their likelihood ratio times the prior odds of a turn
    /// beginning in that interval (a cruise's switching into one) is the
    /// posterior odds of the turn; where the best is above even, the turn
    /// model takes that probability and the fresh rate filtered on from
    /// the fix (with its own noise). A fresh rate pays for its spread (a
    /// broad prior's likelihood is lower where nothing turned), so on a
    /// straight with GPS noise the look-back seldom acts. It is asked only
    /// while the IMM believes a cruise: once it believes a turn or a speed
    /// change (neither of which a straight at constant velocity is) the
    /// straight starts again after it.
    ///
    /// A second, weaker search ([`Self::seek_rate`]) asks the same of the
    /// estimate itself, without the straight, so that it also acts in a
    /// speed change (a bend taken braking or pulling away). Alone it took
    /// the turn's rate no sooner at 5 s (52.5 % against 53 %) but flew the
    /// paper flight onboard better (kinematic, seeds 1–4, y₁ 7.6 against
    /// 9.6 m); the straight's search alone reached 91 % at 5 s and 9.2 m
    /// there; the two together 91 % and 7.7 m (README, the target
    /// estimate).
    fn look_back(&mut self, t_s: f64, z: Vector2<f64>) {
        if self.mu[1] < 0.5 && self.mu[2] < 0.5 {
            self.seek_onset(t_s, z);
        }
        if self.mu[2] < 0.5 {
            self.seek_rate(t_s, z);
        }
        if self.mu[1] >= 0.5 || self.mu[2] >= 0.5 {
            // A manoeuvre believed: the straight starts after it.
            self.straight_from_s = t_s;
        }
        let after = ModelFilter::blended(&self.filters, &self.mu);
        self.kept.push_back(Kept { t_s, z, after });
        while self.kept.len() > LOOK_BACK_FIXES
            || self.kept.front().is_some_and(|k| t_s - k.t_s > HISTORY_S)
        {
            self.kept.pop_front();
        }
    }

    /// The search of [`Self::look_back`] for a turn's onset after a
    /// straight, over the kept fixes since [`Car::straight_from_s`] and the
    /// fix `z` at `t_s`, and the turn model given what it finds.
    fn seek_onset(&mut self, t_s: f64, z: Vector2<f64>) {
        let Some(start) = self
            .kept
            .iter()
            .find(|k| k.t_s >= self.straight_from_s)
            .copied()
        else {
            return;
        };
        if start.after.x[VN].hypot(start.after.x[VE]) < LOOK_BACK_MIN_SPEED_MPS {
            return;
        }
        let rigid = CarSettings {
            cruise_psd: RIGID_PSD,
            turn_rate_psd: RIGID_PSD,
            ..self.settings
        };
        let fixes: Vec<(f64, Vector2<f64>)> = self
            .kept
            .iter()
            .filter(|k| k.t_s > start.t_s)
            .map(|k| (k.t_s, k.z))
            .chain(std::iter::once((t_s, z)))
            .collect();
        let (_, straight) = self.refilter(&rigid, Model::Cruise, start.after, start.t_s, &fixes);
        // The straight up to the candidate onset, and its log-likelihood.
        let (mut before, mut before_log_l, mut t_before) = (start.after, 0.0, start.t_s);
        let mut best: Option<(f64, ModelFilter, f64, usize)> = None;
        for i in 0..fixes.len() {
            if i > 0 {
                let (f, log_l) =
                    self.refilter(&rigid, Model::Cruise, before, t_before, &fixes[i - 1..i]);
                (before, before_log_l, t_before) = (f, before_log_l + log_l, fixes[i - 1].0);
            }
            if t_s - t_before > LOOK_BACK_S {
                continue;
            }
            let fresh = before.fresh_turn_rate();
            let (_, turned) = self.refilter(&rigid, Model::Turn, fresh, t_before, &fixes[i..]);
            let begin = self.switching(fixes[i].0 - t_before)[0][2];
            let log_odds = before_log_l + turned - straight + (begin / (1.0 - begin)).ln();
            if log_odds > 0.0 && best.as_ref().is_none_or(|b| log_odds > b.0) {
                best = Some((log_odds, fresh, t_before, i));
            }
        }
        let Some((log_odds, fresh, t_onset, i)) = best else {
            return;
        };
        // Above even, so above the turn's probability (below even here).
        if self.raise_turn(log_odds) {
            self.filters[2] = self
                .refilter(&self.settings, Model::Turn, fresh, t_onset, &fixes[i..])
                .0;
        }
    }

    /// The turn's probability raised to the posterior of `log_odds` where
    /// that is higher (the other two scaled to keep their ratio); whether
    /// it was.
    fn raise_turn(&mut self, log_odds: f64) -> bool {
        let share = 1.0 / (1.0 + (-log_odds).exp());
        if share <= self.mu[2] {
            return false;
        }
        let rest = (1.0 - share) / (1.0 - self.mu[2]);
        self.mu = [self.mu[0] * rest, self.mu[1] * rest, share];
        true
    }

    /// For each kept fix of the last [`LOOK_BACK_S`], whether a turn began
    /// just after it, judged from the estimate as it stood then: the fixes
    /// since filtered by the cruise and by the turn model with a fresh
    /// rate (each with its own noise), their likelihood ratio times the
    /// prior odds of a turn beginning in that interval. Where the best is
    /// above even and above the turn's probability, the turn takes it, and
    /// the fresh rate too where it explains the fixes better than the turn
    /// model's own rate held from then.
    fn seek_rate(&mut self, t_s: f64, z: Vector2<f64>) {
        let mut best: Option<(f64, ModelFilter, bool)> = None;
        let kept: Vec<Kept> = self
            .kept
            .iter()
            .filter(|k| t_s - k.t_s <= LOOK_BACK_S)
            .copied()
            .collect();
        for (j, from) in kept.iter().enumerate() {
            if from.t_s >= t_s {
                continue;
            }
            let since: Vec<(f64, Vector2<f64>)> = kept
                .iter()
                .skip(j + 1)
                .map(|k| (k.t_s, k.z))
                .chain(std::iter::once((t_s, z)))
                .collect();
            let st = &self.settings;
            let (_, straight) = self.refilter(st, Model::Cruise, from.after, from.t_s, &since);
            let (_, held) = self.refilter(st, Model::Turn, from.after, from.t_s, &since);
            let (fresh, turned) = self.refilter(
                st,
                Model::Turn,
                from.after.fresh_turn_rate(),
                from.t_s,
                &since,
            );
            let begin = self.switching(since[0].0 - from.t_s)[0][2];
            let log_odds = turned - straight + (begin / (1.0 - begin)).ln();
            if log_odds > 0.0 && best.as_ref().is_none_or(|b| log_odds > b.0) {
                best = Some((log_odds, fresh, turned > held));
            }
        }
        let Some((log_odds, fresh, better)) = best else {
            return;
        };
        if self.raise_turn(log_odds) && better {
            self.filters[2] = fresh;
        }
    }

    /// `f` at `t0_s` carried through `fixes` (in time order) by `model`
    /// with `settings`: the filter after the last, and the log-likelihood
    /// of them all.
    fn refilter(
        &self,
        settings: &CarSettings,
        model: Model,
        mut f: ModelFilter,
        t0_s: f64,
        fixes: &[(f64, Vector2<f64>)],
    ) -> (ModelFilter, f64) {
        let (mut t, mut log_l) = (t0_s, 0.0);
        for &(t_fix, z) in fixes {
            log_l += f.step(model, (t_fix - t).max(0.0), z, self.r, settings);
            t = t_fix;
        }
        (f, log_l)
    }

    /// The combined state predicted to `t_s` (each model's mean moved
    /// there and held within the limits, weighed by its probability then).
    pub fn predicted(&self, t_s: f64) -> State {
        let dt = (t_s - self.t_s).max(0.0);
        let mu = self.prior(dt);
        let mut x = State::zeros();
        for (j, model) in MODELS.iter().enumerate() {
            let mut y = model.propagate(&self.filters[j].x, dt, &self.settings);
            self.settings.limits.clamp(&mut y);
            x += y * mu[j];
        }
        x
    }
}

/// The filters as the turn model mixes them: the turn rate, which the
/// other models do not move (they hold it at zero), is the turn model's
/// own in each (Granström, Willett and Bar-Shalom, "Systematic approach
/// to IMM mixing for unequal dimension states", IEEE Trans. AES 51(4),
/// 2015). Mixed with their zero, every fix pulls the turn's rate toward
/// zero by the cruise's share (measured on noise-free fixes of a steady
/// 6°/s turn: 85.5 % of the rate without, 86.6 % with; at a noisy turn's
/// onset the gain was larger, 39 → 46 % of the rate 5 s in).
fn lend_turn_rate(old: &[ModelFilter; 3]) -> [ModelFilter; 3] {
    let turn = old[2];
    let mut lent = *old;
    for f in lent.iter_mut().take(2) {
        f.x[W] = turn.x[W];
        f.p.set_row(W, &SMatrix::<f64, 1, 7>::zeros());
        f.p.set_column(W, &State::zeros());
        f.p[(W, W)] = turn.p[(W, W)];
    }
    lent
}

/// The blend of the filters `old` with weights `w`: mean and covariance
/// (spread of the means included).
fn mix(old: &[ModelFilter; 3], w: &[f64; 3]) -> ModelFilter {
    let x: State = old.iter().zip(w).map(|(f, wi)| f.x * *wi).sum();
    let mut p = Cov::zeros();
    for (f, wi) in old.iter().zip(w) {
        let d = f.x - x;
        p += (f.p + d * d.transpose()) * *wi;
    }
    ModelFilter { x, p }
}

impl ModelFilter {
    /// Moved over `dt` by `model` (its mean, and its covariance through
    /// the transition's Jacobian plus the model's noise).
    fn predict(&mut self, model: Model, dt: f64, settings: &CarSettings) {
        let jac = model.jacobian(&self.x, dt, settings);
        self.x = model.propagate(&self.x, dt, settings);
        self.p = jac * self.p * jac.transpose() + model.noise(dt, settings);
    }

    /// One fix `z` of variance `r` on each axis, `dt` after the last, by
    /// `model`: predicted, updated, the turn's acceleration kept the
    /// product of its rate and velocity (the update moves ω and v), and
    /// held within the car's limits; returns the fix's log-likelihood.
    fn step(
        &mut self,
        model: Model,
        dt: f64,
        z: Vector2<f64>,
        r: f64,
        settings: &CarSettings,
    ) -> f64 {
        if dt > 0.0 {
            self.predict(model, dt, settings);
        }
        let log_l = self.update(z, r);
        if model == Model::Turn {
            self.x[AN] = -self.x[W] * self.x[VE];
            self.x[AE] = self.x[W] * self.x[VN];
        }
        settings.limits.clamp(&mut self.x);
        log_l
    }

    /// The filters blended with weights `mu`, each given the turn model's
    /// rate: the IMM's estimate with the turn rate it believes.
    fn blended(filters: &[ModelFilter; 3], mu: &[f64; 3]) -> Self {
        mix(&lend_turn_rate(filters), mu)
    }

    /// The same estimate with the turn rate forgotten: anything a car
    /// could begin (0 ± [`TURN_PRIOR_RPS`]), uncorrelated with the rest.
    fn fresh_turn_rate(mut self) -> Self {
        self.x[W] = 0.0;
        self.p.set_row(W, &SMatrix::<f64, 1, 7>::zeros());
        self.p.set_column(W, &State::zeros());
        self.p[(W, W)] = TURN_PRIOR_RPS.powi(2);
        self
    }

    /// Folds in a position fix `z` of variance `r` on each axis; returns
    /// the log of its likelihood.
    fn update(&mut self, z: Vector2<f64>, r: f64) -> f64 {
        let s: Matrix2<f64> = self.p.fixed_view::<2, 2>(0, 0) + Matrix2::identity() * r;
        let Some(s_inv) = s.try_inverse() else {
            return f64::NEG_INFINITY;
        };
        let nu = z - Vector2::new(self.x[N], self.x[E]);
        let pht: SMatrix<f64, 7, 2> = self.p.fixed_columns::<2>(0).into_owned();
        let k = pht * s_inv;
        self.x += k * nu;
        // Joseph-free form, symmetrised: P − K S Kᵀ.
        self.p -= k * s * k.transpose();
        self.p = (self.p + self.p.transpose()) * 0.5;
        let m = (nu.transpose() * s_inv * nu)[0];
        -0.5 * m - (2.0 * std::f64::consts::PI).ln() - 0.5 * s.determinant().ln()
    }
}

/// The `car` estimator against the truth and against today's `imm`, on
/// synthetic drives with the paper's GPS: 1 Hz fixes of 2 m noise per
/// axis (seeded as the link's GPS is), each 1 s late, the estimate asked
/// for half a fix after it arrives (as the 1 Hz link's law asks).
#[cfg(test)]
mod against_truth {
    use crate::ground::sensing::{Fix, TargetEstimator};
    use crate::rng::Rng;
    use crate::scenario::{Estimator, EstimatorKind, Target};
    use crate::world::target::TargetState;

    /// The GPS's delay and noise, and when after a fix's arrival the
    /// estimate is used, s.
    const DELAY_S: f64 = 1.0;
    const NOISE_M: f64 = 2.0;
    const ASKED_S: f64 = 0.5;
    const SEEDS: u64 = 20;

    fn estimator(kind: EstimatorKind) -> TargetEstimator {
        let spec = Target {
            estimator: Estimator {
                kind,
                ..Estimator::default()
            },
            gps: crate::scenario::Gps {
                rate_hz: 1.0,
                delay_s: DELAY_S,
                noise_m: NOISE_M,
            },
            north_m: 0.0,
            east_m: 0.0,
            course_deg: 0.0,
            speed_mps: 0.0,
            turn_rate_deg_s: 6.0,
            accel_mps2: 0.5,
            leg: vec![],
            waypoint: vec![],
            capture_radius_m: 15.0,
            track_csv: None,
        };
        TargetEstimator::new(&spec)
    }

    /// For each seed, the estimate and the truth `lead` s after each fix
    /// is taken (`DELAY_S + ASKED_S`: when the law uses it; 0: the
    /// estimate at the fix's own time), over `duration` s of the drive
    /// `truth_at`.
    fn run(
        kind: EstimatorKind,
        duration: u32,
        lead: f64,
        truth_at: &dyn Fn(f64) -> TargetState,
    ) -> Vec<
        Vec<(
            f64,
            gtt_guidance::TargetKinematics,
            gtt_guidance::TargetKinematics,
        )>,
    > {
        (0..SEEDS)
            .map(|seed| {
                let mut est = estimator(kind);

                let mut rng = Rng::stream(seed, "target-gps");
                let mut out = Vec::new();
                for k in 0..duration {
                    let t = f64::from(k);
                    let s = truth_at(t);
                    let fix = Fix {
                        t_s: t,
                        arrival_s: t + DELAY_S,
                        n_m: s.n_m + NOISE_M * rng.normal(),
                        e_m: s.e_m + NOISE_M * rng.normal(),
                    };
                    est.update(&fix);
                    let tq = fix.t_s + lead;
                    let truth = TargetEstimator::Truth
                        .estimate(tq, &truth_at(tq))
                        .unwrap_or_default();
                    if let Some(e) = est.estimate(tq, &truth_at(tq)) {
                        out.push((tq, e, truth));
                    }
                }
                out
            })
            .collect()
    }

    /// A drive north at `speed`, turning right at `rate` from `onset` for
    /// `turn_s`, then straight on.
    fn turn(speed: f64, rate: f64, onset: f64, turn_s: f64) -> impl Fn(f64) -> TargetState {
        move |t: f64| {
            let r = speed / rate;
            let tt = (t - onset).clamp(0.0, turn_s);
            let c = rate * tt;
            let (mut n, mut e) = (speed * t.min(onset) + r * c.sin(), r * (1.0 - c.cos()));
            let after = (t - onset - turn_s).max(0.0);
            n += speed * after * c.cos();
            e += speed * after * c.sin();
            let turning = t >= onset && t < onset + turn_s;
            TargetState {
                n_m: n,
                e_m: e,
                speed_mps: speed,
                course_rad: c,
                speed_rate_mps2: 0.0,
                course_rate_rps: if turning { rate } else { 0.0 },
                leg: 0,
            }
        }
    }

    /// At rest until `onset`, then north at `accel` up to `top`, then held.
    fn pull_away(onset: f64, accel: f64, top: f64) -> impl Fn(f64) -> TargetState {
        move |t: f64| {
            let ramp = top / accel;
            let ta = (t - onset).clamp(0.0, ramp);
            let n = 0.5 * accel * ta * ta + top * (t - onset - ramp).max(0.0);
            let accelerating = t >= onset && t < onset + ramp;
            TargetState {
                n_m: n,
                e_m: 0.0,
                speed_mps: accel * ta,
                course_rad: 0.0,
                speed_rate_mps2: if accelerating { accel } else { 0.0 },
                course_rate_rps: 0.0,
                leg: 0,
            }
        }
    }

    fn speed(k: &gtt_guidance::TargetKinematics) -> f64 {
        k.vn_mps.hypot(k.ve_mps)
    }

    /// The seed-mean course rate at each time asked from `from` to `to`.
    fn mean_rate(
        runs: &[Vec<(
            f64,
            gtt_guidance::TargetKinematics,
            gtt_guidance::TargetKinematics,
        )>],
        from: f64,
        to: f64,
    ) -> Vec<(f64, f64)> {
        let n = runs[0].len();
        (0..n)
            .filter(|&i| runs[0][i].0 >= from && runs[0][i].0 <= to)
            .map(|i| {
                let m =
                    runs.iter().map(|r| r[i].1.course_rate_rps).sum::<f64>() / runs.len() as f64;
                (runs[0][i].0, m)
            })
            .collect()
    }

    const ONSET: f64 = 60.0;

    fn rate() -> f64 {
        6f64.to_radians()
    }

    /// The first fix time after the onset of a 6°/s turn at 8 m/s at which
    /// the seed-mean course rate, estimated at the fix's own time, reaches
    /// 80 % of the truth, s after the onset.
    fn turn_taken_up_s(kind: EstimatorKind) -> Option<f64> {
        let runs = run(kind, 100, 0.0, &turn(8.0, rate(), ONSET, 30.0));
        mean_rate(&runs, ONSET, ONSET + 30.0)
            .into_iter()
            .find(|(_, w)| *w >= 0.8 * rate())
            .map(|(t, _)| t - ONSET)
    }

    /// The goal: a 6°/s turn's rate at 80 % of the truth within 5 s of the
    /// onset (five 2 m fixes of a turn whose path has left the straight by
    /// 10 m at the fifth). Measured 91 % at 5 s with the look-back for a
    /// turn's onset (`Car::look_back`), 53 % without it (80 % at 6 s): the
    /// IMM alone lets the velocity wander on a straight and explains a
    /// bend's first fixes as that.
    #[test]
    fn a_turn_rate_is_taken_up_within_five_seconds() {
        let car = turn_taken_up_s(EstimatorKind::Car);
        assert!(car.is_some_and(|t| t <= 5.0), "car: {car:?} s");
    }

    /// What the turning model does buy: the rate at 80 % of the truth
    /// sooner than today's `imm` has it (measured 6 s against 8 s).
    #[test]
    fn a_turn_rate_is_taken_up_before_the_imm_s() {
        let car = turn_taken_up_s(EstimatorKind::Car);
        let imm = turn_taken_up_s(EstimatorKind::Imm);
        assert!(
            car.is_some_and(|c| imm.is_none_or(|i| c < i)),
            "car: {car:?} s, imm: {imm:?} s"
        );
    }

    /// The largest excess of the seed-mean speed estimate over the truth,
    /// as a fraction of the truth, where the car moves at half its final
    /// speed or more, on a pull-away from rest to 14 m/s at 2.5 m/s², the
    /// estimate used as the law uses it.
    fn pull_away_overshoot(kind: EstimatorKind) -> f64 {
        let runs = run(kind, 90, DELAY_S + ASKED_S, &pull_away(30.0, 2.5, 14.0));
        (0..runs[0].len())
            .filter_map(|i| {
                let truth = speed(&runs[0][i].2);
                let mean = runs.iter().map(|r| speed(&r[i].1)).sum::<f64>() / runs.len() as f64;
                (truth >= 7.0).then(|| (mean - truth) / truth)
            })
            .fold(f64::MIN, f64::max)
    }

    /// The pull-away: never more than 10 % over the true speed (measured
    /// 7.4 % with the speed change's 2 s correlation time and the look-back
    /// for a turn's onset, 8.8 % without it, 7 % with 1.5 s, 10.0 % with
    /// 2.5 s; the look-back's straight, sought during the speed change too,
    /// took it to 13.4 %); today's `imm` carries the acceleration on across
    /// the delay to 27 % over.
    #[test]
    fn a_pull_away_is_not_overshot() {
        let car = pull_away_overshoot(EstimatorKind::Car);
        assert!(car <= 0.10, "car {:.1} % over", 100.0 * car);
        let imm = pull_away_overshoot(EstimatorKind::Imm);
        assert!(imm > 0.10, "imm {:.1} % over", 100.0 * imm);
    }

    /// The velocity error's RMS on a straight at 8 m/s, after 20 s.
    fn straight_velocity_rms(kind: EstimatorKind) -> f64 {
        let runs = run(kind, 150, DELAY_S + ASKED_S, &turn(8.0, rate(), 1e9, 0.0));
        let (mut sq, mut n) = (0.0, 0.0);
        for (t, e, truth) in runs.iter().flatten() {
            if *t > 20.0 {
                sq += (e.vn_mps - truth.vn_mps).powi(2) + (e.ve_mps - truth.ve_mps).powi(2);
                n += 1.0;
            }
        }
        (sq / n).sqrt()
    }

    /// On a straight the three models cost nothing: the velocity error is
    /// no worse than today's `imm`'s on the same seeds (measured 0.733
    /// against 0.742 m/s; 0.707 without the look-back for a turn's onset).
    #[test]
    fn a_straight_is_as_quiet_as_the_imm_s() {
        let car = straight_velocity_rms(EstimatorKind::Car);
        let imm = straight_velocity_rms(EstimatorKind::Imm);
        assert!(car <= imm, "car {car:.3} against imm {imm:.3} m/s");
    }

    /// Noise-free, a steady 6°/s turn's rate is held at 85 % of the truth
    /// or more (measured 86.6 %; the rest is the cruise's probability,
    /// which a 1 s step of the turn, 0.42 m off the straight against 2 m
    /// of assumed fix noise, never drives to zero), never above it; with
    /// turns as short as the speed changes (10 s) it was 65 %. The
    /// estimate never leaves the car's limits.
    #[test]
    fn a_steady_turn_is_estimated_at_its_rate() {
        let truth = turn(8.0, rate(), 10.0, 200.0);
        let mut est = estimator(EstimatorKind::Car);
        let limits = crate::ground::sensing::car_settings(&Estimator::default()).limits;
        let mut share = Vec::new();
        for k in 0..150 {
            let t = f64::from(k);
            let s = truth(t);
            est.update(&Fix {
                t_s: t,
                arrival_s: t,
                n_m: s.n_m,
                e_m: s.e_m,
            });
            let e = est.estimate(t, &s).unwrap_or_default();
            let v = speed(&e);
            assert!(e.course_rate_rps.abs() <= limits.max_turn_rate(v) + 1e-9);
            if k > 60 {
                share.push(e.course_rate_rps / rate());
            }
        }
        let (lo, hi) = share
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(*x), h.max(*x)));
        assert!(lo >= 0.85 && hi <= 1.0, "{lo:.3} .. {hi:.3} of the rate");
    }
}
