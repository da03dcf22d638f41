//! Flights as parallel `gtt fly` processes (JSBSim's Python binding holds
//! the GIL in `run()`, so parallel flights are processes, not threads).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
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
    /// Whether the process started at all (a job that never started says
    /// nothing about its flight).
    pub started: bool,
}

/// Runs `jobs`, at most `parallel` at once; a slot freed by any job is
/// refilled the moment it ends (each child is waited on by its own thread,
/// which reports on a channel: no polling, no waiting in job order).
/// Outcomes are in job order.
pub fn run_jobs(jobs: &[Job], parallel: usize) -> Vec<Outcome> {
    let exe = own_binary();
    let mut outcomes: Vec<Option<Outcome>> = (0..jobs.len()).map(|_| None).collect();
    let (done_tx, done_rx) = mpsc::channel::<(usize, Outcome)>();
    let mut running = 0usize;
    let mut next = 0;
    while next < jobs.len() || running > 0 {
        while running < parallel.max(1) && next < jobs.len() {
            match spawn(&exe, next, &jobs[next], done_tx.clone()) {
                Ok(()) => running += 1,
                Err(e) => {
                    outcomes[next] = Some(Outcome {
                        result: Err(e),
                        wall: Duration::ZERO,
                        started: false,
                    });
                }
            }
            next += 1;
        }
        if running == 0 {
            continue;
        }
        match done_rx.recv() {
            Ok((i, outcome)) => {
                outcomes[i] = Some(outcome);
                running -= 1;
            }
            // Every waiter holds a sender and sends before it ends, and
            // this function holds one too: recv cannot fail while any run.
            Err(_) => break,
        }
    }
    outcomes
        .into_iter()
        .map(|o| {
            o.unwrap_or(Outcome {
                result: Err("not run".into()),
                wall: Duration::ZERO,
                started: false,
            })
        })
        .collect()
}

/// This binary, to run the jobs with. If its file was replaced while it
/// runs (a rebuild, an upgrade), Linux names the running image
/// `PATH (deleted)`: the file now at PATH is what can be started.
fn own_binary() -> PathBuf {
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("gtt"));
    match exe.to_str().and_then(|s| s.strip_suffix(" (deleted)")) {
        Some(path) => PathBuf::from(path),
        None => exe,
    }
}

/// Starts job `index` and a thread that waits for it (draining its stderr,
/// so a chatty child never blocks on a full pipe) and reports its outcome.
fn spawn(
    exe: &Path,
    index: usize,
    job: &Job,
    done: mpsc::Sender<(usize, Outcome)>,
) -> Result<(), String> {
    let child = Command::new(exe)
        .args(&job.args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", exe.display()))?;
    let started = Instant::now();
    std::thread::spawn(move || {
        let result = match child.wait_with_output() {
            Ok(o) if o.status.success() => Ok(()),
            Ok(o) => Err(format!(
                "gtt fly exited with {}: {}",
                o.status,
                String::from_utf8_lossy(&o.stderr).trim()
            )),
            Err(e) => Err(e.to_string()),
        };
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
