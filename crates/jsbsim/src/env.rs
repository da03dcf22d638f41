//! Finding — or making — a Python environment with the pinned `jsbsim`.
//!
//! Candidates, in order: the environment named by `GTT_PYTHON_ENV` (or the
//! caller), the active `$VIRTUAL_ENV`, the `.venv-jsbsim/` of the checkout
//! gtt was built from (a development environment, used while it is there;
//! `GTT_PROJECT_DIR` names another checkout), and the user's own,
//! `venv-jsbsim-1.3.3/` in gtt's data folder (`$XDG_DATA_HOME/gtt`, else
//! `~/.local/share/gtt`: an installed gtt needs no checkout). The first
//! that has `jsbsim==1.3.3` for the embedded interpreter's Python version
//! is used. When none has it, the user's is provisioned from the lock
//! built into gtt (`requirements-jsbsim.txt`, written beside it; once,
//! later runs reuse it), unless `GTT_NO_PROVISION=1`, in which case the
//! error prints the exact commands to run. The data folder is made 0700
//! and checked as the model cache is (`crate::cache`): an environment
//! another user could change would run their code as the user's.
//!
//! `requirements-jsbsim.txt` is a lock: jsbsim and every package pip installs
//! with it, each pinned `==` with the sha256 of every file PyPI has for that
//! version. Provisioning installs it with `--require-hashes` (pip refuses a
//! file whose digest is not listed, and any package the lock does not pin)
//! and `--only-binary=:all:` (wheels only: no package's build code runs on
//! the user's machine). Python runs isolated (`-I`) there too, so the
//! caller's `PYTHONPATH` and user site take no part.

use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The jsbsim version the project is pinned to (see
/// `requirements-jsbsim.txt`).
pub const JSBSIM_VERSION: &str = "1.3.3";

/// How pip installs the lock: every file's digest checked, wheels only.
pub const PIP_INSTALL_FLAGS: [&str; 3] = [
    "--require-hashes",
    "--only-binary=:all:",
    "--disable-pip-version-check",
];

/// The embedded interpreter's `major.minor` (from the build).
pub const EMBEDDED_PYTHON_VERSION: &str = env!("GTT_EMBEDDED_PYTHON_VERSION");

/// Where an environment came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnvSource {
    /// Named by `GTT_PYTHON_ENV` or the caller.
    Explicit,
    /// The active `$VIRTUAL_ENV`.
    VirtualEnv,
    /// The development environment of the checkout gtt was built from.
    ProjectLocal,
    /// The user's own, in gtt's data folder.
    UserData,
    /// The running Python that loaded gtt as a module (`crates/py`).
    Host,
}

impl fmt::Display for EnvSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EnvSource::Explicit => "GTT_PYTHON_ENV",
            EnvSource::VirtualEnv => "$VIRTUAL_ENV",
            EnvSource::ProjectLocal => "the checkout's",
            EnvSource::UserData => "gtt's data folder",
            EnvSource::Host => "the running Python",
        })
    }
}

/// A Python environment with the pinned jsbsim.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PythonEnv {
    /// The environment's root (the folder with `pyvenv.cfg`), absolute.
    pub root: PathBuf,
    /// Its interpreter (`bin/python`): the embedded interpreter is started
    /// as this program, so that it reads the environment's `pyvenv.cfg`.
    pub executable: PathBuf,
    /// Its `site-packages`.
    pub site_packages: PathBuf,
    /// Its Python `major.minor`.
    pub python_version: String,
    /// Where it came from.
    pub source: EnvSource,
    /// Whether this call provisioned it.
    pub provisioned: bool,
}

/// Why no environment could be used.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    /// An environment has another Python than the embedded interpreter.
    #[error(
        "the Python environment {} is Python {env_version}, but gtt embeds Python {embedded}; \
         use an environment made with python{embedded} (or rebuild gtt with PYO3_PYTHON pointing at python{env_version})",
        root.display()
    )]
    VersionMismatch {
        /// The environment.
        root: PathBuf,
        /// Its Python version.
        env_version: String,
        /// The embedded interpreter's.
        embedded: String,
    },
    /// No candidate had jsbsim, and provisioning is turned off.
    #[error(
        "no Python environment with jsbsim=={JSBSIM_VERSION} was found (checked: {}), and GTT_NO_PROVISION is set; \
         create one with:\n  {command}",
        checked.join("; ")
    )]
    NotProvisioned {
        /// What was checked and why it did not qualify.
        checked: Vec<String>,
        /// The exact commands that would provision it.
        command: String,
    },
    /// The explicitly named environment does not qualify.
    #[error("GTT_PYTHON_ENV={}: {reason}", root.display())]
    ExplicitUnusable {
        /// The environment.
        root: PathBuf,
        /// Why.
        reason: String,
    },
    /// Provisioning failed.
    #[error("provisioning the Python environment {} failed: {reason} (full output: {})", root.display(), log.display())]
    ProvisionFailed {
        /// The environment being made.
        root: PathBuf,
        /// What failed, with the last lines of output.
        reason: String,
        /// The provisioning log.
        log: PathBuf,
    },
}

