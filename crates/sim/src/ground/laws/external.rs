//! `law = "external"`: a law in another program, in any language, that gtt
//! starts for the flight and talks to over its stdin and stdout
//! ([`crate::ground::external`] runs it; docs/schemas/external-law.schema.json
//! is the protocol).
//!
//! ```toml
//! [guidance]
//! law = "external"
//! radius_m = 200.0
//! command = ["python3", "my_law.py"]   # an argument list: no shell
//! timeout_s = 5.0                      # per reply; default 10
//! params = { g1 = 0.25, g2 = 3e-5 }    # handed to the law verbatim
//! ```
//!
//! Where the program comes from, so that no other user can choose what
//! runs: a first element with a `/` is a path, relative to the script's
//! folder; a bare name (`python3`) is looked up in the absolute folders of
//! `PATH`, skipping every folder another user could write (one not owned
//! by you or root, or writable by its group or others), and the file found
//! must be as safe. The process runs in the script's folder, so
//! `my_law.py` above is the one beside the script.

use std::collections::BTreeMap;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use gtt_guidance::{GuidanceError, TrackingLaw};
use serde::Deserialize;

use super::LawFactory;
use crate::located::End::{Closed, Open};
use crate::runner::law::FlownLaw;
use crate::scenario::{Guidance, Issues};

/// The script name of the external law.
pub const NAME: &str = "external";

/// One of the law's own parameters, handed to it as it is written.
#[derive(Debug, Clone, PartialEq, Deserialize, serde::Serialize)]
#[serde(untagged)]
pub enum Param {
    /// `true` or `false`.
    Bool(bool),
    /// A number (an integer is handed over as the same number).
    Number(f64),
    /// A string.
    Text(String),
}

/// The external law's script parameters.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExternalSpec {
    /// The program and its arguments (no shell).
    pub command: Vec<String>,
    /// How long gtt waits for each reply (the handshake's too), s, in
    /// (0, 600]; default 10.
    #[serde(default = "timeout_s")]
    pub timeout_s: f64,
    /// The law's own parameters, handed to it in the handshake.
    #[serde(default)]
    pub params: BTreeMap<String, Param>,
    /// The script's folder: where a relative program is found and where
    /// the process runs (set when the script is read).
    #[serde(skip)]
    pub folder: PathBuf,
}

fn timeout_s() -> f64 {
    10.0
}

impl ExternalSpec {
    /// The folder the process runs in.
    pub fn workdir(&self) -> PathBuf {
        if self.folder.as_os_str().is_empty() {
            PathBuf::from(".")
        } else {
            self.folder.clone()
        }
    }

    /// The program to run, resolved as the module says, or why none is.
    pub fn program(&self) -> Result<PathBuf, String> {
        let Some(first) = self.command.first() else {
            return Err("must name a program: command = [\"python3\", \"my_law.py\"]".into());
        };
        if first.contains('/') {
            let path = self.workdir().join(first);
            return safe_program(&path).map(|()| path);
        }
        resolve_on_path(first, std::env::var_os("PATH").as_deref())
    }
}

/// `name` in the folders of `path` that no other user can write.
fn resolve_on_path(name: &str, path: Option<&std::ffi::OsStr>) -> Result<PathBuf, String> {
    if name.is_empty() {
        return Err("the program's name is empty".into());
    }
    let mut skipped = Vec::new();
    for dir in std::env::split_paths(path.unwrap_or_default()) {
        let candidate = dir.join(name);
        if !dir.is_absolute() || !candidate.is_file() {
            continue;
        }
        match trusted(&dir).and_then(|()| safe_program(&candidate)) {
            Ok(()) => return Ok(candidate),
            Err(why) => skipped.push(why),
        }
    }
    let also = if skipped.is_empty() {
        String::new()
    } else {
        format!(" (skipped: {})", skipped.join("; "))
    };
    Err(format!(
        "no program `{name}` in a folder of PATH that only you or root can write{also}; \
         give its path (`./{name}` beside the script, or an absolute one)"
    ))
}

