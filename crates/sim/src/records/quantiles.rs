//! Nearest-rank quantiles of non-negative values in memory that does not
//! grow with the series: exact up to [`EXACT_SAMPLES`] samples and a
//! relative-error sketch beyond (the summary's 95th percentiles, the
//! surfaces' at every plant step).
//!
//! The sketch is DDSketch's logarithmic bucketing (Masson, Rim and Lee,
//! "DDSketch: a fast and fully-mergeable quantile sketch with
//! relative-error guarantees", VLDB 2019): a value x > 0 falls in bucket
//! ⌈ln x / ln γ⌉ with γ = (1 + α)/(1 − α), and a bucket is reported as
//! 2γⁱ/(γ + 1), within a relative error α of every value in it. With
//! α = [`SKETCH_RELATIVE_ERROR`] the nearest-rank quantile it returns is
//! within 0.1 % of the exact one; values below 10⁻⁹ count as zero.

/// Samples kept exactly before the quantile switches to the sketch (2¹⁷:
/// 3.6 h at 10 Hz, 1 MiB).
pub const EXACT_SAMPLES: usize = 1 << 17;

/// The sketch's relative accuracy α.
pub const SKETCH_RELATIVE_ERROR: f64 = 1e-3;

/// Below this a value counts as zero in the sketch.
const SKETCH_MIN: f64 = 1e-9;

/// Nearest-rank quantiles of non-negative values.
#[derive(Debug, Clone, Default)]
pub struct Quantiles {
    exact: Vec<f64>,
    sketch: Option<Sketch>,
}

/// The sketch's buckets: dense counts from bucket index `offset` on (the
/// indices a series spans are contiguous and few: ~5 000 for values from
/// 10⁻³ to 20 at α = 10⁻³), so that a push is an index, not a tree search.
#[derive(Debug, Clone)]
struct Sketch {
    ln_gamma: f64,
    zeros: u64,
    offset: i32,
    counts: Vec<u64>,
    n: u64,
}

impl Sketch {
    fn new() -> Self {
        let a = SKETCH_RELATIVE_ERROR;
        Self {
            ln_gamma: ((1.0 + a) / (1.0 - a)).ln(),
            zeros: 0,
            offset: 0,
            counts: Vec::new(),
            n: 0,
        }
    }

    fn push(&mut self, x: f64) {
        self.n += 1;
        if x < SKETCH_MIN {
            self.zeros += 1;
            return;
        }
        let k = (x.ln() / self.ln_gamma).ceil() as i32;
        if self.counts.is_empty() {
            self.offset = k;
        }
        if k < self.offset {
            let grow = (self.offset - k) as usize;
            self.counts.splice(0..0, std::iter::repeat_n(0, grow));
            self.offset = k;
        }
        let i = (k - self.offset) as usize;
        if i >= self.counts.len() {
            self.counts.resize(i + 1, 0);
        }
        self.counts[i] += 1;
    }

    fn quantile(&self, q: f64) -> f64 {
        let rank = ((q * self.n as f64).ceil() as u64).clamp(1, self.n);
        if rank <= self.zeros {
            return 0.0;
        }
        let mut seen = self.zeros;
        for (i, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                let k = self.offset + i as i32;
                let g = self.ln_gamma.exp();
                return 2.0 * (f64::from(k) * self.ln_gamma).exp() / (g + 1.0);
            }
        }
        f64::NAN
    }
}

impl Quantiles {
    /// Quantiles held in the sketch from the first value: a few kB
    /// whatever the count, within [`SKETCH_RELATIVE_ERROR`] of exact (for
    /// series sampled at a plant's rate, split many ways).
    pub fn sketched() -> Self {
        Self {
            exact: Vec::new(),
            sketch: Some(Sketch::new()),
        }
    }

    /// Adds a value (≥ 0).
    pub fn push(&mut self, x: f64) {
        match &mut self.sketch {
            Some(s) => s.push(x),
            None => {
                self.exact.push(x);
                if self.exact.len() > EXACT_SAMPLES {
                    let mut s = Sketch::new();
                    for v in self.exact.drain(..) {
                        s.push(v);
                    }
                    self.exact = Vec::new();
                    self.sketch = Some(s);
                }
            }
        }
    }

    /// Whether the values are still held exactly.
    pub fn is_exact(&self) -> bool {
        self.sketch.is_none()
    }

    /// The nearest-rank `q` quantile (NaN with no values).
    pub fn quantile(&self, q: f64) -> f64 {
        match &self.sketch {
            Some(s) => s.quantile(q),
            None => {
                let n = self.exact.len();
                if n == 0 {
                    return f64::NAN;
                }
                let k = ((q * n as f64).ceil() as usize).clamp(1, n) - 1;
                let mut v = self.exact.clone();
                let (_, x, _) = v.select_nth_unstable_by(k, f64::total_cmp);
                *x
            }
        }
    }
}
