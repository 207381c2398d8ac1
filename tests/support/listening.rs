//! Starting the service binary on port 0 and learning its port from its log,
//! as the scripts do (`scripts/start_service.sh`): the kernel picks the port
//! as the service binds it, so no two services race for one, and the service
//! reports it in its `listening addr=127.0.0.1:PORT` line (info, target
//! `swinging_spring`). Shared by the test binaries with `#[path]`.

// Shared by several test binaries, each using a different subset.
#![allow(dead_code)]

use std::io::Read;
use std::net::SocketAddr;
use std::os::fd::AsRawFd;
use std::process::{Child, ChildStderr, Command};
use std::time::{Duration, Instant};

/// How long a start may take before the test fails.
pub const START_LIMIT: Duration = Duration::from_secs(20);

/// A service that has reported its address.
pub struct Started {
    /// The process; its stderr is back in `child.stderr`, read up to the end
    /// of the `listening` line and no further.
    pub child: Child,
    /// The address it reported: `127.0.0.1:PORT`.
    pub addr: SocketAddr,
    /// Its log up to and including the `listening` line.
    pub startup_lines: Vec<String>,
}

/// `filter` (a `--log` value) such that it still shows the `listening` line:
/// with `swinging_spring=info` added, unless a bare `info`, `debug` or `trace`
/// already shows it or the filter names that target itself. The service's
/// own lines at info are a few at start-up and shutdown; the per-request
/// lines (target `tower_http`) stay at the level asked.
pub fn keeping_listening_line(filter: &str) -> String {
    let directives = filter.split(',').map(str::trim);
    let shown = directives.clone().any(|d| {
        ["info", "debug", "trace"]
            .iter()
            .any(|level| d.eq_ignore_ascii_case(level))
    });
    let named = directives.clone().any(|d| d.starts_with("swinging_spring"));
    if shown || named {
        filter.to_owned()
    } else {
        format!("{filter},swinging_spring=info")
    }
}

/// `args` with the value of `--log` (as `--log LEVEL` or `--log=LEVEL`)
/// passed through [`keeping_listening_line`].
pub fn args_keeping_listening_line(args: &[&str]) -> Vec<String> {
    let mut out = Vec::with_capacity(args.len());
    let mut value_of_log = false;
    for arg in args {
        if value_of_log {
            out.push(keeping_listening_line(arg));
            value_of_log = false;
        } else if let Some(filter) = arg.strip_prefix("--log=") {
            out.push(format!("--log={}", keeping_listening_line(filter)));
        } else {
            value_of_log = *arg == "--log";
            out.push((*arg).to_owned());
        }
    }
    out
}

/// The address in a `listening` line of target `swinging_spring`, in the
/// text format (`… INFO swinging_spring: listening addr=127.0.0.1:PORT …`)
/// or the JSON one (`"message":"listening","addr":"127.0.0.1:PORT"`).
pub fn listening_addr(line: &str) -> Option<SocketAddr> {
    if let Some((_, rest)) = line.split_once(" swinging_spring: listening addr=") {
        return rest.split_whitespace().next()?.parse().ok();
    }
    let event: serde_json::Value = serde_json::from_str(line).ok()?;
    if event["message"] != "listening" || event["target"] != "swinging_spring" {
        return None;
    }
    event["addr"].as_str()?.parse().ok()
}

/// Spawn `command` (whose arguments bind `127.0.0.1:0`, its stderr piped)
/// and read its stderr until the `listening` line: a byte at a time, so
/// that nothing after the line leaves the pipe (a test may read on, or rely
/// on a pipe nobody reads). Panics with the log read so far, and kills the
/// process first, when it exits before that line or [`START_LIMIT`] passes.
pub fn spawn_until_listening(command: &mut Command) -> Started {
    let mut child = command.spawn().expect("start the service");
    let mut stderr = child.stderr.take().expect("the service's stderr piped");
    let started = Instant::now();
    let mut lines = Vec::new();
    let mut line = Vec::new();
    let mut open = true;
    loop {
        if started.elapsed() > START_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "the service logged no `listening` line within {START_LIMIT:?} (a --log filter \
                 that hides target swinging_spring at info?); killed; its stderr so far:\n{}",
                lines.join("\n")
            );
        }
        if open && readable(&stderr, Duration::from_millis(50)) {
            let mut byte = [0u8];
            match stderr.read(&mut byte) {
                Ok(0) => open = false,
                Ok(_) if byte[0] == b'\n' => {
                    let text = String::from_utf8_lossy(&line).into_owned();
                    line.clear();
                    let addr = listening_addr(&text);
                    lines.push(text);
                    if let Some(addr) = addr {
                        child.stderr = Some(stderr);
                        return Started {
                            child,
                            addr,
                            startup_lines: lines,
                        };
                    }
                }
                Ok(_) => line.push(byte[0]),
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => panic!("reading the service's stderr: {e}"),
            }
            continue;
        }
        if !open {
            std::thread::sleep(Duration::from_millis(20));
        }
        if let Some(status) = child.try_wait().expect("wait") {
            // Its last words are in the pipe, whose writer has exited.
            let mut rest = Vec::new();
            let _ = stderr.read_to_end(&mut rest);
            line.extend_from_slice(&rest);
            lines.extend(String::from_utf8_lossy(&line).lines().map(str::to_owned));
            panic!(
                "the service exited before it listened: {status}; its stderr:\n{}",
                lines.join("\n")
            );
        }
    }
}

/// Whether `stderr` has a byte to read (or its end) within `limit`.
fn readable(stderr: &ChildStderr, limit: Duration) -> bool {
    let mut poll = libc::pollfd {
        fd: stderr.as_raw_fd(),
        events: libc::POLLIN,
        revents: 0,
    };
    let millis = libc::c_int::try_from(limit.as_millis()).unwrap_or(libc::c_int::MAX);
    // SAFETY: `poll` is one valid `pollfd`, alive for the call, on a
    // descriptor `stderr` keeps open; the kernel writes only `revents`.
    let ready = unsafe { libc::poll(&mut poll, 1, millis) };
    ready > 0
}
