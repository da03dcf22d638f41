//! Flights as parallel `gtt fly` processes (JSBSim's Python binding holds
//! the GIL in `run()`, so parallel flights are processes, not threads).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// A flight to run: its output folder and `gtt fly` arguments.
pub struct Job {
    pub out: PathBuf,
    pub args: Vec<String>,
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
        Self { out, args }
    }
}

/// How one job ended: `Ok` or gtt's message, and its wall time.
pub struct Outcome {
    pub result: Result<(), String>,
    pub wall: Duration,
}

/// Runs `jobs`, at most `parallel` at once; a slot freed by any job is
/// refilled at once (the children are polled, not waited on in order).
/// Outcomes are in job order.
pub fn run_jobs(jobs: &[Job], parallel: usize) -> Vec<Outcome> {
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("gtt"));
    let mut outcomes: Vec<Option<Outcome>> = (0..jobs.len()).map(|_| None).collect();
    let mut running: Vec<Running> = Vec::new();
    let mut next = 0;
    while next < jobs.len() || !running.is_empty() {
        while running.len() < parallel.max(1) && next < jobs.len() {
            match Running::spawn(&exe, next, &jobs[next]) {
                Ok(r) => running.push(r),
                Err(e) => {
                    outcomes[next] = Some(Outcome {
                        result: Err(e),
                        wall: Duration::ZERO,
                    });
                }
            }
            next += 1;
        }
        let before = running.len();
        let mut k = 0;
        while k < running.len() {
            match running[k].child.try_wait() {
                Ok(None) => k += 1,
                done => {
                    let r = running.swap_remove(k);
                    let index = r.index;
                    outcomes[index] = Some(r.finish(done.map(|s| s.ok_or(()))));
                }
            }
        }
        if running.len() == before && !running.is_empty() {
            std::thread::sleep(POLL);
        }
    }
    outcomes
        .into_iter()
        .map(|o| {
            o.unwrap_or(Outcome {
                result: Err("not run".into()),
                wall: Duration::ZERO,
            })
        })
        .collect()
}

/// How often running children are polled: far below a flight's second or
/// more, far above the cost of a `waitpid`.
const POLL: Duration = Duration::from_millis(5);

/// A running child, its stderr drained by a thread so that a chatty child
/// never blocks on a full pipe while it waits its turn to be polled.
struct Running {
    index: usize,
    child: Child,
    stderr: Option<std::thread::JoinHandle<String>>,
    started: Instant,
}

impl Running {
    fn spawn(exe: &Path, index: usize, job: &Job) -> Result<Self, String> {
        let mut child = Command::new(exe)
            .args(&job.args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", exe.display()))?;
        let stderr = child.stderr.take().map(|mut pipe| {
            std::thread::spawn(move || {
                let mut text = String::new();
                let _ = pipe.read_to_string(&mut text);
                text
            })
        });
        Ok(Self {
            index,
            child,
            stderr,
            started: Instant::now(),
        })
    }

    fn finish(self, status: std::io::Result<Result<ExitStatus, ()>>) -> Outcome {
        let wall = self.started.elapsed();
        let stderr = self.stderr.and_then(|h| h.join().ok()).unwrap_or_default();
        let result = match status {
            Ok(Ok(s)) if s.success() => Ok(()),
            Ok(Ok(s)) => Err(format!("gtt fly exited with {s}: {}", stderr.trim())),
            Ok(Err(())) => Err("the child vanished".into()),
            Err(e) => Err(e.to_string()),
        };
        Outcome { result, wall }
    }
}
