//! Surface-deflection profiles of runs side by side (compare.json,
//! compare.md, overlays), and a run against a golden profile.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

use gtt_analysis::RunLog;
use gtt_analysis::compare::{
    Align, ChannelFigures, Comparison, RunInput, SurfaceChannel, compare, leg_start,
};
use gtt_analysis::golden;
use gtt_sim::records::summary::Summary;

use crate::error::{Context, Result, bail};
use crate::escape::markdown;

/// `time`, or `leg:N` to align on the start of target leg N.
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
    // Run names are folder names, and the notes may quote them: text.
    let mut md = format!(
        "# Surface-deflection profiles\n\n{}\n\n",
        markdown::text(&format!(
            "Over the {}, measured at every plant step: {spans}.",
            c.over
        ))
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
        names
            .iter()
            .map(|n| markdown::cell(n))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(names.len())
    );
    metric_rows(c, w, &mut term, &mut md);
    for n in &c.notes {
        let _ = writeln!(term, "note: {n}");
        let _ = writeln!(md, "\nNote: {}", markdown::text(n));
    }
    (term, md)
}

/// A row per channel and metric, to the terminal table and the Markdown
/// one; `w` is the terminal's column width.
fn metric_rows(c: &Comparison, w: usize, term: &mut String, md: &mut String) {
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
    for ch in SurfaceChannel::ALL {
        for (label, f) in rows {
            // Throttle has no linear range or travel limit; its level and
            // integral say what its use does.
            if ch == SurfaceChannel::Throttle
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
}

/// What to compare: run folders, how to align them, where the outputs go,
/// and a golden profile with its tolerances to check each run against.
#[derive(Debug, Clone)]
pub struct Options {
    /// Run folders written by `gtt fly`.
    pub runs: Vec<PathBuf>,
    /// How the runs are aligned.
    pub align: Align,
    /// Where compare.json, compare.md and the overlays go [default:
    /// runs/compare].
    pub out: Option<PathBuf>,
    /// A golden profile folder.
    pub golden: Option<PathBuf>,
    /// Per-metric tolerances (TOML) for the golden profile.
    pub tolerance: Option<PathBuf>,
}

/// Compares the runs of `o` (two or more) side by side, writing the
/// table to `w` and compare.json, compare.md and the overlays to the
/// output folder, then checks each against the golden profile if one is
/// given. Returns whether every run is within tolerance (true without a
/// golden profile).
pub fn compare_runs(o: &Options, w: &mut dyn Write) -> Result<bool> {
    let runs = o.runs.iter().map(|d| load(d)).collect::<Result<Vec<_>>>()?;
    if runs.len() >= 2 {
        side_by_side(&runs, o, w)?;
    } else if o.golden.is_none() {
        bail!("compare needs two runs or more, or one run with --golden DIR --tolerance FILE");
    }
    let Some(g) = &o.golden else {
        return Ok(true);
    };
    let tol_path = o
        .tolerance
        .as_deref()
        .context("--golden needs --tolerance FILE")?;
    let tol = golden::read_tolerance(tol_path)?;
    let mut within = true;
    for Run { name, summary, .. } in &runs {
        let check = golden::check(summary, g, &tol)?;
        if check.drifts.is_empty() {
            let _ = writeln!(
                w,
                "{name}: within tolerance of {} ({} metrics)",
                g.display(),
                check.compared
            );
        } else {
            let _ = writeln!(
                w,
                "{name}: {} of {} metrics drifted from {}:\n{}",
                check.drifts.len(),
                check.compared,
                g.display(),
                check.describe()
            );
            within = false;
        }
    }
    Ok(within)
}

/// The runs' table to `w`, and compare.json, compare.md and the overlays.
fn side_by_side(runs: &[Run], o: &Options, w: &mut dyn Write) -> Result<()> {
    let inputs: Vec<RunInput<'_>> = runs
        .iter()
        .map(|r| RunInput {
            name: &r.name,
            summary: &r.summary,
        })
        .collect();
    let c = compare(&inputs, o.align)?;
    let (term, md) = tables(&c);
    let _ = write!(w, "{term}");
    let out = o
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs/compare"));
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let json = serde_json::to_string_pretty(&c)?;
    gtt_sim::files::write_atomic(&out.join("compare.json"), json.as_bytes())?;
    gtt_sim::files::write_atomic(&out.join("compare.md"), md.as_bytes())?;
    let shifts: Vec<(&str, &RunLog, f64)> = runs
        .iter()
        .map(|r| {
            let shift = match o.align {
                Align::Time => 0.0,
                Align::LegStart(k) => leg_start(&r.log, k).unwrap_or(0.0),
            };
            (r.name.as_str(), &r.log, shift)
        })
        .collect();
    match gtt_analysis::plots::write_overlays(&shifts, &out) {
        Ok(files) => {
            let _ = writeln!(
                w,
                "wrote compare.json, compare.md and {} overlay files in {}",
                files.len(),
                out.display()
            );
        }
        Err(e) => eprintln!("warning: overlay plots not drawn: {e}"),
    }
    Ok(())
}

/// Writes the golden profile of the run in `run_dir` to `to` (a complete
/// run only); returns the files written.
pub fn write_golden(run_dir: &Path, to: &Path) -> Result<Vec<PathBuf>> {
    let r = load(run_dir)?;
    if !r.summary.complete {
        bail!(
            "{}: the run did not complete ({}): a golden profile is of a whole run",
            run_dir.display(),
            r.summary.stop_reason.as_deref().unwrap_or("stopped early")
        );
    }
    Ok(golden::write(&r.summary, &r.log, to)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn align_is_time_or_a_leg() {
        assert!(matches!(parse_align("time"), Ok(Align::Time)));
        assert!(matches!(parse_align("leg:2"), Ok(Align::LegStart(2))));
        let e = parse_align("leg:x").unwrap_err().to_string();
        assert_eq!(
            e,
            "--align \"leg:x\": expected `time` or `leg:N` (N a target leg index)"
        );
    }

    #[test]
    fn one_run_needs_a_golden_profile() {
        let o = Options {
            runs: Vec::new(),
            align: Align::Time,
            out: None,
            golden: None,
            tolerance: None,
        };
        let e = compare_runs(&o, &mut Vec::new()).unwrap_err().to_string();
        assert!(e.starts_with("compare needs two runs or more"), "{e}");
    }
}
