//! Where the project's data lives: the folder holding `aircraft/`.

use std::path::{Path, PathBuf};

/// The project folder: `GTT_PROJECT_DIR` if set, else the repository this
/// build came from (the folder holding `aircraft/` and `scripts/`).
pub fn project_dir() -> PathBuf {
    std::env::var_os("GTT_PROJECT_DIR")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let built = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
            built.canonicalize().unwrap_or(built)
        })
}

/// The project's aircraft folder (`<project>/aircraft`).
pub fn aircraft_dir() -> PathBuf {
    project_dir().join("aircraft")
}
