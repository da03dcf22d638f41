//! Builds the shipped models (`aircraft/<model>/`, each folder with a
//! `gtt.toml`) into the crate, so that a gtt installed away from its
//! checkout (`cargo install --path crates/cli`) still flies them:
//! `$OUT_DIR/bundled_aircraft.rs` lists every file of every model folder
//! with its bytes (`include_bytes!`), read by `aircraft::catalog`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../aircraft");
    // Cargo scans a folder given here for any change beneath it.
    println!("cargo:rerun-if-changed={}", root.display());
    println!("cargo:rerun-if-changed=build.rs");
    let mut models: Vec<PathBuf> = std::fs::read_dir(&root)
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    models.retain(|m| m.join("gtt.toml").is_file());
    models.sort();
    let mut out = String::from("&[\n");
    for m in &models {
        let name = m.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        let mut files = Vec::new();
        walk(m, Path::new(""), &mut files);
        files.sort();
        let _ = writeln!(out, "    Bundle {{ name: {name:?}, files: &[");
        for rel in files {
            let abs = m.join(&rel).canonicalize().unwrap_or_else(|_| m.join(&rel));
            let _ = writeln!(
                out,
                "        ({:?}, include_bytes!({:?})),",
                rel.to_string_lossy(),
                abs.to_string_lossy()
            );
        }
        out.push_str("    ] },\n");
    }
    out.push(']');
    let dest = Path::new(&std::env::var("OUT_DIR").unwrap_or_default()).join("bundled_aircraft.rs");
    if let Err(e) = std::fs::write(&dest, out) {
        panic!("writing {}: {e}", dest.display());
    }
}

/// Every regular file under `dir/rel`, by its path relative to `dir`.
fn walk(dir: &Path, rel: &Path, into: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir.join(rel)) else {
        return;
    };
    for e in entries.flatten() {
        let sub = rel.join(e.file_name());
        match e.file_type() {
            Ok(t) if t.is_dir() => walk(dir, &sub, into),
            Ok(t) if t.is_file() => into.push(sub),
            _ => {}
        }
    }
}
