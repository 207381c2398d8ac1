//! Start, answer, stop: the binary serves `/healthz` and exits 0 on SIGTERM;
//! its `healthcheck` subcommand tells a service that answers from none.

use crate::support::Service;
use std::time::Duration;

#[tokio::test]
async fn serves_and_exits_zero_on_sigterm() {
    let mut service = Service::start(&[]);
    let reply = reqwest::get(format!("{}/healthz", service.base))
        .await
        .expect("healthz");
    assert_eq!(reply.status(), 200);
    assert!(service.rss_kib() > 0, "no VmRSS for the process");
    service.terminate();
    let status = service.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "exit status {status:?}");
}

/// `swinging-spring healthcheck` (the container's health check): 0 while the
/// service at `SPRING_BIND` answers, 1 when nothing listens there.
#[test]
fn the_healthcheck_subcommand_reports_up_and_down() {
    let mut service = Service::start(&[]);
    let check = |bind: &str| {
        std::process::Command::new(crate::support::binary())
            .env("SPRING_BIND", bind)
            .arg("healthcheck")
            .stderr(std::process::Stdio::null())
            .status()
            .expect("healthcheck")
    };
    let bind = service.addr.to_string();
    let up = check(&bind);
    assert!(up.success(), "{up:?}");
    let _ = service.child.kill();
    let _ = service.child.wait();
    assert_eq!(check(&bind).code(), Some(1));
}
