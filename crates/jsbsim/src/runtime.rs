//! The embedded interpreter: started once per process, isolated from the
//! caller's Python settings and as the environment's own interpreter
//! (`crate::interpreter`), with jsbsim imported and checked.
//!
//! Inside a Python process (the `gtt` extension module of `crates/py`) the
//! interpreter is the user's own, already running: jsbsim is then imported
//! from that interpreter's `sys.path`, as the user's `import jsbsim` would,
//! and no environment is looked for, provisioned or added to `sys.path` (a
//! second site-packages would put another numpy beside the user's).

use std::ffi::CString;
use std::sync::{Mutex, OnceLock};

use pyo3::prelude::*;
use pyo3::types::PyModule;

use crate::env::{self, EMBEDDED_PYTHON_VERSION, EnvError, EnvOptions, JSBSIM_VERSION, PythonEnv};
use crate::error::{BridgeError, from_pyerr};

/// The started interpreter.
pub struct Runtime {
    /// The environment in use.
    pub env: PythonEnv,
    /// The bridge's Python module.
    pub(crate) bridge: Py<PyModule>,
}

static RUNTIME: OnceLock<Runtime> = OnceLock::new();
static INIT: Mutex<()> = Mutex::new(());

/// The runtime, started from the process environment on first use
/// ([`EnvOptions::from_env`]). A failed start is not cached: the next call
/// tries again.
pub fn runtime() -> Result<&'static Runtime, BridgeError> {
    runtime_with(&EnvOptions::from_env())
}

/// The runtime, started with `opts` on first use. Once started, later calls
/// return it whatever their options.
pub fn runtime_with(opts: &EnvOptions) -> Result<&'static Runtime, BridgeError> {
    if let Some(rt) = RUNTIME.get() {
        return Ok(rt);
    }
    let _guard = INIT.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(rt) = RUNTIME.get() {
        return Ok(rt);
    }
    let rt = if crate::interpreter::started_by_host() {
        Python::attach(start_in_host)?
    } else {
        let env = env::locate(opts)?;
        crate::interpreter::start_isolated(&env)?;
        Python::attach(|py| start(py, env))?
    };
    Ok(RUNTIME.get_or_init(|| rt))
}

/// The runtime of the running Python that loaded gtt (see the module docs):
/// its `sys.prefix` is the environment, the folder jsbsim was imported
/// from its site-packages.
fn start_in_host(py: Python<'_>) -> Result<Runtime, BridgeError> {
    let ctx = |what: &str| format!("using the running Python ({what})");
    let sys = py
        .import("sys")
        .map_err(|e| from_pyerr(py, ctx("import sys"), &e))?;
    let text = |name: &str| -> Result<String, BridgeError> {
        sys.getattr(name)
            .and_then(|v| v.extract::<String>())
            .map_err(|e| from_pyerr(py, ctx(&format!("sys.{name}")), &e))
    };
    let (prefix, executable) = (text("prefix")?, text("executable")?);
    let python_version = py.version_info();
    let jsbsim = import_jsbsim(py, &ctx)?;
    let file: String = jsbsim
        .getattr("__file__")
        .and_then(|v| v.extract())
        .unwrap_or_default();
    // `…/site-packages/jsbsim/__init__.py`: two folders up.
    let site_packages = std::path::Path::new(&file)
        .ancestors()
        .nth(2)
        .map(std::path::Path::to_path_buf)
        .unwrap_or_default();
    let env = PythonEnv {
        root: prefix.into(),
        executable: executable.into(),
        site_packages,
        python_version: format!("{}.{}", python_version.major, python_version.minor),
        source: env::EnvSource::Host,
        provisioned: false,
    };
    load_bridge(py, env, &ctx)
}

fn start(py: Python<'_>, env: PythonEnv) -> Result<Runtime, BridgeError> {
    let ctx = |what: &str| format!("starting the embedded Python ({what})");
    let sys = py
        .import("sys")
        .map_err(|e| from_pyerr(py, ctx("import sys"), &e))?;
    let (major, minor): (u32, u32) = sys
        .getattr("version_info")
        .and_then(|v| {
            Ok((
                v.getattr("major")?.extract()?,
                v.getattr("minor")?.extract()?,
            ))
        })
        .map_err(|e| from_pyerr(py, ctx("sys.version_info"), &e))?;
    let running = format!("{major}.{minor}");
    if running != env.python_version {
        return Err(EnvError::VersionMismatch {
            root: env.root.clone(),
            env_version: env.python_version.clone(),
            embedded: running,
        }
        .into());
    }
    debug_assert_eq!(running, EMBEDDED_PYTHON_VERSION);
    ensure_site_packages(py, &sys, &env)
        .map_err(|e| from_pyerr(py, ctx("adding site-packages"), &e))?;
    import_jsbsim(py, &ctx)?;
    load_bridge(py, env, &ctx)
}