/// How to look for an environment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EnvOptions {
    /// An environment to use (from `GTT_PYTHON_ENV`, or a flag).
    pub explicit: Option<PathBuf>,
    /// The active virtual environment (`$VIRTUAL_ENV`).
    pub virtual_env: Option<PathBuf>,
    /// The checkout gtt was built from: its development `.venv-jsbsim/`.
    pub project_dir: PathBuf,
    /// The user's data directory (`$XDG_DATA_HOME`, else
    /// `~/.local/share`), holding gtt's data folder `gtt/` with the user's
    /// environment; `Err` says why there is none.
    pub data_home: Result<PathBuf, String>,
    /// Whether a missing environment may be provisioned.
    pub provision: bool,
    /// The Python used to create a new environment.
    pub python: PathBuf,
}

/// The checkout: `GTT_PROJECT_DIR`, or the repository this binary was
/// built from.
pub fn default_project_dir() -> PathBuf {
    gtt_sim::paths::project_dir()
}

impl EnvOptions {
    /// From the process environment: `GTT_PYTHON_ENV`, `VIRTUAL_ENV`,
    /// `GTT_PROJECT_DIR`, `XDG_DATA_HOME` and `HOME`, `GTT_NO_PROVISION`
    /// (`1` or `true` turns provisioning off).
    pub fn from_env() -> Self {
        let var = |k: &str| {
            std::env::var_os(k)
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
        };
        let no_provision = std::env::var("GTT_NO_PROVISION")
            .map(|v| matches!(v.trim(), "1" | "true" | "yes"))
            .unwrap_or(false);
        let built = env!("GTT_EMBEDDED_PYTHON");
        let python = if !built.is_empty() && Path::new(built).exists() {
            PathBuf::from(built)
        } else {
            PathBuf::from(format!("python{EMBEDDED_PYTHON_VERSION}"))
        };
        Self {
            explicit: var("GTT_PYTHON_ENV"),
            virtual_env: var("VIRTUAL_ENV"),
            project_dir: default_project_dir(),
            data_home: crate::cache::data_home()
                .map_err(|(p, why)| format!("{}: {why}", p.display())),
            provision: !no_provision,
            python,
        }
    }

    /// The checkout's development environment.
    pub fn project_env(&self) -> PathBuf {
        self.project_dir.join(".venv-jsbsim")
    }

    /// gtt's data folder, if the user has a data directory.
    fn data_dir(&self) -> Option<PathBuf> {
        self.data_home.as_ref().ok().map(|h| h.join("gtt"))
    }

    /// The user's environment, in gtt's data folder: what is provisioned.
    pub fn user_env(&self) -> Option<PathBuf> {
        self.data_dir()
            .map(|d| d.join(format!("venv-jsbsim-{JSBSIM_VERSION}")))
    }

    /// Where the lock built into gtt is written for pip to read.
    fn requirements(&self) -> Option<PathBuf> {
        self.data_dir().map(|d| d.join("requirements-jsbsim.txt"))
    }

    /// The commands that provision the user's environment.
    pub fn provision_command(&self) -> String {
        let (Some(env), Some(lock)) = (self.user_env(), self.requirements()) else {
            return format!(
                "(no data folder: {}) set XDG_DATA_HOME or HOME, or GTT_PYTHON_ENV to an \
                 environment with jsbsim=={JSBSIM_VERSION}",
                self.data_home.as_ref().err().map_or("", String::as_str)
            );
        };
        format!(
            "{} -I -m venv {} && {}/bin/python -I -m pip install {} -r {}",
            self.python.display(),
            env.display(),
            env.display(),
            PIP_INSTALL_FLAGS.join(" "),
            lock.display()
        )
    }

