//! Runs that are safe unattended and many at once: one run per output
//! folder, outputs whole or absent, the signals schedulers send, exit codes
//! that say whose fault a failure was, bad inputs refused before anything
//! is written.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::support::{TempDir, gtt, run, script, stderr};

/// `gtt fly SCRIPT --plant kinematic --out OUT`.
fn fly_kinematic(script: &Path, out: &Path) -> Output {
    run(&[
        "fly",
        script.to_str().unwrap(),
        "--plant",
        "kinematic",
        "--out",
        out.to_str().unwrap(),
    ])
}

/// `still_target.toml` with `edit` applied, written into `dir`.
fn edited(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(script("still_target.toml")).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, edit(text)).unwrap();
    p
}

/// A day-long kinematic flight (many seconds of wall time), started into
/// `out`.
fn long_flight(dir: &Path, out: &Path) -> Child {
    let long = edited(dir, "long.toml", |t| {
        t.replace("duration_s = 600", "duration_s = 86400")
    });
    gtt()
        .args(["fly", long.to_str().unwrap(), "--plant", "kinematic"])
        .args(["--out", out.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits until the run is under way: its partial log has rows on disk
/// (the writer's first 64 KiB flushed, some hundred rows), however slowly
/// a loaded machine starts the process.
fn wait_for_log(out: &Path) {
    let partial = out.join(".log.partial.csv");
    let start = Instant::now();
    while std::fs::metadata(&partial).map_or(0, |m| m.len()) == 0
        && start.elapsed() < Duration::from_secs(60)
    {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        std::fs::metadata(&partial).is_ok_and(|m| m.len() > 0),
        "the run never wrote a row"
    );
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([format!("-{sig}"), child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// No file of `out` is left under a temporary name.
fn no_partials(out: &Path) {
    let partial: Vec<String> = std::fs::read_dir(out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial"))
        .collect();
    assert!(partial.is_empty(), "left behind: {partial:?}");
}

#[test]
fn each_stop_signal_keeps_whole_rows_and_the_summary() {
    for (sig, code) in [("INT", 130), ("TERM", 143), ("HUP", 129)] {
        let dir = TempDir::new("sig");
        let out = dir.path().join("run");
        let child = long_flight(dir.path(), &out);
        wait_for_log(&out);
        signal(&child, sig);
        let o = child.wait_with_output().unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "SIG{sig}: {e}");
        assert!(
            e.contains(&format!("interrupted by SIG{sig} at t =")) && e.contains("log.csv"),
            "SIG{sig}: {e}"
        );
        let log = std::fs::read_to_string(out.join("log.csv")).unwrap();
        let rows = log.lines().count() - 1;
        // Some rows (the writer flushed its first 64 KiB, some hundred rows,
        // before the signal; 10 is a floor well below that) and not the
        // whole day's: 86 400 s at the script's 10 Hz, both ends, is
        // 864 001 rows.
        let day = 86_400.0
            * gtt_sim::scenario::load(&script("still_target.toml"))
                .unwrap()
                .log_rate_hz;
        assert!(
            rows > 10 && rows < day as usize + 1,
            "SIG{sig}: {rows} rows"
        );
        // Every row written is whole, and every buffered row was flushed:
        // the log reaches the time the summary says the run stopped at.
        assert!(log.ends_with('\n'));
        let s = summary(&out);
        assert_eq!(s["complete"], false, "SIG{sig}");
        let reason = s["stop_reason"].as_str().unwrap();
        assert!(
            reason.starts_with(&format!("interrupted by SIG{sig}")),
            "{reason}"
        );
        let last_t: f64 = log
            .lines()
            .last()
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let end = s["simulated_s"].as_f64().unwrap();
        let rate = s["log_rate_hz"].as_f64().unwrap();
        assert!(
            (0.0..=1.0 / rate + 1e-9).contains(&(end - last_t)),
            "SIG{sig}: log ends at {last_t} s, run at {end} s"
        );
        no_partials(&out);
    }
}

#[test]
fn a_second_run_into_a_folder_in_use_fails_at_once_naming_the_holder() {
    let dir = TempDir::new("lock");
    let out = dir.path().join("run");
    let first = long_flight(dir.path(), &out);
    wait_for_log(&out);
    let s = script("still_target.toml");
    let started = Instant::now();
    let o = run(&[
        "fly",
        s.to_str().unwrap(),
        "--plant",
        "kinematic",
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    let waited = started.elapsed();
    signal(&first, "INT");
    let first = first.wait_with_output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&out.display().to_string()) && e.contains(&format!("PID {}", first_pid(&e))),
        "{e}"
    );
    // "At once": the lock is tried, not waited on; a refusal that waited
    // would wait for the day-long first run. 10 s allows for a loaded
    // machine's process start-up (a refused run does nothing else).
    assert!(waited < Duration::from_secs(10), "it waited {waited:?}");
    // The first run was not disturbed: its log is one run's, in order.
    assert_eq!(first.status.code(), Some(130), "{}", stderr(&first));
    let log = std::fs::read_to_string(out.join("log.csv")).unwrap();
    let mut last = f64::NEG_INFINITY;
    for line in log.lines().skip(1) {
        let t: f64 = line.split(',').next().unwrap().parse().unwrap();
        assert!(t > last, "time goes back from {last} to {t}");
        last = t;
    }
    assert_eq!(summary(&out)["seed"], 2);
}

/// The PID the message names (checked to be a number).
fn first_pid(e: &str) -> u32 {
    e.split("PID ")
        .nth(1)
        .and_then(|r| r.split(|c: char| !c.is_ascii_digit()).next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no PID in: {e}"))
}

/// The racing runs' length, s (`--duration`).
const RACE_S: u32 = 120;

#[test]
fn concurrent_forced_runs_never_mix_their_logs() {
    // Two runs with different seeds into one folder at once: exactly one
    // flies, the other is refused; the log is whole and one seed's.
    let dir = TempDir::new("race");
    let out = dir.path().join("run");
    let s = script("still_target.toml");
    for _ in 0..3 {
        let spawn = |seed: &str| {
            gtt()
                .args(["fly", s.to_str().unwrap(), "--plant", "kinematic"])
                .args(["--out", out.to_str().unwrap(), "--force", "--seed", seed])
                .args(["--duration", &RACE_S.to_string()])
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (a, b) = (spawn("11"), spawn("12"));
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        let codes = [a.status.code(), b.status.code()];
        let ok = codes.iter().filter(|c| **c == Some(0)).count();
        let refused = codes.iter().filter(|c| **c == Some(2)).count();
        // Both may succeed one after the other; never both at once.
        assert!(
            ok + refused == 2 && ok >= 1,
            "{codes:?}: {} / {}",
            stderr(&a),
            stderr(&b)
        );
        let sum = summary(&out);
        let seed = sum["seed"].as_u64().unwrap();
        let sole = |o: &Output| o.status.code() == Some(0);
        assert!(
            (seed == 11 && sole(&a)) || (seed == 12 && sole(&b)),
            "summary of seed {seed}"
        );
        let log = std::fs::read_to_string(out.join("log.csv")).unwrap();
        let rate = sum["log_rate_hz"].as_f64().unwrap();
        // The header, then rows at 0, 1/rate, …, RACE_S.
        let rows = (f64::from(RACE_S) * rate).round() as usize + 1;
        assert_eq!(log.lines().count(), 1 + rows, "rows of one run");
    }
}

#[test]
fn a_start_that_fails_on_an_input_names_the_field() {
    let dir = TempDir::new("trim");
    for v in ["5.0", "80.0"] {
        let p = edited(dir.path(), "slow.toml", |t| {
            t.replace("airspeed_mps = 18.0", &format!("airspeed_mps = {v}"))
        });
        let out = dir.path().join(format!("run{v}"));
        let o = run(&[
            "fly",
            p.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--duration",
            "5",
        ]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{v}: {e}");
        assert!(
            e.contains("slow.toml:") && e.contains("field `aircraft.airspeed_mps`"),
            "{v}: {e}"
        );
        assert!(!out.join("log.csv").exists());
    }
}

#[test]
fn bad_csvs_are_refused_before_anything_is_written() {
    let dir = TempDir::new("csv");
    let cases = [
        // A fix 1e12 m from the last.
        (
            "t_s,north_m,east_m\n0,0,0\n1,1e12,0\n2,0,0\n",
            "track.csv:3:",
            "m/s",
        ),
        (
            "t_s,north_m,east_m\n0,0,0\n1,oops,0\n",
            "track.csv:3:",
            "north_m",
        ),
        ("t_s,north_m,east_m\n", "track.csv:1:", "no data rows"),
    ];
    for (csv, place, what) in cases {
        std::fs::write(dir.path().join("track.csv"), csv).unwrap();
        let text = std::fs::read_to_string(script("replay_track.toml"))
            .unwrap()
            .replace("data/winding_road_track.csv", "track.csv");
        let p = dir.path().join("track.toml");
        std::fs::write(&p, text).unwrap();
        let out = dir.path().join("run");
        let o = fly_kinematic(&p, &out);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{csv:?}: {e}");
        assert!(e.contains(place) && e.contains(what), "{csv:?}: {e}");
        // Nothing written that would block the corrected rerun.
        assert!(
            !out.join("log.csv").exists() && !out.exists(),
            "{csv:?}: the output folder was created"
        );
        // Said once.
        assert_eq!(e.matches(place).count(), 1, "{e}");
    }
}

#[test]
fn a_duplicate_key_names_the_key_once() {
    let dir = TempDir::new("dup");
    let p = edited(dir.path(), "dup.toml", |t| {
        t.replace(
            "altitude_m = 200.0",
            "altitude_m = 200.0\naltitude_m = 300.0",
        )
    });
    let o = run(&["fly", p.to_str().unwrap(), "--plant", "kinematic"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("field `aircraft.altitude_m`") && e.contains("duplicate key `altitude_m`"),
        "{e}"
    );
    assert_eq!(e.matches("duplicate").count(), 1, "{e}");
}

/// Mounts a tmpfs of `size` at `dir`, if this machine lets the test do so
/// (root, or CI's provisioned runner).
fn small_disk(dir: &Path, size: &str) -> bool {
    let ok = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
        .arg(dir)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must let this test mount a tmpfs (it runs as root)"
        );
        eprintln!("skipped: cannot mount a tmpfs here (not root)");
    }
    ok
}

struct Unmount<'a>(&'a Path);

impl Drop for Unmount<'_> {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.0).status();
    }
}

#[test]
fn a_full_disk_fails_the_run_naming_the_file_and_keeps_whole_rows() {
    // 200 kB: the log does not fit; 3 MiB: the log fits, the figures do not.
    for size in ["200k", "3m"] {
        let dir = TempDir::new("full");
        let out = dir.path().join("disk");
        std::fs::create_dir_all(&out).unwrap();
        if !small_disk(&out, size) {
            return;
        }
        let _unmount = Unmount(&out);
        let s = script("still_target.toml");
        let o = fly_kinematic(&s, &out);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{size}: {e}");
        assert!(
            e.contains(&out.display().to_string()) && e.contains("No space left"),
            "{size}: {e}"
        );
        no_partials(&out);
        // Whatever is under a final name is whole.
        if let Ok(log) = std::fs::read_to_string(out.join("log.csv")) {
            assert!(log.is_empty() || log.ends_with('\n'), "{size}: cut mid-row");
            let width = log.lines().next().map_or(0, |h| h.split(',').count());
            for (i, line) in log.lines().enumerate() {
                assert_eq!(line.split(',').count(), width, "{size}: line {}", i + 1);
            }
        }
        for f in std::fs::read_dir(&out).unwrap().flatten() {
            let name = f.file_name().to_string_lossy().into_owned();
            let len = f.metadata().unwrap().len();
            assert!(len > 0 || name.starts_with('.'), "{size}: {name} is empty");
            if name.ends_with(".json") {
                let text = std::fs::read_to_string(f.path()).unwrap();
                serde_json::from_str::<serde_json::Value>(&text)
                    .unwrap_or_else(|e| panic!("{size}: {name}: {e}"));
            }
            if name.ends_with(".png") {
                image_is_whole(&f.path());
            }
        }
    }
}

/// A PNG ends with its IEND chunk.
fn image_is_whole(p: &Path) {
    let bytes = std::fs::read(p).unwrap();
    assert!(
        bytes.ends_with(&[0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82]),
        "{} is cut short",
        p.display()
    );
}

/// Mounts a read-only tmpfs at `dir` (root is not stopped by a folder's
/// mode bits: a read-only file system stops everyone), if this machine
/// lets the test do so.
fn read_only_disk(dir: &Path) -> bool {
    if !small_disk(dir, "1m") {
        return false;
    }
    let ok = Command::new("mount")
        .args(["-o", "remount,ro"])
        .arg(dir)
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "remounting {} read-only", dir.display());
    ok
}

/// The `error:` lines of a command's stderr.
fn error_lines(e: &str) -> Vec<&str> {
    e.lines().filter(|l| l.starts_with("error:")).collect()
}

/// `gtt fidelity` of one kinematic still-target case into `out`.
fn fidelity_into(dir: &Path, out: &Path) -> Output {
    let suite = dir.join("suite.toml");
    std::fs::write(
        &suite,
        format!(
            "[[case]]\nname = \"still\"\nscript = {:?}\nplant = \"kinematic\"\nduration_s = 120\n",
            script("still_target.toml").display().to_string()
        ),
    )
    .unwrap();
    run(&[
        "fidelity",
        "--suite",
        suite.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

/// `gtt sweep` of two kinematic still-target flights into `out`.
fn sweep_into(dir: &Path, out: &Path) -> Output {
    let f = dir.join("sweep.toml");
    std::fs::write(
        &f,
        format!(
            "base = {:?}\nplant = \"kinematic\"\nduration_s = 120\n[[parameter]]\nfield = \"seed\"\nvalues = [1, 2]\n",
            script("still_target.toml").display().to_string()
        ),
    )
    .unwrap();
    run(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()])
}

/// On a read-only file system a write failed: `fly`, `sweep` and
/// `fidelity` exit 1 (not 2: no input was wrong), naming the path they
/// could not write, the system's reason said once.
#[test]
fn a_read_only_folder_is_a_failed_write_named_once() {
    let dir = TempDir::new("rofs");
    let out = dir.path().join("ro");
    std::fs::create_dir_all(&out).unwrap();
    if !read_only_disk(&out) {
        return;
    }
    let _unmount = Unmount(&out);
    let flown = fly_kinematic(&script("still_target.toml"), &out);
    let swept = sweep_into(dir.path(), &out);
    let suite = fidelity_into(dir.path(), &out);
    for (what, o) in [("fly", flown), ("sweep", swept), ("fidelity", suite)] {
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{what}: {e}");
        let lines = error_lines(&e);
        assert_eq!(lines.len(), 1, "{what}: {e}");
        assert!(
            lines[0].contains(&out.display().to_string()),
            "{what}: the path is not named: {e}"
        );
        assert_eq!(e.matches("Read-only file system").count(), 1, "{what}: {e}");
    }
}

/// On a full disk `sweep` and `fidelity` exit 1 naming what they could not
/// write, the reason once, leaving no empty error.txt; `fidelity` still
/// says every verdict it has and writes each report it can.
#[test]
fn a_full_disk_fails_a_sweep_and_a_suite_naming_the_file() {
    let dir = TempDir::new("fullbatch");
    for what in ["sweep", "fidelity"] {
        let out = dir.path().join(what);
        std::fs::create_dir_all(&out).unwrap();
        if !small_disk(&out, "64k") {
            return;
        }
        let _unmount = Unmount(&out);
        let o = if what == "sweep" {
            sweep_into(dir.path(), &out)
        } else {
            fidelity_into(dir.path(), &out)
        };
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{what}: {e}");
        for l in error_lines(&e) {
            assert!(l.contains(&out.display().to_string()), "{what}: {l}");
            assert!(l.matches("No space left").count() <= 1, "{what}: {l}");
        }
        for run in ["r0000", "r0001"] {
            let err = out.join("runs").join(run).join("error.txt");
            if let Ok(m) = std::fs::metadata(&err) {
                assert!(m.len() > 0, "{what}: an empty {}", err.display());
            }
        }
        if what == "fidelity" {
            assert!(e.contains("  FAIL still / flight"), "{e}");
            let junit = out.join("junit.xml");
            let written = std::fs::read_to_string(&junit)
                .is_ok_and(|j| j.trim_end().ends_with("</testsuites>"));
            let named = error_lines(&e).iter().any(|l| l.contains("junit.xml"));
            assert!(written != named, "junit.xml neither whole nor named: {e}");
        }
    }
}
