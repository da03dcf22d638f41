//! The figures README.md quotes for the paper flight, each held to a fresh
//! run within its last digit (the quote is the fresh figure rounded to the
//! digits it shows). The kinematic quotes are checked in the default run,
//! beside the flights that measure them (tests/cli/paper_flight.rs). The
//! 6-DOF ones are checked nightly: the case `paper_flight_readme` of
//! tests/fidelity/nightly.toml flies the paper flight and bounds each
//! figure to its quote's last digit, and the test here, in the default run,
//! checks that those bounds are the README's quotes, so that neither can
//! change without the other.

use crate::support::repo;

/// A number README.md quotes: the `nth` number (0 first) after the text
/// `anchor`, where the summary has it at `key`, in the README's unit
/// (`scale` times the summary's).
pub struct Quote {
    pub anchor: &'static str,
    pub nth: usize,
    pub key: &'static str,
    pub scale: f64,
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The 6-DOF paper flight's quotes (scripts/paper_flight_test.toml as it
/// is; the camera row is the same flight watched, equal bit for bit).
pub const SIXDOF: [Quote; 17] = {
    const fn q(anchor: &'static str, nth: usize, key: &'static str, scale: f64) -> Quote {
        Quote {
            anchor,
            nth,
            key,
            scale,
        }
    }
    const ROW: &str = "| IMM, the default (`scripts/paper_flight_test.toml` as it is) |";
    const TUNE: &str = "On the paper flight alone (`runs/tune/compare/`): y₁ RMS after";
    const PLACED: &str = "| law on the ground (the seed's) |";
    const CAMERA: &str = "| GPS fixes, IMM (the paper flight, camera watching) |";
    const TURN: &str = "noisy 3G target estimate through the default IMM, seed/seed";
    const Y1: &str = "after_convergence.y1_rms_m";
    const PSI: &str = "after_convergence.psi_tilde_rms_rad";
    const TV: &str = "surfaces.whole_run.aileron.tv_per_min";
    const RATE: &str = "surfaces.whole_run.aileron.rate_rms";
    const P95: &str = "after_convergence.y1_p95_m";
    [
        q(ROW, 0, Y1, 1.0),
        q(ROW, 1, P95, 1.0),
        q(ROW, 2, PSI, DEG),
        q(ROW, 3, TV, 1.0),
        q(ROW, 4, RATE, 1.0),
        q(TUNE, 0, Y1, 1.0),
        q(TUNE, 2, "convergence.time_s", 1.0),
        q(TUNE, 4, PSI, DEG),
        q(TUNE, 6, TV, 1.0),
        q(TUNE, 8, RATE, 1.0),
        q(PLACED, 0, Y1, 1.0),
        q(PLACED, 1, PSI, DEG),
        q(CAMERA, 0, Y1, 1.0),
        q(CAMERA, 1, P95, 1.0),
        q(CAMERA, 2, PSI, DEG),
        q(CAMERA, 3, TV, 1.0),
        q(TURN, 0, Y1, 1.0),
    ]
};

/// The quoted number and half a unit of its last digit.
pub fn quoted(anchor: &str, nth: usize) -> (f64, f64) {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    // The README wraps its lines: an anchor matches across a line break
    // (and a list item's indentation).
    let flatten = |t: &str| t.split_whitespace().collect::<Vec<_>>().join(" ");
    let flat = flatten(&readme);
    let flat_anchor = flatten(anchor);
    let at = flat
        .find(&flat_anchor)
        .unwrap_or_else(|| panic!("README.md no longer says {anchor:?}"));
    let rest = &flat[at + flat_anchor.len()..];
    let mut numbers = Vec::new();
    let mut cur = String::new();
    for c in rest.chars() {
        if c.is_ascii_digit() || (c == '.' && !cur.is_empty() && !cur.contains('.')) {
            cur.push(c);
        } else if !cur.is_empty() {
            numbers.push(cur.trim_end_matches('.').to_owned());
            cur.clear();
            if numbers.len() > nth {
                break;
            }
        }
    }
    let text = numbers
        .get(nth)
        .unwrap_or_else(|| panic!("no number {nth} after {anchor:?}"));
    let decimals = text.split_once('.').map_or(0, |(_, d)| d.len());
    let half = 0.5 * 10f64.powi(-i32::try_from(decimals).unwrap());
    (text.parse().unwrap(), half)
}

/// Panics unless the README's `nth` number after `anchor` is `fresh`
/// rounded to the digits it shows.
pub fn assert_quoted(anchor: &str, nth: usize, fresh: f64) {
    let (q, half) = quoted(anchor, nth);
    assert!(
        (fresh - q).abs() <= half * (1.0 + 1e-9),
        "README.md quotes {q} after {anchor:?}; a fresh run gives {fresh:.4}"
    );
}

/// The nightly case that holds the 6-DOF quotes.
const CASE: &str = "paper_flight_readme";

#[test]
fn the_nightly_suite_bounds_each_sixdof_quote_to_its_last_digit() {
    let suite: toml::Table = toml::from_str(
        &std::fs::read_to_string(repo().join("tests/fidelity/nightly.toml")).unwrap(),
    )
    .unwrap();
    let case = suite["case"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"].as_str() == Some(CASE))
        .unwrap_or_else(|| panic!("tests/fidelity/nightly.toml has no case {CASE}"));
    assert_eq!(
        case["script"].as_str(),
        Some("../../scripts/paper_flight_test.toml")
    );
    assert_eq!(case["plant"].as_str(), Some("jsbsim"));
    assert!(
        case.get("duration_s").is_none(),
        "the quotes are of the whole flight"
    );
    let bounds = case["regression"].as_table().unwrap();
    let mut wanted = std::collections::BTreeMap::new();
    for q in &SIXDOF {
        let (v, half) = quoted(q.anchor, q.nth);
        let want = [(v - half) / q.scale, (v + half) / q.scale];
        if let Some(other) = wanted.insert(q.key, want) {
            assert!(
                (other[0] - want[0]).abs() <= 1e-9 && (other[1] - want[1]).abs() <= 1e-9,
                "README.md quotes {} twice, as {} and {v} (after {:?})",
                q.key,
                (other[0] + other[1]) / 2.0 * q.scale,
                q.anchor
            );
        }
    }
    let lines: Vec<String> = wanted
        .iter()
        .map(|(k, [lo, hi])| format!("\"{k}\" = [{lo:.10}, {hi:.10}]"))
        .collect();
    for (k, [lo, hi]) in &wanted {
        let got: Vec<f64> = bounds
            .get(*k)
            .and_then(|b| b.as_array())
            .map(|b| b.iter().filter_map(toml::Value::as_float).collect())
            .unwrap_or_default();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(
            got.len() == 2 && close(got[0], *lo) && close(got[1], *hi),
            "{CASE}'s regression bound on {k} is {got:?}, the README's quote gives [{lo}, {hi}]; \
             the case's bounds:\n{}",
            lines.join("\n")
        );
    }
    assert_eq!(
        bounds.len(),
        wanted.len(),
        "{CASE} bounds what the README does not quote"
    );
}