    /// gtt's data folder, made 0700 and checked ([`crate::cache`]), with
    /// the lock written in it; `Err` says why it cannot be used.
    fn prepare_data_dir(&self) -> Result<PathBuf, String> {
        let home = self.data_home.clone()?;
        let dir = crate::cache::private_tree_at(&home, &["gtt"], crate::cache::DATA_HOME_VAR)
            .map_err(|(p, why)| format!("gtt's data folder {}: {why}", p.display()))?;
        let lock = dir.join("requirements-jsbsim.txt");
        if std::fs::read(&lock).ok().as_deref() != Some(LOCK.as_bytes()) {
            gtt_sim::files::write_atomic(&lock, LOCK.as_bytes())
                .map_err(|e| format!("writing {}: {e}", lock.display()))?;
        }
        Ok(dir)
    }
}

/// The lock provisioning installs (`requirements-jsbsim.txt`), built in so
/// that an installed gtt provisions without its checkout.
pub const LOCK: &str = include_str!("../../../requirements-jsbsim.txt");

/// Inspects one environment: its site-packages and Python version, and
/// whether it has the pinned jsbsim. `Err` says why it does not qualify.
fn inspect(root: &Path, source: EnvSource) -> Result<PythonEnv, Reason> {
    let root = &std::path::absolute(root).unwrap_or_else(|_| root.to_owned());
    let lib = root.join("lib");
    let entries = std::fs::read_dir(&lib)
        .map_err(|_| Reason::NotAnEnv(format!("{} has no lib/ folder", root.display())))?;
    let mut found = None;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if let Some(version) = name.strip_prefix("python")
            && e.path().join("site-packages").is_dir()
        {
            found = Some((version.to_owned(), e.path().join("site-packages")));
        }
    }
    let (python_version, site_packages) = found.ok_or_else(|| {
        Reason::NotAnEnv(format!(
            "{} has no lib/pythonX.Y/site-packages",
            root.display()
        ))
    })?;
    if python_version != EMBEDDED_PYTHON_VERSION {
        return Err(Reason::Version(python_version));
    }
    let dist = site_packages.join(format!("jsbsim-{JSBSIM_VERSION}.dist-info"));
    if !dist.is_dir() {
        let other = std::fs::read_dir(&site_packages).ok().and_then(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .find(|n| n.starts_with("jsbsim-") && n.ends_with(".dist-info"))
        });
        return Err(Reason::NoJsbsim(match other {
            Some(o) => format!("{} has {o}, not jsbsim=={JSBSIM_VERSION}", root.display()),
            None => format!("{} has no jsbsim", root.display()),
        }));
    }
    // The interpreter is what CPython's path computation starts from; without
    // it the environment cannot be started as itself.
    let executable = ["python", "python3"]
        .into_iter()
        .map(|n| root.join("bin").join(n))
        .chain(std::iter::once(
            root.join("bin").join(format!("python{python_version}")),
        ))
        .find(|p| p.is_file())
        .ok_or_else(|| {
            Reason::NotAnEnv(format!(
                "{} has no interpreter (bin/python, bin/python3 or bin/python{python_version}); \
                 it is not a usable environment: recreate it with python{python_version} -m venv",
                root.display()
            ))
        })?;
    Ok(PythonEnv {
        root: root.to_owned(),
        executable,
        site_packages,
        python_version,
        source,
        provisioned: false,
    })
}

enum Reason {
    NotAnEnv(String),
    Version(String),
    NoJsbsim(String),
}

impl Reason {
    fn text(&self, root: &Path) -> String {
        match self {
            Reason::NotAnEnv(s) | Reason::NoJsbsim(s) => s.clone(),
            Reason::Version(v) => format!(
                "{} is Python {v}, gtt embeds {EMBEDDED_PYTHON_VERSION}",
                root.display()
            ),
        }
    }
}