/// Whether `path` is owned by the user or root and writable by no one
/// else; `what` says why it matters.
fn owned_safely(path: &Path, m: &std::fs::Metadata) -> Result<(), String> {
    let me = rustix::process::geteuid().as_raw();
    if m.uid() != me && m.uid() != 0 {
        Err(format!(
            "{} is owned by uid {}, neither you (uid {me}) nor root",
            path.display(),
            m.uid()
        ))
    } else if m.mode() & 0o022 != 0 {
        Err(format!(
            "{} is writable by other users (mode {:o})",
            path.display(),
            m.mode() & 0o7777
        ))
    } else {
        Ok(())
    }
}

/// A folder of `PATH` gtt may run a program from.
fn trusted(dir: &Path) -> Result<(), String> {
    let m = std::fs::metadata(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    owned_safely(dir, &m)
}

/// A program file gtt may run: a file, executable, that no other user can
/// change.
fn safe_program(path: &Path) -> Result<(), String> {
    let m = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if !m.is_file() {
        return Err(format!("{} is not a file", path.display()));
    }
    if m.mode() & 0o111 == 0 {
        return Err(format!(
            "{} is not executable (chmod +x it, or run it through its interpreter: \
             command = [\"python3\", \"{}\"])",
            path.display(),
            path.file_name().unwrap_or_default().to_string_lossy()
        ));
    }
    owned_safely(path, &m)
}

impl LawFactory for ExternalSpec {
    fn check(&self, v: &mut Issues) {
        if let Err(why) = self.program() {
            v.push("command", why);
        }
        if let Some(i) = self.command.iter().position(|a| a.contains('\0')) {
            v.push("command", format!("argument {i} holds a NUL character"));
        }
        v.range("timeout_s", self.timeout_s, Open(0.0), Closed(600.0), "s");
        for (name, p) in &self.params {
            if let Param::Number(x) = p
                && !x.is_finite()
            {
                v.push(
                    format!("params.{name}"),
                    format!("= {x}: must be a finite number (JSON has no NaN or infinity)"),
                );
            }
        }
    }

    fn build(&self, _shared: &Guidance) -> Result<Box<dyn TrackingLaw>, GuidanceError> {
        Err(GuidanceError::Unknown {
            what: "law to evaluate outside a flight",
            expected: "a built-in law (an external law is a process gtt starts for a flight)",
        })
    }

    fn flown(&self, shared: &Guidance) -> Option<Box<dyn FlownLaw>> {
        Some(Box::new(crate::ground::external::ExternalLaw::new(
            self, shared,
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("gtt-ext-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        std::fs::set_permissions(&d, std::fs::Permissions::from_mode(0o755)).unwrap();
        d
    }

    fn program(d: &Path, mode: u32) -> PathBuf {
        let p = d.join("law");
        std::fs::write(&p, "#!/bin/sh\n").unwrap();
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(mode)).unwrap();
        p
    }

    /// A program planted in a folder others can write is never run, even
    /// first on PATH; the same name in a private folder later is.
    #[test]
    fn a_bare_name_skips_folders_other_users_can_write() {
        let open = dir("open");
        let private = dir("private");
        program(&open, 0o755);
        let good = program(&private, 0o755);
        std::fs::set_permissions(&open, std::fs::Permissions::from_mode(0o777)).unwrap();
        let path = std::env::join_paths([&open, &private]).unwrap();
        assert_eq!(resolve_on_path("law", Some(&path)).unwrap(), good);
        let only_open = std::env::join_paths([&open]).unwrap();
        let e = resolve_on_path("law", Some(&only_open)).unwrap_err();
        assert!(e.contains("writable by other users"), "{e}");
        // A relative folder of PATH is never searched.
        let relative = std::env::join_paths(["."]).unwrap();
        assert!(resolve_on_path("law", Some(&relative)).is_err());
    }

    #[test]
    fn a_path_is_the_script_folder_s_and_must_be_executable_and_private() {
        let d = dir("path");
        let spec = |cmd: &str| ExternalSpec {
            command: vec![cmd.to_owned()],
            timeout_s: 1.0,
            params: BTreeMap::new(),
            folder: d.clone(),
        };
        let p = program(&d, 0o644);
        let e = spec("./law").program().unwrap_err();
        assert!(e.contains("is not executable"), "{e}");
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o757)).unwrap();
        let e = spec("./law").program().unwrap_err();
        assert!(e.contains("writable by other users"), "{e}");
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
        assert_eq!(spec("./law").program().unwrap(), d.join("./law"));
        assert!(spec("./none").program().is_err());
    }
}
