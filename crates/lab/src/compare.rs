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
use gtt_sim::records::summary::{ErrorStats, Summary};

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

/// One row of the side-by-side tables: a group (a channel, or
/// `tracking`), the metric with its unit, and each run's value.
struct Row {
    group: String,
    metric: String,
    values: Vec<Option<f64>>,
}

impl Row {
    /// The cells after the metric: each run's value, then each later
    /// run's difference from the first and that difference in percent of
    /// the first (`n/a` where a value is missing, or the first is zero).
    fn cells(&self) -> Vec<String> {
        let shown = |v: Option<f64>| v.map_or_else(|| "n/a".to_owned(), |x| format!("{x:.3}"));
        let mut out: Vec<String> = self.values.iter().map(|v| shown(*v)).collect();
        let first = self.values.first().copied().flatten();
        for v in self.values.iter().skip(1) {
            let d = first.zip(*v).map(|(a, b)| b - a);
            out.push(shown(d));
            let pct = first
                .filter(|a| *a != 0.0)
                .zip(d)
                .map(|(a, d)| 100.0 * d / a.abs());
            out.push(pct.map_or_else(|| "n/a".to_owned(), |p| format!("{p:+.1} %")));
        }
        out
    }
}

/// The column heads after the metric: each run, then each later run's
/// difference from the first and its percentage.
fn heads(names: &[&str]) -> Vec<String> {
    let mut h: Vec<String> = names.iter().map(|n| (*n).to_owned()).collect();
    for n in names.iter().skip(1) {
        h.push(format!("{n} - {}", names[0]));
        h.push(format!("{n} vs {} (%)", names[0]));
    }
    h
}

