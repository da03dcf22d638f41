//! Helpers: paths, temporary folders, running the binary, an in-memory log.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use gtt_sim::records::log::{LogRow, LogSink};

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// A script of the repository.
pub fn script(name: &str) -> PathBuf {
    repo().join("scripts").join(name)
}

/// A fixture of `tests/fixtures`.
pub fn fixture(name: &str) -> PathBuf {
    repo().join("tests/fixtures").join(name)
}

/// A fresh, empty temporary folder, removed when dropped.
pub struct TempDir(PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "gtt-test-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Self(p)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The gtt binary, run from the repository root.
pub fn gtt() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gtt"));
    c.current_dir(repo());
    c
}

pub fn run(args: &[&str]) -> Output {
    gtt().args(args).output().unwrap()
}

/// `gtt sweep F --out OUT` with `extra` arguments after.
pub fn sweep_into(f: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend(extra);
    run(&args)
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Keeps every row in memory.
#[derive(Default)]
pub struct MemLog(pub Vec<LogRow>);

impl LogSink for MemLog {
    fn record(&mut self, row: &LogRow) -> std::io::Result<()> {
        self.0.push(row.clone());
        Ok(())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The watchdog sequence of `link_outage.toml`, checked the same on every
/// plant. Its 1 Hz link has 0.4 ± 0.1 s latency, packets sent in
/// [300, 310) s are lost, hold_s = 5 s and two packets are needed to
/// recover. The last command before the outage arrives at ≈ 299.5–300 s;
/// the watchdog calls it overdue 1.5 periods later (≈ 301 s) and lost-comm
/// 5 s after it (≈ 305 s); the first telemetry after the outage is sent at
/// 310 s, so the second command in a row arrives at ≈ 311.8 s. Returns the
/// times of hold, lost-comm and the return to normal.
pub fn check_outage_sequence(rows: &[LogRow]) -> (f64, f64, f64) {
    let first = |state: &str, after: f64| {
        rows.iter()
            .find(|r| r.t_s >= after && r.watchdog_state.as_str() == state)
            .map(|r| r.t_s)
    };
    let hold = first("hold", 290.0).expect("hold");
    let lost = first("lost-comm", 290.0).expect("lost-comm");
    let normal = first("normal", lost).expect("back to normal");
    assert!((300.3..=301.6).contains(&hold), "hold at {hold}");
    assert!(
        (lost - hold - 3.5).abs() <= 0.2,
        "lost-comm at {lost}, hold at {hold}"
    );
    assert!((311.0..=312.3).contains(&normal), "normal at {normal}");
    // Recovered for good: no lost-comm again (a jitter-delayed command can
    // still make a brief `hold`, as it may at any time).
    assert!(
        !rows
            .iter()
            .any(|r| r.t_s > 313.0 && r.watchdog_state.as_str() == "lost-comm"),
        "lost-comm again after the recovery"
    );
    (hold, lost, normal)
}

/// Copies the folder `from` into `to`, recursively.
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dest = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &dest);
        } else {
            std::fs::copy(e.path(), dest).unwrap();
        }
    }
}

/// A copy of `aircraft/antex_x02` in `into` whose autopilot gain `gain`
/// (an `ap/gain/…` property of its system file) is `value` instead of
/// `shipped`; returns the copy's folder.
pub fn antex_with_gain(into: &Path, gain: &str, shipped: &str, value: &str) -> PathBuf {
    let model = into.join("antex_x02");
    copy_dir(&repo().join("aircraft/antex_x02"), &model);
    let system = model.join("Systems/piccolo_autopilot.xml");
    let xml = std::fs::read_to_string(&system).unwrap();
    let line = |v: &str| format!("<property value=\"{v}\"> {gain} </property>");
    assert!(xml.contains(&line(shipped)), "the shipped {gain} moved");
    std::fs::write(&system, xml.replace(&line(shipped), &line(value))).unwrap();
    model
}

/// A fidelity suite of one kinematic case `still` (scripts/still_target.toml
/// flown `duration_s`) with the regression bounds `bounds` (TOML lines),
/// written in `dir`; returns its path.
pub fn one_case_suite(dir: &Path, duration_s: f64, bounds: &str) -> PathBuf {
    let suite = dir.join("suite.toml");
    std::fs::write(
        &suite,
        format!(
            "[[case]]\nname = \"still\"\nscript = \"{}\"\nplant = \"kinematic\"\n\
             duration_s = {duration_s}\n[case.regression]\n{bounds}\n",
            script("still_target.toml").display()
        ),
    )
    .unwrap();
    suite
}

