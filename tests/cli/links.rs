//! A shared output folder (group- or world-writable) may hold links
//! another user planted at the names gtt writes: gtt never writes through
//! them, so a run cannot be made to overwrite a file of the user who runs
//! it (crates/sim/src/files.rs, crates/lab/src/rundir.rs).

use std::path::{Path, PathBuf};

use crate::support::{TempDir, run, script, stderr};

/// A file outside the output folder, and a link to it planted at `at`.
fn plant(dir: &Path, at: &Path) -> PathBuf {
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "the victim's own file\n").unwrap();
    std::fs::create_dir_all(at.parent().unwrap()).unwrap();
    std::os::unix::fs::symlink(&victim, at).unwrap();
    victim
}

fn unchanged(victim: &Path) {
    let bytes = std::fs::read(victim).unwrap();
    assert!(
        bytes == b"the victim's own file\n",
        "written through the planted link: {}",
        String::from_utf8_lossy(&bytes[..bytes.len().min(120)])
    );
}

fn fly(out: &Path, extra: &[&str]) -> std::process::Output {
    let s = script("still_target.toml");
    let mut args = vec![
        "fly",
        s.to_str().unwrap(),
        "--plant",
        "kinematic",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

#[test]
fn a_planted_lock_link_is_refused_naming_it() {
    let dir = TempDir::new("link-lock");
    let out = dir.path().join("out");
    let victim = plant(dir.path(), &out.join(".gtt.lock"));
    let o = fly(&out, &["--force"]);
    let e = stderr(&o);
    unchanged(&victim);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(".gtt.lock") && e.contains("symbolic link"),
        "{e}"
    );
}

#[test]
fn a_planted_partial_link_in_a_sweep_run_is_not_followed() {
    let dir = TempDir::new("link-sweep");
    let base = crate::support::repo().join("scripts/sweeps/ratio_base.toml");
    let f = dir.path().join("sweep.toml");
    std::fs::write(
        &f,
        format!(
            "base = \"{}\"\nplant = \"kinematic\"\nduration_s = 250\n[[parameter]]\nfield = \"guidance.law\"\nvalues = [\"lgvf\"]\n",
            base.display()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let victim = plant(dir.path(), &out.join("runs/r0000/.params.partial.json"));
    let o = run(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    unchanged(&victim);
    assert!(o.status.success(), "{}", stderr(&o));
    let params = out.join("runs/r0000/params.json");
    assert!(!params.is_symlink());
    let text = std::fs::read_to_string(&params).unwrap();
    assert!(text.contains("lgvf"), "{text}");
}

#[test]
fn a_planted_figure_link_is_not_followed_by_plot() {
    let dir = TempDir::new("link-plot");
    let out = dir.path().join("out");
    let o = fly(&out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let victim = plant(dir.path(), &out.join(".fig10_errors.partial.png"));
    std::os::unix::fs::symlink(&victim, out.join(".fig10_errors.partial.svg")).unwrap();
    let o = run(&["plot", out.to_str().unwrap()]);
    unchanged(&victim);
    assert!(o.status.success(), "{}", stderr(&o));
    let png = out.join("fig10_errors.png");
    assert!(!png.is_symlink());
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(out.join("fig10_errors.svg")).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..100.min(svg.len())]);
}
