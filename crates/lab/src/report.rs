//! The short summary `gtt fly` prints.

use std::fmt::Write as _;

use gtt_sim::records::summary::{ErrorStats, Summary};

/// The figures a report shows of error statistics, in its units: y₁ RMS,
/// p95 and max (m), ψ̃ RMS and max (deg), bank saturation (%).
pub fn shown(s: &ErrorStats) -> [f64; 6] {
    [
        s.y1_rms_m,
        s.y1_p95_m,
        s.y1_max_m,
        s.psi_tilde_rms_rad.to_degrees(),
        s.psi_tilde_max_rad.to_degrees(),
        100.0 * s.bank_saturation_fraction,
    ]
}

fn stats_line(s: &ErrorStats) -> String {
    let [rms, p95, max, prms, pmax, sat] = shown(s);
    format!(
        "y1 rms {rms:6.2} m  p95 {p95:6.2} m  max {max:6.2} m | psi~ rms {prms:5.2} deg  max {pmax:6.2} deg | bank sat {sat:5.1} %"
    )
}

/// The attitude beside the command, over the whole run: the level the bank
/// counts as beyond its limit at (the script's limit plus
/// [`gtt_sim::records::surfaces::BANK_LIMIT_TOLERANCE_DEG`], deg), the
/// fraction of the time and the longest stretch (s) past it, and the
/// fraction of samples with the bank reference at its limit; `None` for a
/// summary without the bank's figures (written before gtt measured them).
pub fn bank_beyond(s: &Summary) -> Option<[f64; 4]> {
    let b = s.surfaces.whole_run.bank.as_ref()?;
    Some([
        s.frame.bank_limit_deg + gtt_sim::records::surfaces::BANK_LIMIT_TOLERANCE_DEG,
        b.beyond_limit_fraction?,
        b.beyond_limit_longest_s?,
        s.whole_run
            .as_ref()
            .map_or(0.0, |w| w.bank_saturation_fraction),
    ])
}

fn bank_line(s: &Summary) -> Option<String> {
    let [level, frac, longest, sat] = bank_beyond(s)?;
    Some(format!(
        "|phi| > {level:.1} deg {:.2} % of the time, longest {longest:.1} s | reference at the limit {:.1} % (whole run)",
        100.0 * frac,
        100.0 * sat
    ))
}

/// The camera's line: after convergence if the tracking converged, else
/// over the whole run.
fn camera_line(c: &gtt_sim::records::camera::CameraSummary) -> String {
    let (span, f) = match (&c.after_convergence, &c.whole_run) {
        (Some(a), _) => ("after convergence", a),
        (None, Some(w)) => ("whole run", w),
        (None, None) => return "no frames".to_owned(),
    };
    let geo = f
        .geolocation_rms_m
        .map_or("none".to_owned(), |g| format!("{g:.2} m"));
    format!(
        "in view {:.1} %, gimbal at a stop {:.1} %, slant range {:.0} m, GSD {:.2} m/px, geolocation RMS {geo} ({span})",
        100.0 * f.in_view_fraction,
        100.0 * f.gimbal_limit_fraction,
        f.slant_range_mean_m,
        f.gsd_mean_m,
    )
}

/// The table, as text.
pub fn table(s: &Summary) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "scenario   {} ({} plant, seed {})",
        s.scenario, s.plant, s.seed
    );
    let _ = writeln!(
        o,
        "simulated  {:.1} s of {:.1} s{}",
        s.simulated_s,
        s.duration_s,
        s.stop_reason
            .as_deref()
            .map(|r| format!(" ({r})"))
            .unwrap_or_default()
    );
    let _ = writeln!(
        o,
        "converged  {}",
        crate::verdict::convergence(&s.convergence)
    );
    if let Some(a) = &s.after_convergence {
        let _ = writeln!(o, "after convergence  {}", stats_line(a));
    }
    if let Some(w) = &s.whole_run {
        let _ = writeln!(o, "whole run          {}", stats_line(w));
    }
    if let Some(b) = bank_line(s) {
        let _ = writeln!(o, "bank       {b}");
    }
    let _ = writeln!(o, "guards     {}", crate::verdict::guards(s));
    let [lost, held] = crate::verdict::link(&s.link);
    let _ = writeln!(o, "link       {lost}\n           {held}");
    if let Some(c) = &s.camera {
        let _ = writeln!(o, "camera     {}", camera_line(c));
    }
    for m in &s.regime.infeasible {
        let _ = writeln!(
            o,
            "INFEASIBLE flown on purpose (allow_infeasible = true): {m}"
        );
    }
    for m in &s.regime.notes {
        let _ = writeln!(o, "regime     {m}");
    }
    if s.legs.len() > 1 {
        legs_table(s, &mut o);
    }
    bounds_table(s, &mut o);
    o
}

