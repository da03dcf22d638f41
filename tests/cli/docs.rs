//! Docs that cannot drift: every example a `--help` shows is run and exits
//! as stated, every TOML example in a `--help` (as a 80-column terminal
//! shows it, wrapped by clap) and in README.md parses, and the README's
//! count of the nightly suite's checks is the suite's.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use crate::support::{TempDir, gtt, repo, stderr};

/// Every subcommand with a help of its own.
const COMMANDS: [&[&str]; 13] = [
    &[],
    &["fly"],
    &["law"],
    &["env"],
    &["compare"],
    &["golden"],
    &["fidelity"],
    &["sweep"],
    &["sweep", "merge"],
    &["tune"],
    &["aircraft", "check"],
    &["aircraft", "list"],
    &["plot"],
];

/// `gtt CMD --help` as a terminal `columns` wide shows it.
fn help(cmd: &[&str], columns: u16) -> String {
    let o = gtt()
        .args(cmd)
        .arg("--help")
        .env("COLUMNS", columns.to_string())
        .output()
        .unwrap();
    assert!(o.status.success(), "gtt {cmd:?} --help: {}", stderr(&o));
    String::from_utf8(o.stdout).unwrap()
}

/// The example command lines of a help: the indented lines under each
/// `Example:`/`Examples…:` heading, up to the next blank line.
fn examples(help: &str) -> Vec<String> {
    let mut v = Vec::new();
    let mut inside = false;
    for line in help.lines() {
        if line.starts_with("Example") && line.trim_end().ends_with(':') {
            inside = true;
        } else if line.trim().is_empty() {
            inside = false;
        } else if inside {
            v.push(line.trim().to_owned());
        }
    }
    v
}

/// Whether a line starts a TOML example: a table header or `key = value`.
fn tomlish(line: &str) -> bool {
    let l = line.trim();
    // `key = value` as the examples write it (a shell's `VAR=1 gtt env` is
    // not TOML).
    let key = l.split_once(" = ").map(|(k, _)| k.trim());
    // `[table]` or `[[array]]` (an option's `[default: …]` is not one).
    let header = l.split('#').next().unwrap_or_default().trim();
    let name = header.trim_start_matches('[').trim_end_matches(']');
    let table = header.starts_with('[')
        && header.ends_with(']')
        && !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    // A key, and a value TOML reads (`W_t = w_x cos ψ` in a derivation is
    // not one).
    let value = l.split_once(" = ").map(|(_, v)| v);
    table
        || key.is_some_and(|k| {
            !k.is_empty()
                && k.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-.\"[]".contains(c))
        }) && value.is_some_and(|v| toml::from_str::<toml::Table>(&format!("v = {v}")).is_ok())
}

/// The TOML examples of a help: indented blocks whose first line is
/// TOML-like, up to the next line that is not indented (blank lines inside
/// kept), dedented.
fn help_toml(help: &str) -> Vec<String> {
    let mut v = Vec::new();
    let mut block: Option<String> = None;
    for line in help.lines() {
        let indented = line.starts_with("  ");
        match &mut block {
            Some(b) if indented || line.trim().is_empty() => {
                b.push_str(line.strip_prefix("  ").unwrap_or(line));
                b.push('\n');
            }
            Some(_) => v.push(block.take().unwrap_or_default()),
            None if indented && tomlish(line) => {
                block = Some(format!("{}\n", &line[2..]));
            }
            None => {}
        }
    }
    v.extend(block);
    v
}

