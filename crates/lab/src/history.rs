//! The history of a fidelity suite across nights (`gtt fidelity --history
//! FILE.sqlite`): every run's checks and key metrics appended to a SQLite
//! database, and each metric's trend judged against its own trailing
//! median, so that a regression creeping in by a few percent a night is
//! seen long before it breaks a bound.
//!
//! Drift: a night's value is outside its band when it leaves the trailing
//! median of the previous `nights` runs by more than the larger of three
//! scaled median absolute deviations (1.4826 MAD: a standard deviation for
//! normal noise, robust to an outlier night) and 1 % of the median (the
//! suite's flights are deterministic, so their deviation is often zero;
//! 50 % for the wall time, which moves with the machine's load: see
//! [`floor`]).
//! A metric drifts when the last two nights are both outside their bands,
//! on the same side: one odd night is noise, two in a row are a trend.

use std::path::Path;

use crate::error::{Context, Result};
use gtt_sim::field_path::FieldPath;
use gtt_sim::records::summary::Summary;
use rusqlite::{Connection, params};

/// The metrics kept per case, by summary path.
pub const METRICS: [&str; 9] = [
    "convergence.time_s",
    "after_convergence.y1_rms_m",
    "after_convergence.y1_max_m",
    "after_convergence.psi_tilde_rms_rad",
    "surfaces.whole_run.aileron.rate_rms",
    "surfaces.whole_run.aileron.tv_per_min",
    "surfaces.whole_run.elevator.rate_rms",
    "surfaces.whole_run.throttle.integral",
    "wall_s",
];

/// The smallest half-width of a metric's band, as a fraction of its
/// median: 1 % for the flights' figures (deterministic: their deviation is
/// often zero), 50 % for the wall time, which moves with whatever else the
/// machine runs (only a doubling is news there).
pub fn floor(metric: &str) -> f64 {
    if metric == "wall_s" { 0.5 } else { 0.01 }
}

/// Previous nights a band is drawn from, by default.
pub const DEFAULT_NIGHTS: usize = 14;

/// The fewest previous nights a band needs.
const MIN_HISTORY: usize = 3;

/// One check of a run, as stored.
pub struct CheckRow<'a> {
    /// The case.
    pub case: &'a str,
    /// The check's name.
    pub name: &'a str,
    /// `physical`, `regression`, `golden`, `flight`, `agreement`.
    pub kind: &'a str,
    /// Whether it passed.
    pub passed: bool,
}

/// A case's metrics, from its summary and its flight's wall time.
pub fn case_metrics(summary: &Summary, wall_s: f64) -> Vec<(&'static str, f64)> {
    let v = summary.to_value();
    METRICS
        .iter()
        .filter_map(|m| {
            if *m == "wall_s" {
                return Some((*m, wall_s));
            }
            let x = FieldPath::parse(m)
                .ok()?
                .get_json(&v)
                .and_then(serde_json::Value::as_f64)?;
            x.is_finite().then_some((*m, x))
        })
        .collect()
}

/// The database.
pub struct History {
    conn: Connection,
}

