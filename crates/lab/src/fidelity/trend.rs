//! The history section of a suite's reports: this run appended to the
//! SQLite history, each case's metrics judged against their trailing
//! median, with a trend figure per case.

use std::fmt::Write as _;
use std::path::Path;

use chrono::{DateTime, Utc};
use gtt_analysis::plots::XyPanel;
use gtt_sim::records::summary::Summary;

use super::checks::check_kind;
use super::suite::Flown;
use crate::check::CheckOutcome;
use crate::error::Result;
use crate::escape::html::text as esc;
use crate::escape::{markdown, url};
use crate::history::{CheckRow, History, METRICS, Night, case_metrics, floor, trend};
use crate::html::inline_svg;

/// The history section of a suite's reports, in both formats.
#[derive(Default)]
pub(super) struct Section {
    pub(super) md: String,
    pub(super) html: String,
}

/// Appends this run to the history `db` and returns the report's history
/// section: each case's metrics against their trailing median and band
/// over the last `nights` runs, drifts flagged, with a trend figure per
/// case (`history_CASE.png` and `.svg`).
pub(super) fn record(
    db: &Path,
    nights: usize,
    f: &Flown<'_>,
    checks: &[CheckOutcome],
) -> Result<Section> {
    let mut h = History::open(db)?;
    let rows: Vec<CheckRow<'_>> = checks
        .iter()
        .map(|c| CheckRow {
            case: &c.case,
            name: &c.name,
            kind: check_kind(c),
            passed: c.failure.is_none(),
        })
        .collect();
    let metrics: Vec<(String, Vec<(&'static str, f64)>)> = f
        .suite
        .case
        .iter()
        .zip(f.jobs.iter().zip(f.results))
        .filter_map(|(c, (job, r))| {
            let s = Summary::read(&job.out.join("summary.json")).ok()?;
            Some((c.name.clone(), case_metrics(&s, r.wall.as_secs_f64())))
        })
        .collect();
    let stamp = DateTime::<Utc>::from(f.started).to_rfc3339();
    let id = h.append(&stamp, &f.name, &rows, &metrics)?;
    let intro = format!(
        "Run {id} appended to {}. Each metric against the trailing median of its previous \
         {nights} runs; its band is the larger of 3 scaled MADs and 1 % of the median (50 % for \
         the wall time); DRIFT is two runs in a row outside the band on the same side, even while \
         every bound passes.",
        db.display()
    );
    let mut report = Section {
        md: format!("\n## History\n\n{intro}\n"),
        html: format!("<h2>History</h2><p>{}</p>\n", esc(&intro)),
    };
    let mut drifts = 0;
    for (case, _) in &metrics {
        drifts += case_history(&h, case, nights, f.out, &mut report)?;
    }
    let _ = writeln!(report.md, "\n{drifts} metric(s) drifting.");
    let _ = writeln!(report.html, "<p>{drifts} metric(s) drifting.</p>");
    Ok(report)
}

/// Appends `case`'s part of the history section to `report`: a row per
/// metric (this run, its trailing median and band, the verdict) and the
/// case's trend figure; returns how many of its metrics drift.
fn case_history(
    h: &History,
    case: &str,
    nights: usize,
    out: &Path,
    report: &mut Section,
) -> Result<usize> {
    let _ = writeln!(
        report.md,
        "\n### {}\n\n| metric | this run | median | band | verdict |\n|---|---|---|---|---|",
        markdown::text(case)
    );
    let _ = write!(
        report.html,
        "<h3>{}</h3><table><tr><th>metric</th><th>this run</th><th>median</th><th>band</th>\
         <th>verdict</th></tr>",
        esc(case)
    );
    let mut drifts = 0;
    let mut panels = Vec::new();
    for m in METRICS {
        let t = trend(&h.series(case, m, nights + 2)?, nights, floor(m));
        let Some(&Night { value: v, band, .. }) = t.nights.last() else {
            continue;
        };
        let (median, range, verdict) = match band {
            None => ("–".into(), "–".into(), "too few runs"),
            Some((med, lo, hi)) => (
                format!("{med:.4}"),
                format!("{lo:.4} – {hi:.4}"),
                if t.drifting {
                    drifts += 1;
                    eprintln!("  drift {case} / {m}: {v:.4}, band {lo:.4} – {hi:.4}");
                    "DRIFT"
                } else if !(lo..=hi).contains(&v) {
                    "outside once"
                } else {
                    "ok"
                },
            ),
        };
        let shown = if t.drifting { "**DRIFT**" } else { verdict };
        let _ = writeln!(report.md, "| {m} | {v:.4} | {median} | {range} | {shown} |");
        let _ = write!(
            report.html,
            "<tr><td>{m}</td><td>{v:.4}</td><td>{median}</td><td>{range}</td><td class=\"{}\">{verdict}</td></tr>",
            if t.drifting { "fail" } else { "pass" },
        );
        panels.push(panel(m, &t.nights));
    }
    report.html.push_str("</table>\n");
    let stem = out.join(format!("history_{case}"));
    match gtt_analysis::plots::write_xy(&stem, &format!("{case}: the last runs"), "run", panels) {
        Ok(_) => {
            if let Some(link) = url::relative(&[&format!("history_{case}.png")]) {
                let alt = markdown::text(&format!("history of {case}"));
                let _ = writeln!(report.md, "\n![{alt}]({link})");
            }
            if let Some(svg) = inline_svg(&stem.with_extension("svg")) {
                let _ = writeln!(report.html, "<figure>{svg}</figure>");
            }
        }
        Err(e) => eprintln!("warning: history figure of {case} not drawn: {e}"),
    }
    Ok(drifts)
}

/// The trend figure's panel of metric `m`: its value, trailing median and
/// band over the runs.
fn panel(m: &str, nights: &[Night]) -> XyPanel {
    let pts = |f: fn(&Night) -> Option<f64>| {
        nights
            .iter()
            .filter_map(|n| f(n).map(|y| (n.run as f64, y)))
            .collect::<Vec<_>>()
    };
    (
        m.to_owned(),
        vec![
            ("value".to_owned(), pts(|n| Some(n.value))),
            ("trailing median".to_owned(), pts(|n| n.band.map(|b| b.0))),
            ("band, low".to_owned(), pts(|n| n.band.map(|b| b.1))),
            ("band, high".to_owned(), pts(|n| n.band.map(|b| b.2))),
        ],
    )
}
