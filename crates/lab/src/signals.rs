//! The signals that stop a run gracefully: SIGINT (Ctrl-C), SIGTERM (what
//! Slurm, systemd and CI runners send at a time limit) and SIGHUP (a closed
//! terminal). Each raises the runner's stop flag; the run stops at its
//! next event, keeps whole log rows, writes its summary and exits with
//! 128 + the signal's number (130, 143, 129).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

/// The stop flag and the signal that raised it.
pub struct Stops {
    /// Raised by any of the signals.
    pub flag: Arc<AtomicBool>,
    which: Arc<AtomicUsize>,
}

impl Stops {
    /// Installs the handlers. Failing to install one only loses a graceful
    /// stop on that signal, and is said.
    pub fn install() -> Self {
        let flag = Arc::new(AtomicBool::new(false));
        let which = Arc::new(AtomicUsize::new(0));
        for sig in [SIGINT, SIGTERM, SIGHUP] {
            let ok = signal_hook::flag::register_usize(sig, Arc::clone(&which), sig as usize)
                .and_then(|_| signal_hook::flag::register(sig, Arc::clone(&flag)));
            if let Err(e) = ok {
                eprintln!(
                    "warning: {} will not stop the run gracefully: {e}",
                    name(sig)
                );
            }
        }
        Self { flag, which }
    }

    /// The signal that stopped the run, if one did.
    pub fn signal(&self) -> Option<i32> {
        match self.which.load(Ordering::Relaxed) {
            0 => None,
            s => i32::try_from(s).ok(),
        }
    }
}

/// The signal's name.
pub fn name(sig: i32) -> &'static str {
    match sig {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        SIGHUP => "SIGHUP",
        _ => "a signal",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_are_named() {
        assert_eq!(name(SIGINT), "SIGINT");
        assert_eq!(name(SIGTERM), "SIGTERM");
        assert_eq!(name(SIGHUP), "SIGHUP");
        assert_eq!(name(0), "a signal");
    }
}
