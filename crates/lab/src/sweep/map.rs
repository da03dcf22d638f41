//! The map of which law wins where, drawn by `gtt sweep merge` when a
//! sweep varies `guidance.law`, the seed and at least two numeric fields:
//! the first two numeric fields in the sweep file's order (the seed aside)
//! are the map's axes, a cell each pair of their values; every other
//! numeric field (the seed, a wind direction) is a replicate, and a cell's
//! figures are over its replicates, paired: law A's run and law B's run of
//! one replicate saw the same noise and the same wind. A non-numeric field
//! other than the law (the seed's law's options, `guidance.turn`) is part
//! of the law's label, so one law with two sets of options is two columns.
//!
//! Per law and metric a heat map of the mean over replicates
//! (`law_map_METRIC.png`, a panel per law on one colour scale); and the
//! best law per cell by one metric (`law_map_best.png`, `.csv`, `.md`) with
//! the paired difference to the runner-up and its 95 % bootstrap interval
//! ([`gtt_analysis::stats::paired_bootstrap`]), "tie" where it holds zero
//! or differs from it only by rounding
//! ([`gtt_analysis::stats::Interval::ties`]).
//! A law that could not fly a replicate of a cell (the run failed, or its
//! summary has no value) is marked there, never dropped: its heat-map cell
//! says how many of its runs failed, and the best-law table names it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use gtt_analysis::plots::{Fill, GridCell, GridFigure, GridPanel, Scale, short, write_grid};
use gtt_analysis::stats::{Interval, paired_bootstrap};
use gtt_sim::field_path::FieldPath;

use super::merge::MergedRun;
use crate::error::{Error, Result};
use crate::script::PValue;

/// The field that names the law.
pub const LAW: &str = "guidance.law";

/// The metrics mapped: summary path, label, file stem. The aileron's is
/// drawn only when a run has one (a 6-DOF plant).
const MAP_METRICS: [(&str, &str, &str); 5] = [
    (
        "after_settling.y1_rms_m",
        "y1 RMS after settling (m)",
        "y1_rms",
    ),
    (
        "after_settling.y1_p95_m",
        "y1 p95 after settling (m)",
        "y1_p95",
    ),
    (
        "after_settling.psi_tilde_rms_rad",
        "psi~ RMS after settling (rad)",
        "psi_rms",
    ),
    (
        "after_settling.bank_saturation_fraction",
        "bank at its limit after settling (fraction)",
        "bank_sat",
    ),
    (
        "surfaces.whole_run.aileron.tv_per_min",
        "aileron total variation (deg/min, whole run)",
        "aileron_tv",
    ),
];

/// Resamples of each bootstrap, and its generator's seed (fixed: the
/// same table from the same runs on every machine).
const RESAMPLES: usize = 2000;
const BOOT_SEED: u64 = 1;

/// How `gtt sweep merge` draws the map.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapOptions {
    /// The summary path the best-law map ranks by (lower is better).
    pub best_by: String,
    /// The law set against the best of the others in each cell: every
    /// law whose label starts with it (its forms with options too).
    pub versus: String,
}

impl Default for MapOptions {
    fn default() -> Self {
        Self {
            best_by: "after_settling.y1_p95_m".into(),
            versus: "moving-path".into(),
        }
    }
}

/// The map's layout: its axes' fields and values, the replicate fields,
/// the laws.
struct Design {
    x: String,
    y: String,
    xs: Vec<f64>,
    ys: Vec<f64>,
    reps: Vec<String>,
    /// The non-numeric fields besides the law: part of a law's label.
    options: Vec<String>,
    laws: Vec<String>,
    /// The airspeed, if every run flies the same: speed axes are then
    /// also fractions of it.
    airspeed: Option<f64>,
}

/// One law's runs of one cell: replicate key → the metric (None: the run
/// could not fly or has no value).
type Runs = BTreeMap<String, Option<f64>>;

/// Whether every row has a number at `p`.
fn numeric(rows: &[MergedRun], p: &str) -> bool {
    rows.iter()
        .all(|r| r.1.get(p).and_then(PValue::as_f64).is_some())
}

