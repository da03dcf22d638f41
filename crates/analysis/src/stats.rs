//! Statistics over seeds: the paired bootstrap interval of the difference
//! between two laws' per-seed metrics, so that a map of which law wins can
//! say "tie" where the seeds do not decide.
//!
//! Paired: the two laws fly the same seeds (the same GPS noise, the same
//! gusts), so the seed's own effect cancels in the per-seed difference
//! dᵢ = aᵢ − bᵢ, and the interval is that of the mean of dᵢ: B resamples
//! of n differences drawn with replacement, the 2.5th and 97.5th
//! percentiles of their means (Efron and Tibshirani, "An Introduction to
//! the Bootstrap", 1993, ch. 13, the percentile interval). The resampling
//! is driven by a xoshiro256++ generator seeded by the caller, so the
//! interval is the same on every run and every machine.
//!
//! Written here rather than taken from a crate: the crates that offer a
//! bootstrap bring a statistics framework for this one function of a few
//! lines, and none pairs the samples.

use rand_core::{RngCore, SeedableRng};

/// A mean and its 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The mean of the per-seed differences.
    pub mean: f64,
    /// The interval's lower end.
    pub lo: f64,
    /// The interval's upper end.
    pub hi: f64,
}

impl Interval {
    /// Whether the interval holds zero: the seeds do not decide which law
    /// is better (a "tie").
    pub fn spans_zero(&self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }

    /// Whether the seeds leave the two laws undecided: the interval holds
    /// zero, or lies within [`RESOLUTION`] of `scale` (the metric's own
    /// size) of it. Two forms of one law that coincide (the seed's law
    /// with and without its wind options, in still air) fly different
    /// arithmetic to the same flight, and their runs differ only in the
    /// last bits: a paired interval of such differences can lie wholly on
    /// one side of zero, 10⁻¹⁴ m wide, and that is rounding, not a win.
    pub fn ties(&self, scale: f64) -> bool {
        self.spans_zero() || self.lo.abs().max(self.hi.abs()) <= RESOLUTION * scale.abs()
    }
}

/// The relative size below which a difference between two laws' metrics is
/// taken for rounding ([`Interval::ties`]): far above f64's 2·10⁻¹⁶, far
/// below anything a flight can show (a nanometre in a metre of y₁).
pub const RESOLUTION: f64 = 1e-9;

/// Why no interval could be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StatsError {
    /// The two laws' samples are not paired seed by seed.
    #[error("paired samples differ in length: {0} against {1}")]
    Unpaired(usize, usize),
    /// No seed.
    #[error("no samples")]
    Empty,
    /// A metric is not a finite number.
    #[error("sample {0} is not finite")]
    NotFinite(usize),
    /// Too few resamples for a 95 % interval.
    #[error("{0} resamples: at least 40 are needed for a 95 % interval")]
    TooFewResamples(usize),
}

