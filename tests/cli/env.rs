//! `gtt env`: the binary embeds Python and finds it without
//! LD_LIBRARY_PATH (rpath); the opt-out gives the command to run.

use crate::support::{TempDir, gtt, stderr, stdout};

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
        .env_remove("GTT_PYTHON_ENV")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("no Python environment with jsbsim==1.3.3") && e.contains("GTT_NO_PROVISION"),
        "{e}"
    );
    assert!(e.contains("-m venv") && e.contains("pip install -r"), "{e}");
    // Nothing was provisioned.
    assert!(!dir.path().join(".venv-jsbsim").exists());
}
