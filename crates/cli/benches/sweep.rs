//! Sweep throughput: runs per second of the headline study's 27 runs,
//! kinematic and 6-DOF, with 1 and 2 jobs (processes), and the speed-up.

#![allow(missing_docs, clippy::unwrap_used)]

use std::path::Path;
use std::process::Command;
use std::time::Instant;

fn main() {
    if std::env::args().any(|a| a == "--test") {
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap();
    let exe = env!("CARGO_BIN_EXE_gtt");
    for (name, file) in [
        ("kinematic", "speed_ratio.toml"),
        ("6-DOF", "speed_ratio_6dof.toml"),
    ] {
        let mut rate = Vec::new();
        for jobs in [1, 2] {
            let out =
                std::env::temp_dir().join(format!("gtt-bench-sweep-{}-{jobs}", std::process::id()));
            let _ = std::fs::remove_dir_all(&out);
            let t = Instant::now();
            let status = Command::new(exe)
                .current_dir(&root)
                .args([
                    "sweep",
                    &format!("scripts/sweeps/{file}"),
                    "--out",
                    out.to_str().unwrap(),
                    "--jobs",
                    &jobs.to_string(),
                ])
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .status()
                .unwrap();
            assert!(status.success());
            let r = 27.0 / t.elapsed().as_secs_f64();
            println!(
                "{name:>9} sweep, {jobs} job(s): 27 runs in {:.2} s: {r:.1} runs/s",
                t.elapsed().as_secs_f64()
            );
            rate.push(r);
            let _ = std::fs::remove_dir_all(&out);
        }
        println!("{name:>9} speed-up 1 -> 2 jobs: {:.2}x", rate[1] / rate[0]);
    }
}
