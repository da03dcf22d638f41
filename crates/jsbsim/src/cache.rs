//! gtt's private cache of composed models, under the user's cache
//! directory: `$XDG_CACHE_HOME/gtt/models` (when set and absolute), else
//! `$HOME/.cache/gtt/models`; and gtt's data folder, kept by the same
//! rules ([`data_home`], [`private_tree_at`]).
//!
//! A composed model is flown from here (see [`crate::aircraft`]), so what
//! JSBSim reads must be what gtt wrote. The cache is made safe on a
//! machine shared with other users by these rules:
//!
//! - **Private.** Every level gtt creates is made 0700. Before use, `gtt/`
//!   and `gtt/models/` must be real folders (not symbolic links), owned by
//!   the effective user, and writable by nobody else; the cache directory
//!   holding them (its links resolved) and every folder above it up to
//!   `/` must be owned by the user or root, and sticky if others can
//!   write it. Anything else is refused with the folder and what is
//!   wrong. Since no other user can rename or replace anything on the
//!   way, the paths checked are the paths used.
//! - **Named by content.** An entry's name is a digest of every file it
//!   holds (path and bytes), and an entry is used only after its files
//!   have been compared with the composition's, byte for byte, without
//!   following a link: an entry that differs (edited, truncated, a link)
//!   is set aside and composed again.
//! - **Whole or absent.** An entry is written into a temporary sibling
//!   (an unpredictable name, 0700, files 0600) and renamed into place in
//!   one step; a failure removes the temporary folder. Two gtt processes
//!   making the same entry at once both end with a whole one: the second
//!   rename fails because the entry exists, and the existing entry is
//!   verified and used.

use std::collections::{BTreeMap, BTreeSet};
use std::io::{ErrorKind, Write};
use std::os::unix::fs::{DirBuilderExt, MetadataExt, OpenOptionsExt};
use std::path::{Path, PathBuf};

use crate::error::BridgeError;

/// The files of one entry: folders and files, by their path relative to
/// the entry.
#[derive(Debug, Default, Clone, PartialEq, Eq, Hash)]
pub struct Tree {
    dirs: BTreeSet<PathBuf>,
    files: BTreeMap<PathBuf, Vec<u8>>,
}

impl Tree {
    /// Adds a folder (and its parents).
    pub fn dir(&mut self, rel: &Path) {
        for a in rel.ancestors() {
            if !a.as_os_str().is_empty() {
                self.dirs.insert(a.to_owned());
            }
        }
    }

    /// Adds (or replaces) a file, and its folders.
    pub fn file(&mut self, rel: PathBuf, bytes: Vec<u8>) {
        if let Some(p) = rel.parent() {
            self.dir(p);
        }
        self.files.insert(rel, bytes);
    }

    /// A digest of every path and byte: stable for one build of gtt (the
    /// entry is verified before use, so the digest names, it does not
    /// guard).
    pub fn digest(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.hash(&mut h);
        h.finish()
    }

    /// The tree found at `dir`, without following a link; `None` if
    /// anything in it is neither a folder nor a regular file.
    fn read(dir: &Path) -> std::io::Result<Option<Self>> {
        let mut tree = Self::default();
        let mut stack = vec![PathBuf::new()];
        while let Some(rel) = stack.pop() {
            for e in std::fs::read_dir(dir.join(&rel))? {
                let e = e?;
                let sub = rel.join(e.file_name());
                let kind = e.file_type()?;
                if kind.is_dir() {
                    tree.dir(&sub);
                    stack.push(sub);
                } else if kind.is_file() {
                    let bytes = read_no_follow(&e.path())?;
                    tree.file(sub, bytes);
                } else {
                    return Ok(None);
                }
            }
        }
        Ok(Some(tree))
    }

    /// Writes the tree into the (empty) folder `dir`: folders 0700, files
    /// 0600, none of them existing before.
    fn write(&self, dir: &Path) -> std::io::Result<()> {
        for d in &self.dirs {
            std::fs::DirBuilder::new().mode(0o700).create(dir.join(d))?;
        }
        for (rel, bytes) in &self.files {
            std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .mode(0o600)
                .open(dir.join(rel))?
                .write_all(bytes)?;
        }
        Ok(())
    }
}

