//! The headline kinematic sweep as a real Slurm job array: a one-node
//! cluster (Debian's `slurm-wlm` and `munge`, which `.ci/run` installs)
//! started on localhost in a temporary folder with its own `slurm.conf`,
//! four array tasks each running `gtt sweep --shard slurm`, the shards
//! merged and compared with the same sweep run unsharded.
//!
//! Without the tools (a developer machine) the test says so and skips;
//! under CI (`CI` set) a missing tool fails it.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::{TempDir, repo, run, stderr, stdout, sweep_into};

const TOOLS: [&str; 6] = ["munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo"];

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn short_hostname() -> String {
    let o = Command::new("hostname").arg("-s").output().unwrap();
    String::from_utf8_lossy(&o.stdout).trim().to_owned()
}

/// A one-node cluster, shut down when dropped.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    daemons: Vec<Child>,
}

impl Cluster {
    fn start(dir: &Path) -> Self {
        for sub in ["munge", "state", "spool", "log"] {
            std::fs::create_dir_all(dir.join(sub)).unwrap();
        }
        let key = dir.join("munge/munge.key");
        let mut random = vec![0u8; 1024];
        std::io::Read::read_exact(
            &mut std::fs::File::open("/dev/urandom").unwrap(),
            &mut random,
        )
        .unwrap();
        std::fs::write(&key, random).unwrap();
        chmod(&key, 0o400);
        chmod(&dir.join("munge"), 0o700);
        let socket = dir.join("munge/munge.sock");
        let ok = Command::new("munged")
            .arg("--force")
            .arg(format!("--key-file={}", key.display()))
            .arg(format!("--socket={}", socket.display()))
            .arg(format!(
                "--pid-file={}",
                dir.join("munge/munged.pid").display()
            ))
            .arg(format!(
                "--log-file={}",
                dir.join("munge/munged.log").display()
            ))
            .arg(format!("--seed-file={}", dir.join("munge/seed").display()))
            .status()
            .unwrap();
        assert!(ok.success(), "munged did not start");

        let host = short_hostname();
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        // Ports of our own, away from a real cluster's 6817/6818.
        let port = 17_000 + (std::process::id() % 2000) * 2;
        let conf = dir.join("slurm.conf");
        let d = dir.display();
        std::fs::write(
            &conf,
            format!(
                "ClusterName=gtt-test\nSlurmctldHost={host}\nAuthType=auth/munge\n\
                 AuthInfo=socket={}\nCredType=cred/munge\nSlurmUser=root\nSlurmdUser=root\n\
                 SlurmctldPort={port}\nSlurmdPort={}\nStateSaveLocation={d}/state\n\
                 SlurmdSpoolDir={d}/spool\nSlurmctldPidFile={d}/slurmctld.pid\n\
                 SlurmdPidFile={d}/slurmd.pid\nSlurmctldLogFile={d}/log/slurmctld.log\n\
                 SlurmdLogFile={d}/log/slurmd.log\nProctrackType=proctrack/pgid\n\
                 TaskPlugin=task/none\nSelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n\
                 ReturnToService=2\nMpiDefault=none\nJobCompType=jobcomp/none\n\
                 AccountingStorageType=accounting_storage/none\nSchedulerType=sched/builtin\n\
                 NodeName={host} CPUs={cpus} State=UNKNOWN\n\
                 PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
                socket.display(),
                port + 1,
            ),
        )
        .unwrap();
        let mut cluster = Self {
            dir: dir.to_owned(),
            conf,
            daemons: Vec::new(),
        };
        for daemon in ["slurmctld", "slurmd"] {
            let child = cluster
                .cmd(daemon)
                .args(["-D", "-f"])
                .arg(&cluster.conf)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .unwrap();
            cluster.daemons.push(child);
        }
        cluster.wait_idle();
        cluster
    }

    fn cmd(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", &self.conf);
        c
    }

    fn wait_idle(&self) {
        let start = Instant::now();
        loop {
            let o = self.cmd("sinfo").args(["-h", "-o", "%T"]).output().unwrap();
            let state = String::from_utf8_lossy(&o.stdout).trim().to_owned();
            if state == "idle" {
                return;
            }
            assert!(
                start.elapsed() < Duration::from_secs(40),
                "the node never came up ({state:?}); see {}",
                self.dir.join("log").display()
            );
            std::thread::sleep(Duration::from_millis(250));
        }
    }

