//! Self-contained HTML reports (`report.html`) of a run and of a fidelity
//! suite: figures inline as SVG, tables, the script, and where the result
//! came from (gtt version and git commit, jsbsim version, host, date). They
//! load nothing from the network: every style and figure is in the file.

use std::fmt::Write as _;
use std::path::Path;

use gtt_sim::records::camera::{CameraFigures, CameraSummary};
use gtt_sim::records::summary::{ErrorStats, Summary};
use gtt_sim::records::surfaces::{ChannelSet, SurfaceChannel};

use crate::escape::html::{href, text as esc};

const STYLE: &str = "body{font-family:sans-serif;margin:2em;max-width:1300px;color:#222}\
table{border-collapse:collapse;margin:0.5em 0 1.5em}\
td,th{border:1px solid #bbb;padding:0.25em 0.6em;text-align:right}\
th{background:#eef}td:first-child,th:first-child{text-align:left}\
.fail{color:#b00;font-weight:bold}.pass{color:#070}\
.verdicts td{white-space:nowrap}.verdicts td.why,.verdicts th:last-child{white-space:normal;text-align:left}\
pre{background:#f6f6f6;padding:1em;overflow:auto}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto}";

/// A page with `title` and `body`.
fn page(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>{t}</title><style>{STYLE}</style></head><body>\n<h1>{t}</h1>\n{body}</body></html>\n",
        t = esc(title)
    )
}

fn provenance_table() -> String {
    let mut s = String::from("<table>");
    for (k, v) in crate::provenance::provenance() {
        let _ = write!(s, "<tr><th>{k}</th><td>{}</td></tr>", esc(&v));
    }
    s.push_str("</table>\n");
    s
}

fn stats_row(name: &str, s: Option<&ErrorStats>) -> String {
    match s {
        None => format!("<tr><td>{}</td><td colspan=\"6\">none</td></tr>", esc(name)),
        Some(s) => {
            let [rms, p95, max, prms, pmax, sat] = crate::report::shown(s);
            format!(
                "<tr><td>{}</td><td>{rms:.2}</td><td>{p95:.2}</td><td>{max:.2}</td><td>{prms:.2}</td>\
                 <td>{pmax:.2}</td><td>{sat:.1}</td></tr>",
                esc(name)
            )
        }
    }
}

fn surfaces_table(set: &ChannelSet) -> String {
    let mut s = String::from(
        "<table><tr><th>channel</th><th>max |d|</th><th>p95 |d|</th><th>RMS</th>\
         <th>rate RMS (/s)</th><th>TV per min</th><th>beyond linear (%)</th><th>at limit (s)</th></tr>",
    );
    for ch in SurfaceChannel::ALL {
        let Some(f) = set.get(ch) else { continue };
        let opt = |v: Option<f64>, k: f64| v.map_or("–".into(), |x| format!("{:.2}", k * x));
        let _ = write!(
            s,
            "<tr><td>{} ({})</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td><td>{:.1}</td><td>{}</td><td>{}</td></tr>",
            ch.name(),
            if ch.unit().is_empty() {
                "0–1"
            } else {
                ch.unit()
            },
            f.max_abs,
            f.p95_abs,
            f.rms,
            f.rate_rms,
            f.tv_per_min,
            opt(f.beyond_linear_fraction, 100.0),
            opt(f.at_limit_s, 1.0)
        );
    }
    s.push_str("</table>\n");
    s
}

/// One span's camera figures as a table row.
fn camera_row(name: &str, f: Option<&CameraFigures>) -> String {
    let Some(f) = f else {
        return format!("<tr><td>{}</td><td colspan=\"7\">none</td></tr>", esc(name));
    };
    let opt = |v: Option<f64>| v.map_or("–".into(), |x| format!("{x:.1}"));
    format!(
        "<tr><td>{}</td><td>{:.1}</td><td>{:.1}</td><td>{}</td><td>{:.0}</td><td>{:.2}</td>\
         <td>{}</td><td>{}</td></tr>",
        esc(name),
        100.0 * f.in_view_fraction,
        100.0 * f.gimbal_limit_fraction,
        opt(f.pixel_offset_rms_px),
        f.slant_range_mean_m,
        f.gsd_mean_m,
        opt(f.geolocation_rms_m),
        opt(f.geolocation_p95_m),
    )
}

