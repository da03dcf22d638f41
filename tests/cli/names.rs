//! Names that become paths (a suite's cases, a script's `name`) stay one
//! folder inside the output folder: anything else is refused as bad input
//! with a located error, before anything is written.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::support::{TempDir, gtt, script, stderr};

/// Every file under `root` with its contents, by path.
fn tree(root: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut todo = vec![root.to_owned()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                todo.push(p.clone());
                files.insert(p, Vec::new());
            } else {
                files.insert(p.clone(), std::fs::read(&p).unwrap_or_default());
            }
        }
    }
    files
}

/// A case named `name` (each of the hostile names): exit 2, the error at
/// the name's line and column naming the field, the value and what is
/// allowed, and the folder beside `--out` (the one `../../elsewhere`
/// points at) untouched, as is everything else outside `--out`.
#[test]
fn a_suite_case_name_that_is_not_a_folder_name_is_refused() {
    let dir = TempDir::new("names-suite");
    let sibling = dir.path().join("elsewhere");
    std::fs::create_dir_all(&sibling).unwrap();
    std::fs::write(sibling.join("summary.json"), "someone else's").unwrap();
    let out = dir.path().join("a/out");
    let absolute = sibling.display().to_string();
    for name in [
        "../../elsewhere",
        absolute.as_str(),
        "",
        "javascript:alert(document.cookie)",
        "<script>alert(1)</script>",
    ] {
        let suite = dir.path().join("suite.toml");
        std::fs::write(
            &suite,
            format!(
                "[[case]]\nscript = {:?}\nname = {name:?}\nplant = \"kinematic\"\nduration_s = 2\n",
                script("still_target.toml").display().to_string()
            ),
        )
        .unwrap();
        let before = tree(dir.path());
        let o = gtt()
            .args(["fidelity", "--suite"])
            .arg(&suite)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name:?}: {e}");
        assert!(
            e.contains(&format!("suite.toml:3:8: field `case[0].name`: = {name:?}"))
                && e.contains("ASCII letters, digits, '_', '-', '.' or '+'"),
            "{name:?}: {e}"
        );
        let mut after = tree(dir.path());
        after.retain(|p, _| !p.starts_with(&out));
        assert_eq!(after, before, "{name:?}: written outside --out");
    }
}

/// A script's `name` is its run folder (`runs/NAME`) when no `--out` is
/// given: an absolute name or one going up is refused (exit 2, located),
/// and no folder is made anywhere.
#[test]
fn a_script_name_that_is_not_a_folder_name_is_refused() {
    let dir = TempDir::new("names-script");
    let cwd = dir.path().join("a/b");
    std::fs::create_dir_all(&cwd).unwrap();
    let text = std::fs::read_to_string(script("still_target.toml")).unwrap();
    let absolute = dir.path().join("x").display().to_string();
    for name in [absolute.as_str(), "../../x", ".", ""] {
        let s = dir.path().join("s.toml");
        let line = format!("name = {name:?}");
        let mut found = false;
        let edited: Vec<&str> = text
            .lines()
            .map(|l| {
                if l.starts_with("name =") {
                    found = true;
                    line.as_str()
                } else {
                    l
                }
            })
            .collect();
        assert!(found, "still_target.toml has a name");
        std::fs::write(&s, edited.join("\n")).unwrap();
        let at = text.lines().position(|l| l.starts_with("name =")).unwrap() + 1;
        let before = tree(dir.path());
        let o = gtt()
            .current_dir(&cwd)
            .args(["fly", "--plant", "kinematic", "--duration", "2"])
            .arg(&s)
            .output()
            .unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name:?}: {e}");
        assert!(
            e.contains(&format!("s.toml:{at}:8: field `name`: = {name:?}")),
            "{name:?}: {e}"
        );
        assert_eq!(tree(dir.path()), before, "{name:?}: something was written");
    }
}

/// A script without `name` is named by its file's stem, which becomes its
/// folder the same way: a stem outside the rule is refused too.
#[test]
fn a_script_stem_that_is_not_a_folder_name_is_refused() {
    let dir = TempDir::new("names-stem");
    let text = std::fs::read_to_string(script("still_target.toml")).unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("name ="))
        .map(|l| format!("{l}\n"))
        .collect();
    let s = dir.path().join("..toml");
    std::fs::write(&s, &text).unwrap();
    let before = tree(dir.path());
    let o = gtt()
        .current_dir(dir.path())
        .args(["fly", "--plant", "kinematic", "--duration", "2"])
        .arg(&s)
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("field `name`: the script has no `name`"), "{e}");
    assert_eq!(tree(dir.path()), before, "something was written");
}

/// Every suite, sweep and tune file the repository ships still loads under
/// the name rule (their cases' names and their scripts' stems are folder
/// names).
#[test]
fn every_shipped_suite_sweep_and_tune_loads() {
    let files = |dir: &Path| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        v.sort();
        assert!(!v.is_empty(), "{}", dir.display());
        v
    };
    let repo = crate::support::repo();
    let mut loaded = 0;
    for f in files(&repo.join("tests/fidelity")) {
        gtt_lab::fidelity::Suite::load(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        loaded += 1;
    }
    for f in files(&repo.join("scripts/sweeps")) {
        // Base scripts of the sweeps sit beside them.
        if std::fs::read_to_string(&f)
            .unwrap()
            .contains("[[parameter]]")
        {
            gtt_lab::sweep::Sweep::load(&f)
                .map(drop)
                .map_err(|e| e.to_string())
        } else {
            gtt_sim::scenario::load(&f)
                .map(drop)
                .map_err(|e| e.to_string())
        }
        .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        loaded += 1;
    }
    for f in files(&repo.join("scripts/tune")) {
        gtt_lab::tune::load(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        loaded += 1;
    }
    assert!(loaded >= 10, "{loaded} files");
}

/// A tune's script stem names its flights' folders and, with the
/// evaluation and the seed, their scripts' `name`: a stem outside the rule
/// is refused by `--check`, before any flight (which its name would fail).
#[test]
fn a_tune_script_stem_that_is_not_a_folder_name_is_refused() {
    let dir = TempDir::new("names-tune");
    let s = dir.path().join("my flight.toml");
    std::fs::copy(crate::support::fixture("tune_ideal_ise.toml"), &s).unwrap();
    let tune = dir.path().join("tune.toml");
    std::fs::write(
        &tune,
        format!(
            "budget = 4\nsolver = \"nelder-mead\"\n\n[[script]]\npath = {:?}\n\n\
             [[parameter]]\nfield = \"guidance.g1\"\nrange = [0.02, 0.5]\n\n\
             [[objective]]\nmetric = \"whole_run.y1_rms_m\"\nweight = 1.0\n",
            s.display().to_string()
        ),
    )
    .unwrap();
    let o = gtt().args(["tune", "--check"]).arg(&tune).output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(
            "tune.toml:5:8: field `script[0].path`: the file's stem = \"my flight\" has ' '"
        ),
        "{e}"
    );
}
