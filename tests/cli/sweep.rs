//! `gtt sweep`: shards, restart, failures, merge.

use crate::support::{TempDir, repo, run, stderr, stdout};

fn write_sweep(dir: &std::path::Path, values: &str) -> std::path::PathBuf {
    let base = repo().join("scripts/sweeps/ratio_base.toml");
    let f = dir.join("sweep.toml");
    std::fs::write(
        &f,
        format!(
            "base = \"{}\"\nplant = \"kinematic\"\nduration_s = 250\n[[parameter]]\nfield = [\"target.speed_mps\", \"target.leg[0].speed_mps\"]\nvalues = [{values}]\n[[parameter]]\nfield = \"guidance.law\"\nvalues = [\"moving-path\", \"lgvf\"]\n",
            base.display()
        ),
    )
    .unwrap();
    f
}

#[test]
fn sweep_shards_restart_record_failures_and_merge() {
    let dir = TempDir::new("sweep");
    // −5 m/s is not a valid speed: those runs fail and are recorded.
    let f = write_sweep(dir.path(), "0.0, 9.0, -5.0");
    let out = dir.path().join("out");
    let o = run(&[
        "sweep",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "1/2",
    ]);
    // Shard 1 of 2 holds runs 0, 2, 4: r0004 (−5 m/s, moving-path) fails.
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("2 flown, 0 skipped (done before), 1 failed"),
        "{}",
        stdout(&o)
    );
    let err = std::fs::read_to_string(out.join("runs/r0004/error.txt")).unwrap();
    assert!(
        err.contains("target.speed_mps") && err.contains("must be in [0, 60]"),
        "{err}"
    );
    // Shard 2 of 2 into the same folder; then the whole sweep again: only
    // the failed runs fly again.
    let o = run(&[
        "sweep",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "2/2",
    ]);
    assert!(
        stdout(&o).contains("2 flown, 0 skipped (done before), 1 failed"),
        "{}",
        stdout(&o)
    );
    let o = run(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(
        stdout(&o).contains("0 flown, 4 skipped (done before), 2 failed"),
        "{}",
        stdout(&o)
    );
    // An interrupted run (summary incomplete) is flown again.
    let s = out.join("runs/r0001/summary.json");
    let text = std::fs::read_to_string(&s)
        .unwrap()
        .replace("\"complete\": true", "\"complete\": false");
    std::fs::write(&s, text).unwrap();
    let o = run(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(stdout(&o).contains("1 flown, 3 skipped"), "{}", stdout(&o));

    let o = run(&["sweep", "merge", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let merged = std::fs::read_to_string(out.join("merged.csv")).unwrap();
    // The header and one row per run: 3 speeds × 2 laws, the two failed
    // (−5 m/s) runs included.
    assert_eq!(merged.lines().count(), 1 + 3 * 2, "{merged}");
    assert!(
        merged.lines().next().unwrap().contains("guidance.law") && merged.contains(",lgvf,"),
        "{merged}"
    );
    assert_eq!(merged.matches("failed: ").count(), 2, "{merged}");
    assert!(out.join("sweep_target_leg_0__speed_mps.png").exists());
}

#[test]
fn a_malformed_sweep_names_file_line_and_field() {
    let dir = TempDir::new("sweepbad");
    let f = dir.path().join("bad_sweep.toml");
    std::fs::write(
        &f,
        "base = \"nope.toml\"\ndesign = \"random\"\n[[parameter]]\nfield = \"a\"\n",
    )
    .unwrap();
    let o = run(&[
        "sweep",
        f.to_str().unwrap(),
        "--out",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("bad_sweep.toml:1:") && e.contains("field `base`: file not found"),
        "{e}"
    );
    assert!(
        e.contains("bad_sweep.toml:2:") && e.contains("must be grid or lhs"),
        "{e}"
    );
    assert!(
        e.contains("parameter[0]") && e.contains("needs `values"),
        "{e}"
    );
}

/// A slot freed by a short run is refilled at once, not when the oldest
/// run ends: with two jobs, a day-long run first and two short ones after
/// it, the third run finishes long before the first. (The short ones fly
/// past the base's `settle_s = 200`: a flight that ends before it would be
/// refused, having nothing to settle.)
#[test]
fn a_freed_slot_is_refilled_at_once() {
    let dir = TempDir::new("pool");
    let base = repo().join("scripts/sweeps/ratio_base.toml");
    let f = dir.path().join("sweep.toml");
    std::fs::write(
        &f,
        format!(
            "base = \"{}\"\nplant = \"kinematic\"\n[[parameter]]\nfield = \"duration_s\"\nvalues = [86400, 300, 300]\n",
            base.display()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = run(&[
        "sweep",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let done = |run: &str| {
        std::fs::metadata(out.join("runs").join(run).join("summary.json"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let (long, third) = (done("r0000"), done("r0002"));
    let ahead = long.duration_since(third).unwrap_or_default();
    assert!(
        ahead > std::time::Duration::from_millis(200),
        "the third run ended {ahead:?} before the day-long first"
    );
    // Sweep runs draw no figures unless asked.
    assert!(!out.join("runs/r0001/fig07_tracks.png").exists());
    assert!(out.join("runs/r0001/log.csv").exists());
}
