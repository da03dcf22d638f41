//! Helpers: paths, temporary folders, running the binary, an in-memory log.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use gtt_sim::log::{LogRow, LogSink};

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
