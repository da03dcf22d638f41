//! One direction of the telemetry link: latency (constant + jitter, or a
//! replayed trace), loss (independent or Gilbert–Elliott) and scripted
//! outages.

use std::path::Path;

use crate::csvin::{ColumnRange, CsvError, TIME_S, read_numeric};

/// A trace's latency: as the script's `link.latency_s`, [0, 30] s (a
/// satellite hop is under a second and a congested 3G link a few: 30 s is
/// no link, and 400 is milliseconds written as seconds).
const LATENCY_S: ColumnRange = ColumnRange {
    column: "latency_s",
    min: 0.0,
    max: 30.0,
    unit: "s",
    why: "as link.latency_s",
};
use crate::rng::Rng;
use crate::scenario::{Link as LinkSpec, LossModel};

#[derive(Debug, Clone)]
enum Latency {
    Gaussian {
        mean_s: f64,
        jitter_s: f64,
    },
    /// (send time, latency), sorted; held between rows and after the last.
    Trace(Vec<(f64, f64)>),
}

#[derive(Debug, Clone, Copy)]
enum Loss {
    None,
    Independent(f64),
    GilbertElliott {
        p_gb: f64,
        p_bg: f64,
        loss_good: f64,
        loss_bad: f64,
        bad: bool,
    },
}

/// Counters of one direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct ChannelStats {
    /// Packets sent.
    pub sent: u64,
    /// Packets lost (by the loss model or an outage).
    pub lost: u64,
}

/// One direction of the link.
#[derive(Debug, Clone)]
pub struct Channel {
    latency: Latency,
    loss: Loss,
    outages: Vec<(f64, f64)>,
    rng: Rng,
    stats: ChannelStats,
}

/// Reads a latency trace (`t_s,latency_s`).
pub fn read_latency_trace(path: &Path) -> Result<Vec<(f64, f64)>, CsvError> {
    let table = read_numeric(path, &["t_s", "latency_s"], &[])?;
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(table.rows.len());
    for (line, v) in table.rows {
        let bad = |message: String| CsvError::Format {
            file: path.to_owned(),
            line,
            message,
        };
        TIME_S.check(path, line, v[0])?;
        LATENCY_S.check(path, line, v[1])?;
        if let Some(&(prev, _)) = out.last()
            && v[0] <= prev
        {
            return Err(bad(format!(
                "column `t_s`: {} does not increase (previous row {prev})",
                v[0]
            )));
        }
        out.push((v[0], v[1]));
    }
    Ok(out)
}

impl Channel {
    /// A channel from the script's `[link]`, with its own random stream
    /// `name` (`"downlink"`, `"uplink"`). `trace` is the latency trace
    /// already read, if the script names one.
    pub fn new(spec: &LinkSpec, trace: Option<Vec<(f64, f64)>>, seed: u64, name: &str) -> Self {
        let latency = match trace {
            Some(t) => Latency::Trace(t),
            None => Latency::Gaussian {
                mean_s: spec.latency_s,
                jitter_s: spec.jitter_s,
            },
        };
        let l = &spec.loss;
        let loss = match l.model {
            LossModel::None => Loss::None,
            LossModel::Independent => Loss::Independent(l.probability.unwrap_or(0.0)),
            LossModel::GilbertElliott => Loss::GilbertElliott {
                p_gb: l.p_good_to_bad.unwrap_or(0.0),
                p_bg: l.p_bad_to_good.unwrap_or(1.0),
                loss_good: l.loss_good.unwrap_or(0.0),
                loss_bad: l.loss_bad.unwrap_or(1.0),
                bad: false,
            },
        };
        Self {
            latency,
            loss,
            outages: spec
                .outage
                .iter()
                .map(|o| (o.start_s, o.start_s + o.duration_s))
                .collect(),
            rng: Rng::stream(seed, name),
            stats: ChannelStats::default(),
        }
    }

