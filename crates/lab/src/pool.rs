//! Flights as parallel `gtt fly` processes (JSBSim's Python binding holds
//! the GIL in `run()`, so parallel flights are processes, not threads): a
//! [`Pool`] of so many processes at a time of a given `gtt` binary.

use std::collections::HashMap;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};

use crate::signals::{self, Stops};

/// A flight to run: its output folder and `gtt fly` arguments.
pub struct Job {
    /// The flight's output folder.
    pub out: PathBuf,
    /// The arguments of the `gtt` binary.
    pub args: Vec<String>,
    /// Files of `out` removed once the job succeeded (a sweep that keeps
    /// only what its merge reads: [`crate::sweep::Keep::Summary`]), each
    /// as its flight ends, so the disk holds at most `parallel` logs.
    pub prune: Vec<&'static str>,
}

impl Job {
    /// `gtt fly script --out out --force`, with the plant and duration
    /// overridden where given, and `--no-figures` unless `figures`.
    pub fn fly(
        script: &Path,
        out: PathBuf,
        plant: Option<&str>,
        duration_s: Option<f64>,
        figures: bool,
    ) -> Self {
        let mut args = vec![
            "fly".to_owned(),
            script.display().to_string(),
            "--out".into(),
            out.display().to_string(),
            "--force".into(),
        ];
        if let Some(p) = plant {
            args.extend(["--plant".into(), p.to_owned()]);
        }
        if let Some(d) = duration_s {
            args.extend(["--duration".into(), d.to_string()]);
        }
        if !figures {
            args.push("--no-figures".into());
        }
        Self {
            out,
            args,
            prune: Vec::new(),
        }
    }
}

/// `files` of `dir` removed (one already absent is no error); the first
/// that cannot be removed is named.
fn prune(dir: &Path, files: &[&str]) -> Result<(), String> {
    for f in files {
        let path = dir.join(f);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(format!("removing {}: {e}", path.display()));
            }
            _ => {}
        }
    }
    Ok(())
}

/// How one job ended: `Ok` or gtt's message, and its wall time.
pub struct Outcome {
    /// `Ok`, or what gtt said on stderr.
    pub result: Result<(), String>,
    /// The process's wall time.
    pub wall: Duration,
    /// Whether the process started at all (a job that never started says
    /// nothing about its flight).
    pub started: bool,
}

/// Where flights run: the `gtt` binary to start and how many of its
/// processes at a time.
#[derive(Debug, Clone)]
pub struct Pool {
    exe: PathBuf,
    parallel: usize,
}

impl Pool {
    /// `parallel` processes at a time of the `gtt` binary `exe`.
    pub fn new(exe: impl Into<PathBuf>, parallel: usize) -> Self {
        Self {
            exe: exe.into(),
            parallel,
        }
    }

    /// `parallel` processes at a time of the running binary (for `gtt`
    /// itself). If its file was replaced while it runs (a rebuild, an
    /// upgrade), Linux names the running image `PATH (deleted)`: the file
    /// now at PATH is what can be started.
    pub fn this_binary(parallel: usize) -> Self {
        Self::new(own_binary(), parallel)
    }

    /// Processes at a time, as given.
    pub fn parallel(&self) -> usize {
        self.parallel
    }

    /// Runs `jobs`, at most [`Pool::parallel`] at once; a slot freed by
    /// any job is refilled the moment it ends (each child is waited on by
    /// its own thread, which reports on a channel: no waiting in job
    /// order). Outcomes are in job order.
    pub fn run(&self, jobs: &[Job]) -> Vec<Outcome> {
        run_jobs(&self.exe, jobs, self.parallel, None)
    }

    /// [`Pool::run`], stopped by `stops`: once a stop signal arrives no job
    /// is started, the signal is passed on to every running one (each
    /// `gtt fly` then stops as it would on its own: whole rows, its
    /// summary, 128 + N), and every child is waited for and reaped before
    /// this returns, so none outlives the batch. A child still running
    /// [`STOP_GRACE`] after the signal is killed.
    pub fn run_stoppable(&self, jobs: &[Job], stops: &Stops) -> Vec<Outcome> {
        run_jobs(&self.exe, jobs, self.parallel, Some(stops))
    }
}

/// How long a flight may take to stop after its batch passed a stop signal
/// on: a flight checks its stop flag at every event, so this is a hung
/// process's bound, not a slow one's.
pub const STOP_GRACE: Duration = Duration::from_secs(30);

