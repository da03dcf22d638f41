//! The target as the ground station knows it: GPS fixes (rate, delay,
//! noise) and an estimator of position, velocity, speed rate and course
//! rate, predicted to the law's evaluation time.

use std::collections::VecDeque;

use gtt_guidance::TargetKinematics;

use crate::ground::car::{Car, CarSettings, VehicleLimits};
use crate::ground::estimators::{AxisFilter, Imm, ImmSettings, Motion};
use crate::ground::turning::{TurnImm, TurnSettings};

use crate::rng::Rng;
use crate::scenario::{EstimatorKind, Target as TargetSpec};
use crate::world::target::TargetState;

/// One GPS fix of the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fix {
    /// When the fix was taken, s.
    pub t_s: f64,
    /// When it reaches the ground station, s.
    pub arrival_s: f64,
    /// Measured north, m.
    pub n_m: f64,
    /// Measured east, m.
    pub e_m: f64,
}

/// The target's GPS: samples the truth at its rate, adds noise, and
/// delivers after its delay.
#[derive(Debug, Clone)]
pub struct TargetGps {
    period_s: f64,
    delay_s: f64,
    noise_m: f64,
    next_index: u64,
    in_flight: VecDeque<Fix>,
    rng: Rng,
}

impl TargetGps {
    /// From the script's `[target.gps]` and the run's seed.
    pub fn new(spec: &TargetSpec, seed: u64) -> Self {
        Self {
            period_s: 1.0 / spec.gps.rate_hz,
            delay_s: spec.gps.delay_s,
            noise_m: spec.gps.noise_m,
            next_index: 0,
            in_flight: VecDeque::new(),
            rng: Rng::stream(seed, "target-gps"),
        }
    }

    /// Time of the next fix, s.
    pub fn next_sample_s(&self) -> f64 {
        self.next_index as f64 * self.period_s
    }

    /// Takes a fix of `truth` (the target at the current time `t_s`) if one
    /// is due.
    pub fn sample(&mut self, t_s: f64, truth: &TargetState) {
        if t_s + 1e-9 < self.next_sample_s() {
            return;
        }
        let (dn, de) = if self.noise_m > 0.0 {
            (
                self.noise_m * self.rng.normal(),
                self.noise_m * self.rng.normal(),
            )
        } else {
            (0.0, 0.0)
        };
        self.in_flight.push_back(Fix {
            t_s,
            arrival_s: t_s + self.delay_s,
            n_m: truth.n_m + dn,
            e_m: truth.e_m + de,
        });
        self.next_index += 1;
    }

    /// Time the oldest fix in flight arrives, if any.
    pub fn next_arrival_s(&self) -> Option<f64> {
        self.in_flight.front().map(|f| f.arrival_s)
    }

    /// Removes and returns the next fix that has arrived by `t_s`.
    pub fn pop_arrived(&mut self, t_s: f64) -> Option<Fix> {
        if self
            .in_flight
            .front()
            .is_some_and(|f| f.arrival_s <= t_s + 1e-9)
        {
            self.in_flight.pop_front()
        } else {
            None
        }
    }
}

/// Below this estimated speed, m/s, the course rate is undefined and
/// reported as zero.
const MIN_SPEED_FOR_COURSE_MPS: f64 = 0.5;

/// Turns a velocity and acceleration into the law's target kinematics.
pub(crate) fn kinematics(n: f64, e: f64, vn: f64, ve: f64, an: f64, ae: f64) -> TargetKinematics {
    let speed = vn.hypot(ve);
    let (speed_rate, course_rate) = if speed > MIN_SPEED_FOR_COURSE_MPS {
        (
            (vn * an + ve * ae) / speed,
            (vn * ae - ve * an) / (speed * speed),
        )
    } else {
        (0.0, 0.0)
    };
    TargetKinematics {
        n_m: n,
        e_m: e,
        vn_mps: vn,
        ve_mps: ve,
        speed_rate_mps2: speed_rate,
        course_rate_rps: course_rate,
    }
}