/// The side-by-side table and its Markdown twin: the surface figures of
/// `c`, then the tracking figures of `runs` over the same span.
fn tables(c: &Comparison, runs: &[&Summary]) -> (String, String) {
    let names: Vec<&str> = c.runs.iter().map(|r| r.name.as_str()).collect();
    let heads = heads(&names);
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
    let mut rows = surface_rows(c);
    rows.extend(tracking_rows(&c.over, runs));
    let w = heads.iter().map(|n| n.len() + 2).max().unwrap_or(0).max(12);
    let _ = writeln!(
        term,
        "{:<10} {:<28} {}",
        "channel",
        "metric",
        heads.iter().map(|n| format!("{n:>w$}")).collect::<String>()
    );
    // Every cell escaped: a metric's label has pipes (`max |d|`), which
    // unescaped end the cell and push the numbers out of the table.
    let _ = writeln!(
        md,
        "| channel | metric | {} |\n|---|---|{}",
        heads
            .iter()
            .map(|n| markdown::cell(n))
            .collect::<Vec<_>>()
            .join(" | "),
        "---:|".repeat(heads.len())
    );
    for r in &rows {
        let cells = r.cells();
        let _ = writeln!(
            term,
            "{:<10} {:<28} {}",
            r.group,
            r.metric,
            cells.iter().map(|c| format!("{c:>w$}")).collect::<String>()
        );
        let _ = writeln!(
            md,
            "| {} | {} | {} |",
            markdown::cell(&r.group),
            markdown::cell(&r.metric),
            cells
                .iter()
                .map(|c| markdown::cell(c))
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    for n in &c.notes {
        let _ = writeln!(term, "note: {n}");
        let _ = writeln!(md, "\nNote: {}", markdown::text(n));
    }
    (term, md)
}

/// A row per channel and figure the summaries have (rows no run has a
/// value for are left out).
fn surface_rows(c: &Comparison) -> Vec<Row> {
    // Labels: {u} is the channel's unit (deg, or norm for throttle).
    type Metric = fn(&ChannelFigures) -> Option<f64>;
    let metrics: [(&str, Metric); 13] = [
        ("max |d| ({u})", |m| Some(m.max_abs)),
        ("p95 |d| ({u})", |m| Some(m.p95_abs)),
        ("RMS ({u})", |m| Some(m.rms)),
        ("rate RMS ({u}/s)", |m| Some(m.rate_rms)),
        ("TV per min ({u})", |m| Some(m.tv_per_min)),
        ("beyond linear (% of time)", |m| {
            m.beyond_linear_fraction.map(|f| 100.0 * f)
        }),
        ("at travel limit (% of time)", |m| {
            m.at_limit_fraction.map(|f| 100.0 * f)
        }),
        ("at travel limit (s)", |m| m.at_limit_s),
        ("at rate limit (% of time)", |m| {
            m.at_rate_limit_fraction.map(|f| 100.0 * f)
        }),
        ("at rate limit (s)", |m| {
            m.at_rate_limit_fraction.map(|f| f * m.duration_s)
        }),
        ("integral ({u}·s)", |m| Some(m.integral)),
        ("duration (s)", |m| Some(m.duration_s)),
        ("samples", |m| Some(m.samples as f64)),
    ];
    let mut rows = Vec::new();
    for ch in SurfaceChannel::ALL {
        let unit = if ch.unit().is_empty() {
            "norm"
        } else {
            ch.unit()
        };
        for (label, f) in metrics {
            let values: Vec<Option<f64>> = c
                .runs
                .iter()
                .map(|r| r.channels.get(ch).and_then(f))
                .collect();
            if values.iter().any(Option::is_some) {
                rows.push(Row {
                    group: ch.name().to_owned(),
                    metric: label.replace("{u}", unit),
                    values,
                });
            }
        }
    }
    rows
}

/// The tracking figures of each run over the compared span (`over`:
/// `whole run`, or `leg N`), after convergence, and when it converged.
fn tracking_rows(over: &str, runs: &[&Summary]) -> Vec<Row> {
    let stats = |s: &Summary| match over
        .strip_prefix("leg ")
        .and_then(|k| k.parse::<usize>().ok())
    {
        Some(k) => s
            .legs
            .iter()
            .find(|l| l.leg == k)
            .and_then(|l| l.after_convergence),
        None => s.after_convergence,
    };
    type Metric = fn(&ErrorStats) -> f64;
    let metrics: [(&str, Metric); 8] = [
        ("y1 RMS (m)", |e| e.y1_rms_m),
        ("y1 p95 (m)", |e| e.y1_p95_m),
        ("y1 max (m)", |e| e.y1_max_m),
        ("psi~ RMS (deg)", |e| e.psi_tilde_rms_rad.to_degrees()),
        ("psi~ max (deg)", |e| e.psi_tilde_max_rad.to_degrees()),
        ("bank at limit (% of time)", |e| {
            100.0 * e.bank_saturation_fraction
        }),
        ("altitude error RMS (m)", |e| e.altitude_error_rms_m),
        ("altitude error max (m)", |e| e.altitude_error_max_m),
    ];
    let mut rows = vec![
        Row {
            group: "tracking".into(),
            metric: "converged at (s)".into(),
            values: runs.iter().map(|s| s.convergence.time_s).collect(),
        },
        Row {
            group: "tracking".into(),
            metric: "outside after it (% of time)".into(),
            values: runs
                .iter()
                .map(|s| s.convergence.outside_after_fraction.map(|f| 100.0 * f))
                .collect(),
        },
    ];
    for (label, f) in metrics {
        rows.push(Row {
            group: "tracking".into(),
            metric: format!("{label}, after convergence"),
            values: runs.iter().map(|s| stats(s).map(|e| f(&e))).collect(),
        });
    }
    rows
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
    let summaries: Vec<&Summary> = runs.iter().map(|r| &r.summary).collect();
    let (term, md) = tables(&c, &summaries);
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

    /// Two runs: each figure, the second's difference and percentage;
    /// the time at the rate limit and the tracking figures have rows, and
    /// the Markdown's pipes in labels are escaped.
    #[test]
    fn the_tables_have_differences_and_every_figure() {
        let a = Summary::example();
        let mut b = Summary::example();
        let ail = b.surfaces.whole_run.aileron.as_mut().unwrap();
        ail.max_abs = 2.0;
        ail.duration_s = 100.0;
        ail.at_rate_limit_fraction = Some(0.05);
        b.after_convergence.as_mut().unwrap().y1_rms_m = 3.0;
        let mut a2 = a.clone();
        a2.surfaces.whole_run.aileron.as_mut().unwrap().max_abs = 1.0;
        a2.after_convergence.as_mut().unwrap().y1_rms_m = 4.0;
        let inputs = [
            RunInput {
                name: "a",
                summary: &a2,
            },
            RunInput {
                name: "b",
                summary: &b,
            },
        ];
        let c = compare(&inputs, Align::Time).unwrap();
        let (term, md) = tables(&c, &[&a2, &b]);
        let line = |text: &str, head: &str| {
            text.lines()
                .find(|l| l.contains(head))
                .unwrap_or_else(|| panic!("{head} in\n{text}"))
                .split_whitespace()
                .map(str::to_owned)
                .collect::<Vec<_>>()
        };
        let max = line(&term, "aileron    max |d|");
        assert_eq!(
            max[max.len() - 5..],
            ["1.000", "2.000", "1.000", "+100.0", "%"],
            "{term}"
        );
        let rate = line(&term, "aileron    at rate limit (s)");
        assert_eq!(
            rate[rate.len() - 4..],
            ["0.000", "5.000", "5.000", "n/a"],
            "{term}"
        );
        let y1 = line(&term, "y1 RMS (m), after convergence");
        assert_eq!(
            y1[y1.len() - 5..],
            ["4.000", "3.000", "-1.000", "-25.0", "%"],
            "{term}"
        );
        assert!(
            md.contains("| aileron | max \\|d\\| (deg) | 1.000 | 2.000 | 1.000 | +100.0 % |"),
            "{md}"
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
