//! A fuzz of every input kind's schema: each shipped flight script,
//! fidelity suite, sweep, tune file and model adaptor, a latency trace, a
//! target track and a run log, mutated field by field (removed,
//! duplicated, retyped, set out of range), is read through the validation
//! its command runs before it flies (nothing is flown). Every mutation
//! must give no panic, and either pass or be refused with an error that
//! names the file (and its line where the file has lines to name).
//! Duplicates, retypes and non-finite numbers must always be refused; the
//! mutations that pass are printed (`--nocapture`) for review.

#![allow(clippy::unwrap_used, missing_docs)]

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use toml_edit::{DocumentMut, Item, TableLike, Value};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A copy of the repository's inputs (scripts, suites with their golden
/// profiles, adaptors) in a scratch folder: mutations are written there,
/// never into the repository.
struct Tree(PathBuf);

impl Tree {
    fn new(name: &str) -> Self {
        let root = std::env::temp_dir().join(format!("gtt-fuzz-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        for dir in ["scripts", "tests/fidelity", "tests/golden", "aircraft"] {
            copy_dir(&repo().join(dir), &root.join(dir));
        }
        Self(root)
    }
}

impl Drop for Tree {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

/// How an input kind is validated: what its command runs before flying.
type Check = fn(&Path) -> Result<(), String>;

fn check_script(p: &Path) -> Result<(), String> {
    let s = gtt_sim::scenario::load(p).map_err(|e| e.to_string())?;
    gtt_lab::plants::chosen(None, s.plant.as_deref())
        .map_err(|m| gtt_sim::scenario::locate_field(p, "plant", m).to_string())?;
    // As `gtt fly` reports a setup error: after the script's name.
    gtt_sim::runner::preflight(&s).map_err(|e| format!("setting up {}: {e}", p.display()))
}

fn check_suite(p: &Path) -> Result<(), String> {
    gtt_lab::fidelity::Suite::load(p)
        .map(drop)
        .map_err(|e| e.to_string())
}

fn check_sweep(p: &Path) -> Result<(), String> {
    gtt_lab::sweep::Sweep::load(p)
        .map(drop)
        .map_err(|e| e.to_string())
}

fn check_tune(p: &Path) -> Result<(), String> {
    gtt_lab::tune::load(p).map(drop).map_err(|e| e.to_string())
}

fn check_adaptor(p: &Path) -> Result<(), String> {
    gtt_sim::aircraft::adaptor::Adaptor::load(p)
        .map(drop)
        .map_err(|e| e.to_string())
}

fn check_latency(p: &Path) -> Result<(), String> {
    gtt_sim::link::read_latency_trace(p)
        .map(drop)
        .map_err(|e| format!("link.latency_csv: {e}"))
}

/// A track is checked by the script that names it.
fn check_track(p: &Path) -> Result<(), String> {
    let script = p.with_file_name("fuzz_track.toml");
    let text = std::fs::read_to_string(repo().join("scripts/replay_track.toml"))
        .unwrap()
        .replace("data/winding_road_track.csv", &p.display().to_string());
    std::fs::write(&script, text).unwrap();
    check_script(&script)
}

fn check_log(p: &Path) -> Result<(), String> {
    gtt_analysis::runlog::check_drawable(p).map_err(|e| e.to_string())?;
    gtt_analysis::runlog::RunLog::read(p)
        .map(drop)
        .map_err(|e| e.to_string())
}

/// What a mutation did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Op {
    Remove,
    Duplicate,
    Retype,
    OutOfRange,
    NonFinite,
}

/// One mutation's outcome.
enum Outcome {
    Accepted,
    /// Refused naming the file, with a line (`file:12`) or without.
    Located(bool),
    Unlocated(String),
    Panicked(String),
}

#[derive(Default)]
struct Tally {
    tried: usize,
    accepted: Vec<String>,
    refused: usize,
    with_line: usize,
    failures: Vec<String>,
    /// Accepted, and left to another check (see [`deferred`]).
    deferred: Vec<String>,
}

/// Mutations accepted today whose refusal belongs to a check this fuzz
/// does not reach: a sweep's `field` is a path into its base script, which
/// `Sweep::load` only parses (each path's existence and type are the
/// sweep design's check, made before the first child starts); a log's
/// cells other than `t_s` may be NaN or infinite (a value the run did not
/// have, as `gtt fly` writes them).
fn deferred(label: &str) -> bool {
    (label.contains(": Retype parameter[") && label.contains("].field = \"fuzz\""))
        || (label.starts_with("log.csv: NonFinite") && !label.contains(" t_s = "))
}

impl Tally {
    /// Writes `text` over `file`, checks it, restores `original`.
    fn try_one(
        &mut self,
        file: &Path,
        original: &str,
        text: &str,
        check: Check,
        op: Op,
        what: &str,
    ) {
        std::fs::write(file, text).unwrap();
        let outcome = match catch_unwind(AssertUnwindSafe(|| check(file))) {
            Err(p) => Outcome::Panicked(
                p.downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                    .unwrap_or_default(),
            ),
            Ok(Ok(())) => Outcome::Accepted,
            Ok(Err(e)) => located(&e, file),
        };
        std::fs::write(file, original).unwrap();
        self.tried += 1;
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        let label = format!("{name}: {op:?} {what}");
        match outcome {
            Outcome::Accepted => {
                if deferred(&label) {
                    self.deferred.push(label);
                } else {
                    if matches!(op, Op::Duplicate | Op::Retype | Op::NonFinite) {
                        self.failures.push(format!("{label}: accepted"));
                    }
                    self.accepted.push(label);
                }
            }
            Outcome::Located(line) => {
                self.refused += 1;
                self.with_line += usize::from(line);
            }
            Outcome::Unlocated(e) => {
                self.refused += 1;
                self.failures.push(format!("{label}: not located: {e}"));
            }
            Outcome::Panicked(e) => self.failures.push(format!("{label}: panicked: {e}")),
        }
    }
}

/// Whether `e` names `file`, and with a line (`file:12`).
fn located(e: &str, file: &Path) -> Outcome {
    let name = file.file_name().unwrap().to_string_lossy().into_owned();
    let found = e.match_indices(&format!("{name}:")).any(|(i, m)| {
        e[i + m.len()..]
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit())
    });
    if found || (e.contains(&name) && !e.contains("panicked")) {
        Outcome::Located(found)
    } else {
        Outcome::Unlocated(e.to_owned())
    }
}