/// The children running, by job index: their PIDs, each removed by its
/// waiter after the child exited and before it is reaped (so a PID here is
/// never another process's).
type Running = Arc<Mutex<HashMap<usize, u32>>>;

fn run_jobs(exe: &Path, jobs: &[Job], parallel: usize, stops: Option<&Stops>) -> Vec<Outcome> {
    let mut outcomes: Vec<Option<Outcome>> = (0..jobs.len()).map(|_| None).collect();
    let (done_tx, done_rx) = mpsc::channel::<(usize, Outcome)>();
    let live: Running = Arc::default();
    let mut running = 0usize;
    let mut next = 0;
    // When the stop signal was passed on, and whether the stragglers were
    // killed.
    let mut stopping: Option<(Instant, bool)> = None;
    while next < jobs.len() || running > 0 {
        if stopping.is_none()
            && let Some(sig) = stops.and_then(Stops::signal)
        {
            forward(&live, sig);
            stopping = Some((Instant::now(), false));
        }
        while stopping.is_none() && running < parallel.max(1) && next < jobs.len() {
            match spawn(exe, next, &jobs[next], done_tx.clone(), &live) {
                Ok(()) => running += 1,
                Err(e) => outcomes[next] = Some(not_started(e)),
            }
            next += 1;
        }
        if stopping.is_some() {
            next = jobs.len();
        }
        if running == 0 {
            continue;
        }
        if let Some((since, killed @ false)) = &mut stopping
            && since.elapsed() > STOP_GRACE
        {
            forward(&live, libc::SIGKILL);
            *killed = true;
        }
        // A stop is looked for between reports (a signal handler can only
        // raise a flag): a tenth of a second is its latency, not a slot's.
        let wait = if stops.is_some() {
            Duration::from_millis(100)
        } else {
            Duration::from_secs(3600)
        };
        match done_rx.recv_timeout(wait) {
            Ok((i, outcome)) => {
                outcomes[i] = Some(outcome);
                running -= 1;
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            // Every waiter holds a sender and sends before it ends, and
            // this function holds one too: recv cannot fail while any run.
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    let why = stops
        .and_then(Stops::signal)
        .map_or("not run".to_owned(), |s| {
            format!("not started: the batch was stopped by {}", signals::name(s))
        });
    outcomes
        .into_iter()
        .map(|o| o.unwrap_or_else(|| not_started(why.clone())))
        .collect()
}

fn not_started(why: String) -> Outcome {
    Outcome {
        result: Err(why),
        wall: Duration::ZERO,
        started: false,
    }
}

/// Passes `sig` on to every child still running (one that ended meanwhile
/// is not reaped yet, so its PID is still its own).
fn forward(live: &Running, sig: i32) {
    let live = live
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    for pid in live.values() {
        // Only an exited child can refuse, and it needs no signal.
        let _ = signals::send(*pid, sig);
    }
}

/// The running binary's file.
fn own_binary() -> PathBuf {
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("gtt"));
    match exe.to_str().and_then(|s| s.strip_suffix(" (deleted)")) {
        Some(path) => PathBuf::from(path),
        None => exe,
    }
}

/// Makes the child get SIGTERM when this process dies, however it dies: a
/// batch killed by SIGKILL cannot pass a stop on, and an orphaned flight
/// would fly on holding its folder's lock (the rerun would then refuse
/// that run as in use). SIGTERM, not SIGKILL, so the flight still stops as
/// it would on its own, keeping its rows and summary. The death signal
/// follows the thread that forked, so children are spawned only from the
/// thread that waits for the whole batch ([`run_jobs`]).
#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
fn die_with_parent(command: &mut Command) {
    use std::os::unix::process::CommandExt as _;
    // Taken before the fork: the child compares against it to see whether
    // its parent died before the death signal was armed.
    let parent = std::process::id();
    // SAFETY: the closure runs in the forked child before exec and calls
    // only async-signal-safe functions (prctl, getppid, _exit); it
    // allocates nothing and takes no lock.
    unsafe {
        command.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM) == -1 {
                return Err(std::io::Error::last_os_error());
            }
            // Re-parented already: the parent died between fork and prctl,
            // so no death signal will come.
            if u32::try_from(libc::getppid()).ok() != Some(parent) {
                libc::_exit(1);
            }
            Ok(())
        });
    }
}

/// Elsewhere a child of a killed batch is left to finish on its own.
#[cfg(not(target_os = "linux"))]
fn die_with_parent(_command: &mut Command) {}

