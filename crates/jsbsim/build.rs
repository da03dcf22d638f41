//! Links the embedded interpreter so the binary finds libpython without
//! LD_LIBRARY_PATH (rpath), and records which Python it was built against.

fn main() {
    pyo3_build_config::add_libpython_rpath_link_args();
    let config = pyo3_build_config::get();
    println!(
        "cargo:rustc-env=GTT_EMBEDDED_PYTHON_VERSION={}.{}",
        config.version().major,
        config.version().minor
    );
    println!(
        "cargo:rustc-env=GTT_EMBEDDED_PYTHON={}",
        config.executable().unwrap_or("")
    );
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=PYO3_PYTHON");
}