/// What the camera saw, for a run with one.
fn camera_table(c: &CameraSummary) -> String {
    let mut s = format!(
        "<h2>Camera</h2><p>{}x{} px, {} deg field of view, {} frames/s; {} detections sent, \
         {} reached the geolocation filter ({} GPS fixes fused, {} dropped late, {} rejected, \
         {} track restarts).</p>\
         <table><tr><th>span</th><th>target in view (%)</th><th>gimbal at a stop (%)</th>\
         <th>pixel offset RMS (px)</th><th>slant range (m)</th><th>GSD (m/px)</th>\
         <th>geolocation RMS (m)</th><th>geolocation p95 (m)</th></tr>",
        c.image_px[0],
        c.image_px[1],
        c.hfov_deg,
        c.frame_rate_hz,
        c.detections_sent,
        c.geolocation.detections,
        c.geolocation.fixes,
        c.geolocation.dropped_late,
        c.geolocation.rejected,
        c.geolocation.restarts,
    );
    s.push_str(&camera_row(
        "after convergence",
        c.after_convergence.as_ref(),
    ));
    s.push_str(&camera_row("after settling", c.after_settling.as_ref()));
    s.push_str(&camera_row("whole run", c.whole_run.as_ref()));
    for l in &c.legs {
        s.push_str(&camera_row(&format!("leg {}", l.leg), l.whole_leg.as_ref()));
    }
    s.push_str("</table>\n");
    s
}

/// An SVG file's markup for inlining (its XML declaration dropped).
pub fn inline_svg(path: &Path) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    let start = text.find("<svg")?;
    Some(text[start..].to_owned())
}

/// What was infeasible and flown anyway, and the flight's hard regimes
/// (`summary.regime`); nothing when there is neither.
fn regime_section(r: &gtt_sim::scenario::feasible::Regime) -> String {
    if r.is_empty() {
        return String::new();
    }
    let mut b = String::from("<h2>Regime</h2>");
    if !r.infeasible.is_empty() {
        b.push_str(
            "<p><b>Flown on purpose outside what the aircraft can fly</b> \
             (<code>allow_infeasible = true</code>); its figures are not the law's:</p><ul>",
        );
        for m in &r.infeasible {
            let _ = write!(b, "<li>{}</li>", esc(m));
        }
        b.push_str("</ul>");
    }
    if !r.notes.is_empty() {
        b.push_str("<p>A hard regime, flown by design:</p><ul>");
        for m in &r.notes {
            let _ = write!(b, "<li>{}</li>", esc(m));
        }
        b.push_str("</ul>");
    }
    b.push('\n');
    b
}

/// A row per physical bound: the figure, what was measured, the bound,
/// the verdict and where the bound comes from.
fn bounds_section(judged: &[crate::verdict::Judged<'_>]) -> String {
    if judged.is_empty() {
        return String::new();
    }
    let met = judged.iter().filter(|j| j.passed()).count();
    let mut s = format!(
        "<h2>Verdicts</h2><p>{met} of {} physical bounds of this scenario met: each derived \
         from the script's radius, speeds, wind, gains and GPS noise and the model's limits \
         (<code>physical</code> in summary.json; the derivation the fidelity suites' \
         <code>[case.physical]</code> bounds come from).</p><table class=\"verdicts\"><tr><th>figure</th>\
         <th>measured</th><th>bound</th><th>verdict</th><th>why this bound</th></tr>",
        judged.len()
    );
    for j in judged {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td>{}<td class=\"why\">{}</td></tr>",
            esc(&j.label()),
            esc(&j.shown()),
            esc(&j.bound_shown()),
            verdict_cell(j),
            esc(&j.bound.why)
        );
    }
    s.push_str("</table>\n");
    s
}

fn verdict_cell(j: &crate::verdict::Judged<'_>) -> String {
    format!(
        "<td class=\"{}\">{}</td>",
        if j.passed() { "pass" } else { "fail" },
        esc(j.verdict())
    )
}

