//! The optimiser of `gtt tune`: argmin's particle swarm (the default) or
//! its Nelder–Mead simplex, over the unit cube of the tuned parameters,
//! within a budget of evaluations. The costs come from a [`Batch`]: a
//! whole swarm is asked for at once, so its flights run side by side.
//!
//! Why the particle swarm: a flight's cost is deterministic but rugged
//! (GPS noise, turbulence and link loss are fixed by the seed, so a small
//! gain change moves the cost in steps), gradients are not available, the
//! parameters live in boxes, and every round of the swarm is a batch of
//! independent flights that fills every core (or a cluster). Its
//! evaluations also spread over the box, which is what a trade-off front
//! is drawn from. Nelder–Mead is there for refining from the defaults: one
//! candidate at a time (each candidate's flights still run in parallel).

use std::borrow::Borrow;
use std::sync::Mutex;

use argmin::core::{CostFunction, Error, Executor, SyncAlias};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

/// The solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// argmin's particle swarm (a swarm per round, in parallel).
    #[default]
    ParticleSwarm,
    /// argmin's Nelder–Mead simplex (one candidate at a time).
    NelderMead,
}

impl Solver {
    pub fn name(self) -> &'static str {
        match self {
            Solver::ParticleSwarm => "particle swarm",
            Solver::NelderMead => "Nelder-Mead simplex",
        }
    }
}

/// How the search is run.
#[derive(Debug, Clone)]
pub struct Settings {
    pub solver: Solver,
    /// Evaluations at most.
    pub budget: usize,
    /// The swarm's size.
    pub particles: usize,
    /// The swarm's random generator's seed: the same search every time.
    pub seed: u64,
    /// Nelder–Mead's first vertex, in the unit cube.
    pub start: Vec<f64>,
}

/// Why a batch was not evaluated, or the search stopped.
#[derive(Debug, thiserror::Error)]
pub enum SearchStop {
    #[error("the budget of {0} evaluations is spent")]
    Budget(usize),
    #[error("interrupted by {0}")]
    Interrupted(&'static str),
    #[error("{0}")]
    Failed(String),
}

/// What evaluates candidates: costs for points of the unit cube.
pub trait Batch {
    /// The costs of `points`, in order.
    fn costs(&mut self, points: &[Vec<f64>]) -> Result<Vec<f64>, SearchStop>;
}

/// How the search ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Ended {
    /// Every evaluation of the budget was used.
    BudgetSpent,
    /// The solver's own criterion (the simplex has collapsed).
    Converged,
}

struct Problem<'a, B> {
    batch: Mutex<&'a mut B>,
    budget: usize,
    used: Mutex<usize>,
}

impl<B: Batch> Problem<'_, B> {
    fn evaluate(&self, points: Vec<Vec<f64>>) -> Result<Vec<f64>, SearchStop> {
        let mut used = self
            .used
            .lock()
            .map_err(|_| SearchStop::Failed("tune: evaluation count poisoned".into()))?;
        if *used + points.len() > self.budget {
            return Err(SearchStop::Budget(self.budget));
        }
        *used += points.len();
        let mut batch = self
            .batch
            .lock()
            .map_err(|_| SearchStop::Failed("tune: evaluator poisoned".into()))?;
        batch.costs(&points)
    }
}

/// A point of the unit cube, clamped there (the simplex may step out).
fn clamp(p: &[f64]) -> Vec<f64> {
    p.iter().map(|x| x.clamp(0.0, 1.0)).collect()
}

impl<B: Batch> CostFunction for Problem<'_, B> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Vec<f64>) -> Result<f64, Error> {
        let costs = self.evaluate(vec![clamp(p)])?;
        costs
            .first()
            .copied()
            .ok_or_else(|| SearchStop::Failed("tune: a cost is missing".into()).into())
    }

    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, Error>
    where
        P: Borrow<Vec<f64>> + SyncAlias,
        f64: argmin::core::SendAlias,
        Self: SyncAlias,
    {
        Ok(self.evaluate(params.iter().map(|p| clamp(p.borrow())).collect())?)
    }
}

