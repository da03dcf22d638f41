//! How a candidate is judged: the metrics read from its flights'
//! summaries, its cost, and whether it met every constraint; resolved
//! once the defaults have flown (a metric must be a number in each of
//! their summaries).

use crate::error::{Context as _, Result};
use gtt_sim::field_path::FieldPath;

use super::spec::{Bound, Tune};
use super::store::{FlightRecord, Record};

/// The cost of a candidate that broke a constraint, times (1 + its
/// relative violations): above any feasible cost (the defaults cost the
/// sum of the weights when the terms are scaled by them), and ranked
/// among the infeasible by how far they missed.
const INFEASIBLE: f64 = 1e6;
/// The cost of a candidate with a failed flight or a missing metric.
const FAILED: f64 = 1e12;

/// How an evaluation scored.
#[derive(Debug, Clone)]
pub(super) struct Score {
    pub(super) cost: f64,
    pub(super) feasible: bool,
    /// "ok", or what made it infeasible or failed.
    pub(super) status: String,
    /// Mean over the flights of each metric (NaN where one is missing).
    pub(super) means: Vec<f64>,
    /// Worst over the flights of each constraint's metric.
    pub(super) worst: Vec<f64>,
}

impl Score {
    /// Whether a flight failed or a metric is missing (not merely a
    /// constraint missed).
    pub(super) fn failed(&self) -> bool {
        self.cost >= FAILED
    }
}

/// How many of `scores` there are and the first, if there are some and
/// every one failed: a search whose every point failed has tuned nothing,
/// whatever the defaults scored.
pub(super) fn all_failed<'a>(
    scores: impl IntoIterator<Item = &'a Score>,
) -> Option<(usize, &'a Score)> {
    let mut first = None;
    let mut n = 0;
    for s in scores {
        if !s.failed() {
            return None;
        }
        first.get_or_insert(s);
        n += 1;
    }
    first.map(|f| (n, f))
}

/// A constraint with its bound on each flight (the same for all, or its
/// factor times the defaults' value of that flight).
pub(super) struct Judged {
    pub(super) metric: usize,
    pub(super) written: Bound,
    pub(super) relative: bool,
    /// The defaults' value on each flight (relative constraints).
    pub(super) defaults: Vec<f64>,
}

impl Judged {
    fn bound(&self, flight: usize) -> Bound {
        if self.relative {
            let d = self.defaults.get(flight).copied().unwrap_or(f64::NAN);
            self.written.at(self.written.value() * d)
        } else {
            self.written
        }
    }

    /// The figure judged on one flight: the value, or its ratio to the
    /// defaults'.
    fn figure(&self, flight: usize, x: f64) -> f64 {
        if self.relative {
            x / self.defaults.get(flight).copied().unwrap_or(f64::NAN)
        } else {
            x
        }
    }

    pub(super) fn describe(&self) -> String {
        self.written.describe(self.relative)
    }
}

/// The figures a candidate is judged by, resolved once the defaults flew.
pub(super) struct Judge {
    /// Every metric read from the summaries.
    pub(super) metrics: Vec<String>,
    pub(super) paths: Vec<FieldPath>,
    /// Per objective term: its metric's index, weight and scale.
    pub(super) terms: Vec<(usize, f64, f64)>,
    /// Per constraint: as written, and its bound on each flight.
    pub(super) constraints: Vec<Judged>,
    /// The fronts' metrics: tracking, wear, energy (if the plant has it).
    pub(super) tracking: usize,
    pub(super) wear: usize,
    pub(super) energy: Option<usize>,
}

impl Judge {
    fn index(&self, metric: &str) -> usize {
        self.metrics
            .iter()
            .position(|m| m == metric)
            .unwrap_or_default()
    }

    pub(super) fn read(&self, summary: &serde_json::Value) -> Vec<Option<f64>> {
        self.paths
            .iter()
            .map(|p| p.get_json(summary).and_then(serde_json::Value::as_f64))
            .collect()
    }

    /// Each constraint's worst figure over the flights.
    fn worst(&self, metrics: &[Vec<Option<f64>>]) -> Vec<f64> {
        self.constraints
            .iter()
            .map(|c| {
                let v = metrics
                    .iter()
                    .enumerate()
                    .map(|(f, m)| c.figure(f, m[c.metric].unwrap_or(f64::NAN)));
                match c.written {
                    Bound::Max(_) => v.fold(f64::NEG_INFINITY, f64::max),
                    Bound::Min(_) => v.fold(f64::INFINITY, f64::min),
                }
            })
            .collect()
    }

