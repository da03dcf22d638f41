//! The trade-off front: the evaluations no other beats on both of two
//! figures (both minimised), sorted along the first; and the figures'
//! summary paths in words, for the front's axes.

/// The indices of the points of `points` (x, y) that no other point
/// dominates (≤ on both and < on one), sorted by x; of equal points, the
/// first is kept. Non-finite points are never on the front.
pub fn nondominated(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].0.is_finite() && points[i].1.is_finite())
        .collect();
    // Along x, then y, then first come: a sweep keeping each point that
    // lowers the best y seen so far.
    order.sort_by(|&a, &b| {
        points[a]
            .0
            .total_cmp(&points[b].0)
            .then(points[a].1.total_cmp(&points[b].1))
            .then(a.cmp(&b))
    });
    let mut front = Vec::new();
    let mut best_y = f64::INFINITY;
    for i in order {
        if points[i].1 < best_y {
            best_y = points[i].1;
            front.push(i);
        }
    }
    front
}

/// A summary metric's path (`after_settling.y1_rms_m`,
/// `surfaces.whole_run.aileron.tv_per_min`) in words with its unit, for an
/// axis title ("y1 RMS, after settling (m)", "aileron travel per minute,
/// whole run (deg/min)"); a path it does not know is kept, its
/// underscores as spaces.
pub fn metric_words(path: &str) -> String {
    let parts: Vec<&str> = path.split('.').collect();
    if let ["surfaces", scope, channel, figure] = parts.as_slice() {
        let unit = if *channel == "throttle" { "" } else { "deg" };
        let (what, unit) = surface_figure(figure, unit);
        return titled(&format!("{channel} {what}"), Some(scope), &unit);
    }
    match parts.as_slice() {
        [scope, field] => {
            let (what, unit) = field_words(field);
            titled(&what, Some(scope), unit)
        }
        _ => path.replace('_', " "),
    }
}

/// `what`, its scope in words after a comma, and its unit in brackets.
fn titled(what: &str, scope: Option<&&str>, unit: &str) -> String {
    let scope = scope.map_or(String::new(), |s| format!(", {}", s.replace('_', " ")));
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" ({unit})")
    };
    format!("{what}{scope}{unit}")
}

/// A surface figure's words and unit, the channel's unit being `unit`.
fn surface_figure(figure: &str, unit: &str) -> (String, String) {
    let per = |suffix: &str| {
        if unit.is_empty() {
            format!("1{suffix}")
        } else {
            format!("{unit}{suffix}")
        }
    };
    let (what, unit) = match figure {
        "max_abs" => ("peak |deflection|", unit.to_owned()),
        "p95_abs" => ("95th percentile of |deflection|", unit.to_owned()),
        "rms" => ("RMS", unit.to_owned()),
        "rate_rms" => ("RMS rate", per("/s")),
        "tv_per_min" => ("travel per minute", per("/min")),
        "beyond_linear_fraction" => ("fraction of time beyond the linear range", String::new()),
        "at_limit_fraction" => ("fraction of time at the travel limit", String::new()),
        "at_limit_s" => ("time at the travel limit", "s".to_owned()),
        "at_rate_limit_fraction" => ("fraction of time at the rate limit", String::new()),
        "integral" if unit.is_empty() => ("integral", "throttle·s".to_owned()),
        "integral" => ("integral", per("·s")),
        other => return (other.replace('_', " "), String::new()),
    };
    (what.to_owned(), unit)
}

/// An error statistic's words and unit, from its name's suffix.
fn field_words(field: &str) -> (String, &'static str) {
    const UNITS: [(&str, &str); 5] = [
        ("_m", "m"),
        ("_s", "s"),
        ("_rad", "rad"),
        ("_deg", "deg"),
        ("_mps", "m/s"),
    ];
    let (stem, unit) = UNITS
        .iter()
        .find_map(|(suffix, unit)| Some((field.strip_suffix(suffix)?, *unit)))
        .unwrap_or((field, ""));
    let words = stem
        .split('_')
        .map(|w| match w {
            "rms" => "RMS",
            "p95" => "95th percentile",
            "tilde" => "~",
            other => other,
        })
        .collect::<Vec<_>>()
        .join(" ")
        .replace(" ~", "~");
    (words, unit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metric_paths_read_as_words_with_units() {
        assert_eq!(
            metric_words("after_settling.y1_rms_m"),
            "y1 RMS, after settling (m)"
        );
        assert_eq!(
            metric_words("surfaces.whole_run.aileron.tv_per_min"),
            "aileron travel per minute, whole run (deg/min)"
        );
        assert_eq!(
            metric_words("surfaces.whole_run.throttle.integral"),
            "throttle integral, whole run (throttle·s)"
        );
        assert_eq!(
            metric_words("after_convergence.psi_tilde_max_rad"),
            "psi~ max, after convergence (rad)"
        );
        assert_eq!(
            metric_words("after_settling.bank_saturation_fraction"),
            "bank saturation fraction, after settling"
        );
        assert_eq!(metric_words("a.b.c"), "a.b.c");
    }

    /// Checks the sweep against the definition, pair by pair.
    fn by_definition(p: &[(f64, f64)]) -> Vec<usize> {
        let dominates =
            |a: (f64, f64), b: (f64, f64)| a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1);
        let mut v: Vec<usize> = (0..p.len())
            .filter(|&i| p[i].0.is_finite() && p[i].1.is_finite())
            .filter(|&i| !(0..p.len()).any(|j| j != i && dominates(p[j], p[i])))
            // Of exact duplicates, the first only.
            .filter(|&i| !(0..i).any(|j| p[j] == p[i]))
            .collect();
        v.sort_by(|&a, &b| p[a].0.total_cmp(&p[b].0));
        v
    }

    #[test]
    fn the_front_is_what_nothing_dominates() {
        let p = [
            (1.0, 5.0),
            (2.0, 3.0),
            (2.5, 3.5), // dominated by (2, 3)
            (3.0, 1.0),
            (4.0, 1.0), // dominated by (3, 1)
            (0.5, 9.0),
            (2.0, 3.0), // a duplicate
            (f64::NAN, 0.0),
        ];
        assert_eq!(nondominated(&p), vec![5, 0, 1, 3]);
        assert_eq!(nondominated(&p), by_definition(&p));
    }

    #[test]
    fn agrees_with_the_definition_on_scattered_points() {
        let mut rng = gtt_sim::rng::Rng::stream(9, "front-test");
        for _ in 0..50 {
            let p: Vec<(f64, f64)> = (0..40)
                .map(|_| {
                    // Coarse values, so ties on one axis happen.
                    (
                        (rng.uniform() * 10.0).round(),
                        (rng.uniform() * 10.0).round(),
                    )
                })
                .collect();
            assert_eq!(nondominated(&p), by_definition(&p), "{p:?}");
        }
    }
}
