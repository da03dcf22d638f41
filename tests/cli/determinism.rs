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
fn same_script_and_seed_give_identical_logs() {
    let (a, b, c) = (
        TempDir::new("det-a"),
        TempDir::new("det-b"),
        TempDir::new("det-c"),
    );
    let la = fly("11", &a);
    let lb = fly("11", &b);
    let lc = fly("12", &c);
    assert!(la.len() > 100_000, "log too small: {} bytes", la.len());
    assert!(la == lb, "same seed, different logs");
    assert!(la != lc, "a different seed must change the noisy run");
    let sa = std::fs::read(a.path().join("summary.json")).unwrap();
    let sb = std::fs::read(b.path().join("summary.json")).unwrap();
    assert_eq!(sa, sb);
}