/// The verdicts of what figure `stem` draws, for its caption.
fn figure_verdicts(stem: &str, judged: &[crate::verdict::Judged<'_>]) -> String {
    let mine = crate::verdict::of_figure(stem, judged);
    if mine.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "<table class=\"verdicts\"><tr><th>figure</th><th>measured</th><th>bound</th>\
         <th>verdict</th></tr>",
    );
    for j in mine {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td>{}</tr>",
            esc(&j.label()),
            esc(&j.shown()),
            esc(&j.bound_shown()),
            verdict_cell(j)
        );
    }
    s.push_str("</table>");
    s
}

/// The guards and the link in words.
fn words_section(s: &Summary) -> String {
    let [lost, held] = crate::verdict::link(&s.link);
    format!(
        "<p>Guards: {}.</p><p>Link: {}.<br>{}.</p>\n",
        esc(&crate::verdict::guards(s)),
        esc(&lost),
        esc(&held)
    )
}

/// The report of the run in `dir`, with `summary`.
pub fn run_report(dir: &Path, summary: &Summary) -> String {
    let mut b = provenance_table();
    let _ = writeln!(
        b,
        "<p>Scenario <b>{}</b> on the <b>{}</b> plant, seed {}: {:.1} s of {:.1} s simulated{}; \
         {}.</p>",
        esc(&summary.scenario),
        esc(&summary.plant),
        summary.seed,
        summary.simulated_s,
        summary.duration_s,
        summary
            .stop_reason
            .as_deref()
            .map_or(String::new(), |r| format!(" ({})", esc(r))),
        esc(&format!(
            "converged {}",
            crate::verdict::convergence(&summary.convergence)
        ))
    );
    b.push_str(&words_section(summary));
    let judged = crate::verdict::judge(summary);
    b.push_str(&bounds_section(&judged));
    b.push_str(&regime_section(&summary.regime));
    b.push_str(
        "<h2>Tracking</h2><table><tr><th>span</th><th>y1 RMS (m)</th><th>y1 p95 (m)</th>\
         <th>y1 max (m)</th><th>psi~ RMS (deg)</th><th>psi~ max (deg)</th><th>bank saturated (%)</th></tr>",
    );
    b.push_str(&stats_row(
        "after convergence",
        summary.after_convergence.as_ref(),
    ));
    b.push_str(&stats_row("whole run", summary.whole_run.as_ref()));
    for l in &summary.legs {
        b.push_str(&stats_row(
            &format!(
                "leg {} ({:.0}–{:.0} s), after convergence",
                l.leg, l.start_s, l.end_s
            ),
            l.after_convergence.as_ref(),
        ));
    }
    b.push_str("</table>\n");
    if let Some([level, frac, longest, sat]) = crate::report::bank_beyond(summary) {
        let _ = writeln!(
            b,
            "<p>Bank beyond its limit (|φ| &gt; {level:.1}°): {:.2} % of the time, longest \
             {longest:.1} s; the bank reference at its limit {:.1} % (whole run).</p>",
            100.0 * frac,
            100.0 * sat
        );
    }
    b.push_str("<h2>Surfaces (every plant step)</h2>");
    b.push_str(&surfaces_table(&summary.surfaces.whole_run));
    if let Some(c) = &summary.camera {
        b.push_str(&camera_table(c));
    }
    let mut figs: Vec<_> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.extension().is_some_and(|x| x == "svg")
                && p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("fig"))
        })
        .collect();
    figs.sort();
    b.push_str("<h2>Figures</h2>\n");
    if figs.is_empty() {
        b.push_str("<p>No figures were drawn (draw them with <code>gtt plot</code>).</p>\n");
    }
    for f in figs {
        if let Some(svg) = inline_svg(&f) {
            let name = f
                .file_stem()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let _ = writeln!(
                b,
                "<figure>{svg}<figcaption>{}{}</figcaption></figure>",
                esc(&name),
                figure_verdicts(&name, &judged)
            );
        }
    }
    match std::fs::read_to_string(dir.join("script-as-flown.toml")) {
        Ok(script) => {
            let _ = writeln!(b, "<h2>The script</h2><pre>{}</pre>", esc(&script));
        }
        Err(_) => b.push_str("<h2>The script</h2><p>Not kept with this run.</p>\n"),
    }
    page(&format!("gtt run: {}", summary.scenario), &b)
}

