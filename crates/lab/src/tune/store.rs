//! A tune's folder: each evaluation's flights, flown as `gtt fly`
//! processes into `evals/ID/`, and recorded in `evaluation.json` once
//! they have all ended, so that a later run reads them back.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::error::{Context as _, Result, bail};
use gtt_sim::records::summary::Summary;
use serde::{Deserialize, Serialize};

use super::optim::SearchStop;
use super::spec::{Flight, Tune};
use crate::pool::{Job, Pool};
use crate::signals::{self, Stops};

/// Log rate of the tune's flights, Hz: the summary does not depend on it
/// (its figures are sampled at `metrics.rate_hz` and at every plant step),
/// and a 1 Hz log keeps a few hundred flights' folders small.
const TUNE_LOG_HZ: f64 = 1.0;

/// One flight of an evaluation.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct FlightRecord {
    pub(super) script: String,
    /// The training cell's label (none without `[[cell]]`).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub(super) cell: String,
    pub(super) seed: u64,
    /// Relative to the tune's folder.
    pub(super) dir: String,
    pub(super) error: Option<String>,
}

/// `evals/ID/evaluation.json`: a finished evaluation.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct Record {
    pub(super) id: String,
    /// The parameters' values; `None` for the defaults.
    pub(super) values: Option<Vec<f64>>,
    pub(super) flights: Vec<FlightRecord>,
}

/// Where an evaluation's flights go and whether they finished.
pub(super) struct Folder<'a> {
    pub(super) tune: &'a Tune,
    pub(super) out: &'a Path,
}

impl FlightRecord {
    /// `SCRIPT seed N`, or `SCRIPT cell cNN seed N`: the flight in a
    /// message.
    pub(super) fn what(&self) -> String {
        if self.cell.is_empty() {
            format!("{} seed {}", self.script, self.seed)
        } else {
            format!("{} cell {} seed {}", self.script, self.cell, self.seed)
        }
    }
}

impl Folder<'_> {
    fn evals(&self) -> PathBuf {
        self.out.join("evals")
    }

    /// The flights of evaluation `id` at `values`, their folders made and
    /// their scripts written.
    fn jobs(&self, id: &str, values: Option<&[f64]>) -> Result<(Vec<Job>, Record)> {
        let mut jobs = Vec::new();
        let mut flights = Vec::new();
        let cases = self.tune.scripts.iter().flat_map(|s| {
            self.tune
                .cells
                .iter()
                .flat_map(move |c| s.seeds.iter().map(move |&seed| (s, c, seed)))
        });
        for (s, cell, seed) in cases {
            let flight = format!("{}{}-s{seed}", s.stem, cell.tag());
            let rel = format!("evals/{id}/{flight}");
            let dir = self.out.join(&rel);
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            let at = Flight {
                cell: Some(cell),
                values,
                seed: Some(seed),
                log_rate_hz: Some(TUNE_LOG_HZ),
            };
            let text = self.tune.script(s, at, &format!("{id}-{flight}"))?;
            let script = dir.join("script.toml");
            gtt_sim::files::write_atomic(&script, text.as_bytes())?;
            jobs.push(Job::fly(
                &script,
                dir,
                self.tune.plant.as_deref(),
                self.tune.duration_s,
                false,
            ));
            flights.push(FlightRecord {
                script: s.stem.clone(),
                cell: cell.label.clone(),
                seed,
                dir: rel,
                error: None,
            });
        }
        let record = Record {
            id: id.to_owned(),
            values: values.map(<[f64]>::to_vec),
            flights,
        };
        Ok((jobs, record))
    }

    /// A finished flight's summary, or `None` (not finished).
    pub(super) fn summary(&self, f: &FlightRecord) -> Option<serde_json::Value> {
        let s = Summary::read(&self.out.join(&f.dir).join("summary.json")).ok()?;
        s.complete.then(|| s.to_value())
    }

    /// Flies `batch` (id, values) in `pool`; returns the records
    /// of the evaluations that finished (each written to its folder), and
    /// the signal that arrived meanwhile, if one did: then the
    /// evaluations it may have cut short are not recorded.
    pub(super) fn fly(
        &self,
        batch: &[(String, Option<Vec<f64>>)],
        pool: &Pool,
        stops: &Stops,
    ) -> Result<(Vec<Record>, Option<&'static str>), SearchStop> {
        let mut all_jobs = Vec::new();
        let mut records = Vec::new();
        for (id, values) in batch {
            let (j, r) = self
                .jobs(id, values.as_deref())
                .map_err(|e| SearchStop::Failed(e.chain()))?;
            all_jobs.extend(j);
            records.push(r);
        }
        // A stop signal is passed on to every flight (each reaped): the
        // round ends at once, not when its flights would have.
        let outcomes = pool.run_stoppable(&all_jobs, stops);
        // A flight that never started says nothing of its candidate: the
        // tune stops, recording nothing of this round (a stop signal keeps
        // flights from starting: that is the signal's, below).
        if stops.signal().is_none()
            && let Some(o) = outcomes.iter().find(|o| !o.started)
        {
            return Err(SearchStop::Failed(format!(
                "a flight could not be started: {}",
                o.result.as_ref().err().map_or("", String::as_str)
            )));
        }
        let mut outcome = outcomes.into_iter();
        for r in &mut records {
            for f in &mut r.flights {
                if let Some(Err(e)) = outcome.next().map(|o| o.result) {
                    f.error = Some(first_line(&e));
                }
            }
        }
        let interrupted = stops.signal();
        let mut finished = Vec::new();
        for r in records {
            if interrupted.is_some() && r.flights.iter().any(|f| f.error.is_some()) {
                continue;
            }
            let file = self.evals().join(&r.id).join("evaluation.json");
            let json = serde_json::to_string_pretty(&r).unwrap_or_default();
            gtt_sim::files::write_atomic(&file, json.as_bytes())
                .map_err(|e| SearchStop::Failed(e.to_string()))?;
            finished.push(r);
        }
        Ok((finished, interrupted.map(signals::name)))
    }

    /// The finished evaluations an earlier run left, by their values; the
    /// folders of unfinished ones are removed. Also the next free number.
    pub(super) fn finished(&self) -> Result<(HashMap<Vec<u64>, Record>, usize)> {
        let mut found = HashMap::new();
        let mut next = 0;
        let Ok(entries) = std::fs::read_dir(self.evals()) else {
            return Ok((found, next));
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(n) = name.strip_prefix('e').and_then(|n| n.parse::<usize>().ok()) {
                next = next.max(n + 1);
            }
            let rec: Option<Record> = std::fs::read_to_string(e.path().join("evaluation.json"))
                .ok()
                .and_then(|t| serde_json::from_str(&t).ok());
            match rec {
                Some(r) if r.id == name => {
                    found.insert(key(r.values.as_deref()), r);
                }
                _ => {
                    std::fs::remove_dir_all(e.path())
                        .with_context(|| format!("removing {}", e.path().display()))?;
                }
            }
        }
        Ok((found, next))
    }
}