/// Finds (or provisions) the environment; see the module docs.
pub fn locate(opts: &EnvOptions) -> Result<PythonEnv, EnvError> {
    if let Some(root) = &opts.explicit {
        return inspect(root, EnvSource::Explicit).map_err(|r| match r {
            Reason::Version(v) => EnvError::VersionMismatch {
                root: root.clone(),
                env_version: v,
                embedded: EMBEDDED_PYTHON_VERSION.into(),
            },
            other => EnvError::ExplicitUnusable {
                root: root.clone(),
                reason: other.text(root),
            },
        });
    }
    let mut checked = Vec::new();
    let mut candidates: Vec<(PathBuf, EnvSource)> = opts
        .virtual_env
        .iter()
        .map(|p| (p.clone(), EnvSource::VirtualEnv))
        .collect();
    candidates.push((opts.project_env(), EnvSource::ProjectLocal));
    match (opts.user_env(), opts.data_dir()) {
        // Used only from a data folder no other user could change.
        (Some(env), Some(dir)) => match gtt_sim::trust::untrusted(&dir) {
            Some((at, why)) if dir.exists() => {
                checked.push(format!("gtt's data folder {}: {why}", at.display()))
            }
            _ => candidates.push((env, EnvSource::UserData)),
        },
        _ => checked.push(format!(
            "no data folder: {}",
            opts.data_home.as_ref().err().map_or("", String::as_str)
        )),
    }
    for (root, source) in candidates {
        match inspect(&root, source) {
            Ok(env) => return Ok(env),
            Err(r) => checked.push(r.text(&root)),
        }
    }
    if !opts.provision {
        // The command names the lock: write it, so that it can be run.
        let _ = opts.prepare_data_dir();
        return Err(EnvError::NotProvisioned {
            checked,
            command: opts.provision_command(),
        });
    }
    provision(opts, &checked)
}

