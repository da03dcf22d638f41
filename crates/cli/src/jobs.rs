//! Flights as parallel `gtt fly` processes (JSBSim's Python binding holds
//! the GIL in `run()`, so parallel flights are processes, not threads).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// A flight to run: its output folder and `gtt fly` arguments.
pub struct Job {
    pub out: PathBuf,
    pub args: Vec<String>,
}

impl Job {
    /// `gtt fly script --out out --force`, with the plant and duration
    /// overridden where given.
    pub fn fly(script: &Path, out: PathBuf, plant: Option<&str>, duration_s: Option<f64>) -> Self {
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
        Self { out, args }
    }
}

pub fn run_jobs(jobs: &[Job], parallel: usize) -> Vec<Result<(), String>> {
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("gtt"));
    let mut results: Vec<Option<Result<(), String>>> = (0..jobs.len()).map(|_| None).collect();
    let mut running: Vec<(usize, Child)> = Vec::new();
    let mut next = 0;
    while next < jobs.len() || !running.is_empty() {
        while running.len() < parallel.max(1) && next < jobs.len() {
            let j = &jobs[next];
            let spawned = Command::new(&exe)
                .args(&j.args)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .map_err(|e| format!("cannot start {}: {e}", exe.display()));
            match spawned {
                Ok(c) => running.push((next, c)),
                Err(e) => results[next] = Some(Err(e)),
            }
            next += 1;
        }
        if let Some((i, child)) = (!running.is_empty()).then(|| running.remove(0)) {
            results[i] = Some(match child.wait_with_output() {
                Ok(o) if o.status.success() => Ok(()),
                Ok(o) => Err(format!(
                    "gtt fly exited with {}: {}",
                    o.status,
                    String::from_utf8_lossy(&o.stderr).trim()
                )),
                Err(e) => Err(e.to_string()),
            });
        }
    }
    results
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err("not run".into())))
        .collect()
}
