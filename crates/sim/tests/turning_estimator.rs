//! `kind = "imm-turn"` against the truth and against `imm`: the paper
//! flight's target driven by the script's own motion, its fixes at 1 Hz
//! with 2 m of noise and 1 s late, each estimate asked for when the law
//! uses it; and the paper flight flown with the law onboard, the goal set
//! for it (y₁ RMS after convergence ≤ 6 m, kinematic here; the 6-DOF
//! figures are in the README, "Where the law runs").

#![allow(clippy::unwrap_used, missing_docs)]

mod support;

use gtt_guidance::TargetKinematics;
use gtt_sim::ground::sensing::{Fix, TargetEstimator};
use gtt_sim::rng::Rng;
use gtt_sim::scenario::{EstimatorKind, Target};
use gtt_sim::world::target::build;

/// The paper flight's GPS: its delay and noise, and when after a fix's
/// arrival the law uses the estimate (half the 1 Hz link's period), s.
const DELAY_S: f64 = 1.0;
const NOISE_M: f64 = 2.0;
const ASKED_S: f64 = 0.5;
const SEEDS: u64 = 20;

/// The paper flight's target with estimator `kind`.
fn paper_target(kind: EstimatorKind) -> Target {
    let s =
        gtt_sim::scenario::load(&support::repo().join("scripts/paper_flight_test.toml")).unwrap();
    let mut t = s.target;
    t.estimator.kind = kind;
    t
}

/// For each seed, (time, estimate, truth) `lead` s after each 1 Hz fix of
/// `spec`'s drive is taken, over `duration` s.
fn estimates(
    spec: &Target,
    duration: u32,
    lead: f64,
) -> Vec<Vec<(f64, TargetKinematics, TargetKinematics)>> {
    let step = 0.01;
    (0..SEEDS)
        .map(|seed| {
            let mut est = TargetEstimator::new(spec);
            let mut motion = build(spec).unwrap();
            let mut rng = Rng::stream(seed, "target-gps");
            let mut out = Vec::new();
            let (mut t, mut pending): (f64, Vec<Fix>) = (0.0, Vec::new());
            for k in 0..=duration * 100 {
                let s = motion.state();
                if k % 100 == 0 {
                    pending.push(Fix {
                        t_s: t,
                        arrival_s: t + DELAY_S,
                        n_m: s.n_m + NOISE_M * rng.normal(),
                        e_m: s.e_m + NOISE_M * rng.normal(),
                    });
                }
                // A fix is folded in when it has been taken `lead` s ago:
                // the estimate is then asked for at the current time.
                if let Some(f) = pending.first().copied()
                    && t + 1e-9 >= f.t_s + lead
                {
                    pending.remove(0);
                    est.update(&f);
                    let truth = TargetEstimator::Truth.estimate(t, &s).unwrap();
                    out.push((t, est.estimate(t, &s).unwrap(), truth));
                }
                motion.advance(step);
                t = f64::from(k + 1) * step;
            }
            out
        })
        .collect()
}

/// The RMS over seeds and samples after `from` s of `err`.
fn rms(
    runs: &[Vec<(f64, TargetKinematics, TargetKinematics)>],
    from: f64,
    err: impl Fn(&TargetKinematics, &TargetKinematics) -> f64,
) -> f64 {
    let all: Vec<f64> = runs
        .iter()
        .flatten()
        .filter(|(t, ..)| *t >= from)
        .map(|(_, e, truth)| err(e, truth).powi(2))
        .collect();
    (all.iter().sum::<f64>() / all.len() as f64).sqrt()
}

fn position(e: &TargetKinematics, t: &TargetKinematics) -> f64 {
    (e.n_m - t.n_m).hypot(e.e_m - t.e_m)
}

fn course_rate(e: &TargetKinematics, t: &TargetKinematics) -> f64 {
    e.course_rate_rps - t.course_rate_rps
}

