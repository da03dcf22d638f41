//! Deterministic random numbers: the same seed gives the same sequence on
//! every platform and build, so a script and seed fix a log byte for byte.
//!
//! The generator is versioned ([`GENERATOR`]): xoshiro256++ (Blackman &
//! Vigna, 2018; the `rand_xoshiro` crate, whose output is fixed by its
//! reference implementation), seeded by SplitMix64 from the run's seed
//! mixed with a hash of the stream's name, one independent stream per
//! named subsystem; normal deviates by Marsaglia's polar method on its
//! uniforms. Any change to this recipe changes every noisy log and must
//! bump [`GENERATOR`].

use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The name and version of the recipe above, recorded in every summary.
pub const GENERATOR: &str = "gtt-rng-1 (xoshiro256++, SplitMix64 seeding, polar normals)";

/// A random stream.
#[derive(Debug, Clone)]
pub struct Rng {
    core: Xoshiro256PlusPlus,
    spare_normal: Option<f64>,
}

impl Rng {
    /// The stream called `name` of the run seeded with `seed`. Different
    /// names give independent streams, so adding noise to one subsystem does
    /// not change another's draws.
    pub fn stream(seed: u64, name: &str) -> Self {
        // FNV-1a of the name, mixed with the seed.
        let mut h: u64 = 0xCBF2_9CE4_8422_2325;
        for b in name.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01B3);
        }
        Self {
            core: Xoshiro256PlusPlus::seed_from_u64(seed ^ h.rotate_left(17)),
            spare_normal: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.core.next_u64()
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in [0, n), n > 0 (by scaling a uniform: the bias is
    /// below n·2⁻⁵³).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.uniform() * n as f64) as usize).min(n.saturating_sub(1))
    }

    /// True with probability `p`.
    pub fn bernoulli(&mut self, p: f64) -> bool {
        self.uniform() < p
    }

    /// Standard normal (Marsaglia's polar method).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                self.spare_normal = Some(v * f);
                return u * f;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let mut a = Rng::stream(7, "gps");
        let mut b = Rng::stream(7, "gps");
        let mut c = Rng::stream(7, "uplink");
        let xa: Vec<u64> = (0..8).map(|_| a.next_u64()).collect();
        let xb: Vec<u64> = (0..8).map(|_| b.next_u64()).collect();
        let xc: Vec<u64> = (0..8).map(|_| c.next_u64()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
    }

    /// The recipe is pinned: the first draws of a known stream. A change
    /// here changes every noisy log, and must bump [`GENERATOR`].
    ///
    /// The reference is computed independently from the published
    /// algorithms: SplitMix64 (Steele, Lea, Flood 2014) expands the seed into
    /// the four state words, then one xoshiro256++ step (Blackman & Vigna).
    #[test]
    fn generator_matches_the_published_algorithms() {
        fn splitmix(state: &mut u64) -> u64 {
            *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = *state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        let seed = 12_345u64;
        let mut st = seed;
        let mut s = [0u64; 4];
        for w in &mut s {
            *w = splitmix(&mut st);
        }
        let mut reference = Vec::new();
        for _ in 0..4 {
            reference.push(s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]));
            let t = s[1] << 17;
            s[2] ^= s[0];
            s[3] ^= s[1];
            s[1] ^= s[2];
            s[0] ^= s[3];
            s[2] ^= t;
            s[3] = s[3].rotate_left(45);
        }
        let mut core = Xoshiro256PlusPlus::seed_from_u64(seed);
        let ours: Vec<u64> = (0..4).map(|_| core.next_u64()).collect();
        assert_eq!(ours, reference);
    }

    #[test]
    fn normal_has_unit_moments() {
        let mut r = Rng::stream(1, "n");
        let n = 200_000;
        let (mut m1, mut m2) = (0.0, 0.0);
        for _ in 0..n {
            let z = r.normal();
            m1 += z;
            m2 += z * z;
        }
        let mean = m1 / f64::from(n);
        let var = m2 / f64::from(n) - mean * mean;
        // Standard errors: 1/√n ≈ 0.0022 for the mean, √(2/n) ≈ 0.0032 for
        // the variance; 4σ bounds.
        assert!(mean.abs() < 0.009, "mean {mean}");
        assert!((var - 1.0).abs() < 0.013, "variance {var}");
    }
}
