//! `gtt compare` and `gtt golden`: surface-deflection profiles between runs
//! and against golden profiles.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use gtt_analysis::RunLog;
use gtt_analysis::compare::{
    Align, Channel, ChannelFigures, Comparison, RunInput, compare, leg_start,
};
use gtt_analysis::golden;
use gtt_sim::summary::Summary;

use crate::exit;

pub const HELP: &str = "Examples:
  gtt compare runs/paper_flight_test runs/crosswind_8mps
  gtt compare runs/a runs/b --align leg:2 --out runs/compare-ab
  gtt compare runs/paper_flight_test --golden tests/golden/paper_flight_300s --tolerance tests/golden/tolerance.toml

Metrics per channel (aileron, elevator, rudder, bank; throttle): max |d|, RMS, p95 |d|, RMS of the
rate, total variation per minute (a wear proxy), fraction beyond the linear range, time at the
travel limit, and the throttle integral (an energy proxy). They are each run's own, measured at
every plant step and kept in its summary.json (not from the log, whose rate would change them):
the whole flights with --align time, leg N with --align leg:N (the overlays are aligned on its
start). Each run is judged by its own model's limits (its adaptor file, recorded in the
summary) and its script's bank limit. Exit codes: 0 done (and within tolerance), 1 a golden
check failed, 2 bad input.";

pub fn parse_align(s: &str) -> Result<Align> {
    if s == "time" {
        return Ok(Align::Time);
    }
    if let Some(n) = s.strip_prefix("leg:")
        && let Ok(k) = n.parse()
    {
        return Ok(Align::LegStart(k));
    }
    bail!("--align {s:?}: expected `time` or `leg:N` (N a target leg index)")
}

/// A run folder: its name, log and summary.
struct Run {
    name: String,
    log: RunLog,
    summary: Summary,
}

fn load(dir: &Path) -> Result<Run> {
    let log = RunLog::read(&dir.join("log.csv"))?;
    let summary = Summary::read(&dir.join("summary.json"))?;
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| dir.display().to_string());
    Ok(Run { name, log, summary })
}

