//! What a finished tune leaves: the table of every evaluation, the
//! fronts, best.json, the chosen scripts, the comparison flights, and the
//! table on stdout.

use std::io::Write;
use std::path::Path;

use crate::error::{Context as _, Result};

use super::front::{metric_words, nondominated};
use super::judge::{Evaluation, Judge, all_failed, best};
use super::optim::Ended;
use super::spec::{Flight, Tune};
use super::store::first_line;
use crate::pool::{Job, Pool};

/// How a tune ended (an error aside).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The search finished and its outputs are written.
    Done,
    /// No candidate met the constraints, the scripts as they are do not
    /// fly, a comparison flight failed, or the search failed (said on
    /// stderr).
    Failed,
    /// Stopped by a signal (the one given, if known); what finished is
    /// kept and a run of the same tune goes on from it.
    Interrupted(Option<i32>),
}

/// A search's evaluations and how they were judged: what the outputs are
/// made of.
pub(super) struct Results<'a> {
    pub(super) tune: &'a Tune,
    pub(super) judge: &'a Judge,
    /// Every evaluation, the defaults first.
    pub(super) evals: &'a [Evaluation],
    /// Evaluations the solver asked for (repeats included).
    pub(super) asked: usize,
}

impl Results<'_> {
    /// Of the feasible evaluations that track as well as the defaults or
    /// better, the one least in metric `k`.
    fn least_at_defaults_tracking(&self, k: usize) -> Option<&Evaluation> {
        let x = self.judge.tracking;
        let bar = self.evals.first()?.score.means[x];
        self.evals
            .iter()
            .filter(|e| e.score.feasible && e.score.means[x] <= bar)
            .min_by(|a, b| a.score.means[k].total_cmp(&b.score.means[k]))
    }
}