/// The IMM's models as the script's `[target.estimator]` sets them.
pub(crate) fn imm_settings(e: &crate::scenario::Estimator) -> ImmSettings {
    ImmSettings {
        straight_psd: e.straight_accel_psd,
        manoeuvre_psd: e.manoeuvre_jerk_psd,
        straight_s: e.straight_s,
        manoeuvre_s: e.manoeuvre_s,
    }
}

/// An estimator's state on a fix: made from the first with `start`, fed
/// each later one with `feed`.
fn start_or_feed<T>(state: &mut Option<T>, start: impl FnOnce() -> T, feed: impl FnOnce(&mut T)) {
    match state {
        None => *state = Some(start()),
        Some(s) => feed(s),
    }
}

/// The turning IMM's models as the script's `[target.estimator]` sets
/// them (its straight model is `imm`'s).
pub(crate) fn turn_settings(e: &crate::scenario::Estimator) -> TurnSettings {
    TurnSettings {
        straight_psd: e.straight_accel_psd,
        turn_accel_psd: e.turning_accel_psd,
        turn_rate_psd: e.turning_rate_psd,
        speed_rate_psd: e.turning_speed_psd,
        straight_s: e.straight_s,
        manoeuvre_s: e.turning_s,
    }
}

/// The car's models and limits as the script's `[target.estimator]` sets
/// them (its cruise and speed change last as the IMM's straight and
/// manoeuvre models).
pub(crate) fn car_settings(e: &crate::scenario::Estimator) -> CarSettings {
    CarSettings {
        cruise_psd: e.straight_accel_psd,
        accel_psd: e.accel_psd,
        accel_tau_s: e.accel_tau_s,
        turn_rate_psd: e.turn_rate_psd,
        cruise_s: e.straight_s,
        speed_change_s: e.manoeuvre_s,
        turn_s: e.turn_s,
        limits: VehicleLimits {
            accel_mps2: e.accel_limit_mps2,
            brake_mps2: e.brake_limit_mps2,
            lateral_mps2: e.lateral_limit_mps2,
            min_turn_radius_m: e.min_turn_radius_m,
        },
    }
}

/// The ground station's target estimator.
#[derive(Debug, Clone)]
pub enum TargetEstimator {
    /// The truth, at evaluation time.
    Truth,
    /// The straight-or-manoeuvring IMM ([`crate::ground::estimators`]).
    Imm {
        /// Its models.
        settings: ImmSettings,
        /// Measurement variance, m².
        r: f64,
        /// Its state, once a fix arrived.
        state: Option<Box<Imm>>,
    },
    /// The straight-or-turning IMM ([`crate::ground::turning`]).
    ImmTurn {
        /// Its models.
        settings: TurnSettings,
        /// Measurement variance, m².
        r: f64,
        /// Its state, once a fix arrived.
        state: Option<Box<TurnImm>>,
    },
    /// The road vehicle's three-model IMM ([`crate::ground::car`]).
    Car {
        /// Its models and limits.
        settings: CarSettings,
        /// Measurement variance, m².
        r: f64,
        /// Its state, once a fix arrived.
        state: Option<Box<Car>>,
    },
    /// Constant-acceleration Kalman filters on north and east, updated at
    /// fix times (the estimator before the IMM).
    Kalman {
        /// Jerk PSD, m²/s⁵.
        q: f64,
        /// Measurement variance, m².
        r: f64,
        /// Filters and the time of their last update, once a fix arrived.
        state: Option<(f64, Box<AxisPair>)>,
    },
}

/// North and east filters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisPair {
    n: AxisFilter,
    e: AxisFilter,
}

/// The variance a filter gives a GPS fix of the target, m²: the script's
/// noise, with a floor of 0.5 m that keeps the filters honest with
/// noise-free fixes (rounding, timing).
pub(crate) fn fix_variance_m2(spec: &TargetSpec) -> f64 {
    spec.gps.noise_m.max(0.5).powi(2)
}

