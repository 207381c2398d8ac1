//! The limit of open files: started with a soft limit below its hard one,
//! the service raises it to the hard one; when even that is below what
//! `--max-connections` needs, it says so in its log and in `/metrics`.

use crate::support::Service;
use std::os::unix::process::CommandExt;
use std::process::Command;

const SOFT: u64 = 200;
const HARD: u64 = 512;
const WARNING: &str = "the open-file limit is below what --max-connections needs";

/// Start the service with its open-file limit lowered to `SOFT` (soft) and
/// `HARD` (hard) before it runs.
fn start_with_lowered_limit(args: &[&str]) -> Service {
    Service::start_with(args, &[], |command: &mut Command| {
        let limit = libc::rlimit {
            rlim_cur: SOFT as libc::rlim_t,
            rlim_max: HARD as libc::rlim_t,
        };
        // SAFETY: `setrlimit` is async-signal-safe and only reads `limit`,
        // a copy owned by the closure; nothing else runs in the child
        // between fork and exec.
        unsafe {
            command.pre_exec(move || {
                if libc::setrlimit(libc::RLIMIT_NOFILE, &limit) == 0 {
                    Ok(())
                } else {
                    Err(std::io::Error::last_os_error())
                }
            });
        }
    })
}

/// The soft and hard open-file limits of process `pid`, from
/// `/proc/PID/limits`.
fn open_files_limits(pid: u32) -> (String, String) {
    let limits = std::fs::read_to_string(format!("/proc/{pid}/limits")).expect("limits");
    let line = limits
        .lines()
        .find(|line| line.starts_with("Max open files"))
        .unwrap_or_else(|| panic!("no open-file limit in {limits}"));
    let fields: Vec<&str> = line.split_whitespace().collect();
    (fields[3].to_owned(), fields[4].to_owned())
}

/// The start-up line (the log up to `listening`) containing `text`, or all
/// of them.
fn startup_line<'a>(service: &'a Service, text: &str) -> Result<&'a str, &'a [String]> {
    service
        .startup_lines
        .iter()
        .find(|line| line.contains(text))
        .map(String::as_str)
        .ok_or(&service.startup_lines)
}

async fn metrics(service: &Service) -> String {
    let reply = reqwest::get(format!("{}/metrics", service.base))
        .await
        .expect("GET /metrics");
    assert_eq!(reply.status(), 200);
    reply.text().await.expect("metrics body")
}

#[tokio::test]
async fn the_soft_limit_is_raised_and_a_limit_too_low_for_the_connections_is_reported() {
    let service = start_with_lowered_limit(&["--max-connections", "1000"]);
    assert_eq!(
        open_files_limits(service.pid()),
        (HARD.to_string(), HARD.to_string()),
        "the soft limit was not raised to the hard one"
    );
    let warning = startup_line(&service, WARNING)
        .unwrap_or_else(|seen| panic!("no warning before listening: {seen:#?}"));
    assert!(warning.contains("WARN"), "{warning}");
    assert!(warning.contains(&format!("limit={HARD}")), "{warning}");
    assert!(warning.contains("max_connections=1000"), "{warning}");
    let metrics = metrics(&service).await;
    assert!(
        metrics.contains(&format!("open_files_limit {HARD}\n")),
        "{metrics}"
    );
    assert!(
        metrics.contains("open_files_limit_too_low 1\n"),
        "{metrics}"
    );
}

#[tokio::test]
async fn a_limit_that_fits_the_connections_is_raised_without_a_warning() {
    let service = start_with_lowered_limit(&["--max-connections", "100"]);
    assert_eq!(
        open_files_limits(service.pid()),
        (HARD.to_string(), HARD.to_string())
    );
    let raised = startup_line(&service, "raised the open-file limit")
        .unwrap_or_else(|seen| panic!("the raise is not logged: {seen:#?}"));
    assert!(raised.contains(&format!("from={SOFT}")), "{raised}");
    assert!(raised.contains(&format!("to={HARD}")), "{raised}");
    if let Ok(warning) = startup_line(&service, WARNING) {
        panic!("warned although the limit fits: {warning}");
    }
    let metrics = metrics(&service).await;
    assert!(
        metrics.contains("open_files_limit_too_low 0\n"),
        "{metrics}"
    );
}
