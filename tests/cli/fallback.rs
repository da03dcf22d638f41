//! The lost-comm fallback that survives a poor link: `[link.lost_comm]
//! mode = "predicted-target"` keeps the law flying onboard on the target
//! dead-reckoned from its last estimate, for at most `horizon_s`.

use crate::support::{TempDir, fly_6dof, script};

fn with_lost_comm(mode_lines: &str) -> String {
    let text = std::fs::read_to_string(script("link_outage.toml")).unwrap();
    let t = text.replace(
        "[link.lost_comm]\n",
        &format!("[link.lost_comm]\n{mode_lines}"),
    );
    assert!(mode_lines.is_empty() || t != text);
    t
}

/// The outage script's 10 s outage (the hold ends 5 s into it). With the
/// predicted target the UAV stays on the circle through it; with a 1 s
/// horizon the target data are already too old when lost-comm begins, so
/// the flight is the fixed point's, exactly.
#[test]
fn predicted_target_fallback_holds_the_circle_within_its_horizon_only() {
    let dir = TempDir::new("fallback");
    let fixed = fly_6dof(dir.path(), "fixed", &with_lost_comm(""));
    let short = fly_6dof(
        dir.path(),
        "short",
        &with_lost_comm("mode = \"predicted-target\"\nhorizon_s = 1.0\n"),
    );
    let long = fly_6dof(
        dir.path(),
        "long",
        &with_lost_comm("mode = \"predicted-target\"\nhorizon_s = 60.0\n"),
    );
    let after_outage = |s: &serde_json::Value| s["after_convergence"]["y1_max_m"].as_f64().unwrap();
    // Every reference written before the outage ends (310 s; the first
    // packet after it arrives 0.4 s later) is the fixed point's, bit for
    // bit: through the hold and the lost-comm loiter the 1 s horizon has
    // nothing young enough to predict from. After it the two differ by
    // design: the first packet back brings a fresh target, which the
    // predicted mode flies while the watchdog is still recovering. (The
    // whole run's y1 maximum compared equal only while it fell in the
    // approach; with the shaped bank reference it falls after the outage.)
    let commands = |name: &str| -> Vec<String> {
        std::fs::read_to_string(dir.path().join(name).join("commands.csv"))
            .unwrap()
            .lines()
            .filter(|l| {
                l.split(',')
                    .next()
                    .and_then(|t| t.parse::<f64>().ok())
                    .is_some_and(|t| t < 310.0)
            })
            .map(str::to_owned)
            .collect()
    };
    let (fixed_refs, short_refs) = (commands("fixed"), commands("short"));
    // The loiter's own references are among them: lost-comm begins 5 s
    // after the last packet before the outage (about 304.9 s), and every
    // reference written after 301 s and before 310 s is the loiter's (the
    // packets sent before 300 s have all arrived by 300.5 s, and the hold
    // writes none). The loiter may write a single one: it joins its
    // circle at the bank limit, turning the circle's way.
    let t_of = |l: &String| l.split(',').next().unwrap().parse::<f64>().unwrap();
    assert!(
        fixed_refs.iter().any(|l| t_of(l) >= 301.0),
        "no reference in the lost-comm span"
    );
    assert_eq!(short_refs, fixed_refs, "a 1 s horizon is the fixed point");
    assert_eq!(
        fixed["link"]["lost_comm_entries"],
        short["link"]["lost_comm_entries"]
    );
    assert_eq!(
        fixed["link"]["lost_comm_entries"],
        long["link"]["lost_comm_entries"]
    );
    assert!(
        after_outage(&long) < after_outage(&fixed),
        "predicted {:.1} m, fixed point {:.1} m",
        after_outage(&long),
        after_outage(&fixed)
    );
}

/// The goal the project set for the fallback (a requirement) on
/// `scripts/poor_link.toml` (1.5 s latency, ~15 % bursty loss, 9–12 s
/// outages), as written: y₁ p95 after 200 s ≤ 80 m, and the turn never
/// reverses at a wrap. The seed's autopilot on the same link (fixed point,
/// one packet to recover, no compensation or commitment) is shown to fail
/// it, so the bound can fail.
#[test]
fn poor_link_fallback_meets_its_y1_goal_without_turn_reversals() {
    let dir = TempDir::new("poor-link");
    let text = std::fs::read_to_string(script("poor_link.toml")).unwrap();
    let fallback = fly_6dof(dir.path(), "fallback", &text);
    let seed_text = text
        .replace("mode = \"predicted-target\"", "mode = \"fixed-point\"")
        // The predicted mode's own horizon goes with it: the fixed-point
        // loiter has none, and a script giving one is refused.
        .replace("horizon_s = 60.0\n", "")
        .replace("recovery_packets = 3", "recovery_packets = 1")
        .replace(
            "latency_compensation = true",
            "latency_compensation = false",
        )
        .replace("turn_commitment = true", "turn_commitment = false");
    assert_ne!(seed_text, text);
    let seed = fly_6dof(dir.path(), "seed", &seed_text);
    // 80 m: the goal as set (a requirement); the window is the script's
    // [metrics] settle_s (200 s), which the reversal count below shares.
    let settle_s = gtt_sim::scenario::parse_str(&text, &script("poor_link.toml"))
        .unwrap()
        .metrics
        .settle_s;
    let p95 = |s: &serde_json::Value| s["after_settling"]["y1_p95_m"].as_f64().unwrap();
    assert!(
        p95(&fallback) <= 80.0,
        "y1 p95 after 200 s {:.1} m",
        p95(&fallback)
    );
    assert!(
        p95(&seed) > 80.0,
        "the seed's autopilot: {:.1} m",
        p95(&seed)
    );
    // Turn reversals at the wrap: the applied bank reference changing sign
    // between log rows while |psi~| > 150 deg (within 30° of the ±180°
    // wrap, where the two turn directions are nearly equally short), after
    // settle_s.
    let reversals = |name: &str| -> usize {
        let mut r = csv::Reader::from_path(dir.path().join(name).join("log.csv")).unwrap();
        let h = r.headers().unwrap().clone();
        let col = |n: &str| h.iter().position(|c| c == n).unwrap();
        let (t, psi, bank) = (col("t_s"), col("psi_tilde_rad"), col("bank_cmd_rad"));
        let mut prev: Option<f64> = None;
        let mut n = 0;
        for row in r.records() {
            let row = row.unwrap();
            let (Ok(tt), Ok(p), Ok(b)) = (
                row[t].parse::<f64>(),
                row[psi].parse::<f64>(),
                row[bank].parse::<f64>(),
            ) else {
                prev = None;
                continue;
            };
            if tt > settle_s && p.abs() > 150f64.to_radians() {
                if prev.is_some_and(|q| q * b < 0.0) {
                    n += 1;
                }
                prev = Some(b);
            } else {
                prev = None;
            }
        }
        n
    };
    assert_eq!(reversals("fallback"), 0);
    assert!(
        reversals("seed") > 0,
        "the seed's autopilot never reversed: the count is untested"
    );
}