    pub(super) fn score(&self, record: &Record, metrics: &[Vec<Option<f64>>]) -> Score {
        let n = self.metrics.len();
        let mean = |k: usize| -> f64 {
            let v: Option<Vec<f64>> = metrics.iter().map(|m| m[k]).collect();
            v.map_or(f64::NAN, |v| v.iter().sum::<f64>() / v.len().max(1) as f64)
        };
        let means: Vec<f64> = (0..n).map(mean).collect();
        let worst = self.worst(metrics);
        let failed = |status: String| Score {
            cost: FAILED,
            feasible: false,
            status,
            means: means.clone(),
            worst: worst.clone(),
        };
        if let Some(f) = record.flights.iter().find(|f| f.error.is_some()) {
            return failed(format!(
                "failed: {}: {}",
                f.what(),
                f.error.as_deref().unwrap_or("")
            ));
        }
        let judged = self
            .terms
            .iter()
            .map(|t| t.0)
            .chain(self.constraints.iter().map(|c| c.metric));
        for k in judged {
            if let Some(f) = metrics.iter().position(|m| m[k].is_none()) {
                let fl = &record.flights[f];
                return failed(format!("{} is missing in {}", self.metrics[k], fl.what()));
            }
        }
        let cost: f64 = self.terms.iter().map(|&(k, w, s)| w * means[k] / s).sum();
        let mut violation = 0.0;
        let mut broke = Vec::new();
        for (c, &w) in self.constraints.iter().zip(&worst) {
            let v = metrics
                .iter()
                .enumerate()
                .map(|(f, m)| c.bound(f).violation(m[c.metric].unwrap_or(f64::NAN)))
                .fold(0.0, f64::max);
            if v > 0.0 {
                violation += v;
                broke.push(format!(
                    "{} = {w:.4} not {}",
                    self.metrics[c.metric],
                    c.describe()
                ));
            }
        }
        if violation > 0.0 {
            return Score {
                cost: INFEASIBLE * (1.0 + violation),
                feasible: false,
                status: format!("broke {}", broke.join("; ")),
                means,
                worst,
            };
        }
        Score {
            cost,
            feasible: true,
            status: "ok".into(),
            means,
            worst,
        }
    }
}

/// A located error about a metric of the tune file.
fn metric_error(t: &Tune, field: String, message: String) -> crate::Error {
    gtt_sim::scenario::locate_issues(&t.text, &t.file, vec![(field, message)]).into()
}

/// The numbers a summary has under the deepest part of `path` it has.
fn hint(summary: &serde_json::Value, path: &str) -> String {
    let Ok(p) = FieldPath::parse(path) else {
        return String::new();
    };
    let segs = p.to_string();
    let parts: Vec<&str> = segs.split('.').collect();
    for n in (0..parts.len()).rev() {
        let prefix = parts[..n].join(".");
        let node = if prefix.is_empty() {
            Some(summary)
        } else {
            FieldPath::parse(&prefix)
                .ok()
                .and_then(|q| q.get_json(summary))
        };
        if let Some(serde_json::Value::Object(m)) = node {
            let keys: Vec<String> = m
                .iter()
                .filter(|(_, v)| v.is_number() || v.is_object())
                .map(|(k, _)| k.clone())
                .collect();
            let at = if prefix.is_empty() {
                "at the top".to_owned()
            } else {
                format!("under `{prefix}`")
            };
            return format!("; the summary has {at}: {}", keys.join(", "));
        }
    }
    String::new()
}

/// The first of the defaults' summaries where `m` is not a number.
fn missing_in(defaults: &[serde_json::Value], m: &str) -> Option<usize> {
    let p = FieldPath::parse(m).ok()?;
    defaults
        .iter()
        .position(|s| p.get_json(s).and_then(serde_json::Value::as_f64).is_none())
}

/// `m` (the tune file's `field`) must be a number in every one of the
/// defaults' summaries.
fn require(
    t: &Tune,
    defaults: &[serde_json::Value],
    flights: &[FlightRecord],
    field: String,
    m: &str,
) -> Result<()> {
    match missing_in(defaults, m) {
        None => Ok(()),
        Some(i) => Err(metric_error(
            t,
            field,
            format!(
                "`{m}` is not a number in the summary of {}{}",
                flights[i].what(),
                hint(&defaults[i], m)
            ),
        )),
    }
}

/// The fronts' metrics: tracking, wear and energy, each as the file names
/// it (then it must be there) or the plant's default (the first of the
/// fallbacks the summaries have; energy may have none).
fn front_metrics(
    t: &Tune,
    defaults: &[serde_json::Value],
    flights: &[FlightRecord],
) -> Result<(String, String, Option<String>)> {
    let chosen =
        |field: &str, named: &Option<String>, fallbacks: &[&str]| -> Result<Option<String>> {
            match named {
                Some(m) => require(t, defaults, flights, format!("front.{field}"), m)
                    .map(|()| Some(m.clone())),
                None => Ok(fallbacks
                    .iter()
                    .find(|m| missing_in(defaults, m).is_none())
                    .map(|m| (*m).to_owned())),
            }
        };
    let tracking = chosen("tracking", &t.front.tracking, &["after_settling.y1_rms_m"])?
        .context("the summaries have no after_settling.y1_rms_m")?;
    let wear = chosen(
        "wear",
        &t.front.wear,
        &[
            "surfaces.whole_run.aileron.tv_per_min",
            "surfaces.whole_run.bank.tv_per_min",
        ],
    )?
    .context("the summaries have no surface or bank figures")?;
    let energy = chosen(
        "energy",
        &t.front.energy,
        &["surfaces.whole_run.throttle.integral"],
    )?;
    Ok((tracking, wear, energy))
}