/// A step into a TOML document: a key, and an index if the key holds an
/// array of tables.
type Path_ = Vec<(String, Option<usize>)>;

/// Every key of the document (tables, arrays of tables, values, inline
/// tables' keys), as paths.
fn keys(t: &dyn TableLike, prefix: &Path_, out: &mut Vec<Path_>) {
    for (k, item) in t.iter() {
        let mut p = prefix.clone();
        p.push((k.to_owned(), None));
        out.push(p.clone());
        match item {
            Item::Table(t) => keys(t, &p, out),
            Item::Value(Value::InlineTable(t)) => keys(t, &p, out),
            Item::ArrayOfTables(a) => {
                for (i, t) in a.iter().enumerate() {
                    let mut q = prefix.clone();
                    q.push((k.to_owned(), Some(i)));
                    keys(t, &q, out);
                }
            }
            _ => {}
        }
    }
}

/// The table holding the last key of `path`.
fn parent<'a>(doc: &'a mut DocumentMut, path: &Path_) -> Option<&'a mut dyn TableLike> {
    let mut t: &mut dyn TableLike = doc.as_table_mut();
    for (k, i) in &path[..path.len() - 1] {
        let item = t.get_mut(k)?;
        t = match i {
            Some(i) => item.as_array_of_tables_mut()?.get_mut(*i)?,
            None => item.as_table_like_mut()?,
        };
    }
    Some(t)
}