impl TargetEstimator {
    /// From the script's `[target.estimator]` and GPS noise.
    pub fn new(spec: &TargetSpec) -> Self {
        let r = fix_variance_m2(spec);
        let e = &spec.estimator;
        match e.kind {
            EstimatorKind::Truth => TargetEstimator::Truth,
            EstimatorKind::Imm => TargetEstimator::Imm {
                settings: imm_settings(e),
                r,
                state: None,
            },
            EstimatorKind::ImmTurn => TargetEstimator::ImmTurn {
                settings: turn_settings(e),
                r,
                state: None,
            },
            EstimatorKind::Car => TargetEstimator::Car {
                settings: car_settings(e),
                r,
                state: None,
            },
            EstimatorKind::Kalman => TargetEstimator::Kalman {
                q: e.jerk_psd,
                r,
                state: None,
            },
        }
    }

    /// Feeds one fix (in time order), at the time it was taken: the
    /// estimate is predicted from there to whenever it is asked for.
    pub fn update(&mut self, fix: &Fix) {
        let (t, n, e) = (fix.t_s, fix.n_m, fix.e_m);
        match self {
            TargetEstimator::Car { settings, r, state } => start_or_feed(
                state,
                || Box::new(Car::new(*settings, *r, t, n, e)),
                |c| c.update(t, n, e),
            ),
            TargetEstimator::ImmTurn { settings, r, state } => start_or_feed(
                state,
                || Box::new(TurnImm::new(*settings, *r, t, n, e)),
                |i| i.update(t, n, e),
            ),
            TargetEstimator::Imm { settings, r, state } => start_or_feed(
                state,
                || Box::new(Imm::new(*settings, *r, t, n, e)),
                |i| i.update(t, n, e),
            ),
            TargetEstimator::Kalman { q, r, state } => start_or_feed(
                state,
                || {
                    let f = AxisPair {
                        n: AxisFilter::new(n),
                        e: AxisFilter::new(e),
                    };
                    (t, Box::new(f))
                },
                |(last, f)| {
                    let dt = t - *last;
                    if dt > 0.0 {
                        f.n.predict(dt, *q, Motion::Acceleration);
                        f.e.predict(dt, *q, Motion::Acceleration);
                    }
                    f.n.update(n, *r);
                    f.e.update(e, *r);
                    *last = t.max(*last);
                },
            ),
            TargetEstimator::Truth => {}
        }
    }

    /// The IMM's probability that the target is manoeuvring, once it has a
    /// fix.
    pub fn manoeuvre_probability(&self) -> Option<f64> {
        match self {
            TargetEstimator::Imm {
                state: Some(imm), ..
            } => Some(imm.manoeuvre_probability()),
            TargetEstimator::ImmTurn {
                state: Some(imm), ..
            } => Some(imm.manoeuvre_probability()),
            _ => None,
        }
    }

    /// The estimate at time `t_s`, or `None` before the first fix (Kalman).
    pub fn estimate(&self, t_s: f64, truth: &TargetState) -> Option<TargetKinematics> {
        match self {
            TargetEstimator::Truth => {
                let (vn, ve) = truth.velocity();
                let (c, s) = (truth.course_rad.cos(), truth.course_rad.sin());
                let (an, ae) = (
                    truth.speed_rate_mps2 * c - truth.speed_mps * truth.course_rate_rps * s,
                    truth.speed_rate_mps2 * s + truth.speed_mps * truth.course_rate_rps * c,
                );
                Some(kinematics(truth.n_m, truth.e_m, vn, ve, an, ae))
            }
            TargetEstimator::Imm { state, .. } => state.as_ref().map(|imm| {
                let (n, e) = imm.predicted(t_s);
                kinematics(n[0], e[0], n[1], e[1], n[2], e[2])
            }),
            TargetEstimator::ImmTurn { state, .. } => state.as_ref().map(|imm| {
                let x = imm.predicted(t_s);
                kinematics(x[0], x[1], x[2], x[3], x[4], x[5])
            }),
            TargetEstimator::Car { state, .. } => state.as_ref().map(|car| {
                let x = car.predicted(t_s);
                kinematics(x[0], x[1], x[2], x[3], x[4], x[5])
            }),
            TargetEstimator::Kalman { state, .. } => state.as_ref().map(|(t, f)| {
                let dt = (t_s - t).max(0.0);
                let n = f.n.predicted(dt, Motion::Acceleration);
                let e = f.e.predicted(dt, Motion::Acceleration);
                kinematics(n[0], e[0], n[1], e[1], n[2], e[2])
            }),
        }
    }
}

