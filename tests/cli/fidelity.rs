//! `gtt fidelity`, `gtt compare` and golden profiles through the binary.

use std::path::Path;

use crate::support::{
    TempDir, antex_with_gain, one_case_suite, repo, run, script, stderr, stdout, xmllint,
};

/// Validates a junit.xml with xmllint against the public schemas that
/// `scripts/provision-test-tools.sh` fetches (Ant/Jenkins `JUnit.xsd`,
/// Jenkins' `jenkins-junit.xsd`, pytest's `junit-10.xsd`). Without them
/// the check is skipped with a message, except under CI, where it fails.
fn validate_junit(file: &Path) {
    let schemas = ["JUnit.xsd", "jenkins-junit.xsd", "junit-10.xsd"];
    for (xsd, o) in schemas
        .iter()
        .zip(xmllint(file, &schemas).unwrap_or_default())
    {
        assert!(o.status.success(), "{xsd}: {}", stderr(&o));
    }
}

/// The smoke suite (what the nightly suite is, in small) passes, and writes
/// a Markdown report and JUnit XML.
#[test]
fn fidelity_smoke_suite_passes_and_reports_markdown_and_junit() {
    let dir = TempDir::new("fid");
    let suite = repo().join("tests/fidelity/smoke.toml");
    let o = run(&[
        "fidelity",
        "--suite",
        suite.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert!(o.status.success(), "{}\n{}", stdout(&o), stderr(&o));
    // The checks, counted from the suite: per case one per physical and
    // regression bound, one for the flight and one for a golden profile;
    // one per agreement (22 for smoke.toml: 17 + 4 + 1).
    let doc: toml_edit::DocumentMut = std::fs::read_to_string(&suite).unwrap().parse().unwrap();
    let tables = |v: &toml_edit::Item| {
        v.as_array_of_tables()
            .map_or(0, toml_edit::ArrayOfTables::len)
    };
    let case_checks: Vec<(String, usize)> = doc["case"]
        .as_array_of_tables()
        .unwrap()
        .iter()
        .map(|c| {
            let bounds = |k: &str| c.get(k).and_then(|t| t.as_table()).map_or(0, |t| t.len());
            let golden = usize::from(c.contains_key("golden"));
            let name = c["name"].as_str().unwrap().to_owned();
            (name, bounds("physical") + bounds("regression") + 1 + golden)
        })
        .collect();
    let total = case_checks.iter().map(|(_, n)| n).sum::<usize>() + tables(&doc["agreement"]);
    assert!(
        stdout(&o).contains(&format!("{total} checks, 0 failed")),
        "{total} checks: {}",
        stdout(&o)
    );
    let junit = std::fs::read_to_string(dir.path().join("junit.xml")).unwrap();
    let (paper, paper_checks) = &case_checks[0];
    assert!(
        junit.contains(&format!("<testsuite name=\"{paper}\""))
            && junit.contains(&format!(
                "tests=\"{paper_checks}\" failures=\"0\" errors=\"0\""
            )),
        "{paper}: {paper_checks} checks: {junit}"
    );
    // The flight's wall time is reported, not zero.
    let flight = junit
        .split("<testcase name=\"flight\"")
        .nth(1)
        .and_then(|r| r.split("time=\"").nth(1))
        .and_then(|r| r.split('"').next())
        .and_then(|t| t.parse::<f64>().ok())
        .unwrap();
    assert!(flight > 0.0, "{junit}");
    validate_junit(&dir.path().join("junit.xml"));
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    // Both kinds of bound, counted apart.
    assert!(
        md.contains("18 physical bounds (0 failed), 2 regression bounds (0 failed)"),
        "{md}"
    );
    assert!(
        md.contains("## paper_flight_120s") && md.contains("fig07_tracks.png"),
        "{md}"
    );
}

/// A bound the flight cannot meet fails the suite: exit 1, the check named
/// with its kind and value in the JUnit failure (`[case.bounds]`, the older
/// name, is a regression bound).
#[test]
fn a_violated_bound_fails_the_suite() {
    let dir = TempDir::new("fidfail");
    let suite = dir.path().join("suite.toml");
    let s = script("still_target.toml");
    std::fs::write(
        &suite,
        format!(
            "[[case]]\nname = \"still\"\nscript = \"{}\"\nplant = \"kinematic\"\n[case.bounds]\n\"convergence.time_s\" = [0, 10]\n\"law_evaluations\" = [600, 600]\n",
            s.display()
        ),
    )
    .unwrap();
    let o = run(&[
        "fidelity",
        "--suite",
        suite.to_str().unwrap(),
        "--out",
        dir.path().join("out").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let junit = std::fs::read_to_string(dir.path().join("out/junit.xml")).unwrap();
    assert!(junit.contains("failures=\"1\""), "{junit}");
    assert!(junit.contains("type=\"regression\""), "{junit}");
    assert!(
        junit.contains("name=\"regression: convergence.time_s\""),
        "{junit}"
    );
    validate_junit(&dir.path().join("out/junit.xml"));
    // The kinematic still-target run converges near 180–200 s: the check
    // names the path, the value and the range.
    assert!(
        junit.contains("convergence.time_s = 1") && junit.contains("outside [0, 10]"),
        "{junit}"
    );
}

/// A bound on a key no summary has is the suite's error, located, before
/// anything flies; a key that exists but has no value in this run (never
/// converged) is a failure of the check.
#[test]
fn a_bound_on_a_key_no_summary_has_is_a_suite_error() {
    let dir = TempDir::new("fidkey");
    let suite = dir.path().join("suite.toml");
    let s = script("still_target.toml");
    std::fs::write(
        &suite,
        format!(
            "[[case]]\nname = \"still\"\nscript = \"{}\"\nplant = \"kinematic\"\n[case.bounds]\n\"convergence.time_s\" = [0, 1000]\n\"after_convergence.y1_rms\" = [0, 10]\n\"legs[3].whole_leg.y1_max_m\" = [0, 1000]\n\"frame.surfaces.flaperon.travel_deg\" = [0, 30]\n",
            s.display()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = run(&[
        "fidelity",
        "--suite",
        suite.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("suite.toml:") && e.contains("`after_convergence.y1_rms` is not a number"),
        "{e}"
    );
    assert!(
        e.contains("did you mean `after_convergence.y1_rms_m`"),
        "{e}"
    );
    // Any leg and any surface name are keys a summary can have.
    assert!(!e.contains("legs[3]") && !e.contains("flaperon"), "{e}");
    assert!(!out.join("still").exists(), "it flew");
}

#[test]
fn a_malformed_suite_names_file_line_and_field() {
    let dir = TempDir::new("fidbad");
    let suite = dir.path().join("bad_suite.toml");
    std::fs::write(
        &suite,
        "[[case]]\nname = \"a\"\nscript = \"missing.toml\"\nduration_s = -4\n",
    )
    .unwrap();
    let o = run(&[
        "fidelity",
        "--suite",
        suite.to_str().unwrap(),
        "--out",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("bad_suite.toml:3:")
            && e.contains("case[0].script")
            && e.contains("file not found"),
        "{e}"
    );
    assert!(
        e.contains("bad_suite.toml:4:") && e.contains("case[0].duration_s"),
        "{e}"
    );
    std::fs::write(&suite, "[[case]]\nname = \"a\"\nscript = 7\n").unwrap();
    let o = run(&["fidelity", "--suite", suite.to_str().unwrap()]);
    let e = stderr(&o);
    assert!(
        e.contains("bad_suite.toml:3:") && e.contains("case[0].script"),
        "{e}"
    );
    std::fs::write(&suite, "[[case]]\nname = \"a\"\nscripts = \"x\"\n").unwrap();
    let e = stderr(&run(&["fidelity", "--suite", suite.to_str().unwrap()]));
    assert!(e.contains("unknown field `scripts`"), "{e}");
}

/// The golden check through the CLI: the committed golden profile of the
/// paper flight's first 120 s passes for a fresh run; the same run with its
/// aileron's RMS scaled by 1.5 fails, naming the span and the metric.
#[test]
fn golden_profile_passes_a_fresh_run_and_fails_a_scaled_aileron() {
    let dir = TempDir::new("gold");
    let d = dir.path().join("run");
    let s = script("paper_flight_test.toml");
    let o = run(&[
        "fly",
        s.to_str().unwrap(),
        "--duration",
        "120",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let golden = repo().join("tests/golden/paper_flight_120s");
    let tol = repo().join("tests/golden/tolerance.toml");
    let args = |run_dir: &std::path::Path| {
        vec![
            "compare".to_owned(),
            run_dir.display().to_string(),
            "--golden".into(),
            golden.display().to_string(),
            "--tolerance".into(),
            tol.display().to_string(),
        ]
    };
    let a = args(&d);
    let o = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}\n{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("within tolerance"), "{}", stdout(&o));
    // Perturb: the aileron's RMS × 1.5 in the summary (whole run and legs);
    // the log is left alone (the figures are the summary's, not the log's).
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    let scale = |ch: &mut serde_json::Value| {
        let rms = ch["aileron"]["rms"].as_f64().unwrap();
        ch["aileron"]["rms"] = serde_json::json!(1.5 * rms);
    };
    scale(&mut v["surfaces"]["whole_run"]);
    for leg in v["surfaces"]["legs"].as_array_mut().unwrap() {
        scale(&mut leg["channels"]);
    }
    let p = dir.path().join("perturbed");
    std::fs::create_dir_all(&p).unwrap();
    std::fs::copy(d.join("log.csv"), p.join("log.csv")).unwrap();
    std::fs::write(p.join("summary.json"), v.to_string()).unwrap();
    let a = args(&p);
    let o = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    assert!(
        stdout(&o).contains("whole run aileron rms: golden") && stdout(&o).contains("> allowed"),
        "{}",
        stdout(&o)
    );
    assert!(
        !stdout(&o).contains("elevator rms"),
        "only the aileron was perturbed: {}",
        stdout(&o)
    );
}

/// Runs of different lengths and plants: a message, not a crash.
#[test]
fn compare_runs_of_different_lengths_and_plants() {
    let dir = TempDir::new("cmp");
    let (a, b) = (dir.path().join("six"), dir.path().join("kin"));
    let s = script("still_target.toml");
    assert!(
        run(&[
            "fly",
            s.to_str().unwrap(),
            "--duration",
            "100",
            "--out",
            a.to_str().unwrap()
        ])
        .status
        .success()
    );
    assert!(
        run(&[
            "fly",
            s.to_str().unwrap(),
            "--duration",
            "60",
            "--plant",
            "kinematic",
            "--out",
            b.to_str().unwrap()
        ])
        .status
        .success()
    );
    let out = dir.path().join("cmp");
    let o = run(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    assert!(
        t.contains("differ in length")
            && t.contains("six 100.0 s, kin 60.0 s")
            && t.contains("different plant rates"),
        "{t}"
    );
    assert!(t.contains("kin has no aileron data"), "{t}");
    for f in [
        "compare.json",
        "compare.md",
        "compare_timeseries.png",
        "compare_histograms.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let o = run(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--align",
        "leg:9",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no target leg 9"), "{}", stderr(&o));
}

/// A bound that cannot fail proves nothing: each physical bound on the
/// surfaces can fail. The smoke suite's paper flight case, its bounds as
/// committed, flown on a copy of antex_x02 whose roll-rate gain is 13× too
/// high (0.45 → 6 in a copy of its system file, named by path in a copy of
/// the script): the aileron chatters at its servo's rate limit (measured
/// 96 % of the time, against 0.02 % for the shipped gain), which the
/// surface bound catches, while the bank still follows its reference and
/// every y₁ bound passes.
#[test]
fn a_mistuned_autopilot_fails_the_surface_bounds_not_the_tracking_ones() {
    let dir = TempDir::new("mistuned");
    antex_with_gain(
        &dir.path().join("aircraft"),
        "ap/gain/roll-rate-kp",
        "0.45",
        "6.0",
    );
    // The script, flying the copy by its folder's path.
    let text = std::fs::read_to_string(script("paper_flight_test.toml")).unwrap();
    let text = text.replacen(
        "model = \"antex_x02\"",
        "model = \"./aircraft/antex_x02\"",
        1,
    );
    assert!(text.contains("./aircraft/antex_x02"));
    std::fs::write(dir.path().join("mistuned.toml"), text).unwrap();
    // The smoke suite's first case, without its golden profile (another
    // check), on the mistuned script.
    let smoke = std::fs::read_to_string(repo().join("tests/fidelity/smoke.toml")).unwrap();
    let first = smoke.split("\n[[case]]").nth(1).unwrap();
    let case = first
        .split("\n[case.golden]")
        .next()
        .unwrap()
        .replace("../../scripts/paper_flight_test.toml", "mistuned.toml");
    assert!(case.contains("script = \"mistuned.toml\""), "{case}");
    let suite = dir.path().join("suite.toml");
    std::fs::write(&suite, format!("[[case]]{case}")).unwrap();
    let out = dir.path().join("out");
    let o = run(&[
        "fidelity",
        "--suite",
        suite.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    let verdict = |check: &str| {
        e.lines()
            .find(|l| l.contains(&format!("/ {check}:")))
            .unwrap_or_else(|| panic!("no check {check}: {e}"))
            .trim_start()
            .starts_with("pass")
    };
    assert!(
        !verdict("physical: surfaces.whole_run.aileron.at_rate_limit_fraction"),
        "{e}"
    );
    for tracking in [
        "physical: legs[0].after_convergence.y1_rms_m",
        "physical: legs[0].after_convergence.y1_max_m",
        "physical: after_convergence.bank_saturation_fraction",
    ] {
        assert!(verdict(tracking), "{tracking}: {e}");
    }
    // The report says which kind failed.
    let junit = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    assert!(junit.contains("type=\"physical\""), "{junit}");
}

/// The suite's history across nights, so that a slow drift shows before any
/// bound fails: `--history FILE.sqlite` appends each run's checks and key
/// metrics to a SQLite database (read back here with Python's own sqlite3,
/// not gtt's code), and the report judges each metric against its trailing
/// median. A deterministic suite is steady; a metric that crept up by 2 % a
/// night for the last two nights (older nights written into the database
/// beforehand) is flagged as drift while every bound still passes.
#[test]
fn the_history_flags_a_creeping_metric_before_any_bound_fails() {
    let dir = TempDir::new("history");
    let suite = one_case_suite(
        dir.path(),
        300.0,
        "\"after_convergence.y1_rms_m\" = [0, 20]",
    );
    let db = dir.path().join("history.sqlite");
    let fly = |out: &str| {
        let o = run(&[
            "fidelity",
            "--suite",
            suite.to_str().unwrap(),
            "--out",
            dir.path().join(out).to_str().unwrap(),
            "--history",
            db.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        (
            std::fs::read_to_string(dir.path().join(out).join("report.md")).unwrap(),
            stderr(&o),
        )
    };
    for _ in 0..4 {
        fly("steady");
    }
    let python = |code: &str| {
        let o = std::process::Command::new("python3")
            .args(["-c", code])
            .arg(&db)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
    };
    let counts = python(
        "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); \
         print(c.execute('select count(*) from runs').fetchone()[0], \
               c.execute(\"select count(*) from checks where kind='regression' and passed=1\").fetchone()[0], \
               c.execute(\"select count(distinct metric) from metrics where case_name='still'\").fetchone()[0])",
    );
    assert_eq!(
        counts.trim(),
        "4 4 5",
        "runs, passed regression checks, metrics"
    );
    let (md, _) = fly("steady");
    assert!(md.contains("## History"), "{md}");
    // The flights are deterministic: each of their figures is steady. (Not
    // the wall time of a 0.1 s flight, which doubles when the tests beside
    // this one load the machine.)
    for m in [
        "convergence.time_s",
        "after_convergence.y1_rms_m",
        "after_convergence.y1_max_m",
        "after_convergence.psi_tilde_rms_rad",
    ] {
        let row = md
            .lines()
            .find(|l| l.starts_with(&format!("| {m} |")))
            .unwrap_or_else(|| panic!("no row for {m}: {md}"));
        assert!(row.ends_with("| ok |"), "{row}");
    }
    assert!(dir.path().join("steady/history_still.png").is_file());
    // A creeping history: six steady nights at v/1.04, then v/1.02; the
    // next run flies v, so its last two nights are +2 % and +4 %.
    let v: f64 = python(
        "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); \
         print(c.execute(\"select value from metrics where metric='after_convergence.y1_rms_m' order by run_id desc limit 1\").fetchone()[0])",
    )
    .trim()
    .parse()
    .unwrap();
    std::fs::remove_file(&db).unwrap();
    fly("seed"); // creates the schema
    python(&format!(
        "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); c.execute('delete from metrics'); \
         c.execute('delete from checks'); c.execute('delete from runs'); \
         vals=[{v}/1.04]*6+[{v}/1.02]; \
         [c.execute(\"insert into runs values (?, '2026-12-01T00:00:00Z', 'suite', 'x')\", (i+1,)) for i in range(7)]; \
         [c.execute(\"insert into metrics values (?, 'still', 'after_convergence.y1_rms_m', ?)\", (i+1, x)) for i, x in enumerate(vals)]; \
         c.commit()"
    ));
    let (md, err) = fly("creep");
    assert!(
        md.contains("| after_convergence.y1_rms_m |") && md.contains("**DRIFT**"),
        "{md}"
    );
    assert!(md.contains("1 metric(s) drifting"), "{md}");
    assert!(
        err.contains("drift still / after_convergence.y1_rms_m"),
        "{err}"
    );
    // Every bound still passes: drift is news, not a failure.
    assert!(md.contains("0 failed"), "{md}");
}

/// A suite of two kinematic still-target cases of `duration_s` into
/// `dir/suite.toml`.
fn two_case_suite(dir: &Path, duration_s: u32) -> std::path::PathBuf {
    let s = script("still_target.toml");
    let suite = dir.join("suite.toml");
    let case = |name: &str| {
        format!(
            "[[case]]\nname = \"{name}\"\nscript = {:?}\nplant = \"kinematic\"\nduration_s = {duration_s}\n",
            s.display().to_string()
        )
    };
    std::fs::write(&suite, format!("{}{}", case("a"), case("b"))).unwrap();
    suite
}

/// SIGHUP to a suite reaches both of its flights (each stops and is
/// reaped: no orphan) and the suite exits 129 saying where what they left
/// is; meanwhile a second suite into its folder is refused naming it; the
/// next suite into the folder runs (no stale lock).
#[test]
fn a_stopped_suite_stops_its_flights() {
    use crate::sweep::{KillOnDrop, alive, flight_pid, kill, wait_flying};
    let dir = TempDir::new("fidsig");
    let out = dir.path().join("out");
    let suite = two_case_suite(dir.path(), 86_400);
    let args = |suite: &Path| {
        vec![
            "fidelity".to_owned(),
            "--suite".into(),
            suite.display().to_string(),
            "--out".into(),
            out.display().to_string(),
            "--jobs".into(),
            "2".into(),
        ]
    };
    let first = crate::support::gtt()
        .args(args(&suite))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut guard = KillOnDrop(vec![first.id()]);
    let flights: Vec<u32> = wait_flying(&[out.join("a"), out.join("b")])
        .iter()
        .map(|d| flight_pid(d))
        .collect();
    guard.0.extend(&flights);
    let a: Vec<String> = args(&suite);
    let second = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let e = stderr(&second);
    assert_eq!(second.status.code(), Some(2), "{e}");
    assert!(e.contains(&format!("PID {}", first.id())), "{e}");
    kill(first.id(), "HUP");
    let o = first.wait_with_output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(129), "{e}");
    assert!(
        e.contains("interrupted by SIGHUP") && e.contains(&out.display().to_string()),
        "{e}"
    );
    for pid in flights {
        assert!(!alive(pid), "flight {pid} outlived its suite");
    }
    let short = two_case_suite(dir.path(), 20);
    let a: Vec<String> = args(&short);
    let o = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}
