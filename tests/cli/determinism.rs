//! Same script and seed: the same log, byte for byte. Another seed: another
//! log (so the test can fail). The paper flight runs on its default plant,
//! the 6-DOF JSBSim one.

use crate::support::{TempDir, run, script};

fn fly(seed: &str, dir: &TempDir) -> Vec<u8> {
    let s = script("paper_flight_test.toml");
    let o = run(&[
        "fly",
        s.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
        "--seed",
        seed,
    ]);
    assert!(o.status.success(), "{}", crate::support::stderr(&o));
    std::fs::read(dir.path().join("log.csv")).unwrap()
}

#[test]
fn a_flight_is_reproducible_for_a_seed_and_changes_with_it() {
    let (a, b, c) = (
        TempDir::new("det-a"),
        TempDir::new("det-b"),
        TempDir::new("det-c"),
    );
    let la = fly("11", &a);
    let lb = fly("11", &b);
    let lc = fly("12", &c);
    // A whole flight's log, so that the comparisons below mean something:
    // a header and one row per 1/log_rate_hz over duration_s (the
    // script's), both ends included (was `> 100_000` bytes).
    let sc = gtt_sim::scenario::load(&script("paper_flight_test.toml")).unwrap();
    let rows = (sc.duration_s * sc.log_rate_hz).round() as usize + 1;
    let lines = la.iter().filter(|&&b| b == b'\n').count();
    assert_eq!(lines, 1 + rows, "log of {} bytes", la.len());
    assert!(la == lb, "same seed, different logs");
    assert!(la != lc, "a different seed must change the noisy run");
    let sa = std::fs::read(a.path().join("summary.json")).unwrap();
    let sb = std::fs::read(b.path().join("summary.json")).unwrap();
    assert_eq!(sa, sb);
}