/// The TOML examples of a Markdown text: fenced ```toml blocks, and
/// indented or unlabelled blocks whose first non-comment line is TOML-like.
fn markdown_toml(md: &str) -> Vec<(usize, String)> {
    let mut v = Vec::new();
    let lines: Vec<&str> = md.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i];
        if let Some(lang) = l.trim_start().strip_prefix("```") {
            let start = i + 1;
            i += 1;
            while i < lines.len() && !lines[i].trim_start().starts_with("```") {
                i += 1;
            }
            let body = lines[start..i.min(lines.len())].join("\n");
            if lang.trim() == "toml" || (lang.trim().is_empty() && first_is_toml(&body)) {
                v.push((start + 1, body));
            }
        } else if l.starts_with("    ") && i > 0 && lines[i - 1].trim().is_empty() {
            let start = i;
            while i < lines.len() && (lines[i].starts_with("    ") || lines[i].trim().is_empty()) {
                i += 1;
            }
            let body: Vec<&str> = lines[start..i]
                .iter()
                .map(|l| l.strip_prefix("    ").unwrap_or(l))
                .collect();
            let body = body.join("\n");
            if first_is_toml(&body) {
                v.push((start + 1, body));
            }
            continue;
        }
        i += 1;
    }
    v
}

fn first_is_toml(body: &str) -> bool {
    body.lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .is_some_and(tomlish)
}

#[test]
fn every_toml_example_in_the_help_and_the_readme_parses() {
    let mut seen = 0;
    for cmd in COMMANDS {
        for columns in [80, 100] {
            for block in help_toml(&help(cmd, columns)) {
                seen += 1;
                if let Err(e) = toml::from_str::<toml::Table>(&block) {
                    panic!(
                        "gtt {} --help at {columns} columns: its TOML example does not parse \
                         when pasted: {e}\n{block}",
                        cmd.join(" ")
                    );
                }
            }
        }
    }
    // The suite, sweep and tune files, at two widths each.
    assert!(seen >= 6, "{seen} TOML examples found in the help");
    for doc in ["README.md", "aircraft/README.md", "docs/design.md"] {
        let text = std::fs::read_to_string(repo().join(doc)).unwrap();
        for (line, block) in markdown_toml(&text) {
            if let Err(e) = toml::from_str::<toml::Table>(&block) {
                panic!("{doc}:{line}: a TOML example does not parse: {e}\n{block}");
            }
        }
    }
}

/// How an example is judged.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Expect {
    /// Run to its end: exit 0.
    Done,
    /// A long batch (every script in 6-DOF, a whole tune): started, then
    /// stopped by SIGINT once under way, as its help says it may be: 130,
    /// or 0 if it finished first. Its inputs are all checked before the
    /// first flight, so a start under way means the example is right.
    Started,
}

/// The examples too long for the default test run, by a part of their
/// command line, and why.
const LONG: [(&str, &str); 4] = [
    (
        "fidelity --suite tests/fidelity/nightly.toml",
        "every script in 6-DOF, in full",
    ),
    (
        "fidelity --suite tests/fidelity/smoke.toml",
        "run in full by tests/cli/fidelity.rs",
    ),
    (
        "tune scripts/tune/paper_gains.toml --out",
        "195 6-DOF flights",
    ),
    (
        "fly scripts/link_outage.toml",
        "a whole 6-DOF flight nothing else needs",
    ),
];

fn expect(example: &str) -> Expect {
    if LONG.iter().any(|(k, _)| example.contains(k)) {
        Expect::Started
    } else {
        Expect::Done
    }
}