/// Reads a regular file, refusing a symbolic link at its last component.
pub fn read_no_follow(path: &Path) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let mut f = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(rustix::fs::OFlags::NOFOLLOW.bits() as i32)
        .open(path)?;
    if !f.metadata()?.is_file() {
        return Err(std::io::Error::new(
            ErrorKind::InvalidInput,
            "not a regular file",
        ));
    }
    let mut v = Vec::new();
    f.read_to_end(&mut v)?;
    Ok(v)
}

/// The cache's root (`…/gtt/models`) for the current environment, made
/// if missing and checked as the module docs say.
pub fn root() -> Result<PathBuf, BridgeError> {
    private_tree(&CACHE, &["gtt", "models"])
        .map_err(|(path, problem)| BridgeError::Cache { path, problem })
}

/// The user's data directory (`$XDG_DATA_HOME`, else `~/.local/share`),
/// where gtt keeps its data folder `gtt/` ([`private_tree_at`] makes it).
pub fn data_home() -> Result<PathBuf, (PathBuf, String)> {
    DATA.base()
}

/// The variable that names the user's data directory.
pub const DATA_HOME_VAR: &str = "XDG_DATA_HOME";

/// A base directory of the XDG specification: its variable, and where it
/// is under `$HOME` when the variable is not set.
struct Base {
    var: &'static str,
    under_home: &'static str,
}

const CACHE: Base = Base {
    var: "XDG_CACHE_HOME",
    under_home: ".cache",
};

const DATA: Base = Base {
    var: DATA_HOME_VAR,
    under_home: ".local/share",
};

impl Base {
    /// `$VAR` if set and absolute (the XDG base directory rule: a relative
    /// one is ignored), else `$HOME/<under_home>`.
    fn base(&self) -> Result<PathBuf, (PathBuf, String)> {
        if let Some(x) = std::env::var_os(self.var).map(PathBuf::from)
            && x.is_absolute()
        {
            return Ok(x);
        }
        match std::env::var_os("HOME").map(PathBuf::from) {
            Some(h) if h.is_absolute() => Ok(h.join(self.under_home)),
            _ => Err((
                PathBuf::from(format!("$HOME/{}/gtt", self.under_home)),
                format!(
                    "neither {} nor HOME is an absolute path: set one of them to say where gtt \
                     keeps its files",
                    self.var
                ),
            )),
        }
    }
}

/// `base`'s directory with `subs` below it, each made 0700 if missing:
/// the directory (links resolved) and every folder above it must be safe
/// ancestors, each of `subs` a private folder (module docs).
fn private_tree(base: &Base, subs: &[&str]) -> Result<PathBuf, (PathBuf, String)> {
    private_tree_at(&base.base()?, subs, base.var)
}

/// `dir` (a base directory, named by the variable `var`) with `subs` below
/// it, each made 0700 if missing: `dir` (links resolved) and every folder
/// above it must be safe ancestors, each of `subs` a private folder (module
/// docs). `Err` is the folder at fault and what is wrong.
pub fn private_tree_at(dir: &Path, subs: &[&str], var: &str) -> Result<PathBuf, (PathBuf, String)> {
    let dir = dir.to_owned();
    std::fs::DirBuilder::new()
        .recursive(true)
        .mode(0o700)
        .create(&dir)
        .map_err(|e| (dir.clone(), format!("cannot be created: {e}")))?;
    let dir = std::fs::canonicalize(&dir).map_err(|e| (dir.clone(), e.to_string()))?;
    for a in dir.ancestors() {
        if let Some(problem) = gtt_sim::trust::ancestor_problem(a) {
            return Err((
                a.to_owned(),
                format!(
                    "{problem}: another user could replace gtt's folder under it; set {var} to a \
                     folder of your own"
                ),
            ));
        }
    }
    let mut at = dir;
    for sub in subs {
        at = at.join(sub);
        private_dir(&at, var)?;
    }
    Ok(at)
}

