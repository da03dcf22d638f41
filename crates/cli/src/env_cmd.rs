//! `gtt env`: the Python environment gtt uses for JSBSim.

use gtt_jsbsim::env::{EMBEDDED_PYTHON_VERSION, JSBSIM_VERSION};
use gtt_jsbsim::runtime::runtime;

use crate::exit;

pub const HELP: &str =
    "Finds the Python environment with jsbsim==1.3.3 that gtt embeds: GTT_PYTHON_ENV, then
$VIRTUAL_ENV, then .venv-jsbsim/ in the checkout gtt was built from (while it is there), then
the user's own, venv-jsbsim-1.3.3/ in gtt's data folder ($XDG_DATA_HOME/gtt, else
~/.local/share/gtt; made 0700, refused if another user could change it). When none has it,
gtt provisions the user's (once) from the lock built into it; GTT_NO_PROVISION=1 turns that
into an error that prints the commands to run. Also shows the jsbsim package's models and
gtt's model cache.

Examples:
  gtt env
  GTT_NO_PROVISION=1 gtt env";

pub fn run() -> u8 {
    let rt = match runtime() {
        Ok(rt) => rt,
        Err(e) => {
            eprintln!("error: {e}");
            return exit::USAGE;
        }
    };
    let env = &rt.env;
    outln!(
        "python environment  {} ({})",
        env.root.display(),
        env.source
    );
    outln!("site-packages       {}", env.site_packages.display());
    outln!(
        "python              {} (embedded {EMBEDDED_PYTHON_VERSION})",
        env.python_version
    );
    outln!("jsbsim              {JSBSIM_VERSION}");
    match rt.stock_root_dir() {
        Ok(d) => outln!("stock models        {}", d.join("aircraft").display()),
        Err(e) => {
            eprintln!("error: {e}");
            return exit::FAILED;
        }
    }
    // The private cache composed models are flown from (made if missing,
    // refused if another user could write it: gtt_jsbsim::cache).
    match gtt_jsbsim::cache::root() {
        Ok(d) => outln!("model cache         {}", d.display()),
        Err(e) => {
            eprintln!("error: {e}");
            return exit::FAILED;
        }
    }
    exit::OK
}