/// Searches the unit cube of `settings.start.len()` dimensions for the
/// least cost of `batch`. The batch keeps every evaluation; this says only
/// how the search ended.
pub fn search<B: Batch>(batch: &mut B, settings: &Settings) -> Result<Ended, SearchStop> {
    let d = settings.start.len();
    let problem = Problem {
        batch: Mutex::new(batch),
        budget: settings.budget,
        used: Mutex::new(0),
    };
    let result = match settings.solver {
        Solver::ParticleSwarm => {
            let n = settings.particles;
            let solver = ParticleSwarm::new((vec![0.0; d], vec![1.0; d]), n)
                .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(settings.seed));
            // The first round is the solver's init; each iteration one more.
            let rounds = (settings.budget / n).saturating_sub(1) as u64;
            Executor::new(problem, solver)
                .configure(|s| s.max_iters(rounds))
                .timer(false)
                .run()
                .map(|_| Ended::BudgetSpent)
        }
        Solver::NelderMead => {
            let start = clamp(&settings.start);
            let mut simplex = vec![start.clone()];
            for k in 0..d {
                let mut v = start.clone();
                v[k] = if v[k] + 0.2 <= 1.0 {
                    v[k] + 0.2
                } else {
                    v[k] - 0.2
                };
                simplex.push(v);
            }
            let solver = NelderMead::new(simplex)
                .with_sd_tolerance(1e-6)
                .map_err(|e| SearchStop::Failed(format!("tune: {e}")))?;
            Executor::new(problem, solver)
                .configure(|s| s.max_iters(settings.budget as u64))
                .timer(false)
                .run()
                .map(|r| {
                    if r.state.iter >= settings.budget as u64 {
                        Ended::BudgetSpent
                    } else {
                        Ended::Converged
                    }
                })
        }
    };
    match result {
        Ok(e) => Ok(e),
        Err(e) => match e.downcast::<SearchStop>() {
            Ok(SearchStop::Budget(_)) => Ok(Ended::BudgetSpent),
            Ok(stop) => Err(stop),
            Err(other) => Err(SearchStop::Failed(format!(
                "tune: the solver failed: {other:#}"
            ))),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bowl with its floor at `c`, and every point asked for.
    struct Bowl {
        c: Vec<f64>,
        asked: Vec<Vec<f64>>,
        batches: usize,
    }

    impl Batch for Bowl {
        fn costs(&mut self, points: &[Vec<f64>]) -> Result<Vec<f64>, SearchStop> {
            self.batches += 1;
            self.asked.extend(points.iter().cloned());
            Ok(points
                .iter()
                .map(|p| p.iter().zip(&self.c).map(|(x, c)| (x - c).powi(2)).sum())
                .collect())
        }
    }

    fn best(b: &Bowl) -> Vec<f64> {
        let cost = |p: &Vec<f64>| -> f64 { p.iter().zip(&b.c).map(|(x, c)| (x - c).powi(2)).sum() };
        b.asked
            .iter()
            .min_by(|x, y| cost(x).total_cmp(&cost(y)))
            .cloned()
            .unwrap_or_default()
    }

    fn settings(solver: Solver, budget: usize) -> Settings {
        Settings {
            solver,
            budget,
            particles: 10,
            seed: 4,
            start: vec![0.5, 0.5],
        }
    }

    #[test]
    fn the_swarm_finds_the_floor_within_its_budget_in_whole_rounds() {
        let mut b = Bowl {
            c: vec![0.3, 0.8],
            asked: Vec::new(),
            batches: 0,
        };
        let ended = search(&mut b, &settings(Solver::ParticleSwarm, 300)).unwrap();
        assert_eq!(ended, Ended::BudgetSpent);
        assert_eq!(
            b.asked.len(),
            300,
            "every evaluation of the budget, no more"
        );
        assert_eq!(b.batches, 30, "one batch per round of 10");
        let x = best(&b);
        assert!(
            (x[0] - 0.3).abs() < 0.02 && (x[1] - 0.8).abs() < 0.02,
            "{x:?}"
        );
        // The same seed, the same search.
        let mut again = Bowl {
            c: vec![0.3, 0.8],
            asked: Vec::new(),
            batches: 0,
        };
        search(&mut again, &settings(Solver::ParticleSwarm, 300)).unwrap();
        assert_eq!(again.asked, b.asked);
    }

    #[test]
    fn the_simplex_refines_to_the_floor_and_stays_in_the_cube() {
        let mut b = Bowl {
            c: vec![0.3, 0.8],
            asked: Vec::new(),
            batches: 0,
        };
        search(&mut b, &settings(Solver::NelderMead, 120)).unwrap();
        assert!(b.asked.len() <= 120);
        let x = best(&b);
        assert!(
            (x[0] - 0.3).abs() < 1e-3 && (x[1] - 0.8).abs() < 1e-3,
            "{x:?}"
        );
        // A floor outside the cube: found on its face, never beyond it.
        let mut edge = Bowl {
            c: vec![1.4, 0.5],
            asked: Vec::new(),
            batches: 0,
        };
        search(&mut edge, &settings(Solver::NelderMead, 120)).unwrap();
        assert!(edge.asked.iter().flatten().all(|x| (0.0..=1.0).contains(x)));
        let x = best(&edge);
        assert!((x[0] - 1.0).abs() < 1e-3, "{x:?}");
    }

    #[test]
    fn an_interruption_ends_the_search_with_its_reason() {
        struct Once(usize);
        impl Batch for Once {
            fn costs(&mut self, points: &[Vec<f64>]) -> Result<Vec<f64>, SearchStop> {
                self.0 += 1;
                if self.0 > 2 {
                    return Err(SearchStop::Interrupted("SIGINT"));
                }
                Ok(vec![1.0; points.len()])
            }
        }
        let e = search(&mut Once(0), &settings(Solver::ParticleSwarm, 100)).unwrap_err();
        assert!(matches!(e, SearchStop::Interrupted("SIGINT")), "{e}");
    }
}
