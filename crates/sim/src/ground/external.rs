//! The external law's process: started at the law's first evaluation,
//! spoken to in lockstep, one JSON line each way per evaluation, after a
//! versioned handshake (docs/schemas/external-law.schema.json is the
//! protocol; crates/sim/src/ground/laws/external.rs the script's table).
//!
//! Every way the process can let the flight down — no accepting
//! handshake, a reply later than `timeout_s`, a line that is not the
//! schema's, a command out of range, the process gone — stops the flight
//! with a message naming the law and the script's `guidance.command`, and
//! the last lines the process wrote to its stderr.
//!
//! The process is reaped when the law is dropped (the end of the flight,
//! a failure, or a stop signal, after which the runner returns), and is
//! never left behind: it runs in a process group of its own, so a
//! terminal's Ctrl-C reaches gtt alone (which stops at its next event and
//! reaps it), and on Linux it is killed if gtt dies without reaping it.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use gtt_guidance::{Guards, TrackingInput, TurnCommand};
use serde::{Deserialize, Serialize};

use super::laws::external::{ExternalSpec, Param};
use crate::runner::law::{FlownLaw, LawCommand};
use crate::scenario::{Guidance, Placement};

/// The protocol's name in the handshake.
pub const PROTOCOL: &str = "gtt-law";
/// The protocol's version gtt speaks.
pub const VERSION: u32 = 1;
/// How many of the process's last stderr lines an error shows.
const STDERR_LINES: usize = 20;
/// The longest stderr line kept, in bytes (the rest is cut).
const STDERR_LINE_BYTES: usize = 400;
/// The longest reply line read, in bytes: a reply is a few hundred.
const MAX_REPLY_BYTES: usize = 64 * 1024;
/// How long the process has to exit after `bye` before it is killed.
const EXIT_GRACE: Duration = Duration::from_secs(2);

/// The handshake gtt sends.
#[derive(Serialize)]
struct Hello<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    protocol: &'static str,
    version: u32,
    guidance: Shared,
    params: &'a std::collections::BTreeMap<String, Param>,
}

/// The fields every law shares, as the handshake gives them.
#[derive(Serialize)]
struct Shared {
    radius_m: f64,
    direction: &'static str,
    bank_limit_rad: f64,
    placement: &'static str,
    gravity_mps2: f64,
}

/// The law's answer to the handshake.
#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
enum Greeting {
    Accept {
        protocol: String,
        version: u32,
        name: String,
        #[serde(default)]
        law_version: Option<String>,
    },
    Refuse {
        reason: String,
    },
}

/// One evaluation gtt asks for.
#[derive(Serialize)]
struct Evaluate {
    #[serde(rename = "type")]
    kind: &'static str,
    seq: u64,
    t_s: f64,
    at: &'static str,
    input: Input,
}

#[derive(Serialize)]
struct Input {
    uav_n_m: f64,
    uav_e_m: f64,
    course_rad: f64,
    airspeed_mps: f64,
    wind_n_mps: f64,
    wind_e_mps: f64,
    target: Target,
}

#[derive(Serialize)]
struct Target {
    n_m: f64,
    e_m: f64,
    vn_mps: f64,
    ve_mps: f64,
    speed_rate_mps2: f64,
    course_rate_rps: f64,
}

/// The law's answer to an evaluation.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Reply {
    #[serde(rename = "type")]
    kind: String,
    seq: u64,
    bank_rad: f64,
    psidot_rps: f64,
    #[serde(default)]
    saturated: bool,
    #[serde(default)]
    guards: Vec<String>,
    #[serde(default)]
    airspeed_mps: Option<f64>,
}

/// What one read of the process's stdout gives.
enum Line {
    Text(String),
    TooLong,
    Closed,
    Failed(std::io::Error),
    Late,
}

/// The process's stdout, read a line at a time with a deadline on the
/// runner's own thread: a lockstep exchange then costs the two processes'
/// own wake-ups and no third thread's (BENCHMARKS.md, "An external-process
/// law's cost").
struct Replies {
    out: ChildStdout,
    /// Bytes read past the last whole line.
    buf: Vec<u8>,
}

