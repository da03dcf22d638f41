//! `gtt env`: the binary embeds Python and finds it without
//! LD_LIBRARY_PATH (rpath); the opt-out gives the command to run.

use std::path::Path;

use crate::support::{TempDir, gtt, script, stderr, stdout};

#[test]
fn finds_the_environment_without_a_loader_path() {
    let o = gtt()
        .arg("env")
        .env_remove("LD_LIBRARY_PATH")
        .env_remove("GTT_PYTHON_ENV")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("jsbsim              1.3.3"), "{out}");
    assert!(
        out.contains("stock models") && out.contains("jsbsim/aircraft"),
        "{out}"
    );
}

#[test]
fn an_unusable_environment_with_the_opt_out_is_a_clear_error() {
    let dir = TempDir::new("env");
    let o = gtt()
        .arg("env")
        .env("GTT_NO_PROVISION", "1")
        .env("GTT_PROJECT_DIR", dir.path())
        .env("VIRTUAL_ENV", dir.path().join("nothing-here"))
        // The user's own data folder may hold a provisioned environment
        // (another test, or a real run, made it): an empty one here.
        .env("XDG_DATA_HOME", dir.path().join("data"))
        .env_remove("GTT_PYTHON_ENV")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("no Python environment with jsbsim==1.3.3") && e.contains("GTT_NO_PROVISION"),
        "{e}"
    );
    assert!(
        e.contains("-m venv")
            && e.contains("pip install --require-hashes --only-binary=:all:")
            && e.contains("-r ")
            && e.contains("requirements-jsbsim.txt"),
        "{e}"
    );
    // Nothing was provisioned.
    assert!(!dir.path().join(".venv-jsbsim").exists());
}

/// A short 6-DOF flight into `out`, with `envs` set (and GTT_PYTHON_ENV as
/// the caller has it).
fn fly_jsbsim(out: &Path, envs: &[(&str, &Path)]) -> std::process::Output {
    let mut c = gtt();
    c.args(["fly", script("paper_flight_test.toml").to_str().unwrap()])
        .args([
            "--plant",
            "jsbsim",
            "--duration",
            "5",
            "--no-figures",
            "--out",
        ])
        .arg(out);
    for (k, v) in envs {
        c.env(k, v);
    }
    c.output().unwrap()
}

/// Writes a Python file that, when run, leaves `marker` in `dir`.
fn hook(file: &Path, dir: &Path, marker: &str, then: &str) {
    std::fs::create_dir_all(file.parent().unwrap()).unwrap();
    let target = dir.join(marker);
    std::fs::write(
        file,
        format!(
            "open({:?}, 'w').write('ran')\n{then}",
            target.to_str().unwrap()
        ),
    )
    .unwrap();
}

#[test]
fn the_callers_python_variables_and_user_site_do_not_reach_the_interpreter() {
    let dir = TempDir::new("env-hooks");
    let marks = dir.path().join("marks");
    std::fs::create_dir_all(&marks).unwrap();
    let pp = dir.path().join("pythonpath");
    hook(&pp.join("sitecustomize.py"), &marks, "sitecustomize", "");
    hook(&pp.join("usercustomize.py"), &marks, "usercustomize", "");
    // A package named like the real one, and a standard-library module
    // numpy imports, both ahead of everything on PYTHONPATH.
    hook(
        &pp.join("jsbsim/__init__.py"),
        &marks,
        "fake-jsbsim",
        "raise ImportError('the fake jsbsim on PYTHONPATH')\n",
    );
    hook(&pp.join("textwrap.py"), &marks, "fake-textwrap", "");
    // The user site: a .pth file runs its `import` lines.
    let user_base = dir.path().join("userbase");
    let user_site = user_base.join(format!(
        "lib/python{}/site-packages",
        gtt_jsbsim::env::EMBEDDED_PYTHON_VERSION
    ));
    std::fs::create_dir_all(&user_site).unwrap();
    let pth_marker = marks.join("user-site-pth");
    std::fs::write(
        user_site.join("hook.pth"),
        format!(
            "import os; open({:?}, 'w').write('ran')\n",
            pth_marker.to_str().unwrap()
        ),
    )
    .unwrap();
    hook(
        &user_site.join("usercustomize.py"),
        &marks,
        "user-site-usercustomize",
        "",
    );
    let startup = dir.path().join("startup.py");
    hook(&startup, &marks, "pythonstartup", "");
    let o = fly_jsbsim(
        &dir.path().join("run"),
        &[
            ("PYTHONPATH", &pp),
            ("PYTHONUSERBASE", &user_base),
            ("PYTHONSTARTUP", &startup),
        ],
    );
    let ran: Vec<String> = std::fs::read_dir(&marks)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        ran.is_empty(),
        "the caller's Python hooks ran in the flight: {ran:?}"
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("run/summary.json").is_file());
}