/// Makes `dir` (0700) if missing, then checks that it is a real folder
/// of this user that nobody else can write.
fn private_dir(dir: &Path, var: &str) -> Result<(), (PathBuf, String)> {
    let fail = |problem: String| Err((dir.to_owned(), problem));
    match std::fs::DirBuilder::new().mode(0o700).create(dir) {
        Ok(()) => {}
        Err(e) if e.kind() == ErrorKind::AlreadyExists => {}
        Err(e) => return fail(format!("cannot be created: {e}")),
    }
    let m = std::fs::symlink_metadata(dir).map_err(|e| (dir.to_owned(), e.to_string()))?;
    let me = rustix::process::geteuid().as_raw();
    if m.file_type().is_symlink() {
        fail(
            "is a symbolic link: gtt keeps its files in a folder of its own and does not \
             follow links there; remove the link"
                .into(),
        )
    } else if !m.is_dir() {
        fail("is not a folder; remove it".into())
    } else if m.uid() != me {
        fail(format!(
            "is owned by uid {}, not by you (uid {me}): another user made it; remove it, \
             or set {var} to a folder of your own",
            m.uid()
        ))
    } else if m.mode() & 0o022 != 0 {
        fail(format!(
            "is writable by other users (mode {:o}); make it private (chmod 700)",
            m.mode() & 0o7777
        ))
    } else {
        Ok(())
    }
}

/// The entry `name` of the cache `root` holding exactly `tree`: the
/// existing one once verified, else a new one (module docs).
pub fn install(root: &Path, name: &str, tree: &Tree) -> Result<PathBuf, BridgeError> {
    let entry = root.join(name);
    let fail = |path: &Path, e: std::io::Error| BridgeError::Cache {
        path: path.to_owned(),
        problem: e.to_string(),
    };
    match found(&entry, tree).map_err(|e| fail(&entry, e))? {
        Found::Same => return Ok(entry),
        // Only what is there and wrong is moved: a missing entry may be
        // another run's a moment later, and that one is whole.
        Found::Other => set_aside(root, &entry).map_err(|e| fail(&entry, e))?,
        Found::Missing => {}
    }
    let tmp = private_tempdir(".partial-", root).map_err(|e| fail(root, e))?;
    tree.write(tmp.path()).map_err(|e| fail(tmp.path(), e))?;
    match std::fs::rename(tmp.path(), &entry) {
        Ok(()) => {
            let _ = tmp.keep();
            Ok(entry)
        }
        // Another gtt of this user made it first: theirs is used once
        // verified; ours goes with `tmp`.
        Err(e) => match found(&entry, tree) {
            Ok(Found::Same) => Ok(entry),
            _ => Err(fail(&entry, e)),
        },
    }
}

/// What is at an entry's name.
enum Found {
    /// Nothing.
    Missing,
    /// A real folder holding exactly the tree.
    Same,
    /// Anything else: a link, a file, a folder that differs.
    Other,
}

/// What `entry` holds, compared with `tree` without following a link.
fn found(entry: &Path, tree: &Tree) -> std::io::Result<Found> {
    match std::fs::symlink_metadata(entry) {
        Err(e) if e.kind() == ErrorKind::NotFound => return Ok(Found::Missing),
        Err(e) => return Err(e),
        Ok(m) if !m.is_dir() => return Ok(Found::Other),
        Ok(_) => {}
    }
    match Tree::read(entry) {
        Ok(t) if t.as_ref() == Some(tree) => Ok(Found::Same),
        Ok(_) => Ok(Found::Other),
        // Changed under us, or a link where a file was: not ours.
        Err(e) if matches!(e.kind(), ErrorKind::NotFound) || is_loop(&e) => Ok(Found::Other),
        Err(e) => Err(e),
    }
}