/// Distinct numbers of field `p`, ascending.
fn values(rows: &[MergedRun], p: &str) -> Vec<f64> {
    let mut v: Vec<f64> = rows
        .iter()
        .filter_map(|r| r.1.get(p).and_then(PValue::as_f64))
        .collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// The map's design, if the sweep has one: a law field, a seed, and two
/// numeric fields besides (taken in `order`, the sweep file's).
fn design(rows: &[MergedRun], order: &[String]) -> Option<Design> {
    let has = |p: &str| rows.iter().any(|r| r.1.contains_key(p));
    if !has(LAW) || !numeric(rows, "seed") {
        return None;
    }
    let nums: Vec<&String> = order
        .iter()
        .filter(|p| p.as_str() != "seed" && numeric(rows, p))
        .collect();
    let [x, y, ..] = nums.as_slice() else {
        return None;
    };
    let reps: Vec<String> = order
        .iter()
        .filter(|p| p != x && p != y && numeric(rows, p))
        .cloned()
        .collect();
    let options: Vec<String> = order
        .iter()
        .filter(|p| p.as_str() != LAW && !numeric(rows, p))
        .cloned()
        .collect();
    let mut d = Design {
        x: (*x).clone(),
        y: (*y).clone(),
        xs: values(rows, x),
        ys: values(rows, y),
        reps,
        options,
        laws: Vec::new(),
        airspeed: None,
    };
    let laws: BTreeSet<String> = rows.iter().map(|r| d.law(r)).collect();
    d.laws = laws.into_iter().collect();
    Some(d)
}

impl Design {
    /// A run's law: `guidance.law`, its options after a `+` each.
    fn law(&self, r: &MergedRun) -> String {
        let name = r.1.get(LAW).map_or("(the base's law)".into(), PValue::cell);
        self.options
            .iter()
            .filter_map(|o| r.1.get(o))
            .fold(name, |acc, v| format!("{acc}+{}", v.cell()))
    }

    /// A run's replicate: its values of the replicate fields.
    fn replicate(&self, r: &MergedRun) -> String {
        self.reps
            .iter()
            .map(|p| format!("{p}={}", r.1.get(p).map(PValue::cell).unwrap_or_default()))
            .collect::<Vec<_>>()
            .join(",")
    }

    /// Every run's metric at `path`, by cell `[y][x]` and law.
    fn runs(&self, rows: &[MergedRun], path: &FieldPath) -> Vec<Vec<Vec<Runs>>> {
        let mut cells =
            vec![vec![vec![Runs::new(); self.laws.len()]; self.xs.len()]; self.ys.len()];
        for r in rows {
            let at = |p: &str, vs: &[f64]| {
                let v = r.1.get(p).and_then(PValue::as_f64)?;
                vs.iter().position(|w| w.total_cmp(&v).is_eq())
            };
            let (Some(xi), Some(yi)) = (at(&self.x, &self.xs), at(&self.y, &self.ys)) else {
                continue;
            };
            let law = self.law(r);
            let li = self.laws.iter().position(|l| *l == law).unwrap_or(0);
            let flew = matches!(r.2, Some((_, true)));
            let v =
                r.2.as_ref()
                    .filter(|_| flew)
                    .and_then(|(s, _)| path.get_json(s)?.as_f64())
                    .filter(|v| v.is_finite());
            cells[yi][xi][li].insert(self.replicate(r), v);
        }
        cells
    }
}

/// A law's flown values in the cell whose replicates are `keys`, in key
/// order; `Err(failed)` with how many it could not fly.
fn flown(runs: &Runs, keys: &BTreeSet<String>) -> std::result::Result<Vec<f64>, usize> {
    let vals: Vec<Option<f64>> = keys
        .iter()
        .map(|k| runs.get(k).copied().flatten())
        .collect();
    let failed = vals.iter().filter(|v| v.is_none()).count();
    if failed > 0 {
        Err(failed)
    } else {
        Ok(vals.into_iter().flatten().collect())
    }
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// The best law of one cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Best {
    /// The cell's x and y values.
    pub x: f64,
    /// Its y value.
    pub y: f64,
    /// Replicates in the cell.
    pub n: usize,
    /// The best law and its mean, if any law flew the cell.
    pub best: Option<(String, f64)>,
    /// The runner-up and its mean.
    pub runner_up: Option<(String, f64)>,
    /// The runner-up minus the best, over replicates: its mean and 95 %
    /// interval.
    pub difference: Option<Interval>,
    /// `best`, `tie`, `only law flown` or `no law flew`.
    pub verdict: &'static str,
    /// The laws that could not fly some replicate, with how many.
    pub unflown: Vec<(String, usize)>,
}

/// The best law of the cell whose runs per law are `cell`.
fn best(d: &Design, (x, y): (f64, f64), cell: &[Runs]) -> Result<Best> {
    let keys: BTreeSet<String> = cell.iter().flat_map(|r| r.keys().cloned()).collect();
    let mut ok: Vec<(usize, Vec<f64>)> = Vec::new();
    let mut unflown = Vec::new();
    for (li, runs) in cell.iter().enumerate() {
        match flown(runs, &keys) {
            Ok(v) => ok.push((li, v)),
            Err(n) => unflown.push((d.laws[li].clone(), n)),
        }
    }
    ok.sort_by(|a, b| mean(&a.1).total_cmp(&mean(&b.1)));
    let named = |(li, v): &(usize, Vec<f64>)| (d.laws[*li].clone(), mean(v));
    let difference = match ok.as_slice() {
        [b, r, ..] => Some(
            paired_bootstrap(&r.1, &b.1, RESAMPLES, BOOT_SEED)
                .map_err(|e| Error::msg(format!("the best-law map at ({x}, {y}): {e}")))?,
        ),
        _ => None,
    };
    // The size of the two laws' metric, against which a difference is
    // rounding.
    let scale = ok
        .iter()
        .take(2)
        .map(|(_, v)| mean(v).abs())
        .fold(0.0, f64::max);
    let verdict = match (ok.len(), difference) {
        (0, _) => "no law flew",
        (1, _) => "only law flown",
        (_, Some(i)) if i.ties(scale) => "tie",
        _ => "best",
    };
    Ok(Best {
        x,
        y,
        n: keys.len(),
        best: ok.first().map(named),
        runner_up: ok.get(1).map(named),
        difference,
        verdict,
        unflown,
    })
}

/// The airspeed every run flies, from the first run's script
/// (`first_script`), unless the sweep varies it: a speed axis is then
/// also read as a fraction of it.
fn airspeed(first_script: &Path, order: &[String]) -> Option<f64> {
    if order.iter().any(|p| p == "aircraft.airspeed_mps") {
        return None;
    }
    let text = std::fs::read_to_string(first_script).ok()?;
    let doc: toml::Value = toml::from_str(&text).ok()?;
    doc.get("aircraft")?.get("airspeed_mps")?.as_float()
}

/// The map of which law wins where, if the sweep has one, into `out`
/// (`first_script`: the first run's script); returns the files written.
pub(super) fn write_map(
    rows: &[MergedRun],
    order: &[String],
    opts: &MapOptions,
    out: &Path,
    first_script: &Path,
) -> Result<usize> {
    let Some(mut d) = design(rows, order) else {
        return Ok(0);
    };
    d.airspeed = airspeed(first_script, order);
    let mut files = 0;
    let with_aileron = rows.iter().any(|r| {
        r.2.as_ref()
            .is_some_and(|(s, _)| s["surfaces"]["whole_run"]["aileron"].is_object())
    });
    let metrics = MAP_METRICS
        .iter()
        .filter(|m| with_aileron || m.2 != "aileron_tv");
    for (path, label, stem) in metrics {
        let cells = d.runs(rows, &FieldPath::parse(path)?);
        files += heat(&d, &cells, label, &out.join(format!("law_map_{stem}")))?;
    }
    let by = FieldPath::parse(&opts.best_by).map_err(|e| Error::msg(format!("--best-by: {e}")))?;
    let cells = d.runs(rows, &by);
    let mut bests = Vec::new();
    for (yi, row) in cells.iter().enumerate() {
        for (xi, cell) in row.iter().enumerate() {
            bests.push(best(&d, (d.xs[xi], d.ys[yi]), cell)?);
        }
    }
    write_best_tables(&d, &bests, &opts.best_by, out)?;
    files += 2;
    files += best_figure(&d, &bests, &opts.best_by, &out.join("law_map_best"))?;
    files += write_versus(&d, &cells, opts, out)?;
    Ok(files)
}

/// One form of the law set against the best rival in one cell.
struct Versus {
    /// The rival and its mean, if one flew every replicate.
    rival: Option<(String, f64)>,
    /// The law's mean, if it flew every replicate.
    mean: Option<f64>,
    /// The rival minus the law: positive where the law is better.
    difference: Option<Interval>,
    /// `wins`, `loses`, `tie`, `could not fly` or `no rival flew`.
    verdict: &'static str,
}

/// Law `li` against the best of the laws not named from `opts.versus` in
/// `cell`.
fn versus(d: &Design, li: usize, cell: &[Runs], prefix: &str) -> Result<Versus> {
    let keys: BTreeSet<String> = cell.iter().flat_map(|r| r.keys().cloned()).collect();
    let mine = flown(&cell[li], &keys).ok();
    let rival = cell
        .iter()
        .enumerate()
        .filter(|(k, _)| !d.laws[*k].starts_with(prefix))
        .filter_map(|(k, r)| Some((k, flown(r, &keys).ok()?)))
        .min_by(|a, b| mean(&a.1).total_cmp(&mean(&b.1)));
    let difference = match (&mine, &rival) {
        (Some(m), Some((_, r))) if !m.is_empty() => Some(
            paired_bootstrap(r, m, RESAMPLES, BOOT_SEED)
                .map_err(|e| Error::msg(format!("the law map, {}: {e}", d.laws[li])))?,
        ),
        _ => None,
    };
    let scale = mine
        .iter()
        .chain(rival.iter().map(|r| &r.1))
        .map(|v| mean(v).abs())
        .fold(0.0, f64::max);
    let verdict = match (&mine, &rival, difference) {
        (None, ..) => "could not fly",
        (_, None, _) => "no rival flew",
        (_, _, Some(i)) if i.ties(scale) => "tie",
        (_, _, Some(i)) if i.mean > 0.0 => "wins",
        _ => "loses",
    };
    Ok(Versus {
        rival: rival.map(|(k, v)| (d.laws[k].clone(), mean(&v))),
        mean: mine.as_deref().filter(|m| !m.is_empty()).map(mean),
        difference,
        verdict,
    })
}

/// Each form of the law `opts.versus` (every law whose label starts with
/// it) set against the best of the others in each cell:
/// law_map_versus.csv and .md, and law_map_versus.png (a panel per form).
fn write_versus(
    d: &Design,
    cells: &[Vec<Vec<Runs>>],
    opts: &MapOptions,
    out: &Path,
) -> Result<usize> {
    let prefix = opts.versus.as_str();
    let forms: Vec<usize> = (0..d.laws.len())
        .filter(|k| d.laws[*k].starts_with(prefix))
        .collect();
    if forms.is_empty() || forms.len() == d.laws.len() {
        return Ok(0);
    }
    let header = [
        d.x.as_str(),
        d.y.as_str(),
        "law",
        "law mean",
        "best rival",
        "rival mean",
        "rival minus law",
        "95 % lo",
        "95 % hi",
        "verdict",
    ];
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut panels: Vec<GridPanel> = Vec::new();
    for &li in &forms {
        let mut grid = Vec::new();
        for (yi, row) in cells.iter().enumerate() {
            let mut line = Vec::new();
            for (xi, cell) in row.iter().enumerate() {
                let v = versus(d, li, cell, prefix)?;
                rows.push(versus_row(d, (xi, yi), li, &v));
                line.push(versus_cell(&v));
            }
            grid.push(line);
        }
        panels.push(GridPanel {
            title: d.laws[li].clone(),
            cells: grid,
        });
    }
    write_table_pair(
        out,
        "law_map_versus",
        &format!(
            "Each form of `{prefix}` against the best other law per cell by `{}` (lower is better), over {} paired; rival minus law (positive: the law is better), 95 % paired bootstrap interval ({RESAMPLES} resamples).",
            opts.best_by,
            over(d)
        ),
        &header,
        &rows,
    )?;
    let nx = d.xs.len() as u32;
    let fig = GridFigure {
        title: format!(
            "{prefix} against the best other law in each cell by {}\nover {} paired; rival minus law (positive: the law is better), 95 % bootstrap interval; faded: a tie",
            opts.best_by,
            over(d)
        ),
        x: d.axes().0,
        y: d.axes().1,
        panels,
        columns: 1,
        panel_px: (130 * nx + 80, 95 * d.ys.len() as u32 + 90),
        scale: Scale::Categories(vec!["the law wins".into(), "the law loses".into()]),
    };
    Ok(2 + write_grid(&out.join("law_map_versus"), fig)?.len())
}

/// The versus table's row of law `li` in the cell at `(xi, yi)`.
fn versus_row(d: &Design, (xi, yi): (usize, usize), li: usize, v: &Versus) -> Vec<String> {
    let num = |v: Option<f64>| v.map(|v| format!("{v:.4}")).unwrap_or_default();
    vec![
        d.xs[xi].to_string(),
        d.ys[yi].to_string(),
        d.laws[li].clone(),
        num(v.mean),
        v.rival.as_ref().map(|r| r.0.clone()).unwrap_or_default(),
        num(v.rival.as_ref().map(|r| r.1)),
        num(v.difference.map(|i| i.mean)),
        num(v.difference.map(|i| i.lo)),
        num(v.difference.map(|i| i.hi)),
        v.verdict.into(),
    ]
}

/// A cell of the versus map: blue where the law wins, orange where it
/// loses, faded for a tie; the rival and the interval as text.
fn versus_cell(v: &Versus) -> GridCell {
    let (Some(i), Some((rival, _))) = (v.difference, &v.rival) else {
        return missing(vec![v.verdict.into()]);
    };
    let k = usize::from(i.mean <= 0.0);
    let mut text = vec![v.verdict.to_owned()];
    let mut r = law_lines(rival);
    r[0] = format!("vs {}", r[0]);
    text.extend(r);
    text.push(format!(
        "{} [{}, {}]",
        short(i.mean),
        short(i.lo),
        short(i.hi)
    ));
    GridCell {
        fill: if v.verdict == "tie" {
            Fill::Faded(k)
        } else {
            Fill::Category(k)
        },
        text,
    }
}

/// `stem`.csv and `stem`.md: the same rows, the Markdown under `caption`.
fn write_table_pair(
    out: &Path,
    stem: &str,
    caption: &str,
    header: &[&str],
    rows: &[Vec<String>],
) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.write_record(r)?;
    }
    let bytes = w.into_inner().map_err(|e| Error::msg(e.to_string()))?;
    gtt_sim::files::write_atomic(&out.join(format!("{stem}.csv")), &bytes)?;
    let mut md = format!(
        "{caption}\n\n| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    for r in rows {
        let cells: Vec<String> = r.iter().map(|c| c.replace('|', "\\|")).collect();
        md.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    gtt_sim::files::write_atomic(&out.join(format!("{stem}.md")), md.as_bytes())?;
    Ok(())
}