#[test]
fn a_bogus_pythonhome_is_ignored() {
    let dir = TempDir::new("env-home");
    let nowhere = Path::new("/nonexistent");
    let o = gtt()
        .arg("env")
        .env("PYTHONHOME", nowhere)
        .output()
        .unwrap();
    assert!(o.status.success(), "gtt env: {}", stderr(&o));
    assert!(
        stdout(&o).contains("jsbsim              1.3.3"),
        "{}",
        stdout(&o)
    );
    let o = fly_jsbsim(&dir.path().join("run"), &[("PYTHONHOME", nowhere)]);
    assert!(o.status.success(), "gtt fly: {}", stderr(&o));
}

/// A folder laid out like an environment with jsbsim 1.3.3 installed, but
/// without its interpreter.
fn env_without_interpreter(root: &Path) {
    let sp = root.join(format!(
        "lib/python{}/site-packages",
        gtt_jsbsim::env::EMBEDDED_PYTHON_VERSION
    ));
    std::fs::create_dir_all(sp.join("jsbsim-1.3.3.dist-info")).unwrap();
}

#[test]
fn an_environment_without_its_interpreter_is_named_as_such() {
    let dir = TempDir::new("env-nopython");
    let root = dir.path().join("venv");
    env_without_interpreter(&root);
    let o = gtt()
        .arg("env")
        .env("GTT_PYTHON_ENV", &root)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains(&format!("GTT_PYTHON_ENV={}", root.display()))
            && e.contains("has no interpreter (bin/python"),
        "{e}"
    );
    // A flight cannot start: a run failure, with the same reason.
    let o = fly_jsbsim(&dir.path().join("run"), &[("GTT_PYTHON_ENV", &root)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("has no interpreter"), "{}", stderr(&o));
}

#[test]
fn an_environment_whose_standard_library_is_broken_is_an_error_not_a_fatal_exit() {
    let dir = TempDir::new("env-nostdlib");
    let root = dir.path().join("venv");
    env_without_interpreter(&root);
    let python = root.join("bin/python");
    std::fs::create_dir_all(python.parent().unwrap()).unwrap();
    std::fs::write(&python, "#!/bin/sh\n").unwrap();
    // Its home has the landmark CPython looks for (os.py), and nothing else:
    // no `encodings`, so CPython's start fails.
    let home = dir.path().join("home");
    let stdlib = home.join(format!(
        "lib/python{}",
        gtt_jsbsim::env::EMBEDDED_PYTHON_VERSION
    ));
    std::fs::create_dir_all(&stdlib).unwrap();
    std::fs::write(stdlib.join("os.py"), "").unwrap();
    std::fs::write(
        root.join("pyvenv.cfg"),
        format!("home = {}\n", home.join("bin").display()),
    )
    .unwrap();
    let o = gtt()
        .arg("env")
        .env("GTT_PYTHON_ENV", &root)
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(!e.contains("Fatal Python error"), "{e}");
    assert!(
        e.contains(&format!(
            "the embedded Python could not start as {}",
            python.display()
        )) && e.contains(&home.join("bin").display().to_string())
            && e.contains("init_fs_encoding"),
        "{e}"
    );
}