/// Each physical bound of the run's scenario with its figure and verdict,
/// and how many were met.
fn bounds_table(s: &Summary, o: &mut String) {
    let judged = crate::verdict::judge(s);
    if judged.is_empty() {
        return;
    }
    let met = judged.iter().filter(|j| j.passed()).count();
    let _ = writeln!(
        o,
        "bounds     {met} of {} physical bounds of this scenario met (summary.json `physical`: \
         derived from its radius, speeds, wind, gains, GPS noise and the model's limits)",
        judged.len()
    );
    let w = judged.iter().map(|j| j.label().len()).max().unwrap_or(0);
    for j in &judged {
        let _ = writeln!(
            o,
            "  {:<22} {:<w$} {:>10} {:>12}",
            j.verdict(),
            j.label(),
            j.shown(),
            j.bound_shown()
        );
    }
}

/// A row per target leg: its span and its errors after convergence.
fn legs_table(s: &Summary, o: &mut String) {
    let _ = writeln!(
        o,
        "leg   start     end   y1 rms   y1 max  psi~ rms  bank sat   (after convergence)"
    );
    for leg in &s.legs {
        match &leg.after_convergence {
            Some(a) => {
                let _ = writeln!(
                    o,
                    "{:>3} {:7.1} {:7.1} {:7.2} m {:6.1} m {:6.2} deg {:7.1} %",
                    leg.leg,
                    leg.start_s,
                    leg.end_s,
                    a.y1_rms_m,
                    a.y1_max_m,
                    a.psi_tilde_rms_rad.to_degrees(),
                    100.0 * a.bank_saturation_fraction
                );
            }
            None => {
                let _ = writeln!(
                    o,
                    "{:>3} {:7.1} {:7.1}   (before convergence)",
                    leg.leg, leg.start_s, leg.end_s
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every part of a summary has its line, and a run of several legs its
    /// table.
    #[test]
    fn the_table_has_a_line_per_part() {
        let s = Summary::example();
        let t = table(&s);
        for head in [
            "scenario ",
            "simulated ",
            "converged ",
            "bank ",
            "guards ",
            "link ",
        ] {
            assert!(t.lines().any(|l| l.starts_with(head)), "{head} in\n{t}");
        }
        // Words, not bare figures: the criterion, the link's directions.
        assert!(t.contains("held for"), "{t}");
        assert!(t.contains("downlink (aircraft -> ground)"), "{t}");
        assert!(
            t.lines().any(|l| l.starts_with("after convergence ")),
            "the span named whole, not a bare `after`:\n{t}"
        );
        assert_eq!(shown(s.whole_run.as_ref().unwrap()).len(), 6);
    }

    /// A scenario's bounds are listed with each figure and verdict.
    #[test]
    fn the_table_judges_each_bound() {
        let mut s = Summary::example();
        s.after_convergence.as_mut().unwrap().y1_rms_m = 30.0;
        s.physical = vec![gtt_sim::scenario::bounds::PhysicalBound {
            path: "after_convergence.y1_rms_m".into(),
            max: 18.7,
            why: String::new(),
        }];
        let t = table(&s);
        let line = t
            .lines()
            .find(|l| l.contains("y1 RMS after convergence"))
            .unwrap();
        assert!(
            line.contains("FAIL") && line.contains("30.00 m") && line.contains("<= 18.70 m"),
            "{t}"
        );
        assert!(
            t.contains("0 of 1 physical bounds of this scenario met"),
            "{t}"
        );
    }
}