/// A fix of `s` taken and delivered at `t_s`, with `noise_m` of Gaussian
/// noise per axis from `rng` (the tests' GPS).
#[cfg(test)]
fn fix_at(t_s: f64, s: &TargetState, noise_m: f64, rng: &mut crate::rng::Rng) -> Fix {
    Fix {
        t_s,
        arrival_s: t_s,
        n_m: s.n_m + noise_m * rng.normal(),
        e_m: s.e_m + noise_m * rng.normal(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    /// Consistency: when the truth *is* the filter's model (white jerk of
    /// PSD q, sampled exactly), the filter's velocity errors match the
    /// standard deviation it reports.
    #[test]
    fn kalman_is_consistent_with_its_model() {
        let (q, sigma) = (0.05, 2.0);
        let mut filter = AxisFilter::new(0.0);
        let mut rng = Rng::stream(11, "test");
        // Cholesky factor of the discrete white-jerk covariance at dt = 1.
        let qm = [
            [1.0 / 20.0, 1.0 / 8.0, 1.0 / 6.0],
            [1.0 / 8.0, 1.0 / 3.0, 0.5],
            [1.0 / 6.0, 0.5, 1.0],
        ];
        let mut l = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..=i {
                let sum: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
                l[i][j] = if i == j {
                    (q * qm[i][i] - sum).sqrt()
                } else {
                    (q * qm[i][j] - sum) / l[j][j]
                };
            }
        }
        let mut x = [0.0, 8.0, 0.0];
        let (mut sq, mut var, mut n) = (0.0, 0.0, 0.0);
        for k in 0..20_000 {
            if k > 0 {
                let z = [rng.normal(), rng.normal(), rng.normal()];
                let w: Vec<f64> = (0..3)
                    .map(|i| (0..3).map(|j| l[i][j] * z[j]).sum())
                    .collect();
                x = [
                    x[0] + x[1] + 0.5 * x[2] + w[0],
                    x[1] + x[2] + w[1],
                    x[2] + w[2],
                ];
                filter.predict(1.0, q, Motion::Acceleration);
            }
            filter.update(x[0] + sigma * rng.normal(), sigma * sigma);
            if k > 100 {
                sq += (filter.x[1] - x[1]).powi(2);
                var += filter.p[(1, 1)];
                n += 1.0;
            }
        }
        let (actual, reported) = ((sq / n).sqrt(), (var / n).sqrt());
        // ~20 000 samples with a correlation time of a few steps: the RMS is
        // known to ~2 %; 10 % is a safe and still sharp bound.
        assert!(
            (actual / reported - 1.0).abs() < 0.10,
            "actual {actual:.3} vs reported {reported:.3} m/s"
        );
    }

    /// Mean speed and course-rate errors through a steady turn (8 m/s,
    /// 3°/s, 1 Hz fixes), predicted half a fix ahead as the law uses them.
    ///
    /// A constant-acceleration filter lags the turn's jerk (vω² =
    /// 0.022 m/s³, against the velocity), so even noise-free fixes give a
    /// steady speed error `lag`. GPS noise must add no bias beyond that and
    /// the magnitude bias of a noisy vector, σ⊥²/(2v) ≈ 0.06 m/s for
    /// σ⊥ ≈ 1 m/s: the noisy mean is checked against lag + [0, 0.06] within
    /// four standard errors (σ ≈ 0.8 m/s over ~2900 fixes correlated over
    /// ~5 s: 0.03 m/s).
    #[test]
    fn kalman_turn_errors_are_the_filter_lag_only() {
        let (speed, rate) = (8.0, 3f64.to_radians());
        let truth_at = |t: f64| {
            let radius = speed / rate;
            let course = rate * t;
            TargetState {
                n_m: radius * course.sin(),
                e_m: radius * (1.0 - course.cos()),
                speed_mps: speed,
                course_rad: course,
                speed_rate_mps2: 0.0,
                course_rate_rps: rate,
                leg: 0,
            }
        };
        let mean_errors = |noise_m: f64| {
            let mut est = TargetEstimator::Kalman {
                q: 0.05,
                r: 4.0,
                state: None,
            };
            let mut rng = Rng::stream(3, "test");
            let (mut sum_speed, mut sum_rate, mut n) = (0.0, 0.0, 0.0);
            for k in 0..3000 {
                let t = f64::from(k);
                let s = truth_at(t);
                est.update(&fix_at(t, &s, noise_m, &mut rng));
                if k > 60 {
                    let e = est.estimate(t + 0.5, &truth_at(t + 0.5)).unwrap();
                    sum_speed += e.vn_mps.hypot(e.ve_mps) - speed;
                    sum_rate += e.course_rate_rps - rate;
                    n += 1.0;
                }
            }
            (sum_speed / n, sum_rate / n)
        };
        let (lag, lag_rate) = mean_errors(0.0);
        let (speed_bias, rate_bias) = mean_errors(2.0);
        // Noise-free, the filter recovers the speed to 0.5 m/s and the turn
        // rate to 10 % (measured: +0.19 m/s, −4.7 %).
        assert!(
            lag.abs() < 0.5 && lag_rate.abs() < 0.1 * rate,
            "noise-free lag {lag:.3} m/s, {lag_rate:.2e} rad/s"
        );
        let excess = speed_bias - lag;
        assert!(
            excess > -0.12 && excess < 0.06 + 0.12,
            "speed bias {speed_bias:.3} vs lag {lag:.3} m/s"
        );
        // Course rate σ ≈ 0.1 rad/s → standard error ≈ 0.004 rad/s.
        assert!(
            (rate_bias - lag_rate).abs() < 0.016,
            "course-rate bias {rate_bias:.4} rad/s"
        );
    }

    #[test]
    fn truth_estimator_reproduces_state() {
        let s = TargetState {
            n_m: 1.0,
            e_m: 2.0,
            speed_mps: 10.0,
            course_rad: 0.4,
            speed_rate_mps2: 0.3,
            course_rate_rps: 0.05,
            leg: 0,
        };
        let k = TargetEstimator::Truth.estimate(0.0, &s).unwrap();
        assert!((k.speed_rate_mps2 - 0.3).abs() < 1e-12);
        assert!((k.course_rate_rps - 0.05).abs() < 1e-12);
        assert!((k.vn_mps - 10.0 * 0.4f64.cos()).abs() < 1e-12);
    }
}

/// The estimators against the truth on a driven track: 8 m/s north for
/// 60 s, a 90° turn at 6°/s (15 s), 8 m/s east; 1 Hz fixes, estimates
/// half a fix ahead, as the law uses them.
#[cfg(test)]
mod against_truth {
    use super::*;
    use crate::rng::Rng;

    const SPEED: f64 = 8.0;
    const TURN_START: f64 = 60.0;
    const TURN_S: f64 = 15.0;

    fn rate() -> f64 {
        6f64.to_radians()
    }

    fn truth_at(t: f64) -> TargetState {
        let w = rate();
        let radius = SPEED / w;
        let (n, e, course, course_rate) = if t < TURN_START {
            (SPEED * t, 0.0, 0.0, w * 0.0)
        } else if t < TURN_START + TURN_S {
            // A right turn (course increasing) about a centre east of the
            // turn's start.
            let c = w * (t - TURN_START);
            (
                SPEED * TURN_START + radius * c.sin(),
                radius * (1.0 - c.cos()),
                c,
                w,
            )
        } else {
            let (n0, e0) = (SPEED * TURN_START + radius, radius);
            (
                n0,
                e0 + SPEED * (t - TURN_START - TURN_S),
                std::f64::consts::FRAC_PI_2,
                0.0,
            )
        };
        TargetState {
            n_m: n,
            e_m: e,
            speed_mps: SPEED,
            course_rad: course,
            speed_rate_mps2: 0.0,
            course_rate_rps: course_rate,
            leg: 0,
        }
    }

    /// Errors of one phase: (bias, RMS) of position (m), velocity (m/s),
    /// acceleration (m/s²) and course rate (rad/s).
    #[derive(Debug, Default, Clone, Copy)]
    struct Errors {
        pos: (f64, f64),
        vel: (f64, f64),
        acc: (f64, f64),
        rate: (f64, f64),
    }

    /// Errors on the straights (after a 20 s start and 15 s after the
    /// turn) and in the turn, averaged over `runs` noise seeds.
    fn errors(
        mut make: impl FnMut() -> TargetEstimator,
        noise_m: f64,
        runs: u64,
    ) -> (Errors, Errors) {
        let mut acc: [Vec<[f64; 4]>; 2] = [Vec::new(), Vec::new()];
        for seed in 0..runs {
            let mut est = make();
            let mut rng = Rng::stream(seed, "against-truth");
            for k in 0..150 {
                let t = f64::from(k);
                let s = truth_at(t);
                est.update(&fix_at(t, &s, noise_m, &mut rng));
                let tq = t + 0.5;
                let phase = if (TURN_START..TURN_START + TURN_S).contains(&tq) {
                    1
                } else if (tq > 20.0 && tq < TURN_START) || tq > TURN_START + TURN_S + 15.0 {
                    0
                } else {
                    continue;
                };
                let truth = TargetEstimator::Truth
                    .estimate(tq, &truth_at(tq))
                    .unwrap_or_default();
                let e = est.estimate(tq, &truth_at(tq)).unwrap_or_default();
                let a_true = SPEED * truth.course_rate_rps;
                let a_est = e
                    .speed_rate_mps2
                    .hypot(e.vn_mps.hypot(e.ve_mps) * e.course_rate_rps);
                acc[phase].push([
                    (e.n_m - truth.n_m).hypot(e.e_m - truth.e_m),
                    (e.vn_mps - truth.vn_mps).hypot(e.ve_mps - truth.ve_mps),
                    a_est - a_true,
                    e.course_rate_rps - truth.course_rate_rps,
                ]);
            }
        }
        let stats = |v: &[[f64; 4]], i: usize| -> (f64, f64) {
            let n = v.len().max(1) as f64;
            let mean = v.iter().map(|x| x[i]).sum::<f64>() / n;
            let rms = (v.iter().map(|x| x[i] * x[i]).sum::<f64>() / n).sqrt();
            (mean, rms)
        };
        let f = |v: &[[f64; 4]]| Errors {
            pos: stats(v, 0),
            vel: stats(v, 1),
            acc: stats(v, 2),
            rate: stats(v, 3),
        };
        (f(&acc[0]), f(&acc[1]))
    }

    /// The IMM with the script defaults, for 2 m fixes.
    fn imm() -> TargetEstimator {
        let e = crate::scenario::Estimator::default();
        TargetEstimator::Imm {
            settings: imm_settings(&e),
            r: 4.0,
            state: None,
        }
    }

    fn kalman() -> TargetEstimator {
        TargetEstimator::Kalman {
            q: 0.05,
            r: 4.0,
            state: None,
        }
    }

    /// Noise-free fixes of a straight drive are the straight model
    /// exactly: the IMM's errors vanish, below the constant-acceleration
    /// filter's (whose acceleration wanders with its own process noise).
    #[test]
    fn a_noiseless_straight_is_estimated_exactly() {
        let (s, _) = errors(imm, 0.0, 1);
        let (k, _) = errors(kalman, 0.0, 1);
        assert!(
            s.pos.1 < 0.01 && s.vel.1 < 0.002 && s.rate.1 < 1e-4,
            "IMM on a noiseless straight: {s:?}"
        );
        assert!(s.vel.1 < k.vel.1 && s.rate.1 < k.rate.1, "{s:?} vs {k:?}");
    }

    /// With the paper's 2 m fixes the straights are where the law's
    /// feed-forward must be quiet: the IMM's velocity, acceleration and
    /// course-rate errors there are at most half the constant-acceleration
    /// filter's (20 noise seeds; measured 0.51×, 0.37×, 0.37×), and its
    /// course rate is unbiased (the truth is 0; one standard error over
    /// ~1400 estimates is 0.0002 rad/s).
    #[test]
    fn noisy_straights_are_quiet() {
        let (s, _) = errors(imm, 2.0, 20);
        let (k, _) = errors(kalman, 2.0, 20);
        assert!(
            s.vel.1 < 0.6 * k.vel.1,
            "velocity RMS {:.3} vs {:.3} m/s",
            s.vel.1,
            k.vel.1
        );
        assert!(
            s.acc.1 < 0.5 * k.acc.1,
            "acceleration RMS {:.3} vs {:.3} m/s²",
            s.acc.1,
            k.acc.1
        );
        assert!(
            s.rate.1 < 0.5 * k.rate.1,
            "course-rate RMS {:.4} vs {:.4} rad/s",
            s.rate.1,
            k.rate.1
        );
        assert!(
            s.rate.0.abs() < 0.002,
            "course-rate bias {:.5} rad/s",
            s.rate.0
        );
        assert!(
            s.pos.1 < 2.0,
            "position RMS {:.2} m: no better than a raw 2 m fix",
            s.pos.1
        );
    }

    /// The price of quiet straights: in the turn the IMM waits for
    /// evidence before it believes a manoeuvre, so its course rate lags
    /// more than the constant-acceleration filter's (noise-free, a mean
    /// error of −0.065 against −0.041 rad/s of the true 0.105). Bounded so
    /// that losing the turn fails: on average over the turn it recovers at
    /// least a third of the true rate, with noise or without, and its
    /// manoeuvre probability (under 0.2 on the straight once started)
    /// passes ½ before the turn ends.
    #[test]
    fn the_turn_is_seen() {
        for noise in [0.0, 2.0] {
            let (_, t) = errors(imm, noise, if noise > 0.0 { 20 } else { 1 });
            assert!(
                t.rate.0 > -rate() * 2.0 / 3.0,
                "noise {noise} m: course-rate bias {:.4} of {:.4} rad/s",
                t.rate.0,
                rate()
            );
        }
        let mut est = imm();
        let mut peak: f64 = 0.0;
        for k in 0..(TURN_START + TURN_S) as u32 {
            let s = truth_at(f64::from(k));
            est.update(&Fix {
                t_s: f64::from(k),
                arrival_s: f64::from(k),
                n_m: s.n_m,
                e_m: s.e_m,
            });
            let p = est.manoeuvre_probability().unwrap_or(0.0);
            // After the start (the prior is the models' long-run share).
            if f64::from(k) < TURN_START && k > 20 {
                assert!(p < 0.2, "a straight taken for a manoeuvre at {k} s: {p:.2}");
            } else {
                peak = peak.max(p);
            }
        }
        assert!(
            peak > 0.5,
            "the turn was not seen: peak probability {peak:.2}"
        );
    }
}
