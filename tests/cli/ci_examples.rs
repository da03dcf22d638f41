//! The nightly job definitions users drop into their CI (`ci-examples/`)
//! are valid for the services that run them, checked with
//! check-jsonschema's vendored SchemaStore schemas (GitHub workflows,
//! GitLab CI), and run the suite the README documents.

use std::path::{Path, PathBuf};

use crate::support::{TempDir, repo, stderr, stdout};

/// check-jsonschema from `scripts/provision-test-tools.sh`, if provisioned
/// (without it the checks skip with a message, except under CI).
pub(crate) fn checker() -> Option<PathBuf> {
    let bin = repo().join("target/test-tools/venv/bin/check-jsonschema");
    if bin.is_file() {
        return Some(bin);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI must run scripts/provision-test-tools.sh first"
    );
    eprintln!("skipped the CI-schema check: run scripts/provision-test-tools.sh");
    None
}

fn validate(bin: &Path, schema: &str, file: &Path) -> std::process::Output {
    std::process::Command::new(bin)
        .args(["--builtin-schema", schema])
        .arg(file)
        .output()
        .unwrap()
}

/// The README's nightly command, as the job definitions must run it.
const NIGHTLY: &str = "fidelity --suite tests/fidelity/nightly.toml --out runs/nightly --jobs 2";

#[test]
fn the_nightly_job_definitions_are_valid_and_run_the_suite() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    assert!(
        readme.contains(NIGHTLY),
        "the README's nightly command moved"
    );
    let jobs = [
        ("github-nightly.yml", "vendor.github-workflows"),
        ("gitlab-nightly.yml", "vendor.gitlab-ci"),
    ];
    for (file, _) in jobs {
        let text = std::fs::read_to_string(repo().join("ci-examples").join(file)).unwrap();
        assert!(
            text.contains(NIGHTLY),
            "{file} does not run the nightly suite"
        );
        assert!(
            text.contains("runs/nightly/junit.xml"),
            "{file} keeps no junit.xml"
        );
        assert!(
            readme.contains(&format!("ci-examples/{file}")),
            "the README does not point to {file}"
        );
        // The figures' font is built into gtt (tests/cli/plot.rs draws them
        // with every system font hidden): a job installing one says it is
        // needed.
        assert!(
            !text.contains("fonts-"),
            "{file} installs a font package the figures do not need"
        );
    }
    let Some(bin) = checker() else { return };
    let dir = TempDir::new("ci-examples");
    for (file, schema) in jobs {
        let path = repo().join("ci-examples").join(file);
        let o = validate(&bin, schema, &path);
        assert!(o.status.success(), "{file}: {}{}", stdout(&o), stderr(&o));
        // The checker catches a broken definition (a misspelt key), so its
        // pass above means something.
        let text = std::fs::read_to_string(&path).unwrap();
        let broken = if file.starts_with("github") {
            text.replacen("runs-on:", "run-on:", 1)
        } else {
            text.replacen("script:", "scripts:", 1)
        };
        assert_ne!(broken, text);
        let bad = dir.path().join(file);
        std::fs::write(&bad, broken).unwrap();
        let o = validate(&bin, schema, &bad);
        assert!(!o.status.success(), "{file}: a broken copy passed");
    }
}