impl Design {
    /// An axis (`field`, its values): its label and ticks; a speed's as
    /// fractions of the airspeed V (the tables keep m/s).
    fn axis(&self, field: &str, vs: &[f64]) -> (String, Vec<String>) {
        match self.airspeed.filter(|_| field.ends_with("speed_mps")) {
            Some(v) => (
                format!("{field} / V (V = {} m/s)", short(v)),
                vs.iter().map(|x| format!("{:.2}", x / v)).collect(),
            ),
            None => (field.to_owned(), vs.iter().map(|v| short(*v)).collect()),
        }
    }

    fn axes(&self) -> ((String, Vec<String>), (String, Vec<String>)) {
        (self.axis(&self.x, &self.xs), self.axis(&self.y, &self.ys))
    }
}

/// What the replicates are, for titles.
fn over(d: &Design) -> String {
    d.reps.join(" and ")
}

/// One metric's heat maps, a panel per law on one colour scale; returns
/// the files written.
fn heat(d: &Design, cells: &[Vec<Vec<Runs>>], label: &str, stem: &Path) -> Result<usize> {
    let mut all = Vec::new();
    let mut panels: Vec<GridPanel> = d
        .laws
        .iter()
        .map(|l| GridPanel {
            title: l.clone(),
            cells: Vec::new(),
        })
        .collect();
    for row in cells {
        let keys: Vec<BTreeSet<String>> = row
            .iter()
            .map(|c| c.iter().flat_map(|r| r.keys().cloned()).collect())
            .collect();
        for (li, panel) in panels.iter_mut().enumerate() {
            let line: Vec<GridCell> = row
                .iter()
                .zip(&keys)
                .map(|(c, k)| match flown(&c[li], k) {
                    Ok(v) if !v.is_empty() => {
                        let m = mean(&v);
                        all.push(m);
                        GridCell {
                            fill: Fill::Value(m),
                            text: vec![short(m)],
                        }
                    }
                    Ok(_) => missing(vec!["no run".into()]),
                    Err(n) => missing(vec!["failed".into(), format!("{n}/{}", k.len())]),
                })
                .collect();
            panel.cells.push(line);
        }
    }
    let lo = all.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let log = lo > 0.0 && hi / lo > 20.0;
    let (lo, hi) = if all.is_empty() { (0.0, 1.0) } else { (lo, hi) };
    let fig = GridFigure {
        title: format!(
            "{label}: each law's mean over {}\ncell: {} x {}; grey: the law failed that many of the cell's runs",
            over(d),
            d.x,
            d.y
        ),
        x: d.axes().0,
        y: d.axes().1,
        panels,
        columns: 4,
        panel_px: (400, 270),
        scale: Scale::Values {
            lo,
            hi,
            log,
            label: label.split(" (").next().unwrap_or(label).to_owned(),
        },
    };
    Ok(write_grid(stem, fig)?.len())
}

