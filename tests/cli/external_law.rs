//! `[guidance] law = "external"`: a law in another program, spoken to over
//! its stdin and stdout (docs/schemas/external-law.schema.json).
//!
//! - the reference clients in examples/external_law/ (Python, standard
//!   library; C99, built here with the system `cc`) fly the paper flight
//!   as the built-in law does;
//! - every message of a flight is the schema's, by the real validator;
//! - broken laws (one that exits, answers NaN, answers late, prints
//!   garbage, speaks another version) each stop the flight with an error
//!   naming the law and showing its stderr, exit 1, the log kept;
//! - the process is reaped at the end, on an error and on a signal, and
//!   dies with gtt.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::support::{TempDir, gtt, repo, script, stderr};

/// The paper flight's script with its `[guidance]` law replaced by
/// `law_lines` (its own g1, g2 and ground-speed model dropped: the
/// external law takes them in `params`).
fn paper_with(law_lines: &str) -> String {
    let text = std::fs::read_to_string(script("paper_flight_test.toml")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        match key {
            "law" => {
                out.push_str(law_lines);
                out.push('\n');
            }
            "g1" | "g2" | "ground_speed" => {}
            _ => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    assert!(out.contains(law_lines), "the paper script names its law");
    out
}

/// The `[guidance]` lines of an external law run as `command`.
fn external(command: &[&str], extra: &str) -> String {
    format!(
        "law = \"external\"\ncommand = {command:?}\nparams = {{ g1 = 0.25, g2 = 3.0e-5 }}\n{extra}"
    )
}

/// Flies `text` (written to DIR/NAME.toml) on `plant` into DIR/NAME.
fn fly(dir: &Path, name: &str, text: &str, plant: &str, extra: &[&str]) -> Output {
    let f = dir.join(format!("{name}.toml"));
    std::fs::write(&f, text).unwrap();
    gtt()
        .args(["fly", &f.display().to_string(), "--out"])
        .arg(dir.join(name))
        .args(["--plant", plant, "--no-figures"])
        .args(extra)
        .output()
        .unwrap()
}

fn log_of(dir: &Path, name: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(dir.join(name).join("log.csv")).unwrap();
    text.lines()
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

fn python_client() -> PathBuf {
    repo().join("examples/external_law/moving_path.py")
}

/// The C client, built with the system `cc` into `dir`.
fn c_client(dir: &Path) -> PathBuf {
    let exe = dir.join("moving_path");
    let o = std::process::Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-pedantic",
            "-Werror",
            "-O2",
            "-o",
        ])
        .arg(&exe)
        .arg(repo().join("examples/external_law/moving_path.c"))
        .arg("-lm")
        .output()
        .unwrap();
    assert!(o.status.success(), "cc: {}", stderr(&o));
    exe
}

/// The largest difference between two logs' numbers, column by column
/// the same header, row for row the same times.
fn largest_difference(a: &[Vec<String>], b: &[Vec<String>]) -> f64 {
    assert_eq!(a.len(), b.len(), "row counts");
    assert_eq!(a[0], b[0], "headers");
    let mut worst = 0.0f64;
    for (ra, rb) in a.iter().zip(b).skip(1) {
        for ((x, y), col) in ra.iter().zip(rb).zip(&a[0]) {
            if x == y {
                continue;
            }
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(u), Ok(v)) => worst = worst.max((u - v).abs()),
                _ => panic!("column {col}: {x:?} against {y:?}"),
            }
        }
    }
    worst
}