impl Replies {
    /// The next line without its end (`\n` or `\r\n`), waiting at most
    /// `timeout` for it.
    fn next(&mut self, timeout: Duration) -> Line {
        let deadline = Instant::now() + timeout;
        let mut chunk = [0u8; 8192];
        loop {
            if let Some(end) = self.buf.iter().position(|c| *c == b'\n') {
                if end > MAX_REPLY_BYTES {
                    return Line::TooLong;
                }
                let mut line: Vec<u8> = self.buf.drain(..=end).collect();
                while line.last().is_some_and(|c| *c == b'\n' || *c == b'\r') {
                    line.pop();
                }
                return Line::Text(String::from_utf8_lossy(&line).into_owned());
            }
            if self.buf.len() > MAX_REPLY_BYTES {
                return Line::TooLong;
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Line::Late;
            }
            let wait = rustix::event::Timespec::try_from(left).ok();
            let mut fds = [rustix::event::PollFd::new(
                &self.out,
                rustix::event::PollFlags::IN,
            )];
            match rustix::event::poll(&mut fds, wait.as_ref()) {
                Ok(_) | Err(rustix::io::Errno::INTR) => {}
                Err(e) => return Line::Failed(e.into()),
            }
            if fds[0].revents().is_empty() {
                continue;
            }
            // Readable or closed: this read does not block.
            match self.out.read(&mut chunk) {
                // A last line without its newline is still the process's
                // reply (to be judged as any other); nothing at all is a
                // closed pipe.
                Ok(0) if self.buf.is_empty() => return Line::Closed,
                Ok(0) => {
                    let mut line = std::mem::take(&mut self.buf);
                    while line.last() == Some(&b'\r') {
                        line.pop();
                    }
                    return Line::Text(String::from_utf8_lossy(&line).into_owned());
                }
                Ok(n) => self.buf.extend_from_slice(&chunk[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Line::Failed(e),
            }
        }
    }
}

/// The running process.
struct Running {
    child: Child,
    stdin: Option<ChildStdin>,
    replies: Option<Replies>,
    stderr: Arc<Mutex<VecDeque<String>>>,
    stderr_reader: Option<std::thread::JoinHandle<()>>,
}

/// `law = "external"` in flight.
pub struct ExternalLaw {
    name: String,
    program: Result<PathBuf, String>,
    spec: ExternalSpec,
    hello: String,
    at: &'static str,
    /// The script's bank limit, rad: a command beyond it is refused here,
    /// with the process's stderr.
    bank_limit_rad: f64,
    running: Option<Running>,
    /// What the program called itself in its handshake.
    accepted: Option<String>,
    seq: u64,
    /// Set after a failure: the process is gone and stays gone.
    broken: bool,
}

impl ExternalLaw {
    /// The law `spec` describes with the script's shared `[guidance]`
    /// fields; the process starts at the first evaluation.
    pub fn new(spec: &ExternalSpec, shared: &Guidance) -> Self {
        let placement = match shared.placement {
            Placement::Ground => "ground",
            Placement::Onboard => "onboard",
        };
        let hello = Hello {
            kind: "hello",
            protocol: PROTOCOL,
            version: VERSION,
            guidance: Shared {
                radius_m: shared.radius_m,
                direction: shared.direction.as_str(),
                bank_limit_rad: shared.bank_limit_deg.to_radians(),
                placement,
                gravity_mps2: gtt_guidance::law::STANDARD_GRAVITY_MPS2,
            },
            params: &spec.params,
        };
        Self {
            name: format!("external {:?}", spec.command),
            program: spec.program(),
            spec: spec.clone(),
            hello: serde_json::to_string(&hello).unwrap_or_default(),
            at: placement,
            bank_limit_rad: shared.bank_limit_deg.to_radians(),
            running: None,
            accepted: None,
            seq: 0,
            broken: false,
        }
    }

    /// Starts the process and shakes hands.
    fn start(&mut self) -> Result<(), String> {
        let program = self.program.clone()?;
        let mut cmd = Command::new(&program);
        cmd.args(self.spec.command.iter().skip(1))
            .current_dir(self.spec.workdir())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        confine(&mut cmd);
        let mut child = cmd
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", program.display()))?;
        let (stdin, stdout, stderr) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take());
        let tail = Arc::new(Mutex::new(VecDeque::new()));
        let stderr_reader = stderr.map(|e| {
            let tail = Arc::clone(&tail);
            std::thread::spawn(move || keep_tail(e, &tail))
        });
        self.running = Some(Running {
            child,
            stdin,
            replies: stdout.map(|out| Replies {
                out,
                buf: Vec::new(),
            }),
            stderr: tail,
            stderr_reader,
        });
        let hello = self.hello.clone();
        let line = self.exchange(&hello, "the handshake")?;
        match serde_json::from_str::<Greeting>(&line) {
            Ok(Greeting::Accept {
                protocol,
                version,
                name,
                law_version,
            }) if protocol == PROTOCOL && version == VERSION => {
                let v = law_version.map(|v| format!(" {v}")).unwrap_or_default();
                self.accepted = Some(format!("{name}{v}"));
                Ok(())
            }
            Ok(Greeting::Accept {
                protocol, version, ..
            }) => Err(format!(
                "the handshake: the process speaks {protocol:?} version {version}; gtt speaks \
                 {PROTOCOL:?} version {VERSION} (docs/schemas/external-law.schema.json)"
            )),
            Ok(Greeting::Refuse { reason }) => {
                Err(format!("the process refused the handshake: {reason}"))
            }
            Err(e) => Err(malformed("the handshake's answer", &line, &e)),
        }
    }

    /// Sends `line`, then waits up to `timeout_s` for the reply line.
    fn exchange(&mut self, line: &str, what: &str) -> Result<String, String> {
        let timeout = Duration::from_secs_f64(self.spec.timeout_s);
        let Some(r) = &mut self.running else {
            return Err("the process is not running".into());
        };
        let sent = r.stdin.as_mut().map(|s| {
            s.write_all(line.as_bytes())
                .and_then(|()| s.write_all(b"\n"))
                .and_then(|()| s.flush())
        });
        if let Some(Err(e)) = sent {
            return Err(format!(
                "{what}: cannot write to the process ({e}); {}",
                r.gone()
            ));
        }
        let reply = match &mut r.replies {
            Some(replies) => replies.next(timeout),
            None => Line::Closed,
        };
        match reply {
            Line::Text(t) => Ok(t),
            Line::TooLong => Err(format!(
                "{what}: the reply is longer than {MAX_REPLY_BYTES} bytes without a newline"
            )),
            Line::Failed(e) => Err(format!("{what}: reading the reply: {e}")),
            Line::Closed => Err(format!("{what}: no reply: {}", r.gone())),
            Line::Late => Err(format!(
                "{what}: no reply within timeout_s = {} s",
                self.spec.timeout_s
            )),
        }
    }

    /// The evaluation at `t_s`, or why there is none (the process is
    /// still running).
    fn evaluate(&mut self, t_s: f64, input: &TrackingInput) -> Result<LawCommand, String> {
        if self.running.is_none() {
            self.start()?;
        }
        self.seq += 1;
        let what = format!("evaluation {}", self.seq);
        let line = serde_json::to_string(&evaluate(self.seq, t_s, self.at, input))
            .map_err(|e| format!("{what}: cannot write the request: {e}"))?;
        let reply = self.exchange(&line, &what)?;
        let r: Reply = serde_json::from_str(&reply).map_err(|e| malformed(&what, &reply, &e))?;
        if r.kind != "command" || r.seq != self.seq {
            return Err(format!(
                "{what}: expected {{\"type\": \"command\", \"seq\": {}, …}}, got type {:?} seq {}: {}",
                self.seq,
                r.kind,
                r.seq,
                shown(&reply)
            ));
        }
        let mut guards = Guards::NONE;
        for g in &r.guards {
            let Some(guard) = gtt_guidance::law::Guard::from_name(g) else {
                return Err(format!(
                    "{what}: unknown guard {g:?}: the guards are over-target, target-outruns, \
                     gamma-singular, ground-speed"
                ));
            };
            guards.insert(guard);
        }
        let cmd = LawCommand {
            turn: TurnCommand {
                psidot_cmd_rps: r.psidot_rps,
                bank_cmd_rad: r.bank_rad,
                bank_saturated: r.saturated,
                guards,
            },
            airspeed_mps: r.airspeed_mps,
        };
        crate::runner::law::check_command(&cmd, self.bank_limit_rad)
            .map_err(|m| format!("{what}: {m}"))?;
        Ok(cmd)
    }

    /// `message` with where the law is in the script and what the process
    /// last wrote to its stderr; the process is reaped.
    fn failure(&mut self, message: String) -> String {
        self.broken = true;
        let stderr = self.running.take().map(Running::kill).unwrap_or_default();
        let called = self
            .accepted
            .as_ref()
            .map(|n| format!(", which calls itself {n:?}"))
            .unwrap_or_default();
        let mut out = format!(
            "guidance.command = {:?} (run in {}{called}): {message}",
            self.spec.command,
            self.spec.workdir().display()
        );
        if stderr.is_empty() {
            out.push_str("\n  (nothing on its stderr)");
        } else {
            out.push_str(&format!("\n  its stderr, last {} lines:", stderr.len()));
            for l in stderr {
                out.push_str("\n  | ");
                out.push_str(&l);
            }
        }
        out
    }
}

impl FlownLaw for ExternalLaw {
    fn name(&self) -> &str {
        &self.name
    }