pub(super) fn first_line(e: &str) -> String {
    // `gtt fly exited with …: error: …`: the message, on one line.
    e.lines()
        .filter(|l| !l.trim().is_empty())
        .collect::<Vec<_>>()
        .join(" ")
        .chars()
        .take(400)
        .collect()
}

/// The cache key of an evaluation: its values' bits (none: the defaults).
pub(super) fn key(values: Option<&[f64]>) -> Vec<u64> {
    values.unwrap_or(&[]).iter().map(|x| x.to_bits()).collect()
}

/// What names the folder's flights: if it differs, what it holds was
/// flown for another tune and cannot be reused.
/// (A script's `set` and the cells are recorded only where the tune has
/// them, so that a folder of a tune without them is still its own.)
fn setup_of(t: &Tune) -> serde_json::Value {
    let mut setup = serde_json::json!({
        "scripts": t.scripts.iter().map(|s| {
            let mut j = serde_json::json!({
                "path": s.path.display().to_string(),
                "text": s.text,
                "seeds": s.seeds,
            });
            if !s.set.is_empty() {
                j["set"] = sets_json(&s.set);
            }
            j
        }).collect::<Vec<_>>(),
        "plant": t.plant,
        "duration_s": t.duration_s,
        "parameters": t.params.iter().map(|p| serde_json::json!({
            "name": p.name, "fields": p.fields,
        })).collect::<Vec<_>>(),
    });
    if t.cells.iter().any(|c| !c.sets.is_empty()) {
        setup["cells"] = t
            .cells
            .iter()
            .map(|c| (c.label.clone(), sets_json(&c.sets)))
            .collect::<serde_json::Map<_, _>>()
            .into();
    }
    setup
}

/// Fields and their values, as a JSON list of `[field, value]` (in order).
fn sets_json(sets: &[(String, crate::script::PValue)]) -> serde_json::Value {
    sets.iter()
        .map(|(f, v)| serde_json::json!([f, v]))
        .collect::<Vec<_>>()
        .into()
}

/// Checks (or records) that `out` holds this tune's flights.
pub(super) fn claim(out: &Path, t: &Tune, force: bool) -> Result<()> {
    let file = out.join("tune-setup.json");
    let setup = setup_of(t);
    if force {
        for p in [out.join("evals"), out.join("compare"), out.join("chosen")] {
            if p.exists() {
                std::fs::remove_dir_all(&p).with_context(|| format!("removing {}", p.display()))?;
            }
        }
    } else if let Ok(text) = std::fs::read_to_string(&file) {
        let old: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("reading {}", file.display()))?;
        if old != setup {
            let what: Vec<&str> = ["scripts", "cells", "plant", "duration_s", "parameters"]
                .into_iter()
                .filter(|k| old.get(k) != setup.get(k))
                .collect();
            bail!(
                "{} holds the flights of another tune (its {} differ); pass --force to start over or choose another --out",
                out.display(),
                what.join(", ")
            );
        }
    }
    gtt_sim::files::write_atomic(
        &file,
        serde_json::to_string_pretty(&setup)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    gtt_sim::files::write_atomic(&out.join("tune-as-run.toml"), t.text.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_message_is_one_line_and_a_key_is_the_values_bits() {
        assert_eq!(
            first_line("gtt fly exited with 1:\n\nerror: x\n  at y"),
            "gtt fly exited with 1: error: x   at y"
        );
        assert_eq!(first_line(&"x".repeat(500)).len(), 400);
        assert_eq!(key(None), Vec::<u64>::new());
        assert_eq!(
            key(Some(&[1.0, -0.0])),
            [1.0f64.to_bits(), (-0.0f64).to_bits()]
        );
        assert_ne!(key(Some(&[0.0])), key(Some(&[-0.0])));
    }
}
