//! Start, answer, stop: the binary serves `/healthz` and exits 0 on SIGTERM.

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