/// Imports jsbsim and checks it is the pinned version.
fn import_jsbsim<'py>(
    py: Python<'py>,
    ctx: &dyn Fn(&str) -> String,
) -> Result<Bound<'py, PyModule>, BridgeError> {
    let jsbsim = py
        .import("jsbsim")
        .map_err(|e| from_pyerr(py, ctx("import jsbsim"), &e))?;
    let version: String = jsbsim
        .getattr("__version__")
        .and_then(|v| v.extract())
        .map_err(|e| from_pyerr(py, ctx("jsbsim.__version__"), &e))?;
    let file: String = jsbsim
        .getattr("__file__")
        .and_then(|v| v.extract())
        .unwrap_or_default();
    if version != JSBSIM_VERSION {
        return Err(BridgeError::Python {
            context: ctx("checking jsbsim"),
            kind: "VersionError".into(),
            message: format!(
                "imported jsbsim {version} from {file}, but gtt is pinned to {JSBSIM_VERSION}"
            ),
            traceback: String::new(),
        });
    }
    Ok(jsbsim)
}

/// Loads the bridge module (jsbsim imported) into the runtime of `env`.
fn load_bridge(
    py: Python<'_>,
    env: PythonEnv,
    ctx: &dyn Fn(&str) -> String,
) -> Result<Runtime, BridgeError> {
    let code =
        CString::new(include_str!("../python/gtt_bridge.py")).map_err(|e| BridgeError::Python {
            context: ctx("loading gtt_bridge.py"),
            kind: "ValueError".into(),
            message: e.to_string(),
            traceback: String::new(),
        })?;
    let bridge = PyModule::from_code(py, &code, c"gtt_bridge.py", c"gtt_bridge")
        .map_err(|e| from_pyerr(py, ctx("loading gtt_bridge.py"), &e))?;
    Ok(Runtime {
        env,
        bridge: bridge.unbind(),
    })
}

/// Makes sure the environment's site-packages is on `sys.path`. Started as
/// the environment's interpreter, `site` has added it already (with its
/// `.pth` files); an environment without `pyvenv.cfg` whose interpreter
/// computes another prefix gets it added here, first, as before isolation.
fn ensure_site_packages(
    py: Python<'_>,
    sys: &Bound<'_, PyModule>,
    env: &PythonEnv,
) -> PyResult<()> {
    let wanted = std::fs::canonicalize(&env.site_packages).ok();
    let path: Vec<String> = sys.getattr("path")?.extract()?;
    if path
        .iter()
        .any(|p| std::fs::canonicalize(p).ok() == wanted && wanted.is_some())
    {
        return Ok(());
    }
    let site_packages = env.site_packages.to_string_lossy().into_owned();
    sys.getattr("path")?
        .call_method1("insert", (0, site_packages.as_str()))?;
    py.import("site")?
        .call_method1("addsitedir", (site_packages.as_str(),))?;
    Ok(())
}

impl Runtime {
    /// The bridge module, bound to `py`.
    pub(crate) fn bridge<'py>(&self, py: Python<'py>) -> &Bound<'py, PyModule> {
        self.bridge.bind(py)
    }

    /// JSBSim's log records since the last call, as `LEVEL: text` lines.
    pub fn drain_log(&self) -> Vec<String> {
        Python::attach(|py| {
            self.bridge(py)
                .getattr("LOGGER")
                .and_then(|l| l.call_method0("drain"))
                .and_then(|r| r.extract::<Vec<(String, String)>>())
                .map(|v| {
                    v.into_iter()
                        .map(|(level, text)| {
                            format!("{}: {text}", level.trim_start_matches("LogLevel."))
                        })
                        .collect()
                })
                .unwrap_or_default()
        })
    }

    /// The stock data folder of the jsbsim package (it has `aircraft/`,
    /// `engine/` and `systems/` with JSBSim's example models).
    pub fn stock_root_dir(&self) -> Result<std::path::PathBuf, BridgeError> {
        Python::attach(|py| {
            self.bridge(py)
                .call_method0("stock_root_dir")
                .and_then(|d| d.extract::<String>())
                .map(std::path::PathBuf::from)
                .map_err(|e| from_pyerr(py, "locating the jsbsim package's data", &e))
        })
    }
}
