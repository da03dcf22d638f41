//! Decimation for display, in memory that does not grow with the run.
//!
//! - [`MinMax`]: a time series cut into equal time bins (one or two per
//!   pixel column of a figure); each bin keeps its first, lowest, highest
//!   and last point, in time order. Peaks survive, lines stay continuous,
//!   and a series of any length draws at most four points per bin.
//! - [`Every`]: every k-th point, k chosen from the expected count so that
//!   at most a given number are kept (tracks on a map or a plane, where
//!   min/max per time bin has no meaning).

/// Min/max decimation of a time series over a known time span.
#[derive(Debug, Clone)]
pub struct MinMax {
    t0: f64,
    span: f64,
    bins: Vec<Option<Bin>>,
}

#[derive(Debug, Clone, Copy)]
struct Bin {
    first: (f64, f64),
    min: (f64, f64),
    max: (f64, f64),
    last: (f64, f64),
}

impl MinMax {
    /// `bins` bins over [t0, t1].
    pub fn new(t0: f64, t1: f64, bins: usize) -> Self {
        Self {
            t0,
            span: (t1 - t0).max(f64::MIN_POSITIVE),
            bins: vec![None; bins.max(1)],
        }
    }

    /// Adds a point (non-finite values are skipped).
    pub fn push(&mut self, t: f64, v: f64) {
        if !(t.is_finite() && v.is_finite()) {
            return;
        }
        let n = self.bins.len();
        let i = (((t - self.t0) / self.span) * n as f64).floor();
        let i = (i.max(0.0) as usize).min(n - 1);
        let p = (t, v);
        match &mut self.bins[i] {
            None => {
                self.bins[i] = Some(Bin {
                    first: p,
                    min: p,
                    max: p,
                    last: p,
                });
            }
            Some(b) => {
                if v < b.min.1 {
                    b.min = p;
                }
                if v > b.max.1 {
                    b.max = p;
                }
                b.last = p;
            }
        }
    }

    /// The kept points, in time order.
    pub fn points(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for b in self.bins.iter().flatten() {
            let mut pts = [b.first, b.min, b.max, b.last];
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            for p in pts {
                if out.last() != Some(&p) {
                    out.push(p);
                }
            }
        }
        out
    }
}

/// Keeps every k-th of `expected` points, at most `max` of them.
#[derive(Debug, Clone)]
pub struct Every<T> {
    k: usize,
    seen: usize,
    kept: Vec<T>,
    last: Option<T>,
}

impl<T: Clone> Every<T> {
    /// For about `expected` points, keeping at most about `max` (and the
    /// last one).
    pub fn new(expected: usize, max: usize) -> Self {
        Self {
            k: expected.div_ceil(max.max(1)).max(1),
            seen: 0,
            kept: Vec::new(),
            last: None,
        }
    }

    /// Offers a point.
    pub fn push(&mut self, p: T) {
        if self.seen.is_multiple_of(self.k) {
            self.kept.push(p);
            self.last = None;
        } else {
            self.last = Some(p);
        }
        self.seen += 1;
    }

    /// The kept points, the last offered included.
    pub fn into_points(mut self) -> Vec<T> {
        self.kept.extend(self.last);
        self.kept
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_max_keeps_peaks_and_bounds_the_count() {
        // A 1 Hz sine over 10 000 s at 100 Hz: a million points.
        let mut d = MinMax::new(0.0, 10_000.0, 500);
        let mut peak = (0.0, f64::NEG_INFINITY);
        for k in 0..1_000_000 {
            let t = f64::from(k) * 0.01;
            let v = (std::f64::consts::TAU * t / 7.3).sin() + if k == 123_457 { 5.0 } else { 0.0 };
            if v > peak.1 {
                peak = (t, v);
            }
            d.push(t, v);
        }
        let pts = d.points();
        assert!(pts.len() <= 4 * 500, "{} points", pts.len());
        assert!(pts.contains(&peak), "the spike at {peak:?} was dropped");
        assert!(pts.windows(2).all(|w| w[0].0 <= w[1].0));
        // Short series are kept whole.
        let mut s = MinMax::new(0.0, 10.0, 1000);
        for k in 0..=10 {
            s.push(f64::from(k), f64::from(k * k));
        }
        assert_eq!(s.points().len(), 11);
    }

    #[test]
    fn every_keeps_at_most_max_and_the_last() {
        let mut e = Every::new(100_000, 1000);
        for k in 0..100_000 {
            e.push(k);
        }
        let pts = e.into_points();
        assert!(pts.len() <= 1001, "{}", pts.len());
        assert_eq!((pts[0], pts[pts.len() - 1]), (0, 99_999));
    }
}