fn shown(path: &Path_) -> String {
    path.iter()
        .map(|(k, i)| match i {
            Some(i) => format!("{k}[{i}]"),
            None => k.clone(),
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// The values a field of this kind is retyped to and set out of range to.
fn replacements(item: &Item) -> Vec<(Op, &'static str)> {
    let number = item.as_integer().is_some() || item.as_float().is_some();
    let mut r: Vec<(Op, &'static str)> = [
        ("string", "\"fuzz\""),
        ("number", "7"),
        ("bool", "true"),
        ("array", "[1]"),
        ("table", "{ fuzz = 1 }"),
    ]
    .into_iter()
    .filter(|(kind, _)| match *kind {
        "string" => item.as_str().is_none(),
        "number" => !number,
        "bool" => item.as_bool().is_none(),
        "array" => item.as_array().is_none(),
        _ => !item.is_table_like(),
    })
    .map(|(_, v)| (Op::Retype, v))
    .collect();
    if number {
        for v in ["-1", "0", "0.5", "1e12", "-1e12"] {
            r.push((Op::OutOfRange, v));
        }
        for v in ["nan", "inf", "-inf", "\"NaN\""] {
            r.push((Op::NonFinite, v));
        }
    }
    if item.as_str().is_some() {
        r.push((Op::OutOfRange, "\"\""));
    }
    if let Some(a) = item.as_array()
        && let Some(last) = a.iter().last()
    {
        // One element more, one fewer.
        let more = format!(
            "[{}, {last}]",
            a.iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(",")
        );
        r.push((Op::OutOfRange, Box::leak(more.into_boxed_str())));
        if a.len() > 1 {
            let fewer = format!(
                "[{}]",
                a.iter()
                    .take(a.len() - 1)
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join(",")
            );
            r.push((Op::OutOfRange, Box::leak(fewer.into_boxed_str())));
        }
    }
    r
}

/// Whether a key is fuzzed: every key but a suite's bounds after the first
/// two of each table (each bound is the same schema, and a suite is
/// checked with all its scripts: the whole of nightly.toml's bounds would
/// take minutes and try nothing new).
fn sampled(doc: &DocumentMut, path: &Path_) -> bool {
    let n = path.len();
    if n < 2 || !["physical", "regression", "bounds"].contains(&path[n - 2].0.as_str()) {
        return true;
    }
    let mut d = doc.clone();
    parent(&mut d, path).is_some_and(|t| {
        t.iter()
            .position(|(k, _)| k == path[n - 1].0)
            .is_some_and(|i| i < 2)
    })
}

/// Every mutation of a TOML file.
fn fuzz_toml(t: &mut Tally, file: &Path, check: Check) {
    let original = std::fs::read_to_string(file).unwrap();
    assert!(
        check(file).is_ok(),
        "{} must pass unmutated: {:?}",
        file.display(),
        check(file)
    );
    let doc: DocumentMut = original.parse().unwrap();
    let mut paths = Vec::new();
    keys(doc.as_table(), &Vec::new(), &mut paths);
    for path in paths.iter().filter(|p| sampled(&doc, p)) {
        let (key, _) = path.last().unwrap();
        let mut removed = doc.clone();
        let Some(p) = parent(&mut removed, path) else {
            continue;
        };
        let current = p.get(key).cloned().unwrap_or(Item::None);
        p.remove(key);
        t.try_one(
            file,
            &original,
            &removed.to_string(),
            check,
            Op::Remove,
            &shown(path),
        );
        for (op, v) in replacements(&current) {
            let mut d = doc.clone();
            let p = parent(&mut d, path).unwrap();
            p.insert(key, Item::Value(v.parse::<Value>().unwrap()));
            t.try_one(
                file,
                &original,
                &d.to_string(),
                check,
                op,
                &format!("{} = {v}", shown(path)),
            );
        }
    }
    // A key given twice (TOML refuses it; toml_edit cannot write it: the
    // line is repeated in the text).
    for (n, line) in original.lines().enumerate() {
        let code = line.split('#').next().unwrap_or("").trim();
        if code.is_empty() || code.starts_with('[') || !code.contains('=') || code.ends_with('[') {
            continue;
        }
        let mut lines: Vec<&str> = original.lines().collect();
        lines.insert(n + 1, line);
        t.try_one(
            file,
            &original,
            &(lines.join("\n") + "\n"),
            check,
            Op::Duplicate,
            &format!("line {}", n + 1),
        );
    }
}

/// Every mutation of a CSV file: each cell of its first rows and its last
/// set out of range or to text, each column removed or duplicated, and
/// two rows swapped.
fn fuzz_csv(t: &mut Tally, file: &Path, check: Check) {
    let original = std::fs::read_to_string(file).unwrap();
    assert!(check(file).is_ok(), "{}: {:?}", file.display(), check(file));
    let lines: Vec<&str> = original.lines().collect();
    let header = lines.iter().position(|l| !l.starts_with('#')).unwrap();
    let columns: Vec<&str> = lines[header].split(',').collect();
    let rows: Vec<usize> = (header + 1..lines.len().min(header + 4))
        .chain([lines.len() - 1])
        .collect();
    for &r in &rows {
        for c in 0..columns.len() {
            for (op, v) in [
                (Op::Retype, "fuzz"),
                (Op::Remove, ""),
                (Op::OutOfRange, "-1"),
                (Op::OutOfRange, "1e12"),
                (Op::OutOfRange, "400"),
                (Op::NonFinite, "nan"),
                (Op::NonFinite, "inf"),
            ] {
                let mut cells: Vec<String> = lines[r].split(',').map(str::to_owned).collect();
                cells[c] = v.to_owned();
                let mut l: Vec<String> = lines.iter().map(|s| (*s).to_owned()).collect();
                l[r] = cells.join(",");
                let what = format!("line {} {} = {v:?}", r + 1, columns[c]);
                t.try_one(file, &original, &(l.join("\n") + "\n"), check, op, &what);
            }
        }
    }
    for c in 0..columns.len() {
        for op in [Op::Remove, Op::Duplicate] {
            let l: Vec<String> = lines
                .iter()
                .enumerate()
                .map(|(i, line)| {
                    if i < header {
                        return (*line).to_owned();
                    }
                    let mut cells: Vec<&str> = line.split(',').collect();
                    if op == Op::Remove {
                        cells.remove(c);
                    } else {
                        cells.insert(c, cells[c]);
                    }
                    cells.join(",")
                })
                .collect();
            let what = format!("column {}", columns[c]);
            t.try_one(file, &original, &(l.join("\n") + "\n"), check, op, &what);
        }
    }
    let mut l: Vec<&str> = lines.clone();
    l.swap(header + 1, header + 2);
    t.try_one(
        file,
        &original,
        &(l.join("\n") + "\n"),
        check,
        Op::OutOfRange,
        "rows 1 and 2 swapped",
    );
}

fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

/// A sweep file names a `base`; the other TOML files of scripts/sweeps/
/// are the scripts they sweep.
fn is_sweep(p: &Path) -> bool {
    let t: toml::Table = toml::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
    t.contains_key("base")
}

/// A short run log, as `gtt fly` writes it.
fn write_log(path: &Path) {
    use gtt_sim::records::log::{CsvLog, LogRow, LogSink};
    let mut log = CsvLog::new(std::fs::File::create(path).unwrap()).unwrap();
    for i in 0..5 {
        log.record(&LogRow {
            t_s: f64::from(i) * 0.1,
            ..LogRow::default()
        })
        .unwrap();
    }
    log.flush().unwrap();
}

#[test]
fn every_input_kind_refuses_its_mutations_with_a_located_error() {
    let tree = Tree::new("schema");
    let root = &tree.0;
    let mut tally = Tally::default();
    let mut kinds: Vec<(&str, PathBuf, Check)> = Vec::new();
    for p in toml_files(&root.join("scripts")) {
        kinds.push(("script", p, check_script));
    }
    for p in toml_files(&root.join("scripts/sweeps")) {
        if is_sweep(&p) {
            kinds.push(("sweep", p, check_sweep));
        } else {
            kinds.push(("script", p, check_script));
        }
    }
    for p in toml_files(&root.join("scripts/tune")) {
        kinds.push(("tune", p, check_tune));
    }
    for p in toml_files(&root.join("tests/fidelity")) {
        kinds.push(("suite", p, check_suite));
    }
    for m in ["antex_x02", "c172x"] {
        kinds.push((
            "adaptor",
            root.join("aircraft").join(m).join("gtt.toml"),
            check_adaptor,
        ));
    }
    let started = std::time::Instant::now();
    let only = std::env::var("GTT_FUZZ_ONLY").ok();
    for (kind, p, check) in &kinds {
        if only.as_deref().is_some_and(|o| o != *kind) {
            continue;
        }
        fuzz_toml(&mut tally, p, *check);
    }
    let latency = root.join("scripts/data/latency.csv");
    std::fs::write(
        &latency,
        "# a trace\nt_s,latency_s\n0,0.2\n10,0.4\n20,0.3\n30,1.5\n",
    )
    .unwrap();
    let log = root.join("log.csv");
    write_log(&log);
    for (kind, p, check) in [
        ("latency", latency, check_latency as Check),
        (
            "track",
            root.join("scripts/data/winding_road_track.csv"),
            check_track,
        ),
        ("log", log, check_log),
    ] {
        if only.as_deref().is_some_and(|o| o != kind) {
            continue;
        }
        fuzz_csv(&mut tally, &p, check);
    }
    eprintln!(
        "schema fuzz: {} inputs, {} mutations in {:.1} s: {} accepted, {} refused ({} with a file:line), {} deferred",
        kinds.len() + 3,
        tally.tried,
        started.elapsed().as_secs_f64(),
        tally.accepted.len(),
        tally.refused,
        tally.with_line,
        tally.deferred.len(),
    );
    for a in &tally.accepted {
        eprintln!("  accepted: {a}");
    }
    for a in &tally.deferred {
        eprintln!("  deferred: {a}");
    }
    assert!(
        tally.failures.is_empty(),
        "{} failures:\n{}",
        tally.failures.len(),
        tally.failures.join("\n")
    );
}

/// `file` (in `tree`) with its first line matching `from` replaced by `to`.
fn edited(file: &Path, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with(from))
        .unwrap_or_else(|| panic!("no {from:?} in {}", file.display()));
    text.replacen(line, to, 1)
}

/// A fixed-length array of a batch file (a suite's bound, a sweep's or a
/// tune's range) with an element more is refused at its line, not read
/// as its first two.
#[test]
fn batch_files_take_their_pairs_exactly() {
    let tree = Tree::new("pairs");
    let root = &tree.0;
    let cases: [(&str, &str, &str, Check); 3] = [
        (
            "tests/fidelity/smoke.toml",
            "\"legs[0].after_convergence.y1_rms_m\"",
            "\"legs[0].after_convergence.y1_rms_m\" = [0, 19, 30]",
            check_suite,
        ),
        (
            "scripts/tune/paper_gains.toml",
            "range = [0.05, 1.0]",
            "range = [0.05, 1.0, 2.0]",
            check_tune,
        ),
        (
            "scripts/sweeps/camera_gains_radius.toml",
            "values = [100.0, 150.0",
            "range = [100, 200, 300]\nsteps = 3",
            check_sweep,
        ),
    ];
    for (file, from, to, check) in cases {
        let p = root.join(file);
        let text = edited(&p, from, to);
        std::fs::write(&p, &text).unwrap();
        let first = to.lines().next().unwrap();
        let line = text.lines().position(|l| l == first).unwrap() + 1;
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let e = check(&p).expect_err(to);
        assert!(
            e.contains(&format!("{name}:{line}:")) && e.contains("exactly 2 elements"),
            "{to}: {e}"
        );
    }
}
