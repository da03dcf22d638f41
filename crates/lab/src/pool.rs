//! Flights as parallel `gtt fly` processes (JSBSim's Python binding holds
//! the GIL in `run()`, so parallel flights are processes, not threads): a
//! [`Pool`] of so many processes at a time of a given `gtt` binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// A flight to run: its output folder and `gtt fly` arguments.
pub struct Job {
    /// The flight's output folder.
    pub out: PathBuf,
    /// The arguments of the `gtt` binary.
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
    /// its own thread, which reports on a channel: no polling, no waiting
    /// in job order). Outcomes are in job order.
    pub fn run(&self, jobs: &[Job]) -> Vec<Outcome> {
        run_jobs(&self.exe, jobs, self.parallel)
    }
}

fn run_jobs(exe: &Path, jobs: &[Job], parallel: usize) -> Vec<Outcome> {
    let mut outcomes: Vec<Option<Outcome>> = (0..jobs.len()).map(|_| None).collect();
    let (done_tx, done_rx) = mpsc::channel::<(usize, Outcome)>();
    let mut running = 0usize;
    let mut next = 0;
    while next < jobs.len() || running > 0 {
        while running < parallel.max(1) && next < jobs.len() {
            match spawn(exe, next, &jobs[next], done_tx.clone()) {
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

/// The running binary's file.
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
}
