//! `gtt._gtt`: the compiled half of the `gtt` Python package (the other
//! half, python/gtt/, holds the classes users see, their stubs and
//! docstrings). Each function here is the command line's own code path
//! called from Python: the script loading and checks of `gtt fly`, its
//! flight and files, the law registry of `gtt law`.
//!
//! Inside Python the interpreter is the user's own: jsbsim is imported
//! from it (crates/jsbsim/src/runtime.rs), none is started.

mod errors;
mod flight;
mod laws;
mod pylaw;
mod script;

use pyo3::prelude::*;

/// The project folder (the one holding `aircraft/` and `scripts/`).
#[pyfunction]
fn project_dir() -> std::path::PathBuf {
    gtt_sim::paths::project_dir()
}

/// The registered plants' names, the default first.
#[pyfunction]
fn plant_names() -> Vec<&'static str> {
    gtt_lab::plants::names()
}

#[pymodule]
fn _gtt(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<script::Script>()?;
    m.add_class::<pylaw::LawInput>()?;
    m.add_function(wrap_pyfunction!(script::load, m)?)?;
    m.add_function(wrap_pyfunction!(flight::fly, m)?)?;
    m.add_function(wrap_pyfunction!(laws::evaluate_law, m)?)?;
    m.add_function(wrap_pyfunction!(laws::law_names, m)?)?;
    m.add_function(wrap_pyfunction!(laws::state_fields, m)?)?;
    m.add_function(wrap_pyfunction!(project_dir, m)?)?;
    m.add_function(wrap_pyfunction!(plant_names, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