/// One check of a suite, for its report.
pub struct CheckLine<'a> {
    /// The case (its run folder's name).
    pub case: &'a str,
    /// The check.
    pub name: &'a str,
    /// Passed.
    pub passed: bool,
    /// The bound and the measured value, or the failure's message.
    pub detail: &'a str,
}

/// The report of a fidelity suite: every check with its verdict, bound and
/// measured value, each case linked to its run's own report.
/// `extra` is appended as it is (the history section, already HTML).
pub fn suite_report(
    suite: &str,
    checks: &[CheckLine<'_>],
    dirs: &[(String, bool)],
    extra: &str,
) -> String {
    let failed = checks.iter().filter(|c| !c.passed).count();
    let mut b = provenance_table();
    let _ = writeln!(
        b,
        "<p>{} checks, <span class=\"{}\">{failed} failed</span>.</p>",
        checks.len(),
        if failed == 0 { "pass" } else { "fail" }
    );
    let mut cases: Vec<&str> = Vec::new();
    for c in checks {
        if !cases.contains(&c.case) {
            cases.push(c.case);
        }
    }
    for case in cases {
        let _ = write!(b, "<h2>{}</h2>", esc(case));
        if let Some((dir, link)) = dirs
            .iter()
            .find(|(d, has)| *has && (d == case || d.starts_with(&format!("{case}-"))))
            .and_then(|(d, _)| Some((d, href(&[d, "report.html"])?)))
        {
            let _ = write!(
                b,
                "<p><a href=\"{link}\">the run's report ({})</a></p>",
                esc(dir)
            );
        }
        b.push_str(
            "<table><tr><th>check</th><th>verdict</th><th>bound and measured, or why</th></tr>",
        );
        for c in checks.iter().filter(|c| c.case == case) {
            let _ = write!(
                b,
                "<tr><td>{}</td><td class=\"{}\">{}</td><td>{}</td></tr>",
                esc(c.name),
                if c.passed { "pass" } else { "fail" },
                if c.passed { "pass" } else { "FAIL" },
                esc(c.detail).replace('\n', "<br>")
            );
        }
        b.push_str("</table>\n");
    }
    b.push_str(extra);
    page(&format!("gtt fidelity: {suite}"), &b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_the_page_is_whole() {
        assert_eq!(esc("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
        let p = page("x<y", "<p>b</p>");
        assert!(p.starts_with("<!DOCTYPE html>") && p.trim_end().ends_with("</html>"));
        assert!(p.contains("<title>x&lt;y</title>"));
        assert!(
            !p.contains("http://") && !p.contains("https://"),
            "no network"
        );
    }

    /// A suite's report with hostile case and check names (and a run
    /// folder of that name): a real HTML tokenizer finds only the report's
    /// own elements and attributes, the names come back as text, and the
    /// link to a case's run is relative, with no scheme.
    #[test]
    fn hostile_names_in_a_suite_report_stay_text() {
        use crate::escape::html::tests::{HOSTILE, tags, texts};
        let lines: Vec<CheckLine<'_>> = HOSTILE
            .iter()
            .map(|h| CheckLine {
                case: h,
                name: h,
                passed: false,
                detail: h,
            })
            .collect();
        let dirs: Vec<(String, bool)> = HOSTILE.iter().map(|h| ((*h).to_owned(), true)).collect();
        let page = suite_report(HOSTILE[0], &lines, &dirs, "");
        let own = [
            "html", "head", "meta", "title", "style", "body", "h1", "table", "tr", "th", "td", "p",
            "span", "h2", "a", "br",
        ];
        let text = texts(&page);
        for (tag, attrs) in tags(&page) {
            assert!(own.contains(&tag.as_str()), "<{tag}> came from a name");
            for (k, v) in attrs {
                assert!(
                    ["lang", "charset", "class", "colspan", "href"].contains(&k.as_str()),
                    "<{tag} {k}>"
                );
                if k == "href" {
                    assert!(!v.contains(':') && v.ends_with("/report.html"), "href {v}");
                }
            }
        }
        for h in HOSTILE {
            assert!(text.contains(h), "{h} shown as text");
        }
    }
}