/// `ELOOP`: what opening a link with `O_NOFOLLOW` gives.
fn is_loop(e: &std::io::Error) -> bool {
    e.raw_os_error() == Some(rustix::io::Errno::LOOP.raw_os_error())
}

/// A folder of an unpredictable name in `root`, made 0700 (tempfile's
/// default mode is the umask's).
fn private_tempdir(prefix: &str, root: &Path) -> std::io::Result<tempfile::TempDir> {
    use std::os::unix::fs::PermissionsExt;
    tempfile::Builder::new()
        .prefix(prefix)
        .permissions(std::fs::Permissions::from_mode(0o700))
        .tempdir_in(root)
}

/// Removes whatever is at `entry` (a link itself, never its target; a
/// folder moved out of the way first, so that the name is free at once).
fn set_aside(root: &Path, entry: &Path) -> std::io::Result<()> {
    let m = match std::fs::symlink_metadata(entry) {
        Err(e) if e.kind() == ErrorKind::NotFound => return Ok(()),
        m => m?,
    };
    if !m.is_dir() {
        return std::fs::remove_file(entry);
    }
    let stale = private_tempdir(".stale-", root)?;
    // A folder renamed onto an empty folder replaces it; `stale` then
    // removes it (std's remove_dir_all does not follow links).
    match std::fs::rename(entry, stale.path()) {
        Err(e) if e.kind() != ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use std::os::unix::fs::PermissionsExt;

    use super::*;

    fn tree() -> Tree {
        let mut t = Tree::default();
        t.file("aircraft/m/m.xml".into(), b"<fdm_config/>".to_vec());
        t.file("aircraft/m/Systems/s.xml".into(), b"<system/>".to_vec());
        t.dir(Path::new("engine"));
        t
    }

    fn fresh(tag: &str) -> tempfile::TempDir {
        tempfile::Builder::new()
            .prefix(&format!("gtt-cache-{tag}-"))
            .tempdir()
            .unwrap()
    }

    /// Eight installs of one entry at once: each gets the same whole
    /// entry, and no temporary folder stays.
    #[test]
    fn concurrent_installs_end_with_one_whole_entry() {
        let root = fresh("race");
        let t = tree();
        let got: Vec<PathBuf> = std::thread::scope(|s| {
            let hs: Vec<_> = (0..8)
                .map(|_| s.spawn(|| install(root.path(), "m-1", &t).unwrap()))
                .collect();
            hs.into_iter().map(|h| h.join().unwrap()).collect()
        });
        assert!(got.iter().all(|p| *p == root.path().join("m-1")));
        let names: Vec<_> = std::fs::read_dir(root.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["m-1"]);
        assert!(matches!(
            found(&root.path().join("m-1"), &t).unwrap(),
            Found::Same
        ));
    }

    /// Folders 0700 and files 0600: nothing readable by others.
    #[test]
    fn an_entry_is_private() {
        let root = fresh("mode");
        let e = install(root.path(), "m-1", &tree()).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&e), 0o700);
        assert_eq!(mode(&e.join("aircraft/m")), 0o700);
        assert_eq!(mode(&e.join("aircraft/m/m.xml")), 0o600);
    }

    /// A file of an entry replaced by a link to a file elsewhere: the
    /// entry is composed again, and the link's target is left alone.
    #[test]
    fn a_link_inside_an_entry_is_not_followed() {
        let root = fresh("link");
        let t = tree();
        let e = install(root.path(), "m-1", &t).unwrap();
        let outside = root.path().join("outside.xml");
        std::fs::write(&outside, b"<fdm_config/>").unwrap();
        let f = e.join("aircraft/m/m.xml");
        std::fs::remove_file(&f).unwrap();
        std::os::unix::fs::symlink(&outside, &f).unwrap();
        assert!(matches!(found(&e, &t).unwrap(), Found::Other));
        assert_eq!(install(root.path(), "m-1", &t).unwrap(), e);
        assert!(
            !std::fs::symlink_metadata(&f)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&outside).unwrap(), b"<fdm_config/>");
    }
}
