//! A run's output folder, held by one run at a time: an exclusive lock on
//! `DIR/.gtt.lock` (which also records the holder's PID) for as long as the
//! run and its figures take. A second `gtt fly` into the same folder fails
//! at once, naming the folder and the holder.
//!
//! The folder may be shared with other users, so the lock file is opened
//! without following a link (`O_NOFOLLOW`): a link planted at its name
//! would otherwise have the run write its PID into the link's target.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};

use crate::error::{Context, Result, bail, output};

/// The files a flight writes in its folder (`gtt fly`, and `gtt.fly` from
/// Python): `force` replaces exactly these.
pub const FLY_OUTPUTS: [&str; 24] = [
    "report.html",
    "script-as-flown.toml",
    "log.csv",
    "summary.json",
    gtt_sim::records::envelope::FILE,
    "commands.csv",
    "replay.json",
    "tracks.kml",
    "fig07_tracks.png",
    "fig07_tracks.svg",
    "fig08_surfaces.png",
    "fig08_surfaces.svg",
    "fig09_target_wind.png",
    "fig09_target_wind.svg",
    "fig10_errors.png",
    "fig10_errors.svg",
    "fig11_link.png",
    "fig11_link.svg",
    "fig12_airspeed_bank.png",
    "fig12_airspeed_bank.svg",
    "fig13_camera.png",
    "fig13_camera.svg",
    "fig14_geolocation.png",
    "fig14_geolocation.svg",
];

/// The lock file's name in a run folder.
pub const LOCK: &str = ".gtt.lock";

/// A locked output folder.
pub struct RunDir {
    dir: PathBuf,
    _lock: File,
}

impl RunDir {
    /// Creates `dir` if needed and locks it. If it already holds files
    /// other than gtt's lock and temporary files, they are kept and the
    /// folder is refused unless `force`, in which case exactly `outputs`
    /// are removed.
    pub fn open(dir: &Path, force: bool, outputs: &[&str]) -> Result<Self> {
        let held = Self::hold(dir, LOCK)?;
        let others = std::fs::read_dir(dir)
            .with_context(|| format!("reading output folder {}", dir.display()))?
            .flatten()
            .any(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                name != LOCK && !name.contains(".partial")
            });
        let dir = held.path();
        if others && !force {
            bail!(
                "output folder {} is not empty; pass --force to overwrite its log, summary, figures and map, or choose another --out",
                dir.display()
            );
        }
        for f in outputs {
            let p = dir.join(f);
            if p.exists() {
                std::fs::remove_file(&p).map_err(output("removing", &p))?;
            }
        }
        // Temporary files of an earlier run that was killed.
        for e in std::fs::read_dir(dir)?.flatten() {
            if e.file_name().to_string_lossy().contains(".partial") {
                let _ = std::fs::remove_file(e.path());
            }
        }
        Ok(held)
    }

    /// Creates `dir` if needed and locks its lock file `lock_name` (a
    /// sweep's shards each hold their own, so that shards of one sweep
    /// share its folder while the same shard twice is refused). A lock
    /// held by another process is refused naming it (bad input: choose
    /// another folder); a folder or lock file that cannot be made or
    /// written is a failed write.
    pub fn hold(dir: &Path, lock_name: &str) -> Result<Self> {
        std::fs::create_dir_all(dir).map_err(output("creating output folder", dir))?;
        let lock_path = dir.join(lock_name);
        let mut lock = open_lock(&lock_path)?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = lock.read_to_string(&mut holder);
                let holder = holder.trim();
                bail!(
                    "output folder {} is in use by another gtt run ({}); wait for it to finish or choose another --out",
                    dir.display(),
                    if holder.is_empty() {
                        "its PID is not recorded yet".to_owned()
                    } else {
                        format!("PID {holder}")
                    }
                );
            }
            Err(std::fs::TryLockError::Error(e)) => {
                return Err(output("locking", &lock_path)(e));
            }
        }
        lock.set_len(0)
            .and_then(|()| lock.seek(SeekFrom::Start(0)).map(|_| ()))
            .and_then(|()| writeln!(lock, "{}", std::process::id()))
            .map_err(output("writing", &lock_path))?;
        Ok(Self {
            dir: dir.to_owned(),
            _lock: lock,
        })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// A file in it.
    pub fn join(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
}

/// Opens (creating it if needed) the lock file at `path`, refusing a link
/// or anything else that is not a plain file, naming it.
fn open_lock(path: &Path) -> Result<File> {
    let refuse = |what: &str| -> Result<File> {
        bail!(
            "{} is {what}, not a lock file; gtt does not write through it (remove it, or choose another --out)",
            path.display()
        )
    };
    let lock = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .custom_flags(libc::O_NOFOLLOW)
        .open(path);
    match lock {
        Err(e) if e.raw_os_error() == Some(libc::ELOOP) => refuse("a symbolic link"),
        Err(e) => Err(output("creating", path)(e)),
        Ok(f) if !f.metadata().is_ok_and(|m| m.is_file()) => refuse("not a plain file"),
        Ok(f) => Ok(f),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `RunDir::open(dir, true, outputs)`, retried for up to 2 s while the
    /// lock is held by this very process: another test of this binary that
    /// forks a child (the pool's, provenance's `git`) gives the child a copy
    /// of every open descriptor until it execs (close-on-exec closes them
    /// only then), and a copy keeps the lock's open file description, so
    /// the lock just dropped here can outlive its drop for that moment.
    fn open_once_released(dir: &Path, outputs: &[&str]) -> RunDir {
        let own = format!("PID {}", std::process::id());
        let start = std::time::Instant::now();
        loop {
            match RunDir::open(dir, true, outputs) {
                Ok(d) => return d,
                Err(e) if e.to_string().contains(&own) && start.elapsed().as_secs() < 2 => {
                    std::thread::sleep(std::time::Duration::from_millis(10));
                }
                Err(e) => panic!("{e}"),
            }
        }
    }

    /// A folder is held by one run at a time; a non-empty one is refused
    /// unless forced, and forcing removes exactly the outputs named.
    #[test]
    fn a_folder_is_held_once_and_kept_unless_forced() {
        let dir = std::env::temp_dir().join(format!("gtt-lab-rundir-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let held = RunDir::open(&dir, false, &[]).unwrap();
        assert_eq!(held.path(), dir);
        let e = RunDir::open(&dir, true, &[]).err().unwrap().to_string();
        assert!(e.contains("is in use by another gtt run"), "{e}");
        assert!(e.contains(&format!("PID {}", std::process::id())), "{e}");
        drop(held);
        std::fs::write(dir.join("log.csv"), "t\n").unwrap();
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        std::fs::write(dir.join("x.partial"), "").unwrap();
        let e = RunDir::open(&dir, false, &["log.csv"])
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("is not empty; pass --force"), "{e}");
        let d = open_once_released(&dir, &["log.csv"]);
        assert!(!d.join("log.csv").exists() && !d.join("x.partial").exists());
        assert!(d.join("notes.txt").exists());
        drop(d);
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A link planted at the lock's name is refused naming it, and its
    /// target is left as it was.
    #[test]
    fn a_planted_lock_link_is_refused() {
        let dir = std::env::temp_dir().join(format!("gtt-lab-rundir-link-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let victim = dir.join("plan.txt");
        std::fs::write(&victim, "mine").unwrap();
        std::os::unix::fs::symlink(&victim, dir.join(LOCK)).unwrap();
        let e = RunDir::open(&dir, true, &[]).err().unwrap().to_string();
        assert!(e.contains(LOCK) && e.contains("symbolic link"), "{e}");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "mine");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
