//! A run's figures judged by its scenario's physical bounds (kept in its
//! `summary.json` as `physical`, derived by
//! [`gtt_sim::scenario::bounds::physical`], the derivation the fidelity
//! suites' `[case.physical]` bounds come from), and the words the printed
//! table and report.html use for what a bare figure does not say: the
//! convergence criterion, the link, the guards and the hold.

use gtt_sim::field_path::FieldPath;
use gtt_sim::records::summary::{Convergence, LinkSummary, Summary};
use gtt_sim::scenario::bounds::PhysicalBound;

/// The number at the dotted `path` of a summary's JSON `value`, if it has
/// one there (a run that never converged has no figure after convergence).
pub fn figure(value: &serde_json::Value, path: &str) -> Option<f64> {
    FieldPath::parse(path)
        .ok()
        .and_then(|p| p.get_json(value).and_then(serde_json::Value::as_f64))
}

/// One bound and what the run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged<'a> {
    /// The bound.
    pub bound: &'a PhysicalBound,
    /// The figure, where the summary has it.
    pub value: Option<f64>,
}

impl Judged<'_> {
    /// Whether the figure is there and within its bound.
    pub fn passed(&self) -> bool {
        self.value
            .is_some_and(|v| (0.0..=self.bound.max).contains(&v))
    }

    /// `pass`, `FAIL`, or why there is no figure to judge.
    pub fn verdict(&self) -> &'static str {
        match self.value {
            Some(_) if self.passed() => "pass",
            Some(_) => "FAIL",
            None if self.bound.path.contains("after_convergence") => "FAIL (never converged)",
            None => "not measured",
        }
    }

    /// What the figure is, in words with its unit.
    pub fn label(&self) -> String {
        label(&self.bound.path)
    }

    /// The measured figure, in the label's unit.
    pub fn shown(&self) -> String {
        let (_, unit, k) = unit(&self.bound.path);
        self.value
            .map_or_else(|| "none".to_owned(), |v| format!("{:.2} {unit}", k * v))
    }

    /// The bound, in the label's unit.
    pub fn bound_shown(&self) -> String {
        let (_, unit, k) = unit(&self.bound.path);
        format!("<= {:.2} {unit}", k * self.bound.max)
    }
}

/// Every physical bound of `s` with its figure.
pub fn judge(s: &Summary) -> Vec<Judged<'_>> {
    let value = s.to_value();
    s.physical
        .iter()
        .map(|b| Judged {
            bound: b,
            value: figure(&value, &b.path),
        })
        .collect()
}

/// The figure's last field: its name, its unit and the factor from the
/// summary's SI value (fractions as %, radians as degrees).
fn unit(path: &str) -> (&str, &'static str, f64) {
    let field = path.rsplit('.').next().unwrap_or(path);
    if field.ends_with("_fraction") {
        (field.trim_end_matches("_fraction"), "%", 100.0)
    } else if let Some(f) = field.strip_suffix("_rad") {
        (f, "deg", 1f64.to_degrees())
    } else if let Some(f) = field.strip_suffix("_m") {
        (f, "m", 1.0)
    } else if let Some(f) = field.strip_suffix("_s") {
        (f, "s", 1.0)
    } else {
        (field, "", 1.0)
    }
}

/// `path` in words: `legs[0].after_convergence.y1_rms_m` is
/// "leg 0: y1 RMS after convergence".
fn label(path: &str) -> String {
    let (field, _, _) = unit(path);
    let what = match field {
        "y1_rms" => "y1 RMS".to_owned(),
        "y1_max" => "y1 max".to_owned(),
        "psi_tilde_rms" => "psi~ RMS".to_owned(),
        "bank_saturation" => "bank at its limit".to_owned(),
        "altitude_error_max" => "altitude error max".to_owned(),
        "beyond_linear" => "beyond its linear range".to_owned(),
        "at_limit" => "at its travel stop".to_owned(),
        "at_rate_limit" => "at its servo's rate limit".to_owned(),
        "beyond_limit" => "beyond its limit".to_owned(),
        "beyond_limit_longest" => "beyond its limit, longest stretch".to_owned(),
        f => f.replace('_', " "),
    };
    let mut parts = path.split('.');
    match parts.next() {
        Some(leg) if leg.starts_with("legs[") => {
            let k = leg.trim_start_matches("legs[").trim_end_matches(']');
            format!("leg {k}: {what} after convergence")
        }
        Some("surfaces") => {
            let surface = parts.nth(1).unwrap_or_default();
            // A fraction is of the flight's time; a stretch is in seconds.
            if path.ends_with("_fraction") {
                format!("{surface} {what} (time)")
            } else {
                format!("{surface} {what}")
            }
        }
        Some("after_convergence") => format!("{what} after convergence"),
        _ => what,
    }
}

/// The convergence criterion in words, read from the summary.
pub fn criterion(c: &Convergence) -> String {
    format!(
        "|y1| <= {} m and |psi~| <= {} deg held for {} s",
        c.y1_bound_m,
        round(c.psi_tilde_bound_rad.to_degrees()),
        c.hold_s
    )
}

