//! `gtt sweep`: shards, restart, failures, merge.

use std::path::{Path, PathBuf};

use crate::support::{TempDir, repo, run, stderr, stdout, sweep_into};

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
    let f = write_sweep(dir.path(), "0.0, 9.0, 4.5");
    let out = dir.path().join("out");
    // Runs 4 and 5 (4.5 m/s) fail as they fly: a folder stands where
    // their log.csv would be replaced (a fault no check before the flight
    // can see; a value the script refuses is refused before any flight).
    for r in ["r0004", "r0005"] {
        std::fs::create_dir_all(out.join("runs").join(r).join("log.csv")).unwrap();
    }
    let o = sweep_into(&f, &out, &["--shard", "1/2"]);
    // Shard 1 of 2 holds runs 0, 2, 4: r0004 (4.5 m/s, moving-path) fails.
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("2 flown, 0 skipped (done before), 1 failed"),
        "{}",
        stdout(&o)
    );
    let err = std::fs::read_to_string(out.join("runs/r0004/error.txt")).unwrap();
    assert!(err.contains("log.csv"), "{err}");
    // Shard 2 of 2 into the same folder; then the whole sweep again: only
    // the failed runs fly again.
    let o = sweep_into(&f, &out, &["--shard", "2/2"]);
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
    // (4.5 m/s) runs included.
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
    let o = sweep_into(&f, &dir.path().join("o"), &[]);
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