#[test]
fn the_python_and_c_reference_laws_fly_the_paper_flight_as_the_built_in_law() {
    let dir = TempDir::new("external-kinematic");
    let base = std::fs::read_to_string(script("paper_flight_test.toml")).unwrap();
    let o = fly(dir.path(), "built-in", &base, "kinematic", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let built_in = log_of(dir.path(), "built-in");
    let c = c_client(dir.path());
    let py = python_client();
    let clients = [
        (
            "python",
            external(&["python3", &py.display().to_string()], ""),
        ),
        ("c", external(&[&c.display().to_string()], "")),
    ];
    for (name, law) in clients {
        let o = fly(dir.path(), name, &paper_with(&law), "kinematic", &[]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let flown = log_of(dir.path(), name);
        let worst = largest_difference(&built_in, &flown);
        assert!(worst <= 1e-9, "{name}: the logs differ by {worst:e}");
        eprintln!("{name}: the largest difference from the built-in law's log is {worst:e}");
    }
}

/// A law written in Python for the occasion, run by python3 from the
/// test's folder.
fn broken(dir: &Path, name: &str, body: &str) -> String {
    let file = dir.join(format!("{name}.py"));
    let program = format!(
        "import json, sys, time\n\
         hello = json.loads(sys.stdin.readline())\n\
         VERSION = 1\n\
         def send(o):\n    sys.stdout.write(json.dumps(o) + '\\n'); sys.stdout.flush()\n\
         def accept():\n    send({{'type': 'accept', 'protocol': 'gtt-law', 'version': VERSION, 'name': '{name}'}})\n\
         {body}\n"
    );
    std::fs::write(&file, program).unwrap();
    external(&["python3", &format!("{name}.py")], "timeout_s = 2.0")
}

/// Answers like the seed's law until t = 30 s, then `then`.
fn until_30s(then: &str) -> String {
    format!(
        "accept()\n\
         for line in sys.stdin:\n    \
             m = json.loads(line)\n    \
             if m['type'] == 'bye': break\n    \
             if m['t_s'] >= 30.0:\n        {then}\n    \
             send({{'type': 'command', 'seq': m['seq'], 'bank_rad': 0.1, 'psidot_rps': 0.05}})\n"
    )
}

#[test]
fn a_broken_external_law_stops_the_flight_naming_it_with_its_stderr_and_keeps_the_log() {
    let dir = TempDir::new("external-broken");
    let cases: [(&str, String, &[&str]); 8] = [
        (
            "raises",
            until_30s("raise RuntimeError('the law broke here')"),
            &[
                "RuntimeError: the law broke here",
                "exited (exit status: 1)",
            ],
        ),
        (
            "nan",
            until_30s(
                "send({'type': 'command', 'seq': m['seq'], 'bank_rad': float('nan'), 'psidot_rps': 0.0}); continue",
            ),
            &["NaN and Infinity are not JSON numbers"],
        ),
        (
            "late",
            until_30s("sys.stderr.write('thinking\\n'); sys.stderr.flush(); time.sleep(30)"),
            &["no reply within timeout_s = 2 s", "| thinking"],
        ),
        (
            "garbage",
            until_30s("print('hello there', flush=True); continue"),
            &["not the protocol's", "\"hello there\""],
        ),
        (
            "wide",
            until_30s(
                "send({'type': 'command', 'seq': m['seq'], 'bank_rad': 1.25, 'psidot_rps': 0.0}); continue",
            ),
            &["bank command 1.25 rad refused"],
        ),
        (
            // A last line cut short by the process's exit is judged as
            // what it is, not lost as "no reply".
            "unterminated",
            until_30s("sys.stdout.write('goodbye there'); sys.stdout.flush(); sys.exit(0)"),
            &["not the protocol's", "\"goodbye there\""],
        ),
        (
            "endless",
            until_30s("sys.stdout.write('x' * 70000); sys.stdout.flush(); time.sleep(30)"),
            &["the reply is longer than 65536 bytes without a newline"],
        ),
        (
            "version",
            "VERSION = 2\naccept()\nsys.stdin.read()".to_owned(),
            &["speaks \"gtt-law\" version 2; gtt speaks \"gtt-law\" version 1"],
        ),
    ];
    for (name, body, expected) in cases {
        let law = broken(dir.path(), name, &body);
        let o = fly(dir.path(), name, &paper_with(&law), "kinematic", &[]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert!(
            err.contains(&format!(
                "the law `external [\"python3\", \"{name}.py\"]` failed at t = "
            )),
            "{name}: {err}"
        );
        assert!(err.contains("guidance.command"), "{name}: {err}");
        for e in expected {
            assert!(err.contains(e), "{name}: no {e:?} in {err}");
        }
        // The log and the summary of what was flown are kept.
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(name).join("summary.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(summary["complete"], false, "{name}");
        let rows = log_of(dir.path(), name).len();
        if name == "version" {
            assert!(rows >= 1, "{name}: {rows}");
        } else {
            assert!(rows > 100, "{name}: {rows} rows kept");
        }
    }
}

/// A law that writes its process id to `pid` and answers slowly (5 ms an
/// evaluation), so that a flight of it can be stopped midway.
fn slow_law(dir: &Path, name: &str) -> (String, PathBuf) {
    let pid = dir.join(format!("{name}.pid"));
    let body = format!(
        "import os\n\
         open({:?}, 'w').write(str(os.getpid()))\n\
         accept()\n\
         for line in sys.stdin:\n    \
             m = json.loads(line)\n    \
             if m['type'] == 'bye': break\n    \
             time.sleep(0.005)\n    \
             send({{'type': 'command', 'seq': m['seq'], 'bank_rad': 0.1, 'psidot_rps': 0.05}})\n",
        pid.display().to_string()
    );
    (broken(dir, name, &body), pid)
}

/// The law process of `pid_file`, once it has written it.
fn law_pid(pid_file: &Path) -> u32 {
    for _ in 0..2000 {
        if let Some(pid) = std::fs::read_to_string(pid_file)
            .ok()
            .and_then(|t| t.trim().parse().ok())
        {
            return pid;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    panic!("the law never started: {}", pid_file.display());
}

/// Whether the process `pid` is gone: no entry, or (its parent gone, before
/// init reaps it) a zombie that runs nothing.
fn gone(pid: u32) -> bool {
    for _ in 0..300 {
        match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
            Err(_) => return true,
            Ok(stat)
                if stat
                    .rsplit(')')
                    .next()
                    .is_some_and(|s| s.trim_start().starts_with('Z')) =>
            {
                return true;
            }
            Ok(_) => std::thread::sleep(std::time::Duration::from_millis(10)),
        }
    }
    false
}

/// In-process, the library's run: the law is reaped (no entry left, not
/// even a zombie) when the flight ends and when it fails.
#[test]
fn the_law_process_is_reaped_at_the_end_of_the_flight_and_on_its_failure() {
    let dir = TempDir::new("external-reaped");
    for (name, fails) in [("ends", false), ("fails", true)] {
        let (mut law, pid_file) = slow_law(dir.path(), name);
        if fails {
            law = broken(
                dir.path(),
                name,
                &format!(
                    "import os\nopen({:?}, 'w').write(str(os.getpid()))\n{}",
                    pid_file.display().to_string(),
                    until_30s("sys.exit(3)")
                ),
            );
        }
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(
            &file,
            paper_with(&law).replace("duration_s = 820", "duration_s = 60"),
        )
        .unwrap();
        let s = gtt_sim::scenario::load(&file).unwrap();
        let mut plant = gtt_sim::aircraft::plant::KinematicPlant::new(&s);
        let mut log = crate::support::MemLog::default();
        let report = gtt_sim::runner::run(&s, &mut plant, &mut log, Default::default()).unwrap();
        let pid = law_pid(&pid_file);
        assert_eq!(
            matches!(report.stop, gtt_sim::runner::Stop::Failed { .. }),
            fails,
            "{name}: {:?}",
            report.stop
        );
        // Reaped by the run itself: no zombie waits for this process.
        assert!(
            !Path::new(&format!("/proc/{pid}")).exists(),
            "{name}: the law process {pid} is still there"
        );
    }
}

/// A terminal's Ctrl-C (SIGINT to gtt's whole process group) stops the
/// flight as without an external law (exit 130, the log kept): the law
/// is in a group of its own and is reaped by gtt. SIGKILL to gtt takes
/// the law with it.
#[test]
fn ctrl_c_stops_the_flight_and_reaps_the_law_and_a_killed_gtt_takes_it_along() {
    use std::os::unix::process::CommandExt;
    let dir = TempDir::new("external-signal");
    for (name, signal) in [("int", "INT"), ("kill", "KILL")] {
        let (law, pid_file) = slow_law(dir.path(), name);
        let f = dir.path().join(format!("{name}.toml"));
        std::fs::write(&f, paper_with(&law)).unwrap();
        let child = gtt()
            .args(["fly", &f.display().to_string(), "--out"])
            .arg(dir.path().join(name))
            .args(["--plant", "kinematic", "--no-figures"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .process_group(0)
            .spawn()
            .unwrap();
        let pid = law_pid(&pid_file);
        std::thread::sleep(std::time::Duration::from_millis(300));
        let group = format!("-{}", child.id());
        let ok = std::process::Command::new("kill")
            .args([&format!("-{signal}"), "--", &group])
            .status()
            .unwrap();
        assert!(ok.success());
        let o = child.wait_with_output().unwrap();
        if signal == "INT" {
            assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
            assert!(
                stderr(&o).contains("interrupted by SIGINT"),
                "{}",
                stderr(&o)
            );
            assert!(dir.path().join(name).join("summary.json").is_file());
        }
        assert!(gone(pid), "{name}: the law process {pid} outlived gtt");
    }
}

/// A law that keeps every line it reads in `heard.jsonl` and every line it
/// answers in `said.jsonl`, answering with every optional field.
const RECORDER: &str = "heard = open('heard.jsonl', 'w')\n\
said = open('said.jsonl', 'w')\n\
def tell(o):\n    said.write(json.dumps(o) + '\\n'); said.flush(); send(o)\n\
heard.write(json.dumps(hello) + '\\n')\n\
tell({'type': 'accept', 'protocol': 'gtt-law', 'version': 1, 'name': 'recorder', 'law_version': '1'})\n\
for line in sys.stdin:\n    \
    heard.write(line); heard.flush()\n    \
    m = json.loads(line)\n    \
    if m['type'] == 'bye': break\n    \
    tell({'type': 'command', 'seq': m['seq'], 'bank_rad': -0.25, 'psidot_rps': -0.1, 'saturated': True, 'guards': ['over-target', 'ground-speed'], 'airspeed_mps': 18.5})\n";

/// Every message of a flight, both ways, is valid by the schema in the
/// repository, checked by the real validator (check-jsonschema); and the
/// schema is not vacuous: a reply gtt refuses, it refuses too.
#[test]
fn every_message_of_a_flight_is_the_schema_s() {
    let Some(bin) = crate::ci_examples::checker() else {
        return;
    };
    let dir = TempDir::new("external-schema");
    let law = broken(dir.path(), "recorder", RECORDER);
    let o = fly(
        dir.path(),
        "recorder",
        &paper_with(&law).replace(
            "params = { g1 = 0.25, g2 = 3.0e-5 }",
            "params = { g1 = 0.25, mode = \"x\", on = true }",
        ),
        "kinematic",
        &["--duration", "20"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let schema = repo().join("docs/schemas/external-law.schema.json");
    let mut files = Vec::new();
    for log in ["heard.jsonl", "said.jsonl"] {
        let text = std::fs::read_to_string(dir.path().join(log)).unwrap();
        for (i, line) in text.lines().enumerate() {
            let f = dir.path().join(format!("{log}-{i}.json"));
            std::fs::write(&f, line).unwrap();
            files.push(f);
        }
    }
    let kinds: Vec<String> = files
        .iter()
        .map(|f| {
            let v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
            v["type"].as_str().unwrap().to_owned()
        })
        .collect();
    for kind in ["hello", "evaluate", "bye", "accept", "command"] {
        assert!(kinds.iter().any(|k| k == kind), "no {kind} in {kinds:?}");
    }
    let check = |files: &[PathBuf]| {
        std::process::Command::new(&bin)
            .arg("--schemafile")
            .arg(&schema)
            .args(files)
            .output()
            .unwrap()
    };
    let o = check(&files);
    assert!(
        o.status.success(),
        "{}{}",
        crate::support::stdout(&o),
        stderr(&o)
    );
    // A command with a field the protocol lacks, and a command with a NaN
    // gtt could not read: refused by the schema as by gtt.
    let bad = dir.path().join("bad.json");
    std::fs::write(
        &bad,
        r#"{"type":"command","seq":1,"bank_rad":0.1,"psidot_rps":0.0,"bank_deg":5.7}"#,
    )
    .unwrap();
    assert!(
        !check(&[bad]).status.success(),
        "the schema took an unknown field"
    );
}

/// A reply may reach the pipe in pieces (a client that writes without a
/// line buffer, or a long line split by the pipe): gtt reads up to the
/// newline, however many reads that takes, and waits no longer than the
/// timeout for the whole of it.
#[test]
fn a_reply_written_in_pieces_is_read_whole() {
    let dir = TempDir::new("external-pieces");
    let body = "accept()\n\
         for line in sys.stdin:\n    \
             m = json.loads(line)\n    \
             if m['type'] == 'bye': break\n    \
             reply = json.dumps({'type': 'command', 'seq': m['seq'], 'bank_rad': 0.1, 'psidot_rps': 0.05}) + '\\r\\n'\n    \
             half = len(reply) // 2\n    \
             sys.stdout.write(reply[:half]); sys.stdout.flush(); time.sleep(0.002)\n    \
             sys.stdout.write(reply[half:]); sys.stdout.flush()\n";
    let law = broken(dir.path(), "pieces", body);
    let o = fly(dir.path(), "pieces", &paper_with(&law), "kinematic", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let commands = std::fs::read_to_string(dir.path().join("pieces").join("commands.csv")).unwrap();
    let mut rows = commands.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let bank = header.iter().position(|h| *h == "bank_cmd_rad").unwrap();
    let banks: Vec<f64> = rows
        .map(|r| r.split(',').nth(bank).unwrap().parse().unwrap())
        .collect();
    // The references start level; from the first packet on they are the
    // law's 0.1 rad, every reply having been parsed whole.
    assert_eq!(
        banks.first().map(|b| b.to_bits()),
        Some(0.0f64.to_bits()),
        "{commands}"
    );
    assert!(banks.len() > 1, "{commands}");
    assert!(
        banks[1..].iter().all(|b| b.to_bits() == 0.1f64.to_bits()),
        "{banks:?}"
    );
}
