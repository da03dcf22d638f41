//! gtt-lab links gtt-jsbsim, which embeds Python: its unit-test binaries
//! get an rpath to the libpython it was built against, so they run without
//! LD_LIBRARY_PATH (a dependency's link arguments do not reach them).

fn main() {
    pyo3_build_config::add_libpython_rpath_link_args();
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=PYO3_PYTHON");
}
