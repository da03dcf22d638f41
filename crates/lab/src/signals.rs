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

/// Sends `sig` to the process `pid`: how a batch passes its stop signal on
/// to its flights, each of which then stops as `gtt fly` does. `pid` must
/// be a child not yet reaped (see [`wait_exited`]), so that it cannot have
/// been reused by another process.
#[allow(unsafe_code)]
pub fn send(pid: u32, sig: i32) -> std::io::Result<()> {
    let pid = libc::pid_t::try_from(pid).map_err(std::io::Error::other)?;
    // SAFETY: kill(2) takes two integers and touches no memory of ours.
    if unsafe { libc::kill(pid, sig) } == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// Blocks until the child `pid` has exited, without reaping it (waitid's
/// `WNOWAIT`): its PID stays its own until the caller reaps it
/// ([`std::process::Child::wait`]), so a signal sent to it meanwhile
/// cannot reach a process that reused the number.
#[allow(unsafe_code)]
pub fn wait_exited(pid: u32) -> std::io::Result<()> {
    let id = libc::id_t::from(pid);
    loop {
        // SAFETY: an all-zero siginfo_t is a valid value of the plain C
        // struct, and waitid(2) writes only into the one we pass.
        let mut info: libc::siginfo_t = unsafe { std::mem::zeroed() };
        let r = unsafe { libc::waitid(libc::P_PID, id, &mut info, libc::WEXITED | libc::WNOWAIT) };
        if r == 0 {
            return Ok(());
        }
        let e = std::io::Error::last_os_error();
        if e.kind() != std::io::ErrorKind::Interrupted {
            return Err(e);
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

    /// A signal sent to a child reaches it; waiting for its exit leaves
    /// it to be reaped, once, by its owner.
    #[test]
    fn a_child_is_signalled_and_reaped_once() {
        let mut child = std::process::Command::new("sleep")
            .arg("30")
            .spawn()
            .unwrap();
        send(child.id(), SIGTERM).unwrap();
        wait_exited(child.id()).unwrap();
        let status = child.wait().unwrap();
        use std::os::unix::process::ExitStatusExt as _;
        assert_eq!(status.signal(), Some(SIGTERM));
    }
}