/// Validates `file` with xmllint against each of `schemas` (paths under
/// `target/test-tools/schemas/`, as `scripts/provision-test-tools.sh`
/// fetches them), returning xmllint's output per schema; `None` (with a
/// message) where xmllint or a schema is missing, which fails under CI.
pub fn xmllint(file: &Path, schemas: &[&str]) -> Option<Vec<Output>> {
    let root = repo().join("target/test-tools/schemas");
    let have_xmllint = Command::new("xmllint")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !have_xmllint || !schemas.iter().all(|s| root.join(s).is_file()) {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must run scripts/provision-test-tools.sh first"
        );
        eprintln!("skipped a schema check ({schemas:?}): run scripts/provision-test-tools.sh");
        return None;
    }
    Some(
        schemas
            .iter()
            .map(|s| {
                Command::new("xmllint")
                    .args(["--noout", "--schema"])
                    .arg(root.join(s))
                    .arg(file)
                    .output()
                    .unwrap()
            })
            .collect(),
    )
}

/// Flies `text` (a script, written to DIR/NAME.toml) in 6-DOF without
/// figures into DIR/NAME; returns its summary.
pub fn fly_6dof(dir: &Path, name: &str, text: &str) -> serde_json::Value {
    let f = dir.join(format!("{name}.toml"));
    std::fs::write(&f, text).unwrap();
    let out = dir.join(name);
    let o = gtt()
        .args([
            "fly",
            &f.display().to_string(),
            "--out",
            &out.display().to_string(),
        ])
        .args(["--plant", "jsbsim", "--no-figures"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// The tables of the Markdown `md`, read by a real GitHub-flavoured
/// Markdown parser (pulldown-cmark with tables), each as its rows of cell
/// texts, the head first. Every row of the source must have as many cells
/// as the head: GitHub drops a row's extra cells (an unescaped `|` in a
/// cell pushes the numbers after it out of the table), so the row's
/// source cells are counted too, split at the pipes the parser splits at.
pub fn markdown_tables(md: &str) -> Vec<Vec<Vec<String>>> {
    use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};
    let mut tables: Vec<Vec<Vec<String>>> = Vec::new();
    let parser = Parser::new_ext(md, Options::ENABLE_TABLES).into_offset_iter();
    for (e, range) in parser {
        match e {
            Event::Start(Tag::Table(_)) => tables.push(Vec::new()),
            Event::Start(Tag::TableHead | Tag::TableRow) => {
                let t = tables.last_mut().unwrap();
                let line = md[range].lines().next().unwrap_or_default();
                let source = line.trim().trim_start_matches('|');
                let cells = source_cells(source);
                let head = t.first().map_or(cells, Vec::len);
                assert_eq!(
                    cells, head,
                    "a row of {cells} cells under {head}: {source}\n{md}"
                );
                t.push(Vec::new());
            }
            Event::Start(Tag::TableCell) => {
                tables
                    .last_mut()
                    .unwrap()
                    .last_mut()
                    .unwrap()
                    .push(String::new());
            }
            Event::Text(t) | Event::Code(t) => {
                if let Some(cell) = tables
                    .last_mut()
                    .and_then(|t| t.last_mut())
                    .and_then(|r| r.last_mut())
                {
                    cell.push_str(&t);
                }
            }
            Event::End(TagEnd::Table) => {
                let t = tables.last().unwrap();
                let n = t[0].len();
                assert!(t.iter().all(|r| r.len() == n), "{t:?}");
            }
            _ => {}
        }
    }
    tables
}

/// The cells of a table row's source (its leading pipe removed): split at
/// each pipe not escaped by a backslash (GitHub splits at one inside a
/// code span too).
fn source_cells(row: &str) -> usize {
    let (mut cells, mut escaped, mut closed) = (0, false, false);
    for c in row.chars() {
        closed = c == '|' && !escaped;
        match c {
            '\\' if !escaped => escaped = true,
            '|' if !escaped => cells += 1,
            _ => escaped = false,
        }
    }
    cells + usize::from(!closed)
}