/// The paired bootstrap 95 % interval of mean(a − b) from `resamples`
/// resamples, the generator seeded with `seed`.
pub fn paired_bootstrap(
    a: &[f64],
    b: &[f64],
    resamples: usize,
    seed: u64,
) -> Result<Interval, StatsError> {
    if a.len() != b.len() {
        return Err(StatsError::Unpaired(a.len(), b.len()));
    }
    if a.is_empty() {
        return Err(StatsError::Empty);
    }
    if resamples < 40 {
        return Err(StatsError::TooFewResamples(resamples));
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    if let Some(i) = d.iter().position(|v| !v.is_finite()) {
        return Err(StatsError::NotFinite(i));
    }
    let n = d.len();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut means: Vec<f64> = (0..resamples)
        .map(|_| {
            let sum: f64 = (0..n).map(|_| d[index(&mut rng, n)]).sum();
            sum / n as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    Ok(Interval {
        mean: d.iter().sum::<f64>() / n as f64,
        lo: percentile(&means, 0.025),
        hi: percentile(&means, 0.975),
    })
}

/// A uniform index below `n` (Lemire's multiply-shift: no modulo bias
/// beyond 2⁻⁶⁴ n).
fn index(rng: &mut impl RngCore, n: usize) -> usize {
    ((u128::from(rng.next_u64()) * n as u128) >> 64) as usize
}

/// The `q` quantile of sorted `v`, linearly interpolated between ranks.
fn percentile(v: &[f64], q: f64) -> f64 {
    let pos = q * (v.len() - 1) as f64;
    let (i, frac) = (pos.floor() as usize, pos - pos.floor());
    match v.get(i + 1) {
        Some(next) => v[i] + frac * (next - v[i]),
        None => v[i],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_is_a_tie_and_a_nanometre_more_is_not() {
        // Two forms of one law in still air: the same flights to the last
        // few bits, one always a hair ahead.
        let b = [7.690_4, 8.1, 12.0, 5.5];
        let a: Vec<f64> = b.iter().map(|v| v + 4.0e-14).collect();
        let i = paired_bootstrap(&a, &b, 2000, 1).unwrap();
        assert!(!i.spans_zero(), "{i:?}");
        assert!(i.ties(8.3), "{i:?}");
        // A difference a flight can show decides, however small the
        // spread.
        let a: Vec<f64> = b.iter().map(|v| v + 1.0e-6).collect();
        let i = paired_bootstrap(&a, &b, 2000, 1).unwrap();
        assert!(!i.ties(8.3), "{i:?}");
    }

    #[test]
    fn a_constant_difference_has_a_point_interval() {
        // Paired: the seeds' large common effect cancels exactly.
        let b = [3.0, 40.0, 7.5, 120.0, 0.2];
        let a: Vec<f64> = b.iter().map(|v| v + 1.25).collect();
        let i = paired_bootstrap(&a, &b, 2000, 1).unwrap();
        assert_eq!((i.mean, i.lo, i.hi), (1.25, 1.25, 1.25));
        assert!(!i.spans_zero());
    }

    #[test]
    fn two_seeds_give_the_exact_resampling_distribution() {
        // d = {0, 1}: resample means 0, ½, 1 with probabilities ¼, ½, ¼, so
        // the 2.5th percentile is 0 and the 97.5th is 1.
        let i = paired_bootstrap(&[1.0, 2.0], &[1.0, 1.0], 4000, 7).unwrap();
        assert_eq!((i.mean, i.lo, i.hi), (0.5, 0.0, 1.0));
        assert!(i.spans_zero());
    }

    #[test]
    fn many_seeds_give_the_normal_half_width() {
        // 400 differences with a known mean and spread: the percentile
        // interval is the mean ± 1.96 s/√n to within a few per cent.
        let d: Vec<f64> = (0..400).map(|k| ((k * 37 % 400) as f64) / 40.0).collect();
        let zeros = vec![0.0; d.len()];
        let n = d.len() as f64;
        let mean = d.iter().sum::<f64>() / n;
        let s = (d.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        let i = paired_bootstrap(&d, &zeros, 4000, 11).unwrap();
        let half = 1.96 * s / n.sqrt();
        assert!((i.mean - mean).abs() < 1e-12);
        assert!(
            ((i.hi - i.lo) / 2.0 - half).abs() < 0.05 * half,
            "{i:?} against ±{half}"
        );
        assert!(((i.lo + i.hi) / 2.0 - mean).abs() < 0.05 * half, "{i:?}");
    }

    #[test]
    fn the_same_seed_gives_the_same_interval() {
        let a = [1.0, 2.5, 0.3, 4.0, 2.2, 1.9];
        let b = [1.1, 2.0, 0.9, 3.1, 2.0, 2.5];
        let one = paired_bootstrap(&a, &b, 1000, 5).unwrap();
        assert_eq!(one, paired_bootstrap(&a, &b, 1000, 5).unwrap());
        assert_ne!(one, paired_bootstrap(&a, &b, 1000, 6).unwrap());
    }

    #[test]
    fn unpaired_empty_and_non_finite_samples_are_refused() {
        assert_eq!(
            paired_bootstrap(&[1.0], &[1.0, 2.0], 100, 1),
            Err(StatsError::Unpaired(1, 2))
        );
        assert_eq!(paired_bootstrap(&[], &[], 100, 1), Err(StatsError::Empty));
        assert_eq!(
            paired_bootstrap(&[1.0, f64::NAN], &[1.0, 2.0], 100, 1),
            Err(StatsError::NotFinite(1))
        );
        assert_eq!(
            paired_bootstrap(&[1.0], &[1.0], 10, 1),
            Err(StatsError::TooFewResamples(10))
        );
    }
}