/// Over the paper flight's drive (its three turns, two speed changes and
/// the straights between), where the law uses it: the position and the
/// course rate closer to the truth than `imm`'s (measured 2.64 against
/// 2.82 m, 0.0236 against 0.0286 rad/s: the position is the fixes' noise
/// either way, the course rate is what the turn buys).
#[test]
fn the_paper_target_is_followed_closer_than_by_the_imm() {
    let lead = DELAY_S + ASKED_S;
    let turn = estimates(&paper_target(EstimatorKind::ImmTurn), 820, lead);
    let imm = estimates(&paper_target(EstimatorKind::Imm), 820, lead);
    let (pt, pi) = (rms(&turn, 20.0, position), rms(&imm, 20.0, position));
    let (wt, wi) = (rms(&turn, 20.0, course_rate), rms(&imm, 20.0, course_rate));
    eprintln!("position {pt:.2} against {pi:.2} m, course rate {wt:.4} against {wi:.4} rad/s");
    assert!(pt < pi, "position {pt:.2} against {pi:.2} m");
    assert!(wt < wi, "course rate {wt:.4} against {wi:.4} rad/s");
}

/// The first fix after the paper target's first turn begins (150 s: north
/// to west at 6°/s) at which the seed-mean course rate, estimated at the
/// fix's own time, reaches 80 % of the truth, s after the onset.
fn turn_taken_up_s(kind: EstimatorKind) -> Option<f64> {
    let onset = 150.0;
    let runs = estimates(&paper_target(kind), 180, 0.0);
    let rate = -6f64.to_radians();
    (0..runs[0].len())
        .map(|i| {
            let mean = runs.iter().map(|r| r[i].1.course_rate_rps).sum::<f64>() / SEEDS as f64;
            (runs[0][i].0, mean)
        })
        .find(|(t, w)| *t >= onset && *w <= 0.8 * rate)
        .map(|(t, _)| t - onset)
}

/// The goal: a 6°/s turn's rate at 80 % of the truth within 5 s of its
/// onset (measured 5 s); `imm`, whose manoeuvre is an acceleration, takes
/// longer (6 s).
#[test]
fn a_turn_rate_is_taken_up_within_five_seconds() {
    let turn = turn_taken_up_s(EstimatorKind::ImmTurn);
    let imm = turn_taken_up_s(EstimatorKind::Imm);
    eprintln!("imm-turn {turn:?} s, imm {imm:?} s");
    assert!(turn.is_some_and(|t| t <= 5.0), "imm-turn: {turn:?} s");
    assert!(imm.is_none_or(|t| t > 5.0), "imm: {imm:?} s");
}

/// On the first straight (north at 8 m/s, after 20 s) the velocity is no
/// noisier than `imm`'s (measured 0.51 against 0.56 m/s RMS).
#[test]
fn a_straight_is_as_quiet_as_the_imm_s() {
    let velocity = |e: &TargetKinematics, t: &TargetKinematics| {
        (e.vn_mps - t.vn_mps).hypot(e.ve_mps - t.ve_mps)
    };
    let turn = rms(
        &estimates(&paper_target(EstimatorKind::ImmTurn), 145, 0.0),
        20.0,
        velocity,
    );
    let imm = rms(
        &estimates(&paper_target(EstimatorKind::Imm), 145, 0.0),
        20.0,
        velocity,
    );
    eprintln!("straight velocity {turn:.3} against {imm:.3} m/s");
    assert!(turn <= imm, "{turn:.3} against {imm:.3} m/s");
}

/// The paper flight with the law onboard and the heading-rate conversion,
/// kinematic, seeds 1–4: y₁ RMS after convergence within the goal's 6 m
/// on `imm-turn` (measured 5.45 m; `imm`: 9.18 m).
#[test]
fn the_paper_flight_onboard_meets_its_goal() {
    let mut sum = 0.0;
    for seed in 1..=4_i64 {
        let s = support::fly_edited_summary("paper_flight_test.toml", |doc| {
            doc["seed"] = toml_edit::value(seed);
            doc["target"]["estimator"]["kind"] = toml_edit::value("imm-turn");
            doc["guidance"]["placement"] = toml_edit::value("onboard");
            doc["guidance"]["turn"] = toml_edit::value("heading-rate");
        });
        sum += s.after_convergence.expect("converged").y1_rms_m;
    }
    eprintln!("onboard, imm-turn: y1 rms {:.2} m", sum / 4.0);
    assert!(sum / 4.0 <= 6.0, "{:.2} m", sum / 4.0);
}