fn missing(text: Vec<String>) -> GridCell {
    GridCell {
        fill: Fill::Missing,
        text,
    }
}

/// A law's label in lines: its name, then each option.
fn law_lines(l: &str) -> Vec<String> {
    let mut parts = l.split('+');
    let first = parts.next().unwrap_or_default().to_owned();
    std::iter::once(first)
        .chain(parts.map(|p| format!("+{p}")))
        .collect()
}

/// The best-law map: each cell in its best law's colour (faded for a
/// tie) with the difference to the runner-up and its interval.
fn best_figure(d: &Design, bests: &[Best], by: &str, stem: &Path) -> Result<usize> {
    let nx = d.xs.len();
    let cells: Vec<Vec<GridCell>> = bests
        .chunks(nx.max(1))
        .map(|row| row.iter().map(|b| best_cell(d, b)).collect())
        .collect();
    let fig = GridFigure {
        title: format!(
            "the best law in each cell by {by} (lower is better)\nover {} paired; runner-up minus best, 95 % bootstrap interval; faded: a tie (it holds 0, or differs by rounding); x N: N laws could not fly some runs",
            over(d)
        ),
        x: d.axes().0,
        y: d.axes().1,
        panels: vec![GridPanel {
            title: String::new(),
            cells,
        }],
        columns: 1,
        panel_px: (170 * nx as u32 + 80, 150 * d.ys.len() as u32 + 70),
        scale: Scale::Categories(d.laws.iter().map(|l| law_lines(l).join("\n")).collect()),
    };
    Ok(write_grid(stem, fig)?.len())
}