/// Each objective term's metric, weight and scale (given, or the defaults'
/// mean, which must be positive).
fn scaled_terms(
    t: &Tune,
    j: &Judge,
    defaults: &[serde_json::Value],
) -> Result<Vec<(usize, f64, f64)>> {
    let mut terms = Vec::new();
    for (i, o) in t.objective.iter().enumerate() {
        let k = j.index(&o.metric);
        let scale = match o.scale {
            Some(s) => s,
            None => {
                let p = &j.paths[k];
                let mean = defaults
                    .iter()
                    .filter_map(|s| p.get_json(s)?.as_f64())
                    .sum::<f64>()
                    / defaults.len().max(1) as f64;
                if !(mean.is_finite() && mean > 0.0) {
                    return Err(metric_error(
                        t,
                        format!("objective[{i}]"),
                        format!(
                            "the defaults' mean of `{}` is {mean}, which cannot scale the term; give `scale = …` (a typical value)",
                            o.metric
                        ),
                    ));
                }
                mean
            }
        };
        terms.push((k, o.weight, scale));
    }
    Ok(terms)
}

/// The judge of this tune, from the defaults' summaries: each metric must
/// be a number in every one of them; the fronts' defaults follow the
/// plant (the aileron's wear, else the bank's; the throttle's energy if
/// there is a throttle).
pub(super) fn judge(
    t: &Tune,
    defaults: &[serde_json::Value],
    flights: &[FlightRecord],
) -> Result<Judge> {
    for (i, o) in t.objective.iter().enumerate() {
        require(
            t,
            defaults,
            flights,
            format!("objective[{i}].metric"),
            &o.metric,
        )?;
    }
    for (i, c) in t.constraints.iter().enumerate() {
        require(
            t,
            defaults,
            flights,
            format!("constraint[{i}].metric"),
            &c.metric,
        )?;
    }
    let (tracking, wear, energy) = front_metrics(t, defaults, flights)?;
    let mut metrics = t.metrics();
    for m in [Some(&tracking), Some(&wear), energy.as_ref()]
        .into_iter()
        .flatten()
    {
        if !metrics.contains(m) {
            metrics.push(m.clone());
        }
    }
    let paths = metrics
        .iter()
        .map(|m| FieldPath::parse(m))
        .collect::<Result<Vec<_>, _>>()?;
    let mut j = Judge {
        metrics,
        paths,
        terms: Vec::new(),
        constraints: Vec::new(),
        tracking: 0,
        wear: 0,
        energy: None,
    };
    j.tracking = j.index(&tracking);
    j.wear = j.index(&wear);
    j.energy = energy.as_deref().map(|m| j.index(m));
    j.constraints = t
        .constraints
        .iter()
        .map(|c| {
            let k = j.index(&c.metric);
            Judged {
                metric: k,
                written: c.bound,
                relative: c.relative,
                defaults: defaults
                    .iter()
                    .map(|s| {
                        j.paths[k]
                            .get_json(s)
                            .and_then(serde_json::Value::as_f64)
                            .unwrap_or(f64::NAN)
                    })
                    .collect(),
            }
        })
        .collect();
    j.terms = scaled_terms(t, &j, defaults)?;
    Ok(j)
}

/// An evaluation, its flights' metrics and its score.
#[derive(Debug, Clone)]
pub(super) struct Evaluation {
    pub(super) record: Record,
    /// Read back from an earlier run rather than flown.
    pub(super) reused: bool,
    pub(super) score: Score,
}

/// The feasible evaluation of least cost.
pub(super) fn best(evals: &[Evaluation]) -> Option<&Evaluation> {
    evals
        .iter()
        .filter(|e| e.score.feasible)
        .min_by(|a, b| a.score.cost.total_cmp(&b.score.cost))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(cost: f64) -> Score {
        Score {
            cost,
            feasible: false,
            status: format!("cost {cost}"),
            means: Vec::new(),
            worst: Vec::new(),
        }
    }

    #[test]
    fn a_search_failed_only_when_every_point_failed() {
        let failed = [score(FAILED), score(FAILED)];
        let (n, first) = all_failed(&failed).unwrap();
        assert_eq!((n, first.status.as_str()), (2, "cost 1000000000000"));
        // One flown point, even an infeasible one, is a search.
        let one = [score(FAILED), score(INFEASIBLE + 0.5), score(FAILED)];
        assert!(all_failed(&one).is_none());
        // No point searched (a budget of the defaults alone): not failed.
        assert!(all_failed(&[]).is_none());
    }
}