/// Starts job `index` and a thread that waits for it (draining its stderr,
/// so a chatty child never blocks on a full pipe) and reports its outcome;
/// its PID is in `live` from its start until it has exited.
fn spawn(
    exe: &Path,
    index: usize,
    job: &Job,
    done: mpsc::Sender<(usize, Outcome)>,
    live: &Running,
) -> Result<(), String> {
    // Registered under the lock, so a stop passed on meanwhile reaches it.
    let mut registry = live
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let mut command = Command::new(exe);
    command
        .args(&job.args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    die_with_parent(&mut command);
    let mut child = command
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", exe.display()))?;
    let pid = child.id();
    registry.insert(index, pid);
    drop(registry);
    let live = Arc::clone(live);
    let started = Instant::now();
    let (out, pruned) = (job.out.clone(), job.prune.clone());
    std::thread::spawn(move || {
        let mut said = Vec::new();
        if let Some(mut err) = child.stderr.take() {
            let _ = err.read_to_end(&mut said);
        }
        // Exited, not yet reaped: out of the registry first, then reaped.
        let exited = signals::wait_exited(pid);
        live.lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .remove(&index);
        let result = match exited.and_then(|()| child.wait()) {
            Ok(status) if status.success() => Ok(()),
            Ok(status) => Err(format!(
                "gtt fly exited with {status}: {}",
                String::from_utf8_lossy(&said).trim()
            )),
            Err(e) => Err(e.to_string()),
        }
        .and_then(|()| prune(&out, &pruned));
        let _ = done.send((
            index,
            Outcome {
                result,
                wall: started.elapsed(),
                started: true,
            },
        ));
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fly_jobs_carry_their_overrides() {
        let j = Job::fly(
            Path::new("a.toml"),
            PathBuf::from("out"),
            Some("ideal"),
            Some(30.0),
            false,
        );
        assert_eq!(
            j.args,
            [
                "fly",
                "a.toml",
                "--out",
                "out",
                "--force",
                "--plant",
                "ideal",
                "--duration",
                "30",
                "--no-figures"
            ]
        );
        let j = Job::fly(Path::new("a.toml"), PathBuf::from("out"), None, None, true);
        assert_eq!(j.args, ["fly", "a.toml", "--out", "out", "--force"]);
    }

    /// Every job gets its outcome, in job order, whatever order they end
    /// in; one that cannot start says so and was not started.
    #[test]
    fn outcomes_are_in_job_order() {
        let job = |secs: &str| Job {
            out: PathBuf::from(secs),
            args: vec![secs.to_owned()],
            prune: Vec::new(),
        };
        let pool = Pool::new("sleep", 2);
        let o = pool.run(&[job("0.3"), job("0"), job("x")]);
        assert_eq!(o.len(), 3);
        assert!(o[0].result.is_ok() && o[1].result.is_ok() && o[0].started);
        assert!(o[2].result.is_err() && o[2].started, "sleep x fails");
        assert!(o[0].wall > o[1].wall);
        let missing = Pool::new("/nonexistent/gtt", 1).run(&[job("0")]);
        assert!(!missing[0].started);
        assert!(
            missing[0]
                .result
                .as_ref()
                .is_err_and(|e| e.contains("cannot start"))
        );
    }

    /// A stop signal keeps jobs from starting, is passed on to each
    /// running child, and every child has ended and been reaped when the
    /// batch returns: no half-minute sleep outlives it.
    #[test]
    fn a_stop_reaches_every_child_and_none_outlives_the_batch() {
        let stops = Stops::install();
        let jobs: Vec<Job> = (0..4)
            .map(|i| Job {
                out: PathBuf::from(format!("j{i}")),
                args: vec!["30".to_owned()],
                prune: Vec::new(),
            })
            .collect();
        let raise = std::thread::spawn(|| {
            std::thread::sleep(Duration::from_millis(300));
            signal_hook::low_level::raise(signal_hook::consts::SIGHUP).unwrap();
        });
        let begun = Instant::now();
        let o = Pool::new("sleep", 2).run_stoppable(&jobs, &stops);
        raise.join().unwrap();
        assert!(
            begun.elapsed() < Duration::from_secs(10),
            "waited for the sleeps"
        );
        assert_eq!(stops.signal(), Some(signal_hook::consts::SIGHUP));
        assert!(o[0].started && o[1].started && !o[2].started && !o[3].started);
        for r in &o[..2] {
            let e = r.result.as_ref().unwrap_err();
            assert!(e.contains("signal: 1 (SIGHUP)"), "{e}");
        }
        assert!(
            o[3].result
                .as_ref()
                .is_err_and(|e| e.contains("stopped by SIGHUP"))
        );
    }
}
