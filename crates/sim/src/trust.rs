//! Whether another user of a shared machine could change what gtt reads
//! from (or writes into) a folder: the one rule for gtt's private folders
//! (the model cache, `gtt_jsbsim::cache`; the data folder holding the Python
//! environment) and for the folders it finds models in
//! ([`crate::aircraft::catalog`]).
//!
//! A folder's owner can always rename or replace what is in it, and so can
//! anyone who may write it, unless it is sticky (as `/tmp` is: there only a
//! file's owner may rename it). So a folder gtt trusts must belong to the
//! user or root and be writable by nobody else, and every folder above it
//! up to `/` must belong to the user or root and, if others may write it,
//! be sticky. OpenSSH checks a key file's folders the same way.

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// Why another user could change `dir` or what it holds, if one could:
/// the folder (its links resolved) and what is wrong with it.
pub fn untrusted(dir: &Path) -> Option<(PathBuf, String)> {
    let real = match std::fs::canonicalize(dir) {
        Ok(r) => r,
        Err(e) => return Some((dir.to_owned(), e.to_string())),
    };
    if let Some(problem) = folder_problem(&real, true) {
        return Some((real, problem));
    }
    real.ancestors()
        .skip(1)
        .find_map(|a| ancestor_problem(a).map(|p| (a.to_owned(), p)))
}

/// Why another user could replace what is in `dir` (a folder above one gtt
/// trusts), if one could: it must belong to this user or root, and be
/// sticky if group or others may write it.
pub fn ancestor_problem(dir: &Path) -> Option<String> {
    let m = match std::fs::metadata(dir) {
        Ok(m) => m,
        Err(e) => return Some(e.to_string()),
    };
    owner_problem(&m, true).or_else(|| {
        (m.mode() & 0o022 != 0 && m.mode() & 0o1000 == 0).then(|| {
            format!(
                "is writable by other users (mode {:o}) and not sticky",
                m.mode() & 0o7777
            )
        })
    })
}

/// Why `dir` itself is not a folder only this user (or, if `root_ok`,
/// root) can change, if it is not: it must be a folder, belong to them,
/// and be writable by nobody else (sticky or not).
pub fn folder_problem(dir: &Path, root_ok: bool) -> Option<String> {
    let m = match std::fs::metadata(dir) {
        Ok(m) => m,
        Err(e) => return Some(e.to_string()),
    };
    if !m.is_dir() {
        return Some("is not a folder".into());
    }
    owner_problem(&m, root_ok).or_else(|| {
        (m.mode() & 0o022 != 0)
            .then(|| format!("is writable by other users (mode {:o})", m.mode() & 0o7777))
    })
}

/// Why a file of owner `m.uid()` is not this user's (or root's), if not.
fn owner_problem(m: &std::fs::Metadata, root_ok: bool) -> Option<String> {
    let me = rustix::process::geteuid().as_raw();
    if m.uid() == me || (root_ok && m.uid() == 0) {
        None
    } else if root_ok {
        Some(format!(
            "is owned by uid {}, neither you (uid {me}) nor root",
            m.uid()
        ))
    } else {
        Some(format!(
            "is owned by uid {}, not by you (uid {me})",
            m.uid()
        ))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use std::os::unix::fs::PermissionsExt;

    use super::*;

    #[test]
    fn a_folder_others_can_write_is_not_trusted_and_a_private_one_is() {
        let dir = std::env::temp_dir().join(format!("gtt-trust-{}", std::process::id()));
        let inner = dir.join("models");
        std::fs::create_dir_all(&inner).unwrap();
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
        std::fs::set_permissions(&inner, std::fs::Permissions::from_mode(0o755)).unwrap();
        assert_eq!(untrusted(&inner), None);
        std::fs::set_permissions(&inner, std::fs::Permissions::from_mode(0o775)).unwrap();
        let (at, why) = untrusted(&inner).unwrap();
        assert_eq!(at, inner.canonicalize().unwrap());
        assert!(why.contains("writable by other users (mode 775)"), "{why}");
        // Above it: group-writable and not sticky is refused, sticky is not.
        std::fs::set_permissions(&inner, std::fs::Permissions::from_mode(0o755)).unwrap();
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o777)).unwrap();
        let (at, why) = untrusted(&inner).unwrap();
        assert_eq!(at, dir.canonicalize().unwrap());
        assert!(why.contains("not sticky"), "{why}");
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o1777)).unwrap();
        assert_eq!(untrusted(&inner), None);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
