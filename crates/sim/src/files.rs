//! Output files that are whole or absent: each is written under a
//! temporary name in its own folder and renamed to its final name only
//! when complete, so that a full disk, a crash or a kill never leaves a
//! partial file under a name a reader trusts.
//!
//! A streamed file ([`RowFile`]) keeps track of where its last whole line
//! ends, so that after a failed write it can be cut back to whole lines
//! and still be kept (a failed or interrupted run keeps its log).
//!
//! An output folder may be shared (group- or world-writable), so another
//! user may have planted a link at a temporary name: every temporary file
//! is made by [`create_fresh`], which never writes through one.

use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The temporary name of `path` while it is written: `.STEM.partial.EXT`
/// in the same folder (so the final rename stays within one file system,
/// and a writer that goes by the extension, as image encoders do, still
/// sees it).
pub fn partial_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!(".{stem}.partial.{}", ext.to_string_lossy()),
        None => format!(".{stem}.partial"),
    };
    path.with_file_name(name)
}

/// A file write that failed, naming the file. The system's reason is part
/// of the message and not a second cause (a field named `source` would be
/// one), so that an error chain prints it once.
#[derive(Debug, thiserror::Error)]
#[error("writing {}: {reason}", path.display())]
pub struct WriteError {
    /// The final name of the file.
    pub path: PathBuf,
    /// What failed.
    pub reason: io::Error,
}

impl WriteError {
    fn new(path: &Path, reason: io::Error) -> Self {
        Self {
            path: path.to_owned(),
            reason,
        }
    }
}

/// Creates `path` new for writing. Whatever stale entry holds the name
/// (a killed run's temporary file, or a link someone planted) is removed
/// first: unlinking removes a link itself, never its target. The file is
/// then made exclusively (`O_EXCL`), which never follows a link and fails
/// rather than share a name another process made in the meantime.
pub fn create_fresh(path: &Path) -> io::Result<File> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(e),
        _ => {}
    }
    OpenOptions::new().write(true).create_new(true).open(path)
}

/// Writes `bytes` to `path` whole or not at all.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic_via(&partial_path(path), path, bytes)
}

/// [`write_atomic`] under the temporary name `tmp` (in `path`'s folder),
/// for a file that several processes write at once (the shards of one
/// sweep each write its `parameters.json`): each under a name of its own,
/// since one writer's [`create_fresh`] of a shared temporary name removes
/// the other's, whose rename then fails.
pub fn write_atomic_via(tmp: &Path, path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let tmp = tmp.to_owned();
    let result = create_fresh(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_data()))
        .and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(WriteError::new(path, e));
    }
    Ok(())
}

/// Renames a finished temporary file to its final name (removing the
/// temporary file if that fails).
pub fn commit(tmp: &Path, path: &Path) -> Result<(), WriteError> {
    std::fs::rename(tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(tmp);
        WriteError::new(path, e)
    })
}

/// A line-oriented file streamed under its temporary name: it knows where
/// its last whole line ends, is cut back to it if a write failed, and is
/// renamed to its final name when finished.
#[derive(Debug)]
pub struct RowFile {
    file: File,
    path: PathBuf,
    tmp: PathBuf,
    written: u64,
    whole: u64,
    failed: Option<io::ErrorKind>,
}

impl RowFile {
    /// Creates `path`'s temporary file.
    pub fn create(path: &Path) -> Result<Self, WriteError> {
        let tmp = partial_path(path);
        let file = create_fresh(&tmp).map_err(|e| WriteError::new(path, e))?;
        Ok(Self {
            file,
            path: path.to_owned(),
            tmp,
            written: 0,
            whole: 0,
            failed: None,
        })
    }

    /// The temporary file being written.
    pub fn partial(&self) -> &Path {
        &self.tmp
    }

    /// Cuts the file back to its last whole line (if a write failed) and
    /// renames it to its final name. Returns the final path and whether
    /// anything was cut.
    pub fn finish(mut self) -> Result<(PathBuf, bool), WriteError> {
        let _ = self.file.flush();
        let cut = self.failed.is_some() || self.whole != self.written;
        if cut {
            self.file
                .set_len(self.whole)
                .map_err(|e| WriteError::new(&self.path, e))?;
        }
        let _ = self.file.sync_data();
        commit(&self.tmp, &self.path)?;
        Ok((self.path, cut))
    }
}

impl Write for RowFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self.file.write(buf) {
            Ok(n) => {
                if let Some(i) = buf[..n].iter().rposition(|b| *b == b'\n') {
                    self.whole = self.written + i as u64 + 1;
                }
                self.written += n as u64;
                Ok(n)
            }
            Err(e) => {
                self.failed = Some(e.kind());
                Err(e)
            }
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_or_absent_and_cut_to_whole_lines() {
        let dir = std::env::temp_dir().join(format!("gtt-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.json");
        write_atomic(&p, b"{}\n").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"{}\n");
        assert!(!partial_path(&p).exists());
        // A folder that does not exist: an error naming the file, nothing left.
        let bad = dir.join("missing/b.json");
        let e = write_atomic(&bad, b"x").unwrap_err();
        assert!(e.to_string().contains("missing/b.json"), "{e}");

        // Two writers of one file, each under its own temporary name:
        // one's write leaves the other's half-written file alone (under
        // one shared name, `create_fresh` would have removed it).
        let shared = dir.join("shared.json");
        let other = partial_path(&shared);
        std::fs::write(&other, b"half").unwrap();
        write_atomic_via(&dir.join(".shared.2-of-2.partial.json"), &shared, b"[]").unwrap();
        assert_eq!(std::fs::read(&shared).unwrap(), b"[]");
        assert_eq!(std::fs::read(&other).unwrap(), b"half");

        let log = dir.join("log.csv");
        let mut f = RowFile::create(&log).unwrap();
        assert!(!log.exists(), "no final name while it is written");
        f.write_all(b"t,a\n1,2\n3,").unwrap();
        let (path, cut) = f.finish().unwrap();
        assert!(cut);
        assert_eq!(std::fs::read_to_string(path).unwrap(), "t,a\n1,2\n");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A link planted at a temporary name is removed, not written
    /// through: its target keeps its text and the real file is written.
    #[test]
    fn a_planted_link_at_a_temporary_name_is_not_followed() {
        let dir = std::env::temp_dir().join(format!("gtt-files-link-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let victim = dir.join("victim.txt");
        std::fs::write(&victim, "mine").unwrap();
        let p = dir.join("params.json");
        let log = dir.join("log.csv");
        for f in [&p, &log] {
            std::os::unix::fs::symlink(&victim, partial_path(f)).unwrap();
        }
        write_atomic(&p, b"{}\n").unwrap();
        let mut f = RowFile::create(&log).unwrap();
        f.write_all(b"t\n").unwrap();
        f.finish().unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "mine");
        assert_eq!(std::fs::read(&p).unwrap(), b"{}\n");
        assert_eq!(std::fs::read(&log).unwrap(), b"t\n");
        assert!(!p.is_symlink() && !log.is_symlink());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