/// The side-by-side table and its Markdown twin.
fn tables(c: &Comparison) -> (String, String) {
    let names: Vec<&str> = c.runs.iter().map(|r| r.name.as_str()).collect();
    let w = names.iter().map(|n| n.len() + 2).max().unwrap_or(0).max(12);
    let spans = c
        .runs
        .iter()
        .map(|r| {
            format!(
                "{} {:.1}–{:.1} s at {:.0} Hz",
                r.name, r.span_s.0, r.span_s.1, r.sample_rate_hz
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    let mut term = format!("over the {}: {spans}\n", c.over);
    let mut md = format!(
        "# Surface-deflection profiles\n\nOver the {}, measured at every plant step: {spans}.\n\n",
        c.over
    );
    let _ = writeln!(
        term,
        "{:<10} {:<24} {}",
        "channel",
        "metric",
        names.iter().map(|n| format!("{n:>w$}")).collect::<String>()
    );
    let _ = writeln!(
        md,
        "| channel | metric | {} |\n|---|---|{}",
        names.join(" | "),
        "---|".repeat(names.len())
    );
    // Labels: {u} is the channel's unit (deg, or nothing for throttle).
    type Metric = fn(&ChannelFigures) -> Option<f64>;
    let rows: [(&str, Metric); 8] = [
        ("max |d| ({u})", |m| Some(m.max_abs)),
        ("RMS ({u})", |m| Some(m.rms)),
        ("p95 |d| ({u})", |m| Some(m.p95_abs)),
        ("rate RMS ({u}/s)", |m| Some(m.rate_rms)),
        ("TV per min ({u})", |m| Some(m.tv_per_min)),
        ("beyond linear (%)", |m| {
            m.beyond_linear_fraction.map(|f| 100.0 * f)
        }),
        ("at limit (s)", |m| m.at_limit_s),
        ("integral ({u}·s)", |m| Some(m.integral)),
    ];
    for ch in Channel::ALL {
        for (label, f) in rows {
            // Throttle has no linear range or travel limit; its level and
            // integral say what its use does.
            if ch == Channel::Throttle
                && (label.contains('%')
                    || label.contains("limit")
                    || label.contains("p95")
                    || label.contains("TV"))
            {
                continue;
            }
            let cells: Vec<String> = c
                .runs
                .iter()
                .map(|r| {
                    r.channels
                        .get(ch)
                        .and_then(f)
                        .map(|v| format!("{v:.3}"))
                        .unwrap_or_else(|| "n/a".into())
                })
                .collect();
            let unit = if ch.unit().is_empty() {
                "norm"
            } else {
                ch.unit()
            };
            let metric = label.replace("{u}", unit);
            let _ = writeln!(
                term,
                "{:<10} {:<24} {}",
                ch.name(),
                metric,
                cells.iter().map(|c| format!("{c:>w$}")).collect::<String>()
            );
            let _ = writeln!(md, "| {} | {} | {} |", ch.name(), metric, cells.join(" | "));
        }
    }
    for n in &c.notes {
        let _ = writeln!(term, "note: {n}");
        let _ = writeln!(md, "\nNote: {n}");
    }
    (term, md)
}

pub struct CompareArgs {
    pub runs: Vec<PathBuf>,
    pub align: String,
    pub out: Option<PathBuf>,
    pub golden: Option<PathBuf>,
    pub tolerance: Option<PathBuf>,
}

pub fn run(a: CompareArgs) -> u8 {
    match compare_runs(a) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            exit::USAGE
        }
    }
}

fn compare_runs(a: CompareArgs) -> Result<u8> {
    let align = parse_align(&a.align)?;
    let runs = a.runs.iter().map(|d| load(d)).collect::<Result<Vec<_>>>()?;
    let mut code = exit::OK;
    if runs.len() >= 2 {
        let inputs: Vec<RunInput<'_>> = runs
            .iter()
            .map(|r| RunInput {
                name: &r.name,
                summary: &r.summary,
            })
            .collect();
        let c = compare(&inputs, align)?;
        let (term, md) = tables(&c);
        out!("{term}");
        let out = a
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("runs/compare"));
        std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
        std::fs::write(out.join("compare.json"), serde_json::to_string_pretty(&c)?)?;
        std::fs::write(out.join("compare.md"), md)?;
        let shifts: Vec<(&str, &RunLog, f64)> = runs
            .iter()
            .map(|r| {
                let shift = match align {
                    Align::Time => 0.0,
                    Align::LegStart(k) => leg_start(&r.log, k).unwrap_or(0.0),
                };
                (r.name.as_str(), &r.log, shift)
            })
            .collect();
        match gtt_analysis::plots::write_overlays(&shifts, &out) {
            Ok(files) => outln!(
                "wrote compare.json, compare.md and {} overlay files in {}",
                files.len(),
                out.display()
            ),
            Err(e) => eprintln!("warning: overlay plots not drawn: {e}"),
        }
    } else if a.golden.is_none() {
        bail!("compare needs two runs or more, or one run with --golden DIR --tolerance FILE");
    }
    if let Some(g) = &a.golden {
        let tol_path = a
            .tolerance
            .as_deref()
            .context("--golden needs --tolerance FILE")?;
        let tol = golden::read_tolerance(tol_path)?;
        for Run { name, summary, .. } in &runs {
            let check = golden::check(summary, g, &tol)?;
            if check.drifts.is_empty() {
                outln!(
                    "{name}: within tolerance of {} ({} metrics)",
                    g.display(),
                    check.compared
                );
            } else {
                outln!(
                    "{name}: {} of {} metrics drifted from {}:\n{}",
                    check.drifts.len(),
                    check.compared,
                    g.display(),
                    check.describe()
                );
                code = exit::FAILED;
            }
        }
    }
    Ok(code)
}

/// `gtt golden RUN_DIR --to DIR`: the only way golden profiles are written.
pub fn write_golden(run_dir: &Path, to: &Path) -> u8 {
    let result = load(run_dir).and_then(|r| {
        if !r.summary.complete {
            bail!(
                "{}: the run did not complete ({}): a golden profile is of a whole run",
                run_dir.display(),
                r.summary.stop_reason.as_deref().unwrap_or("stopped early")
            );
        }
        Ok(golden::write(&r.summary, &r.log, to)?)
    });
    match result {
        Ok(files) => {
            for p in files {
                outln!("wrote {}", p.display());
            }
            exit::OK
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            exit::USAGE
        }
    }
}