    /// Sends a packet at `t_s`: its arrival time, or `None` if lost.
    ///
    /// The random draws per packet are fixed (state transition, loss,
    /// jitter), so changing the loss model does not shift the jitter
    /// sequence.
    pub fn send(&mut self, t_s: f64) -> Option<f64> {
        self.stats.sent += 1;
        let u_trans = self.rng.uniform();
        let u_loss = self.rng.uniform();
        let z = self.rng.normal();
        let lost_by_model = match &mut self.loss {
            Loss::None => false,
            Loss::Independent(p) => u_loss < *p,
            Loss::GilbertElliott {
                p_gb,
                p_bg,
                loss_good,
                loss_bad,
                bad,
            } => {
                // Transition first, then the loss in the new state.
                *bad = if *bad {
                    u_trans >= *p_bg
                } else {
                    u_trans < *p_gb
                };
                u_loss < if *bad { *loss_bad } else { *loss_good }
            }
        };
        let in_outage = self.outages.iter().any(|&(a, b)| t_s >= a && t_s < b);
        if lost_by_model || in_outage {
            self.stats.lost += 1;
            return None;
        }
        let latency = match &self.latency {
            Latency::Gaussian { mean_s, jitter_s } => (mean_s + jitter_s * z).max(0.0),
            Latency::Trace(rows) => {
                let i = rows.partition_point(|&(t, _)| t <= t_s);
                rows[i.saturating_sub(1)].1
            }
        };
        Some(t_s + latency)
    }

    /// Counters so far.
    pub fn stats(&self) -> ChannelStats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Loss as LossSpec, Outage};

    fn spec(loss: LossSpec) -> LinkSpec {
        LinkSpec {
            loss,
            ..LinkSpec::default()
        }
    }

    #[test]
    fn independent_loss_rate() {
        let mut c = Channel::new(
            &spec(LossSpec {
                model: LossModel::Independent,
                probability: Some(0.2),
                ..LossSpec::default()
            }),
            None,
            1,
            "x",
        );
        let n = 20_000;
        let lost = (0..n).filter(|k| c.send(f64::from(*k)).is_none()).count();
        // Binomial σ = √(n p (1−p)) ≈ 57: 5σ bound.
        assert!((lost as f64 - 4000.0).abs() < 285.0, "lost {lost}");
        assert_eq!(c.stats().lost as usize, lost);
    }

    #[test]
    fn gilbert_elliott_is_bursty_with_the_stationary_rate() {
        // π_B = 0.05/(0.05 + 0.25) = 1/6; loss in bad = 1 → 16.7 % loss,
        // mean burst 1/0.25 = 4 packets.
        let mut c = Channel::new(
            &spec(LossSpec {
                model: LossModel::GilbertElliott,
                p_good_to_bad: Some(0.05),
                p_bad_to_good: Some(0.25),
                loss_good: Some(0.0),
                loss_bad: Some(1.0),
                ..LossSpec::default()
            }),
            None,
            2,
            "x",
        );
        let n = 60_000;
        let lost: Vec<bool> = (0..n).map(|k| c.send(f64::from(k)).is_none()).collect();
        let rate = lost.iter().filter(|l| **l).count() as f64 / f64::from(n);
        let bursts = lost.windows(2).filter(|w| w[1] && !w[0]).count();
        let mean_burst = lost.iter().filter(|l| **l).count() as f64 / bursts as f64;
        assert!((rate - 1.0 / 6.0).abs() < 0.02, "loss rate {rate}");
        assert!((mean_burst - 4.0).abs() < 0.5, "mean burst {mean_burst}");
    }

    #[test]
    fn latency_jitter_and_outages() {
        let mut s = LinkSpec {
            latency_s: 0.5,
            jitter_s: 0.1,
            ..LinkSpec::default()
        };
        s.outage.push(Outage {
            start_s: 10.0,
            duration_s: 5.0,
        });
        let mut c = Channel::new(&s, None, 3, "x");
        let lat: Vec<f64> = (0..10)
            .map(|k| c.send(f64::from(k)).unwrap() - f64::from(k))
            .collect();
        assert!(lat.iter().all(|l| (*l - 0.5).abs() < 0.5));
        assert!(
            lat.iter().any(|l| (*l - 0.5).abs() > 1e-6),
            "jitter applied"
        );
        assert!(c.send(10.0).is_none() && c.send(14.9).is_none());
        assert!(c.send(15.0).is_some());
        let mut t = Channel::new(&s, Some(vec![(0.0, 1.0), (5.0, 2.5)]), 3, "x");
        assert!((t.send(4.0).unwrap() - 5.0).abs() < 1e-12);
        assert!((t.send(7.0).unwrap() - 9.5).abs() < 1e-12);
    }
}