fn cell(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// An evaluation's parameter values as table cells (the defaults': the
/// first script's, blank where it leaves one to the code's default).
fn value_cells(t: &Tune, e: &Evaluation) -> Vec<String> {
    match &e.record.values {
        Some(v) => v.iter().map(|x| cell(*x)).collect(),
        None => t
            .params
            .iter()
            .map(|p| t.first_script_value(p).map(cell).unwrap_or_default())
            .collect(),
    }
}

/// `evaluations.csv`: every evaluation of this run, in the order asked.
pub(super) fn write_evaluations(res: &Results<'_>, out: &Path) -> Result<()> {
    let t = res.tune;
    let j = &res.judge;
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["evaluation".into(), "read_back".into()];
    header.extend(t.params.iter().map(|p| p.name.clone()));
    header.extend(["cost".into(), "feasible".into(), "status".into()]);
    header.extend(j.metrics.iter().map(|m| format!("mean {m}")));
    header.extend(
        j.constraints
            .iter()
            .map(|c| format!("worst {} ({})", j.metrics[c.metric], c.describe())),
    );
    w.write_record(&header)?;
    for e in res.evals {
        let mut row = vec![e.record.id.clone(), e.reused.to_string()];
        row.extend(value_cells(t, e));
        row.extend([
            cell(e.score.cost),
            e.score.feasible.to_string(),
            e.score.status.clone(),
        ]);
        row.extend(e.score.means.iter().map(|x| cell(*x)));
        row.extend(e.score.worst.iter().map(|x| cell(*x)));
        w.write_record(&row)?;
    }
    let bytes = w.into_inner().map_err(crate::Error::msg)?;
    gtt_sim::files::write_atomic(&out.join("evaluations.csv"), &bytes)?;
    Ok(())
}

/// One trade-off: its CSV and its panel.
fn front_of(
    res: &Results<'_>,
    out: &Path,
    name: &str,
    y: usize,
    chosen: &Evaluation,
) -> Result<gtt_analysis::plots::FrontPanel> {
    let j = &res.judge;
    let x = j.tracking;
    let feasible: Vec<&Evaluation> = res.evals.iter().filter(|e| e.score.feasible).collect();
    let pts: Vec<(f64, f64)> = feasible
        .iter()
        .map(|e| (e.score.means[x], e.score.means[y]))
        .collect();
    let idx = nondominated(&pts);
    let t = res.tune;
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["evaluation".into()];
    header.extend(t.params.iter().map(|p| p.name.clone()));
    header.extend([j.metrics[x].clone(), j.metrics[y].clone(), "cost".into()]);
    w.write_record(&header)?;
    for &i in &idx {
        let e = feasible[i];
        let mut row = vec![e.record.id.clone()];
        row.extend(value_cells(t, e));
        row.extend([cell(pts[i].0), cell(pts[i].1), cell(e.score.cost)]);
        w.write_record(&row)?;
    }
    let bytes = w.into_inner().map_err(crate::Error::msg)?;
    gtt_sim::files::write_atomic(&out.join(format!("front_{name}.csv")), &bytes)?;
    let at = |e: &Evaluation| (e.score.means[x], e.score.means[y]);
    Ok(gtt_analysis::plots::FrontPanel {
        x_label: format!("mean {}", metric_words(&j.metrics[x])),
        y_label: format!("mean {}", metric_words(&j.metrics[y])),
        feasible: pts.clone(),
        infeasible: res
            .evals
            .iter()
            .filter(|e| !e.score.feasible)
            .map(at)
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect(),
        front: idx.iter().map(|&i| pts[i]).collect(),
        marks: vec![
            ("defaults".into(), at(&res.evals[0])),
            (format!("chosen ({})", chosen.record.id), at(chosen)),
        ],
    })
}

/// The outputs of a finished search: best.json, the fronts, the chosen
/// scripts, the comparison; and the table to `w`.
pub(super) fn finish(
    res: &Results<'_>,
    out: &Path,
    how: &Ended,
    pool: &Pool,
    w: &mut dyn Write,
) -> Result<Status> {
    let j = &res.judge;
    let Some(chosen) = best(res.evals) else {
        let _ = writeln!(
            w,
            "gtt tune: none of {} evaluations met every constraint (evaluations.csv says why each failed)",
            res.evals.len()
        );
        return Ok(Status::Failed);
    };
    // The defaults alone flew: whatever is chosen, nothing was searched.
    if let Some((n, first)) = all_failed(res.evals.iter().skip(1).map(|e| &e.score)) {
        let _ = writeln!(
            w,
            "gtt tune: every one of the {n} evaluations the search made failed, so nothing was tuned (the first: {}; evaluations.csv says why each failed)",
            first.status
        );
        return Ok(Status::Failed);
    }
    let mut panels = vec![front_of(res, out, "wear", j.wear, chosen)?];
    if let Some(e) = j.energy {
        panels.push(front_of(res, out, "energy", e, chosen)?);
    }
    gtt_analysis::plots::write_fronts(
        &out.join("front"),
        &format!(
            "gtt tune: {} evaluations, the front of each trade-off",
            res.evals.len()
        ),
        panels,
    )?;
    let best = best_json(res, how, chosen);
    gtt_sim::files::write_atomic(
        &out.join("best.json"),
        serde_json::to_string_pretty(&best)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    write_chosen(res, out, chosen)?;
    print_table(res, chosen, how, w);
    if chosen.record.values.is_none() {
        let _ = writeln!(
            w,
            "the defaults are the best evaluated: nothing to compare (see front.png)"
        );
        return Ok(Status::Done);
    }
    compare(res, out, chosen, pool, w)
}

/// The parameters' names.
fn names(t: &Tune) -> Vec<String> {
    t.params.iter().map(|p| p.name.clone()).collect()
}

/// best.json: the chosen evaluation, the defaults, and the least wear and
/// energy at the defaults' tracking.
fn best_json(res: &Results<'_>, how: &Ended, chosen: &Evaluation) -> serde_json::Value {
    let t = res.tune;
    let j = &res.judge;
    let defaults = &res.evals[0];
    let names = names(t);
    let as_map = |v: Option<&[f64]>| -> serde_json::Value {
        match v {
            Some(v) => serde_json::json!(
                names
                    .iter()
                    .zip(v)
                    .map(|(n, x)| (n.clone(), serde_json::json!(x)))
                    .collect::<serde_json::Map<_, _>>()
            ),
            None => serde_json::Value::Null,
        }
    };
    let metric_map = |e: &Evaluation| -> serde_json::Value {
        j.metrics
            .iter()
            .zip(&e.score.means)
            .map(|(m, x)| (m.clone(), serde_json::json!(x)))
            .collect::<serde_json::Map<_, _>>()
            .into()
    };
    serde_json::json!({
        "tune": t.file.display().to_string(),
        "solver": t.solver,
        "budget": t.budget,
        "evaluations": res.evals.len(),
        "ended": match how { Ended::BudgetSpent => "budget spent", Ended::Converged => "converged" },
        "chosen": {
            "evaluation": chosen.record.id,
            "values": as_map(chosen.record.values.as_deref()),
            "cost": chosen.score.cost,
            "means": metric_map(chosen),
        },
        "defaults": {
            "cost": defaults.score.cost,
            "means": metric_map(defaults),
        },
        "at_defaults_tracking": at_defaults_tracking(res)
            .into_iter()
            .map(|(what, e)| (what.to_owned(), serde_json::json!({
                "evaluation": e.record.id,
                "values": as_map(e.record.values.as_deref()),
                "means": metric_map(e),
            })))
            .collect::<serde_json::Map<_, _>>(),
    })
}

/// chosen/SCRIPT.toml: each script with the chosen values, ready to fly
/// anywhere.
fn write_chosen(res: &Results<'_>, out: &Path, chosen: &Evaluation) -> Result<()> {
    let t = res.tune;
    let names = names(t);
    let values: Option<&[f64]> = chosen.record.values.as_deref();
    let chosen_dir = out.join("chosen");
    std::fs::create_dir_all(&chosen_dir)?;
    for s in &t.scripts {
        let at = Flight {
            values,
            ..Flight::default()
        };
        let text = t.script(s, at, &format!("{}_tuned", s.stem))?;
        let head = format!(
            "# {} with the values `gtt tune {}` chose ({}): {}\n",
            s.path.display(),
            t.file.display(),
            chosen.record.id,
            describe(&names, values)
        );
        gtt_sim::files::write_atomic(
            &chosen_dir.join(format!("{}.toml", s.stem)),
            format!("{head}{text}").as_bytes(),
        )?;
    }
    Ok(())
}

/// The least wear and the least energy among the evaluations that track
/// as well as the defaults or better.
fn at_defaults_tracking<'a>(res: &'a Results<'_>) -> Vec<(&'static str, &'a Evaluation)> {
    let j = &res.judge;
    [("least_wear", Some(j.wear)), ("least_energy", j.energy)]
        .into_iter()
        .filter_map(|(what, k)| Some((what, res.least_at_defaults_tracking(k?)?)))
        .collect()
}

fn describe(names: &[String], values: Option<&[f64]>) -> String {
    match values {
        Some(v) => names
            .iter()
            .zip(v)
            .map(|(n, x)| format!("{n} = {x}"))
            .collect::<Vec<_>>()
            .join(", "),
        None => "the scripts' own values".into(),
    }
}

fn print_table(res: &Results<'_>, chosen: &Evaluation, how: &Ended, w: &mut dyn Write) {
    let t = res.tune;
    let defaults = &res.evals[0];
    let names = names(t);
    let reused = res.evals.iter().filter(|e| e.reused).count();
    let _ = writeln!(
        w,
        "gtt tune: {} evaluations asked, {} distinct and the defaults ({reused} read back), of {} flights each, by {}; {}",
        res.asked,
        res.evals.len() - 1,
        t.flights_per_evaluation(),
        t.solver.name(),
        match how {
            Ended::BudgetSpent => "budget spent",
            Ended::Converged => "the simplex converged",
        }
    );
    let _ = writeln!(
        w,
        "chosen {}: {}; cost {:.4} (defaults {:.4})",
        chosen.record.id,
        describe(&names, chosen.record.values.as_deref()),
        chosen.score.cost,
        defaults.score.cost
    );
    let width = res
        .judge
        .metrics
        .iter()
        .map(|m| m.len())
        .max()
        .unwrap_or(10)
        + 8;
    let _ = writeln!(
        w,
        "{:<width$} {:>12} {:>12} {:>9}",
        "mean over flights", "defaults", "chosen", "change"
    );
    for (k, m) in res.judge.metrics.iter().enumerate() {
        let (d, c) = (defaults.score.means[k], chosen.score.means[k]);
        let change = if d.abs() > 0.0 {
            format!("{:+.1} %", 100.0 * (c - d) / d.abs())
        } else {
            String::new()
        };
        let _ = writeln!(w, "{m:<width$} {d:>12.4} {c:>12.4} {change:>9}");
    }
    let j = &res.judge;
    let pct = |k: usize, e: &Evaluation| -> String {
        let d = defaults.score.means[k];
        format!(
            "{} {:.4} ({:+.1} %)",
            j.metrics[k],
            e.score.means[k],
            100.0 * (e.score.means[k] - d) / d.abs().max(1e-300)
        )
    };
    let _ = writeln!(
        w,
        "at the defaults' tracking or better ({} <= {:.4}):",
        j.metrics[j.tracking], defaults.score.means[j.tracking]
    );
    for (what, e) in at_defaults_tracking(res) {
        let k = if what == "least_wear" {
            j.wear
        } else {
            j.energy.unwrap_or(j.wear)
        };
        let _ = writeln!(
            w,
            "  {} {} ({}): {}; {}",
            what.replace('_', " "),
            e.record.id,
            describe(&names, e.record.values.as_deref()),
            pct(k, e),
            pct(j.tracking, e)
        );
    }
}

/// The first script, first cell, first seed, flown with the defaults and
/// the chosen values at its own log rate with figures, and `gtt compare`
/// of the two.
fn compare(
    res: &Results<'_>,
    out: &Path,
    chosen: &Evaluation,
    pool: &Pool,
    w: &mut dyn Write,
) -> Result<Status> {
    let t = res.tune;
    let Some(s) = t.scripts.first() else {
        return Ok(Status::Done);
    };
    let seed = s.seeds.first().copied();
    let dir = out.join("compare");
    let mut flights = Vec::new();
    for (name, values) in [
        ("defaults", None),
        ("chosen", chosen.record.values.as_deref()),
    ] {
        let run = dir.join(name);
        std::fs::create_dir_all(&run).with_context(|| format!("creating {}", run.display()))?;
        let script = run.join("script.toml");
        let at = Flight {
            cell: t.cells.first(),
            values,
            seed,
            log_rate_hz: None,
        };
        let text = t.script(s, at, &format!("{}_{name}", s.stem))?;
        gtt_sim::files::write_atomic(&script, text.as_bytes())?;
        flights.push(Job::fly(
            &script,
            run,
            t.plant.as_deref(),
            t.duration_s,
            true,
        ));
    }
    for (f, o) in flights.iter().zip(pool.run(&flights)) {
        if let Err(e) = o.result {
            eprintln!(
                "error: the comparison flight {} failed: {}",
                f.out.display(),
                first_line(&e)
            );
            return Ok(Status::Failed);
        }
    }
    let _ = writeln!(
        w,
        "\n{} with the defaults and with the chosen values:",
        s.stem
    );
    crate::compare::compare_runs(
        &crate::compare::Options {
            runs: flights.iter().map(|f| f.out.clone()).collect(),
            align: gtt_analysis::compare::Align::Time,
            out: Some(dir),
            golden: None,
            tolerance: None,
        },
        w,
    )?;
    Ok(Status::Done)
}