    /// Waits until job `id` has left the queue.
    fn wait_job(&self, id: &str, limit: Duration) {
        let start = Instant::now();
        loop {
            let o = self.cmd("squeue").args(["-h", "-j", id]).output().unwrap();
            if String::from_utf8_lossy(&o.stdout).trim().is_empty() {
                return;
            }
            assert!(
                start.elapsed() < limit,
                "job {id} still queued after {limit:?}: {}",
                String::from_utf8_lossy(&o.stdout)
            );
            std::thread::sleep(Duration::from_millis(250));
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = self
            .cmd("scontrol")
            .arg("shutdown")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
        for d in &mut self.daemons {
            let deadline = Instant::now() + Duration::from_secs(5);
            while matches!(d.try_wait(), Ok(None)) && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(50));
            }
            let _ = d.kill();
            let _ = d.wait();
        }
        let _ = Command::new("munged")
            .arg(format!(
                "--socket={}",
                self.dir.join("munge/munge.sock").display()
            ))
            .arg("-s")
            .stderr(Stdio::null())
            .status();
    }
}

fn chmod(p: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode)).unwrap();
}

/// merged.csv's lines, header first, the rest sorted.
fn merged(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("merged.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[1..].sort();
    lines
}

#[test]
fn the_headline_sweep_as_a_slurm_job_array_matches_the_unsharded_sweep() {
    let missing: Vec<&str> = TOOLS.into_iter().filter(|t| !have(t)).collect();
    let root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    if !missing.is_empty() || !root {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must provide Slurm and munge as root (scripts/provision-test-tools.sh); missing: {missing:?}, root: {root}"
        );
        eprintln!(
            "skipped: a one-node Slurm cluster needs root and {missing:?} (scripts/provision-test-tools.sh installs them)"
        );
        return;
    }
    let tmp = TempDir::new("slurm");
    let cluster = Cluster::start(&tmp.path().join("cluster"));
    let sweep = repo().join("scripts/sweeps/speed_ratio.toml");
    let sharded = tmp.path().join("sharded");
    let job = tmp.path().join("sweep.sbatch");
    // A job-array sbatch file as a user writes it (four tasks, one shard
    // each), with this build's binary.
    std::fs::write(
        &job,
        format!(
            "#!/bin/bash\n#SBATCH --job-name=gtt-sweep\n#SBATCH --array=0-3\n\
             #SBATCH --cpus-per-task=1\n#SBATCH --output={}/slurm-%A_%a.out\n\
             #SBATCH --chdir={}\n\
             exec {} sweep {} --out {} --shard slurm --jobs 1\n",
            tmp.path().display(),
            repo().display(),
            env!("CARGO_BIN_EXE_gtt"),
            sweep.display(),
            sharded.display()
        ),
    )
    .unwrap();
    let o = cluster
        .cmd("sbatch")
        .arg("--parsable")
        .arg(&job)
        .output()
        .unwrap();
    assert!(o.status.success(), "sbatch: {}", stderr(&o));
    let id = stdout(&o).trim().split(';').next().unwrap().to_owned();
    cluster.wait_job(&id, Duration::from_secs(90));

    // Each task ran its own shard of the four.
    let mut shards = Vec::new();
    for task in 0..4 {
        let out = tmp.path().join(format!("slurm-{id}_{task}.out"));
        let text =
            std::fs::read_to_string(&out).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
        let shard = text
            .split("shard ")
            .nth(1)
            .and_then(|r| r.split(':').next())
            .unwrap_or_else(|| panic!("task {task}: {text}"))
            .to_owned();
        assert!(text.contains("0 failed"), "task {task}: {text}");
        shards.push(shard);
    }
    shards.sort();
    assert_eq!(shards, ["1/4", "2/4", "3/4", "4/4"]);

    let o = run(&["sweep", "merge", sharded.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let unsharded = tmp.path().join("unsharded");
    let o = sweep_into(&sweep, &unsharded, &["--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["sweep", "merge", unsharded.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));

    let (a, b) = (merged(&sharded), merged(&unsharded));
    // 9 ratios × 3 laws, each run once.
    assert_eq!(a.len(), 1 + 27, "{a:?}");
    let ids: std::collections::BTreeSet<&str> = a[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(ids.len(), 27, "a run appears twice");
    assert_eq!(
        a, b,
        "the array's results differ from the unsharded sweep's"
    );
}
