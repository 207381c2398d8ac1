//! Starting the service binary and watching it from outside.
#![allow(dead_code)] // each test binary module uses a part of it

use crate::listening::{
    args_keeping_listening_line, keeping_listening_line, spawn_until_listening,
};
use std::process::{Child, ChildStderr, ChildStdout, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// The binary under test: `$SPRING_BIN`, or the one built for these tests.
pub fn binary() -> String {
    std::env::var("SPRING_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_swinging-spring").to_owned())
}

/// A running service. Killed when dropped.
pub struct Service {
    pub child: Child,
    /// `http://127.0.0.1:PORT`.
    pub base: String,
    /// `127.0.0.1:PORT`, as the service reported it.
    pub addr: std::net::SocketAddr,
    /// Its log up to and including the `listening` line (the first line
    /// says what the binary is).
    pub startup_lines: Vec<String>,
    /// Kept open and never read after start-up (a stalled log collector),
    /// unless a test takes them; stderr is read up to the end of the
    /// `listening` line, not beyond.
    pub stdout: Option<ChildStdout>,
    pub stderr: Option<ChildStderr>,
    /// One service at a time: the tests measure latency, memory and
    /// timeouts, which a neighbour's flood on the same two cores would skew.
    _turn: std::sync::MutexGuard<'static, ()>,
}

static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

impl Service {
    /// Start the binary on port 0 of 127.0.0.1 with `args` (after
    /// `--bind`), its stdout and stderr on pipes that nothing reads after its
    /// `listening` line (a stalled log collector) unless a test takes them;
    /// returns once it has logged that line, with the port it reports (no
    /// port chosen beforehand that another process could take). Panics with
    /// its stderr when it exits first or does not listen within 20 s.
    pub fn start(args: &[&str]) -> Service {
        Service::start_with_env(args, &[])
    }

    /// [`Service::start`] with extra environment variables (the `SPRING_*`
    /// twins of the flags).
    pub fn start_with_env(args: &[&str], env: &[(&str, &str)]) -> Service {
        Service::start_with(args, env, |_| {})
    }

    /// [`Service::start_with_env`], with the command adjusted by `configure`
    /// before it is spawned (such as limits set in the child).
    pub fn start_with(
        args: &[&str],
        env: &[(&str, &str)],
        configure: impl FnOnce(&mut Command),
    ) -> Service {
        // A test that failed while holding the turn leaves it poisoned; the
        // next one may still run.
        let turn = ONE_AT_A_TIME
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        // The port is learnt from the `listening` line (info, target
        // `swinging_spring`): a test's `--log warn` (or `SPRING_LOG=warn`,
        // also from the environment of the tests) would hide it, so the
        // filter keeps that target at info; per-request lines stay out.
        let args = args_keeping_listening_line(args);
        let env: Vec<(&str, String)> = env
            .iter()
            .map(|&(key, value)| match key {
                "SPRING_LOG" => (key, keeping_listening_line(value)),
                _ => (key, value.to_owned()),
            })
            .collect();
        let mut command = Command::new(binary());
        command
            .args(["--bind", "127.0.0.1:0"])
            .args(&args)
            .env_remove("RUST_LOG");
        if let Ok(filter) = std::env::var("SPRING_LOG") {
            command.env("SPRING_LOG", keeping_listening_line(&filter));
        }
        command
            .envs(env.iter().map(|(key, value)| (*key, value.as_str())))
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        configure(&mut command);
        let started = spawn_until_listening(&mut command);
        let mut child = started.child;
        let stdout = child.stdout.take();
        let stderr = child.stderr.take();
        Service {
            child,
            base: format!("http://{}", started.addr),
            addr: started.addr,
            startup_lines: started.startup_lines,
            stdout,
            stderr,
            _turn: turn,
        }
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Send SIGTERM.
    pub fn terminate(&self) {
        let status = Command::new("kill")
            .args(["-TERM", &self.pid().to_string()])
            .status()
            .expect("kill");
        assert!(status.success(), "kill -TERM failed");
    }

    /// Wait for the process to exit, at most `limit`.
    pub fn wait_exit(&mut self, limit: Duration) -> ExitStatus {
        let started = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().expect("wait") {
                return status;
            }
            assert!(
                started.elapsed() < limit,
                "the process did not exit within {limit:?}"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Resident set size in KiB (`VmRSS` of `/proc/PID/status`).
    pub fn rss_kib(&self) -> u64 {
        proc_status_kib(self.pid(), "VmRSS:")
    }

    /// Peak resident set size in KiB (`VmHWM`).
    pub fn peak_rss_kib(&self) -> u64 {
        proc_status_kib(self.pid(), "VmHWM:")
    }
}

impl Drop for Service {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn proc_status_kib(pid: u32, key: &str) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(key))
                .and_then(|l| l.split_whitespace().nth(1).map(str::to_owned))
        })
        .and_then(|v| v.parse().ok())
        .unwrap_or(0)
}