/// One cell of the best-law map.
fn best_cell(d: &Design, b: &Best) -> GridCell {
    let Some((name, _)) = &b.best else {
        return missing(vec!["no law flew".into()]);
    };
    let k = d.laws.iter().position(|l| l == name).unwrap_or(0);
    let mut text = Vec::new();
    if b.verdict == "tie" {
        text.push("tie".into());
    }
    text.extend(law_lines(name));
    if let (Some(i), Some((r, _))) = (b.difference, &b.runner_up) {
        let mut r = law_lines(r);
        r[0] = format!("vs {}", r[0]);
        text.extend(r);
        text.push(format!(
            "by {} [{}, {}]",
            short(i.mean),
            short(i.lo),
            short(i.hi)
        ));
    }
    if !b.unflown.is_empty() {
        text.push(format!("x {}", b.unflown.len()));
    }
    GridCell {
        fill: if b.verdict == "tie" {
            Fill::Faded(k)
        } else {
            Fill::Category(k)
        },
        text,
    }
}

/// law_map_best.csv and .md: a row per cell.
fn write_best_tables(d: &Design, bests: &[Best], by: &str, out: &Path) -> Result<()> {
    let header = [
        d.x.as_str(),
        d.y.as_str(),
        "replicates",
        "best",
        "best mean",
        "runner-up",
        "runner-up mean",
        "difference",
        "95 % lo",
        "95 % hi",
        "verdict",
        "could not fly",
    ];
    let rows: Vec<Vec<String>> = bests.iter().map(best_row).collect();
    write_table_pair(
        out,
        "law_map_best",
        &format!(
            "Best law per cell by `{by}` (lower is better), over {} paired; difference = runner-up minus best, 95 % paired bootstrap interval ({RESAMPLES} resamples).",
            over(d)
        ),
        &header,
        &rows,
    )
}

/// A cell's row of the best-law tables.
fn best_row(b: &Best) -> Vec<String> {
    let num = |v: Option<f64>| v.map(|v| format!("{v:.4}")).unwrap_or_default();
    let name = |v: &Option<(String, f64)>| v.as_ref().map(|p| p.0.clone()).unwrap_or_default();
    vec![
        b.x.to_string(),
        b.y.to_string(),
        b.n.to_string(),
        name(&b.best),
        num(b.best.as_ref().map(|p| p.1)),
        name(&b.runner_up),
        num(b.runner_up.as_ref().map(|p| p.1)),
        num(b.difference.map(|i| i.mean)),
        num(b.difference.map(|i| i.lo)),
        num(b.difference.map(|i| i.hi)),
        b.verdict.into(),
        b.unflown
            .iter()
            .map(|(l, n)| format!("{l} ({n} of {})", b.n))
            .collect::<Vec<_>>()
            .join("; "),
    ]
}