    fn command(&mut self, t_s: f64, input: &TrackingInput) -> Result<LawCommand, String> {
        if self.broken {
            return Err("the process failed before".into());
        }
        self.evaluate(t_s, input).map_err(|m| self.failure(m))
    }
}

impl Drop for ExternalLaw {
    /// The end of the flight: `bye`, stdin closed, the process given
    /// two seconds to exit, then killed; reaped either way.
    fn drop(&mut self) {
        if let Some(mut r) = self.running.take() {
            if let Some(mut stdin) = r.stdin.take() {
                let _ = stdin.write_all(b"{\"type\":\"bye\"}\n");
            }
            let deadline = Instant::now() + EXIT_GRACE;
            while Instant::now() < deadline {
                match r.child.try_wait() {
                    Ok(None) => std::thread::sleep(Duration::from_millis(5)),
                    _ => break,
                }
            }
            r.kill();
        }
    }
}

impl Running {
    /// Why the process cannot answer: its exit status once it has exited
    /// (waited for briefly), else that it closed its stdout.
    fn gone(&mut self) -> String {
        let deadline = Instant::now() + Duration::from_millis(500);
        loop {
            match self.child.try_wait() {
                Ok(Some(status)) => return format!("the process exited ({status})"),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(5));
                }
                _ => return "the process closed its stdout".into(),
            }
        }
    }

    /// Kills and reaps the process; its last stderr lines.
    fn kill(mut self) -> Vec<String> {
        drop(self.stdin.take());
        let _ = self.child.kill();
        let _ = self.child.wait();
        // The stderr reader ends when the pipe closes, which a grandchild
        // holding it may delay: it is waited for briefly, not joined.
        if let Some(h) = self.stderr_reader.take() {
            let deadline = Instant::now() + Duration::from_millis(500);
            while !h.is_finished() && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(5));
            }
        }
        let tail = self.stderr.lock().map(|t| t.iter().cloned().collect());
        tail.unwrap_or_default()
    }
}