fn provision(opts: &EnvOptions, checked: &[String]) -> Result<PythonEnv, EnvError> {
    let unusable = |reason: String| EnvError::ProvisionFailed {
        root: opts.user_env().unwrap_or_default(),
        reason,
        log: PathBuf::new(),
    };
    let dir = opts.prepare_data_dir().map_err(unusable)?;
    let root = opts.user_env().unwrap_or_default();
    let lock_file = opts.requirements().unwrap_or_default();
    let log_path = dir.join("venv-jsbsim.log");
    let fail = |reason: String| EnvError::ProvisionFailed {
        root: root.clone(),
        reason,
        log: log_path.clone(),
    };
    // One process provisions; the others wait on the lock, then find it.
    let lock_path = dir.join("venv-jsbsim.lock");
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock_path)
        .map_err(|e| fail(format!("cannot open the lock {}: {e}", lock_path.display())))?;
    lock.lock()
        .map_err(|e| fail(format!("cannot lock {}: {e}", lock_path.display())))?;
    if let Ok(env) = inspect(&root, EnvSource::UserData) {
        return Ok(env);
    }
    eprintln!(
        "gtt: no Python environment with jsbsim=={JSBSIM_VERSION} ({}); provisioning one in {} (once; later runs reuse it):\n  {}",
        checked.join("; "),
        root.display(),
        opts.provision_command()
    );
    let mut log = String::new();
    let mut step = |what: &str, cmd: &mut Command| -> Result<(), EnvError> {
        let out = cmd
            .output()
            .map_err(|e| fail(format!("{what}: cannot run {:?}: {e}", cmd.get_program())))?;
        log.push_str(&format!(
            "$ {cmd:?}\n{}{}\n",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ));
        let _ = std::fs::write(&log_path, &log);
        if out.status.success() {
            Ok(())
        } else {
            let tail: Vec<&str> = log.lines().rev().take(8).collect();
            Err(fail(format!(
                "{what} exited with {}: {}",
                out.status,
                tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
            )))
        }
    };
    step(
        "creating the venv",
        Command::new(&opts.python)
            .args(["-I", "-m", "venv"])
            .arg(&root),
    )?;
    step(
        "installing jsbsim",
        Command::new(root.join("bin/python"))
            .args(["-I", "-m", "pip", "install"])
            .args(PIP_INSTALL_FLAGS)
            .arg("-r")
            .arg(&lock_file),
    )?;
    let mut env = inspect(&root, EnvSource::UserData).map_err(|r| fail(r.text(&root)))?;
    env.provisioned = true;
    eprintln!("gtt: provisioned {}", root.display());
    Ok(env)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(dir: &Path) -> EnvOptions {
        EnvOptions {
            explicit: None,
            virtual_env: None,
            project_dir: dir.to_owned(),
            data_home: Ok(dir.join("data")),
            provision: false,
            python: PathBuf::from("python3"),
        }
    }

    fn fake_env(root: &Path, version: &str, jsbsim: Option<&str>) {
        let sp = root.join(format!("lib/python{version}/site-packages"));
        std::fs::create_dir_all(&sp).unwrap();
        std::fs::create_dir_all(root.join("bin")).unwrap();
        std::fs::write(root.join("bin/python"), "").unwrap();
        if let Some(v) = jsbsim {
            std::fs::create_dir_all(sp.join(format!("jsbsim-{v}.dist-info"))).unwrap();
        }
    }

    #[test]
    fn finds_candidates_in_order_and_explains_misses() {
        let dir = std::env::temp_dir().join(format!("gtt-env-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let venv = dir.join("active");
        fake_env(&venv, EMBEDDED_PYTHON_VERSION, Some("1.2.0"));
        let mut o = opts(&dir);
        o.virtual_env = Some(venv.clone());
        // Neither qualifies, provisioning off: the error lists both and the
        // exact command.
        let err = locate(&o).unwrap_err().to_string();
        assert!(
            err.contains("jsbsim-1.2.0.dist-info, not jsbsim==1.3.3"),
            "{err}"
        );
        assert!(err.contains(".venv-jsbsim has no lib/ folder"), "{err}");
        assert!(
            err.contains("-m venv") && err.contains("requirements-jsbsim.txt"),
            "{err}"
        );
        assert!(
            err.contains("venv-jsbsim-1.3.3 has no lib/ folder")
                && err.contains(&format!(
                    "-m venv {}",
                    dir.join("data/gtt/venv-jsbsim-1.3.3").display()
                ))
                && err.contains(
                    &dir.join("data/gtt/requirements-jsbsim.txt")
                        .display()
                        .to_string()
                ),
            "the user's environment is the last candidate and the one to provision: {err}"
        );
        // The lock the command names is there, the built-in one.
        assert_eq!(
            std::fs::read_to_string(dir.join("data/gtt/requirements-jsbsim.txt")).unwrap(),
            LOCK
        );
        // The user's one qualifies; from a data folder others can write,
        // it is not used.
        fake_env(
            &o.user_env().unwrap(),
            EMBEDDED_PYTHON_VERSION,
            Some(JSBSIM_VERSION),
        );
        assert_eq!(locate(&o).unwrap().source, EnvSource::UserData);
        {
            use std::os::unix::fs::PermissionsExt;
            let data = dir.join("data/gtt");
            std::fs::set_permissions(&data, std::fs::Permissions::from_mode(0o777)).unwrap();
            let err = locate(&o).unwrap_err().to_string();
            assert!(err.contains("writable by other users"), "{err}");
            std::fs::set_permissions(&data, std::fs::Permissions::from_mode(0o700)).unwrap();
        }
        // The checkout's comes before it.
        fake_env(
            &o.project_env(),
            EMBEDDED_PYTHON_VERSION,
            Some(JSBSIM_VERSION),
        );
        let env = locate(&o).unwrap();
        assert_eq!(env.source, EnvSource::ProjectLocal);
        // The active venv wins when it qualifies.
        fake_env(&venv, EMBEDDED_PYTHON_VERSION, Some(JSBSIM_VERSION));
        assert_eq!(locate(&o).unwrap().source, EnvSource::VirtualEnv);
        // An explicit environment of another Python is a version mismatch
        // naming both.
        let other = dir.join("py39");
        fake_env(&other, "3.9", Some(JSBSIM_VERSION));
        o.explicit = Some(other);
        let err = locate(&o).unwrap_err().to_string();
        assert!(
            err.contains("is Python 3.9")
                && err.contains(&format!("embeds Python {EMBEDDED_PYTHON_VERSION}")),
            "{err}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[cfg(test)]
mod lock_tests {
    use super::*;

    /// The repository's pip lock files: what provisioning installs, and the
    /// test tools.
    const LOCKS: [&str; 5] = [
        "requirements-jsbsim.txt",
        "requirements-test-tools.txt",
        "requirements-test-sources.txt",
        "requirements-py.txt",
        "requirements-py-test.txt",
    ];

    /// The requirements of a pip lock: each `name==version` with its
    /// hashes. A line continued with `\` belongs to the requirement above.
    fn requirements(text: &str) -> Vec<(String, Vec<String>)> {
        let joined = text.replace("\\\n", " ");
        joined
            .lines()
            .map(|l| l.split('#').next().unwrap_or_default().trim())
            .filter(|l| !l.is_empty())
            .map(|l| {
                let mut words = l.split_whitespace();
                let spec = words.next().unwrap_or_default().to_owned();
                let hashes = words.map(str::to_owned).collect();
                (spec, hashes)
            })
            .collect()
    }

    /// Why a requirement of a lock is not pinned and hashed, if it is not.
    fn unpinned(spec: &str, hashes: &[String]) -> Option<String> {
        let Some((name, version)) = spec.split_once("==") else {
            return Some(format!("`{spec}` is not pinned with =="));
        };
        let bad_name = name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
        let bad_version = version.is_empty()
            || !version
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '.');
        if bad_name || bad_version {
            return Some(format!("`{spec}` is not a plain name==version"));
        }
        let is_sha256 = |h: &String| {
            h.strip_prefix("--hash=sha256:")
                .is_some_and(|d| d.len() == 64 && d.chars().all(|c| c.is_ascii_hexdigit()))
        };
        if hashes.is_empty() || !hashes.iter().all(is_sha256) {
            return Some(format!(
                "`{spec}` needs one or more --hash=sha256:<64 hex digits> and nothing else, has {hashes:?}"
            ));
        }
        None
    }

    fn read(name: &str) -> String {
        let path = default_project_dir().join(name);
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()))
    }

    #[test]
    fn every_lock_pins_every_requirement_with_a_sha256() {
        for lock in LOCKS {
            let reqs = requirements(&read(lock));
            assert!(!reqs.is_empty(), "{lock} pins nothing");
            for (spec, hashes) in &reqs {
                assert_eq!(unpinned(spec, hashes), None, "{lock}");
            }
        }
    }

    #[test]
    fn the_lock_pins_the_jsbsim_the_bridge_and_the_readme_name() {
        let reqs = requirements(&read("requirements-jsbsim.txt"));
        let pinned = format!("jsbsim=={JSBSIM_VERSION}");
        assert!(reqs.iter().any(|(s, _)| *s == pinned), "{reqs:?}");
        assert!(
            reqs.iter().any(|(s, _)| s.starts_with("numpy==")),
            "numpy, which jsbsim needs, is pinned: {reqs:?}"
        );
        let readme = read("README.md");
        assert!(
            readme.contains(&format!("`{pinned}`")),
            "README quotes {pinned}"
        );
    }

    /// The Python package's locks install the jsbsim and numpy the bridge
    /// is pinned to: the same files as `requirements-jsbsim.txt`.
    #[test]
    fn the_python_package_locks_pin_the_bridge_s_jsbsim_and_numpy() {
        let bridge = requirements(&read("requirements-jsbsim.txt"));
        for lock in ["requirements-py.txt", "requirements-py-test.txt"] {
            let reqs = requirements(&read(lock));
            for name in ["jsbsim==", "numpy=="] {
                let want = bridge.iter().find(|(s, _)| s.starts_with(name));
                let got = reqs.iter().find(|(s, _)| s.starts_with(name));
                assert!(
                    want.is_some() && got == want,
                    "{lock}: {name} {got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn the_lock_check_refuses_what_pip_would_not_check() {
        // Each is a lock line the checks above must refuse.
        let refused = [
            "jsbsim==1.3.3",
            "jsbsim>=1.3.3 --hash=sha256:0000000000000000000000000000000000000000000000000000000000000000",
            "jsbsim --hash=sha256:0000000000000000000000000000000000000000000000000000000000000000",
            "jsbsim==1.3.3 --hash=md5:00000000000000000000000000000000",
            "jsbsim==1.3.3 --hash=sha256:00",
            "jsbsim==1.3.3 --hash=sha256:0000000000000000000000000000000000000000000000000000000000000000 --index-url=http://x",
            "jsbsim==1.3.3;python_version<'3' --hash=sha256:0000000000000000000000000000000000000000000000000000000000000000",
        ];
        for line in refused {
            let reqs = requirements(line);
            assert_eq!(reqs.len(), 1, "{line}");
            assert!(
                unpinned(&reqs[0].0, &reqs[0].1).is_some(),
                "accepted: {line}"
            );
        }
        let ok = requirements(
            "numpy==2.4.6 \\\n    --hash=sha256:1111111111111111111111111111111111111111111111111111111111111111 \\\n    --hash=sha256:2222222222222222222222222222222222222222222222222222222222222222\n    # via jsbsim\n",
        );
        assert_eq!(ok.len(), 1);
        assert_eq!(unpinned(&ok[0].0, &ok[0].1), None);
    }
}