/// Runs `example` with `sh` in `dir`, `gtt` on the PATH; a `Started` one
/// is sent SIGINT after `under_way`.
fn run_example(example: &str, dir: &Path, bin: &Path, under_way: Duration) -> Output {
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    // A long one is exec'd, so that the stop reaches gtt itself.
    let line = match expect(example) {
        Expect::Started => format!("exec {example}"),
        Expect::Done => example.to_owned(),
    };
    let mut child = Command::new("sh")
        .args(["-c", &line])
        .env("PATH", path)
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    if expect(example) == Expect::Started {
        let t = Instant::now();
        while t.elapsed() < under_way {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        let _ = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .stderr(std::process::Stdio::null())
            .status();
    }
    child.wait_with_output().unwrap()
}

/// A folder laid out as the repository's root for the examples (its
/// scripts and test data, read-only uses), with `gtt` in `bin/`.
fn workspace(dir: &Path) -> PathBuf {
    for sub in ["scripts", "tests", "aircraft"] {
        std::os::unix::fs::symlink(repo().join(sub), dir.join(sub)).unwrap();
    }
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_gtt"), bin.join("gtt")).unwrap();
    bin
}

/// Every example of every `--help`, in the order the helps list them (the
/// main help's flight first, so the compare and plot examples find its
/// run), each run once from a folder laid out as the repository's root.
#[test]
fn every_help_example_runs() {
    let dir = TempDir::new("help-examples");
    let bin = workspace(dir.path());
    let mut all: Vec<String> = Vec::new();
    for cmd in COMMANDS {
        for e in examples(&help(cmd, 200)) {
            if !all.contains(&e) {
                all.push(e);
            }
        }
    }
    // What other examples' runs need comes first: flights before compare,
    // golden and plot.
    all.sort_by_key(|e| !e.starts_with("gtt fly"));
    assert!(all.len() >= 20, "{} examples: {all:#?}", all.len());
    let mut failed = Vec::new();
    for e in &all {
        let o = run_example(e, dir.path(), &bin, Duration::from_secs(8));
        let ok = match expect(e) {
            Expect::Done => o.status.success(),
            Expect::Started => matches!(o.status.code(), Some(0 | 130)),
        };
        if !ok {
            failed.push(format!(
                "{e}\n  exit {:?} (expected {:?}): {}",
                o.status.code(),
                expect(e),
                stderr(&o).lines().last().unwrap_or_default()
            ));
        }
    }
    assert!(
        failed.is_empty(),
        "help examples that fail:\n{}",
        failed.join("\n")
    );
}

/// The README's count of the nightly suite's checks: a check per case's
/// flight, per bound, per golden profile and per agreement (as
/// crates/lab/src/fidelity/checks.rs makes them).
#[test]
fn the_readme_counts_the_nightly_suites_checks() {
    let suite: toml::Table = toml::from_str(
        &std::fs::read_to_string(repo().join("tests/fidelity/nightly.toml")).unwrap(),
    )
    .unwrap();
    let table_len =
        |c: &toml::Value, k: &str| c.get(k).and_then(|t| t.as_table()).map_or(0, |t| t.len());
    let cases = suite["case"].as_array().unwrap();
    let checks: usize = cases
        .iter()
        .map(|c| {
            1 + table_len(c, "physical")
                + table_len(c, "regression")
                + table_len(c, "bounds")
                + usize::from(c.get("golden").is_some())
        })
        .sum::<usize>()
        + suite
            .get("agreement")
            .and_then(|a| a.as_array())
            .map_or(0, Vec::len);
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let said = format!("({checks}\nchecks");
    let said_one_line = format!("({checks} checks");
    assert!(
        readme.contains(&said) || readme.contains(&said_one_line),
        "the README does not say the nightly suite has {checks} checks"
    );
}

/// BENCHMARKS.md's count of the log's columns is a fresh log's.
#[test]
fn benchmarks_counts_the_logs_columns() {
    let dir = TempDir::new("columns");
    let out = dir.path().join("run");
    let o = crate::support::run(&[
        "fly",
        crate::support::script("still_target.toml")
            .to_str()
            .unwrap(),
        "--plant",
        "ideal",
        "--duration",
        "200",
        "--no-figures",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let log = std::fs::read_to_string(out.join("log.csv")).unwrap();
    let columns = log.lines().next().unwrap().split(',').count();
    let text = std::fs::read_to_string(repo().join("BENCHMARKS.md")).unwrap();
    assert!(
        text.contains(&format!("The log has {columns} columns today")),
        "BENCHMARKS.md does not say the log has {columns} columns"
    );
}