/// The request for one evaluation.
fn evaluate(seq: u64, t_s: f64, at: &'static str, i: &TrackingInput) -> Evaluate {
    Evaluate {
        kind: "evaluate",
        seq,
        t_s,
        at,
        input: Input {
            uav_n_m: i.uav_n_m,
            uav_e_m: i.uav_e_m,
            course_rad: i.course_rad,
            airspeed_mps: i.airspeed_mps,
            wind_n_mps: i.wind_n_mps,
            wind_e_mps: i.wind_e_mps,
            target: Target {
                n_m: i.target.n_m,
                e_m: i.target.e_m,
                vn_mps: i.target.vn_mps,
                ve_mps: i.target.ve_mps,
                speed_rate_mps2: i.target.speed_rate_mps2,
                course_rate_rps: i.target.course_rate_rps,
            },
        },
    }
}

/// A reply line that is not the schema's, with the reader's reason.
fn malformed(what: &str, line: &str, e: &serde_json::Error) -> String {
    let hint = if ["NaN", "Infinity"].iter().any(|w| line.contains(w)) {
        " (NaN and Infinity are not JSON numbers: a law answers finite numbers)"
    } else {
        ""
    };
    format!(
        "{what}: the reply is not the protocol's (docs/schemas/external-law.schema.json): \
         {e}{hint}: {}",
        shown(line)
    )
}

/// A line as an error shows it: quoted, cut at 200 characters.
fn shown(line: &str) -> String {
    let cut: String = line.chars().take(200).collect();
    if cut.len() < line.len() {
        format!("{cut:?}…")
    } else {
        format!("{cut:?}")
    }
}

/// Keeps the last [`STDERR_LINES`] lines of the process's stderr.
fn keep_tail(err: impl Read, tail: &Mutex<VecDeque<String>>) {
    let mut reader = BufReader::new(err);
    let mut buf = Vec::new();
    loop {
        buf.clear();
        match reader.read_until(b'\n', &mut buf) {
            Ok(0) | Err(_) => return,
            Ok(_) => {
                let text = String::from_utf8_lossy(&buf);
                let mut line: String = text.trim_end().to_owned();
                if line.len() > STDERR_LINE_BYTES {
                    let mut end = STDERR_LINE_BYTES;
                    while !line.is_char_boundary(end) {
                        end -= 1;
                    }
                    line.truncate(end);
                    line.push('…');
                }
                if let Ok(mut t) = tail.lock() {
                    t.push_back(line);
                    while t.len() > STDERR_LINES {
                        t.pop_front();
                    }
                }
            }
        }
    }
}

/// The process in a group of its own (a terminal's signals reach gtt,
/// which stops and reaps it) and, on Linux, killed if gtt dies first.
#[allow(unsafe_code)]
fn confine(cmd: &mut Command) {
    use std::os::unix::process::CommandExt;
    cmd.process_group(0);
    #[cfg(target_os = "linux")]
    {
        let parent = rustix::process::getpid();
        // SAFETY: the closure runs in the child between fork and exec and
        // makes only two system calls (prctl and getppid), which are
        // async-signal-safe; it allocates nothing and takes no lock.
        unsafe {
            cmd.pre_exec(move || {
                rustix::process::set_parent_process_death_signal(Some(
                    rustix::process::Signal::KILL,
                ))?;
                // gtt died before the prctl: nobody would kill this child.
                if rustix::process::getppid() != Some(parent) {
                    return Err(std::io::Error::other("gtt exited while starting the law"));
                }
                Ok(())
            });
        }
    }
}