/// A parameter's fields: each swept by one parameter only (else one value
/// would silently override the other), at least one, and never `name`
/// (each run is named by the sweep, which would replace it).
#[test]
fn a_field_swept_twice_none_or_the_name_is_refused() {
    let dir = TempDir::new("sweepfields");
    let f = dir.path().join("fields.toml");
    let base = repo().join("scripts/sweeps/ratio_base.toml");
    std::fs::write(
        &f,
        format!(
            "base = {:?}\nplant = \"kinematic\"\n\
             [[parameter]]\nfield = \"seed\"\nvalues = [1]\n\
             [[parameter]]\nfield = [\"guidance.g1\", \"seed\"]\nvalues = [2]\n\
             [[parameter]]\nfield = []\nvalues = [3]\n\
             [[parameter]]\nfield = \"name\"\nvalues = [\"x\"]\n",
            base.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = dir.path().join("o");
    let o = run(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for (field, says) in [
        ("parameter[1].field", "`seed` is also set by parameter[0]"),
        ("parameter[2].field", "names no field"),
        ("parameter[3].field", "`name` cannot be swept"),
    ] {
        assert!(
            e.lines()
                .any(|l| l.contains("fields.toml:") && l.contains(field) && l.contains(says)),
            "{field}: {says} in\n{e}"
        );
    }
    assert!(!out.join("runs").exists());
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
    let o = sweep_into(&f, &out, &["--jobs", "2"]);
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

/// `ratio_base.toml` without the line `drop`, into `dir`: a base that does
/// not set a field a sweep then sets.
fn base_without(dir: &Path, drop: &str) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("scripts/sweeps/ratio_base.toml")).unwrap();
    let kept: String = text
        .lines()
        .filter(|l| l.trim() != drop)
        .map(|l| format!("{l}\n"))
        .collect();
    assert_ne!(kept, text, "{drop:?} is not in the base");
    let p = dir.join("base.toml");
    std::fs::write(&p, kept).unwrap();
    p
}

/// A sweep file `body` (after `base = …`) into `dir`.
fn sweep_file(dir: &Path, base: &Path, body: &str) -> PathBuf {
    let f = dir.join("sweep.toml");
    std::fs::write(
        &f,
        format!("base = {:?}\n{body}", base.display().to_string()),
    )
    .unwrap();
    f
}

/// Integers swept stay integers: a seed and a packet count the base does
/// not set fly as written (every run, its summary's seed the run's); a
/// float for an integer field is refused before any run starts, at the
/// sweep file's value.
#[test]
fn integer_fields_are_swept_as_integers() {
    let dir = TempDir::new("sweepint");
    let base = base_without(dir.path(), "seed = 31");
    let f = sweep_file(
        dir.path(),
        &base,
        // 300 s: past the base's settle_s of 200 s, which a flight may not end before.
        "plant = \"kinematic\"\nduration_s = 300\n[[parameter]]\nfield = \"seed\"\nvalues = [1, 2]\n\
         [[parameter]]\nfield = \"link.recovery_packets\"\nvalues = [1, 3]\n",
    );
    let out = dir.path().join("out");
    let o = sweep_into(&f, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("4 flown, 0 skipped (done before), 0 failed"),
        "{}",
        stdout(&o)
    );
    for (r, seed) in [("r0000", 1), ("r0001", 1), ("r0002", 2), ("r0003", 2)] {
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("runs").join(r).join("summary.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(s["seed"], seed, "{r}");
    }
    // 2.0 where the schema takes an integer: refused at the value, with
    // how to write it, and nothing started.
    let f = sweep_file(
        dir.path(),
        &base,
        "plant = \"kinematic\"\n[[parameter]]\nfield = \"seed\"\nvalues = [1, 2.0]\n",
    );
    let out = dir.path().join("out-float");
    let o = sweep_into(&f, &out, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("sweep.toml:5:")
            && e.contains("field `parameter[0].values[1]`")
            && e.contains("seed = 2")
            && e.contains("write the value without a point"),
        "{e}"
    );
    assert!(!e.contains("values[0]"), "{e}");
    assert!(!out.exists(), "a refused sweep made its folder");
}

/// The whole design is checked before the first flight: a plant that does
/// not exist, a negative duration, a Latin hypercube of 10¹¹ samples (no
/// 800 GB allocation), a value the script refuses, each located in the
/// sweep file, exit 2, nothing started or written.
#[test]
fn a_sweep_is_checked_whole_before_any_flight() {
    let dir = TempDir::new("sweepcheck");
    let base = repo().join("scripts/sweeps/ratio_base.toml");
    let speed = "[[parameter]]\nfield = \"target.speed_mps\"\n";
    let cases = [
        (
            format!("plant = \"warp\"\n{speed}values = [1.0]\n"),
            "field `plant`: \"warp\" is not a plant",
        ),
        (
            format!("duration_s = -5\n{speed}values = [1.0]\n"),
            "field `duration_s`: = -5: must be in (0, 86400] s",
        ),
        (
            format!("design = \"lhs\"\nsamples = 100000000000\n{speed}range = [0, 9]\n"),
            "field `samples`: the sweep has 100000000000 runs; at most 100000",
        ),
        (
            format!("{speed}values = [0.0, 9.0, -5.0]\n"),
            "field `parameter[0].values[2]`: target.speed_mps = -5: field `target.speed_mps`: = -5: must be in [0, 60]",
        ),
        (
            format!("{speed}range = [-5, 9]\nsteps = 3\n"),
            "field `parameter[0].range`: target.speed_mps = -5: field `target.speed_mps`",
        ),
    ];
    for (body, said) in cases {
        let f = sweep_file(dir.path(), &base, &body);
        let out = dir.path().join("out");
        let started = std::time::Instant::now();
        let o = sweep_into(&f, &out, &[]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{body}: {e}");
        assert!(e.contains("sweep.toml:") && e.contains(said), "{body}: {e}");
        assert!(
            !e.contains("panicked") && !e.contains("memory allocation"),
            "{e}"
        );
        assert!(!out.exists(), "{body}: a refused sweep made its folder");
        assert!(started.elapsed().as_secs() < 20, "{body}: it flew");
    }
}

/// A run's status is its own outputs': an error.txt an earlier attempt
/// left in a run that has since finished (two sweeps raced into one
/// folder before it was held) neither fails the merge nor flies it again.
#[test]
fn a_stale_error_does_not_fail_a_finished_run() {
    let dir = TempDir::new("sweepstale");
    let f = write_sweep(dir.path(), "0.0");
    let out = dir.path().join("out");
    let o = sweep_into(&f, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::write(
        out.join("runs/r0001/error.txt"),
        "gtt fly exited with exit status: 2: error: output folder … is in use by another gtt run",
    )
    .unwrap();
    let o = sweep_into(&f, &out, &[]);
    assert!(
        stdout(&o).contains("0 flown, 2 skipped (done before), 0 failed"),
        "{}",
        stdout(&o)
    );
    let o = run(&["sweep", "merge", out.to_str().unwrap()]);
    assert!(
        stdout(&o).contains("merged 2 runs (0 failed)"),
        "{}",
        stdout(&o)
    );
    let merged = std::fs::read_to_string(out.join("merged.csv")).unwrap();
    assert_eq!(merged.matches(",ok").count(), 2, "{merged}");
}

/// Whether the flight into `dir` is under way: its partial log has rows
/// on disk (the writer's first 64 KiB flushed).
fn flying(dir: &Path) -> bool {
    std::fs::metadata(dir.join(".log.partial.csv")).is_ok_and(|m| m.len() > 0)
}

/// Waits (up to a minute, for a loaded machine) until the flights into
/// `dirs` are all under way; returns their folders.
pub(crate) fn wait_flying(dirs: &[PathBuf]) -> Vec<PathBuf> {
    let start = std::time::Instant::now();
    while !dirs.iter().all(|d| flying(d)) && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    for d in dirs {
        assert!(flying(d), "no flight under way in {}", d.display());
    }
    dirs.to_vec()
}

/// The PID a `gtt fly` recorded in its folder's lock.
pub(crate) fn flight_pid(dir: &Path) -> u32 {
    std::fs::read_to_string(dir.join(".gtt.lock"))
        .unwrap()
        .trim()
        .parse()
        .unwrap()
}

/// Whether process `pid` exists and is not a zombie.
pub(crate) fn alive(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            s.rsplit(')')
                .next()
                .map(|r| r.trim_start().starts_with('Z'))
        })
        .is_some_and(|zombie| !zombie)
}

/// Kills the processes still alive when dropped, so that a failed
/// assertion leaves no day-long flight behind.
#[derive(Default)]
pub(crate) struct KillOnDrop(pub(crate) Vec<u32>);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        for pid in self.0.iter().filter(|p| alive(**p)) {
            let _ = std::process::Command::new("kill")
                .args(["-KILL", &pid.to_string()])
                .status();
        }
    }
}

/// Sends `sig` (`TERM`, `INT`, `HUP`) to `pid`.
pub(crate) fn kill(pid: u32, sig: &str) {
    let ok = std::process::Command::new("kill")
        .args([format!("-{sig}"), pid.to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

/// A sweep of day-long kinematic flights, two at a time, started into
/// `out`: the first two runs are short and finish (300 s, past the base's
/// `settle_s` of 200 s, which a shorter flight may not end before), the
/// other two fly until stopped.
fn long_sweep(dir: &Path, out: &Path) -> (PathBuf, std::process::Child) {
    let base = repo().join("scripts/sweeps/ratio_base.toml");
    let f = sweep_file(
        dir,
        &base,
        "plant = \"kinematic\"\n[[parameter]]\nfield = [\"duration_s\", \"target.leg[0].duration_s\"]\n\
         values = [300, 300, 86400, 86400]\n",
    );
    let child = crate::support::gtt()
        .args([
            "sweep",
            f.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "2",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    (f, child)
}

/// SIGTERM to a sweep reaches both of its flights: each stops and is
/// reaped (no orphan), the sweep exits 143 saying where the finished runs
/// are; meanwhile a second sweep into its folder is refused naming it.
/// The same command again goes on where it stopped (no stale lock), and
/// SIGINT stops it likewise (130).
#[test]
fn a_stopped_sweep_stops_its_flights_and_goes_on() {
    let dir = TempDir::new("sweepsig");
    let out = dir.path().join("out");
    let (f, sweep) = long_sweep(dir.path(), &out);
    let mut guard = KillOnDrop(vec![sweep.id()]);
    let runs = out.join("runs");
    let long = [runs.join("r0002"), runs.join("r0003")];
    let flights: Vec<u32> = wait_flying(&long).iter().map(|d| flight_pid(d)).collect();
    guard.0.extend(&flights);
    let second = sweep_into(&f, &out, &[]);
    let e = stderr(&second);
    assert_eq!(second.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&out.display().to_string()) && e.contains(&format!("PID {}", sweep.id())),
        "{e}"
    );
    kill(sweep.id(), "TERM");
    let o = sweep.wait_with_output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(143), "{e}");
    assert!(
        e.contains("interrupted by SIGTERM")
            && e.contains(&runs.display().to_string())
            && e.contains("run the same command again to go on"),
        "{e}"
    );
    for pid in &flights {
        assert!(!alive(*pid), "flight {pid} outlived its sweep");
    }
    for r in ["r0002", "r0003"] {
        let s = std::fs::read_to_string(runs.join(r).join("summary.json")).unwrap();
        assert!(
            s.contains("\"complete\": false") && s.contains("interrupted by SIGTERM"),
            "{s}"
        );
        assert!(
            !runs.join(r).join("error.txt").exists(),
            "{r}: a stopped run is not failed"
        );
    }
    // Again: the two finished runs are skipped, the two stopped fly again.
    let (_, again) = long_sweep(dir.path(), &out);
    guard.0.push(again.id());
    let flights: Vec<u32> = wait_flying(&long).iter().map(|d| flight_pid(d)).collect();
    guard.0.extend(&flights);
    kill(again.id(), "INT");
    let o = again.wait_with_output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{e}");
    assert!(
        e.contains("2 to fly, 2 already done") && e.contains("interrupted by SIGINT"),
        "{e}"
    );
    for pid in &flights {
        assert!(!alive(*pid), "flight {pid} outlived its sweep");
    }
}

/// SIGKILL to a sweep (no handler can pass it on) still ends its flights:
/// each was told to die with its parent, so none flies on as an orphan
/// holding its folder's lock, and the rerun finds nothing in use.
#[test]
fn a_killed_sweep_leaves_no_flight_behind() {
    let dir = TempDir::new("sweepkill");
    let out = dir.path().join("out");
    let (_, mut sweep) = long_sweep(dir.path(), &out);
    let mut guard = KillOnDrop(vec![sweep.id()]);
    let runs = out.join("runs");
    let long = [runs.join("r0002"), runs.join("r0003")];
    let flights: Vec<u32> = wait_flying(&long).iter().map(|d| flight_pid(d)).collect();
    guard.0.extend(&flights);
    kill(sweep.id(), "KILL");
    sweep.wait().unwrap();
    let start = std::time::Instant::now();
    while flights.iter().any(|p| alive(*p)) && start.elapsed().as_secs() < 10 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    for pid in &flights {
        assert!(!alive(*pid), "flight {pid} outlived its killed sweep");
    }
}

/// `--jobs 0` would start no flight and wait for ever: every batch
/// command refuses it as bad input, saying what is allowed.
#[test]
fn no_jobs_at_a_time_is_refused() {
    for cmd in [&["sweep", "x.toml"][..], &["tune", "x.toml"], &["fidelity"]] {
        let o = run(&[cmd, &["--jobs", "0"]].concat());
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}: {e}");
        assert!(
            e.contains("--jobs") && e.contains("at least 1"),
            "{cmd:?}: {e}"
        );
    }
}
