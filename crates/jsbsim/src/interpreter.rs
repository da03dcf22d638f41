//! Starting the embedded CPython isolated from the caller's Python settings.
//!
//! pyo3's own start (`Py_InitializeEx`) reads the caller's environment as
//! the `python` command does: `PYTHONPATH` puts folders (and their
//! `sitecustomize.py` / `usercustomize.py`) ahead of the standard library,
//! `PYTHONUSERBASE` and the user site add `.pth` files that run code,
//! `PYTHONHOME=/nonexistent` ends the process with CPython's fatal
//! "init_fs_encoding" and no word from gtt. On a shared machine those are
//! another person's settings reaching every flight. So the interpreter is
//! started here, before pyo3 first attaches, with CPython's isolated
//! configuration (what `python -I` uses: no `PYTHON*` variable read, no user
//! site, no script folder on `sys.path`) and the environment's own
//! interpreter as the program, so that CPython's path computation reads its
//! `pyvenv.cfg` and `site` adds its `site-packages` (jsbsim, numpy) as in
//! that environment's `python -I`. pyo3 then finds the interpreter running
//! and uses it (its start skips `Py_InitializeEx` when `Py_IsInitialized`).
//!
//! A start that CPython refuses comes back as a [`BridgeError`] naming
//! CPython's reason, the step that failed and the interpreter tried, not as
//! CPython's fatal exit. Such a start is not retried (CPython cannot be
//! started twice in one process): later calls get the same error.

// The only unsafe code of the crate: CPython's C configuration API has no
// safe wrapper in pyo3. Each block states what it relies on.
#![allow(unsafe_code)]

use std::ffi::{CStr, CString};
use std::mem::MaybeUninit;
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use pyo3::ffi;

use crate::env::PythonEnv;
use crate::error::BridgeError;

/// Why CPython refused to start (kept, since a start is not retried).
#[derive(Debug, Clone)]
struct Refused {
    step: String,
    reason: String,
    executable: PathBuf,
    home: Option<String>,
}

impl Refused {
    fn error(&self) -> BridgeError {
        BridgeError::InterpreterStart {
            step: self.step.clone(),
            reason: self.reason.clone(),
            executable: self.executable.clone(),
            home: self.home.clone(),
        }
    }
}

static STARTED: OnceLock<Result<(), Refused>> = OnceLock::new();

/// Whether a Python interpreter runs that gtt did not start: gtt is then a
/// module loaded by the user's own Python (`crates/py`), whose settings and
/// `sys.path` hold.
pub(crate) fn started_by_host() -> bool {
    // SAFETY: Py_IsInitialized may be called at any time.
    STARTED.get().is_none() && unsafe { ffi::Py_IsInitialized() } != 0
}

/// Starts the interpreter for `env`, isolated (see the module docs), unless
/// it is already running. Callers serialise the first call.
pub(crate) fn start_isolated(env: &PythonEnv) -> Result<(), BridgeError> {
    STARTED
        .get_or_init(|| {
            // SAFETY: Py_IsInitialized may be called at any time.
            if unsafe { ffi::Py_IsInitialized() } != 0 {
                // Started by the embedding program itself; its settings hold.
                return Ok(());
            }
            initialize(&env.executable).map_err(|(step, reason)| Refused {
                step,
                reason,
                executable: env.executable.clone(),
                home: pyvenv_home(&env.root),
            })
        })
        .as_ref()
        .map_err(Refused::error)
        .copied()
}

/// The `home` line of `root/pyvenv.cfg`: where CPython looks for the
/// standard library of a virtual environment.
fn pyvenv_home(root: &Path) -> Option<String> {
    let text = std::fs::read_to_string(root.join("pyvenv.cfg")).ok()?;
    text.lines().find_map(|l| {
        let (k, v) = l.split_once('=')?;
        (k.trim() == "home").then(|| v.trim().to_owned())
    })
}

/// `Err((step, reason))` when a CPython status is an error or an exit.
fn check(step: &str, status: ffi::PyStatus) -> Result<(), (String, String)> {
    // SAFETY: the status came from CPython; its strings are static C strings
    // or null.
    unsafe {
        if ffi::PyStatus_Exception(status) == 0 {
            return Ok(());
        }
        let text = |p: *const std::ffi::c_char| {
            (!p.is_null()).then(|| CStr::from_ptr(p).to_string_lossy().into_owned())
        };
        let reason = if ffi::PyStatus_IsExit(status) != 0 {
            format!("CPython asked to exit with status {}", status.exitcode)
        } else {
            text(status.err_msg).unwrap_or_else(|| "no reason given".into())
        };
        let step = text(status.func).map_or_else(|| step.to_owned(), |f| format!("{step} ({f})"));
        Err((step, reason))
    }
}

fn initialize(executable: &Path) -> Result<(), (String, String)> {
    let exe = CString::new(executable.as_os_str().as_bytes()).map_err(|_| {
        (
            "naming the interpreter".to_owned(),
            "a NUL in its path".into(),
        )
    })?;
    // SAFETY: the interpreter is not running (checked by the caller under
    // its lock), so the pre-configuration may be set; the configs are
    // initialised by CPython's own init functions before use, and cleared.
    unsafe {
        let mut pre = MaybeUninit::<ffi::PyPreConfig>::zeroed().assume_init();
        ffi::PyPreConfig_InitIsolatedConfig(&mut pre);
        // UTF-8 for file names whatever the caller's locale, and the
        // process's locale left as gtt set it.
        pre.utf8_mode = 1;
        check("pre-initialising", ffi::Py_PreInitialize(&pre))?;
        let mut config = MaybeUninit::<ffi::PyConfig>::zeroed().assume_init();
        ffi::PyConfig_InitIsolatedConfig(&mut config);
        config.site_import = 1;
        config.user_site_directory = 0;
        config.install_signal_handlers = 0;
        let cfg: *mut ffi::PyConfig = &raw mut config;
        let step = "setting the interpreter's path";
        let result = check(
            step,
            ffi::PyConfig_SetBytesString(cfg, &raw mut (*cfg).program_name, exe.as_ptr()),
        )
        .and_then(|()| {
            check(
                step,
                ffi::PyConfig_SetBytesString(cfg, &raw mut (*cfg).executable, exe.as_ptr()),
            )
        })
        .and_then(|()| check("starting", ffi::Py_InitializeFromConfig(cfg)));
        ffi::PyConfig_Clear(cfg);
        result?;
        // Py_InitializeFromConfig leaves this thread attached; pyo3 attaches
        // with PyGILState_Ensure, as after its own start.
        ffi::PyEval_SaveThread();
    }
    Ok(())
}