impl History {
    /// Opens (creating if needed) the history at `path`.
    pub fn open(path: &Path) -> Result<Self> {
        let conn = Connection::open(path)
            .with_context(|| format!("opening the history {}", path.display()))?;
        conn.execute_batch(
            "CREATE TABLE IF NOT EXISTS runs (
                 id INTEGER PRIMARY KEY,
                 started TEXT NOT NULL,
                 suite TEXT NOT NULL,
                 gtt_version TEXT NOT NULL);
             CREATE TABLE IF NOT EXISTS checks (
                 run_id INTEGER NOT NULL REFERENCES runs(id),
                 case_name TEXT NOT NULL,
                 check_name TEXT NOT NULL,
                 kind TEXT NOT NULL,
                 passed INTEGER NOT NULL);
             CREATE TABLE IF NOT EXISTS metrics (
                 run_id INTEGER NOT NULL REFERENCES runs(id),
                 case_name TEXT NOT NULL,
                 metric TEXT NOT NULL,
                 value REAL NOT NULL);
             CREATE INDEX IF NOT EXISTS metrics_by_key ON metrics (case_name, metric, run_id);",
        )
        .with_context(|| format!("{}: not a gtt history database", path.display()))?;
        Ok(Self { conn })
    }

    /// Appends a run, in one transaction; returns its id.
    pub fn append(
        &mut self,
        started: &str,
        suite: &str,
        checks: &[CheckRow<'_>],
        metrics: &[(String, Vec<(&'static str, f64)>)],
    ) -> Result<i64> {
        let tx = self.conn.transaction()?;
        tx.execute(
            "INSERT INTO runs (started, suite, gtt_version) VALUES (?1, ?2, ?3)",
            params![started, suite, env!("CARGO_PKG_VERSION")],
        )?;
        let id = tx.last_insert_rowid();
        for c in checks {
            tx.execute(
                "INSERT INTO checks VALUES (?1, ?2, ?3, ?4, ?5)",
                params![id, c.case, c.name, c.kind, i64::from(c.passed)],
            )?;
        }
        for (case, ms) in metrics {
            for (m, v) in ms {
                tx.execute(
                    "INSERT INTO metrics VALUES (?1, ?2, ?3, ?4)",
                    params![id, case, m, v],
                )?;
            }
        }
        tx.commit()?;
        Ok(id)
    }

    /// The last `n` values of `metric` of `case`, oldest first, with their
    /// run ids.
    pub fn series(&self, case: &str, metric: &str, n: usize) -> Result<Vec<(i64, f64)>> {
        let mut st = self.conn.prepare(
            "SELECT run_id, value FROM metrics WHERE case_name = ?1 AND metric = ?2
             ORDER BY run_id DESC LIMIT ?3",
        )?;
        let mut out: Vec<(i64, f64)> = st
            .query_map(params![case, metric, n as i64], |r| {
                Ok((r.get(0)?, r.get(1)?))
            })?
            .collect::<Result<_, _>>()?;
        out.reverse();
        Ok(out)
    }
}

/// A band: (trailing median, low, high).
pub type Band = (f64, f64, f64);

/// One night of a metric's trend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Night {
    /// The run's id.
    pub run: i64,
    /// The metric's value.
    pub value: f64,
    /// Its band from the nights before it, if there were enough.
    pub band: Option<Band>,
}

impl Night {
    /// +1 above its band, −1 below, 0 inside or without one.
    fn side(&self) -> i8 {
        self.band.map_or(0, |(_, lo, hi)| {
            if self.value > hi {
                1
            } else if self.value < lo {
                -1
            } else {
                0
            }
        })
    }
}

/// The band of a value from the values before it: (median, low, high),
/// at least `floor` × |median| either side.
pub fn band(previous: &[f64], floor: f64) -> Option<Band> {
    if previous.len() < MIN_HISTORY {
        return None;
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        }
    };
    let m = median(&mut previous.to_vec());
    let mad = median(&mut previous.iter().map(|x| (x - m).abs()).collect());
    let half = (3.0 * 1.4826 * mad).max(floor * m.abs()).max(1e-9);
    Some((m, m - half, m + half))
}

/// A metric's trend: each night with its band (from the `nights` before
/// it), and whether it drifts.
#[derive(Debug, Clone, PartialEq)]
pub struct Trend {
    /// The nights, oldest first.
    pub nights: Vec<Night>,
    /// The last two nights are outside their bands on the same side.
    pub drifting: bool,
}

/// The trend of `values` ((run id, value), oldest first) with bands from
/// `nights` previous values, at least `floor` of the median wide.
pub fn trend(values: &[(i64, f64)], nights: usize, floor: f64) -> Trend {
    let out: Vec<Night> = values
        .iter()
        .enumerate()
        .map(|(i, &(run, value))| {
            let from = i.saturating_sub(nights);
            let prev: Vec<f64> = values[from..i].iter().map(|x| x.1).collect();
            Night {
                run,
                value,
                band: band(&prev, floor),
            }
        })
        .collect();
    let n = out.len();
    let drifting = n >= 2 && out[n - 1].side() != 0 && out[n - 1].side() == out[n - 2].side();
    Trend {
        nights: out,
        drifting,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(v: &[f64]) -> Vec<(i64, f64)> {
        v.iter().enumerate().map(|(i, x)| (i as i64, *x)).collect()
    }

    /// A deterministic metric is steady; one that creeps by 2 % a night is
    /// flagged on its second night of creep, while a 25 % regression bound
    /// would let it through for eleven nights more.
    #[test]
    fn a_two_percent_creep_is_flagged_on_its_second_night() {
        let mut v = vec![10.0; 10];
        assert!(!trend(&ids(&v), 14, 0.01).drifting);
        let mut flagged = None;
        for night in 1..=15 {
            v.push(10.0 * 1.02f64.powi(night));
            if flagged.is_none() && trend(&ids(&v), 14, 0.01).drifting {
                flagged = Some(night);
            }
        }
        assert_eq!(flagged, Some(2));
        let bound_fails = (1..).find(|k| 10.0 * 1.02f64.powi(*k) > 12.5).unwrap();
        assert_eq!(bound_fails, 12);
    }

    /// Noise is not drift: ±3 % scatter around a level, and one outlier
    /// night, are not flagged.
    #[test]
    fn noise_and_one_odd_night_are_not_drift() {
        let noisy: Vec<f64> = (0..20)
            .map(|k| 2.0 * (1.0 + 0.03 * (f64::from(k) * 2.39996).sin()))
            .collect();
        for n in 5..=noisy.len() {
            assert!(!trend(&ids(&noisy[..n]), 14, 0.01).drifting, "{n} nights");
        }
        let mut odd = vec![5.0; 8];
        odd.push(7.0);
        assert!(!trend(&ids(&odd), 14, 0.01).drifting);
        odd.push(5.0);
        assert!(!trend(&ids(&odd), 14, 0.01).drifting);
        // Too little history: no band, no verdict.
        assert_eq!(band(&[1.0, 2.0], 0.01), None);
        // The wall time's wide floor: 30 % faster twice is not news.
        let wall = [1.0, 1.0, 1.1, 0.9, 0.7, 0.7];
        assert!(!trend(&ids(&wall), 14, floor("wall_s")).drifting);
    }
}
