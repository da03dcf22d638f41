//! The gtt binary embeds Python (through gtt-jsbsim): link it with an rpath
//! to the libpython it was built against, so it runs without
//! LD_LIBRARY_PATH. (A dependency's link arguments do not reach this
//! binary, so the rpath is set here too.)

fn main() {
    pyo3_build_config::add_libpython_rpath_link_args();
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=PYO3_PYTHON");
}