/// A number read back through a conversion, without its rounding noise
/// (10 deg, not 10.000000000000002).
fn round(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// When the run converged, by which criterion, and how much of the time
/// after it the errors were outside it again.
pub fn convergence(c: &Convergence) -> String {
    match (c.time_s, c.outside_after_fraction) {
        (Some(t), Some(f)) => format!(
            "at {t:.1} s ({}); after it {:.1} % of the samples are outside that again",
            criterion(c),
            100.0 * f
        ),
        (Some(t), None) => format!("at {t:.1} s ({})", criterion(c)),
        (None, _) => format!("never ({})", criterion(c)),
    }
}

/// The link in words: each direction's packets lost, the time the
/// autopilot held its last command and the lost-communication loiter.
pub fn link(l: &LinkSummary) -> [String; 2] {
    [
        format!(
            "downlink (aircraft -> ground): {} of {} packets lost; uplink (ground -> aircraft): \
             {} of {} lost",
            l.downlink.lost, l.downlink.sent, l.uplink.lost, l.uplink.sent
        ),
        format!(
            "hold (no fresh command, the last one kept) {:.1} s in all; lost-comm loiter \
             {:.1} s ({} times), recovering {:.1} s",
            l.hold_s, l.lost_comm_s, l.lost_comm_entries, l.recovering_s
        ),
    ]
}

/// The guards in words: which of the law's guards acted (and in how many
/// of its evaluations), or that none did.
pub fn guards(s: &Summary) -> String {
    let acted: Vec<String> = s
        .guards
        .iter()
        .filter(|(_, v)| **v > 0)
        .map(|(k, v)| format!("{k} in {v}"))
        .collect();
    if acted.is_empty() {
        format!(
            "none acted in the {} law evaluations (a guard floors or clamps the law where \
             its formula breaks down: UAV over the target, target outrunning it, wind as \
             strong as the airspeed)",
            s.law_evaluations
        )
    } else {
        format!(
            "acted: {} of the {} law evaluations (each floors or clamps the law where its \
             formula breaks down)",
            acted.join(", "),
            s.law_evaluations
        )
    }
}

/// The bounds that apply to what figure `stem` (`fig10_errors`) draws.
pub fn of_figure<'a>(stem: &str, judged: &'a [Judged<'a>]) -> Vec<&'a Judged<'a>> {
    let keys: &[&str] = match stem.split('_').next().unwrap_or_default() {
        "fig07" => &["y1_"],
        "fig08" => &["surfaces."],
        "fig10" => &["y1_", "psi_tilde"],
        "fig12" => &["bank_saturation"],
        "fig15" => &["altitude"],
        _ => &[],
    };
    judged
        .iter()
        .filter(|j| keys.iter().any(|k| j.bound.path.contains(k)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bound(path: &str, max: f64) -> PhysicalBound {
        PhysicalBound {
            path: path.into(),
            max,
            why: "w".into(),
        }
    }

    /// A figure within its bound passes, one above fails, a missing one
    /// after convergence fails as never converged; labels and units read
    /// as words.
    #[test]
    fn figures_are_judged_and_named() {
        let mut s = Summary::example();
        s.after_convergence.as_mut().unwrap().y1_rms_m = 12.0;
        s.physical = vec![
            bound("after_convergence.y1_rms_m", 18.7),
            bound("legs[0].after_convergence.y1_rms_m", 1.0),
            bound("surfaces.whole_run.aileron.at_rate_limit_fraction", 0.01),
            bound("legs[7].after_convergence.y1_max_m", 100.0),
        ];
        s.legs[0].after_convergence.as_mut().unwrap().y1_rms_m = 2.0;
        let j = judge(&s);
        let v: Vec<&str> = j.iter().map(Judged::verdict).collect();
        assert_eq!(v, ["pass", "FAIL", "pass", "FAIL (never converged)"]);
        assert_eq!(j[0].label(), "y1 RMS after convergence");
        assert_eq!(j[1].label(), "leg 0: y1 RMS after convergence");
        assert_eq!(j[2].label(), "aileron at its servo's rate limit (time)");
        assert_eq!(
            (j[0].shown(), j[0].bound_shown()),
            ("12.00 m".into(), "<= 18.70 m".into())
        );
        assert_eq!(j[2].bound_shown(), "<= 1.00 %");
        assert_eq!(of_figure("fig08_surfaces", &j).len(), 1);
        assert_eq!(of_figure("fig10_errors", &j).len(), 3);
    }

    /// The bank's stretch beyond its limit is in seconds, not a share of
    /// the time.
    #[test]
    fn the_bank_s_longest_stretch_reads_in_seconds() {
        let b = bound("surfaces.whole_run.bank.beyond_limit_longest_s", 0.5);
        let j = Judged {
            bound: &b,
            value: Some(0.25),
        };
        assert_eq!(j.label(), "bank beyond its limit, longest stretch");
        assert_eq!(
            (j.shown(), j.bound_shown()),
            ("0.25 s".into(), "<= 0.50 s".into())
        );
        let f = bound("surfaces.whole_run.bank.beyond_limit_fraction", 0.0);
        assert_eq!(label(&f.path), "bank beyond its limit (time)");
    }

    #[test]
    fn the_criterion_and_the_link_read_as_words() {
        let mut s = Summary::example();
        s.convergence.y1_bound_m = 10.0;
        s.convergence.psi_tilde_bound_rad = 10f64.to_radians();
        s.convergence.hold_s = 20.0;
        s.convergence.time_s = Some(93.5);
        s.convergence.outside_after_fraction = Some(0.371);
        assert_eq!(
            convergence(&s.convergence),
            "at 93.5 s (|y1| <= 10 m and |psi~| <= 10 deg held for 20 s); after it 37.1 % of \
             the samples are outside that again"
        );
        s.link.downlink.lost = 21;
        s.link.downlink.sent = 821;
        let [l, _] = link(&s.link);
        assert!(
            l.starts_with("downlink (aircraft -> ground): 21 of 821 packets lost"),
            "{l}"
        );
        assert!(guards(&s).starts_with("none acted"), "{}", guards(&s));
    }
}
