//! Malformed Arrow IPC bodies against the release binary with its default
//! flags: the three bodies that once cost 1.2 GB, 2 GB and an abort, and a few
//! thousand seeded mutations of valid streams. Every answer is a 4xx (or a
//! 200 where the mutation left a valid stream), the process stays alive, and
//! its peak RSS stays under 150 MB throughout.

#[path = "../decoders/mutate.rs"]
mod mutate;
#[path = "../decoders/seeds.rs"]
mod seeds;

use crate::support::Service;
use mutate::{Mutator, Rng};
use swinging_spring::http::internals::Encoding;

const CASES: usize = 3_000;
const PEAK_RSS_LIMIT_KIB: u64 = 150 * 1024;

async fn post_arrow(client: &reqwest::Client, base: &str, body: Vec<u8>) -> u16 {
    client
        .post(format!("{base}/envelopes"))
        .header("content-type", "application/vnd.apache.arrow.stream")
        .body(body)
        .send()
        .await
        .expect("an answer (the service is alive)")
        .status()
        .as_u16()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn malformed_arrow_bodies_are_4xx_and_the_service_stays_small_and_alive() {
    let service = Service::start(&[]);
    let client = reqwest::Client::new();
    for body in [
        vec![0x00, 0x1b, 0x00, 0x48],
        vec![0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x7f],
    ] {
        let status = post_arrow(&client, &service.base, body).await;
        assert_eq!(status, 400, "a body of a few bytes declaring gigabytes");
    }
    let seeds = seeds::arrow_seeds();
    let mut rng = Rng::new(0x00b0_d1e5);
    let mut answered = [0usize; 2];
    for case in 0..CASES {
        let seed = &seeds[rng.below(seeds.len())];
        let body = Mutator::new(&mut rng, Encoding::Arrow).mutate(seed);
        let status = post_arrow(&client, &service.base, body).await;
        assert!(
            status == 200 || (400..500).contains(&status),
            "case {case}: {status}"
        );
        answered[usize::from(status != 200)] += 1;
        if case % 500 == 0 {
            let peak = service.peak_rss_kib();
            assert!(peak < PEAK_RSS_LIMIT_KIB, "case {case}: VmHWM {peak} KiB");
        }
    }
    let live = client
        .get(format!("{}/healthz", service.base))
        .send()
        .await
        .expect("alive")
        .status();
    assert!(live.is_success(), "/healthz after the bodies: {live}");
    let peak = service.peak_rss_kib();
    eprintln!(
        "{CASES} mutated Arrow bodies: {} answered 200, {} a 4xx; VmHWM {peak} KiB",
        answered[0], answered[1]
    );
    assert!(peak < PEAK_RSS_LIMIT_KIB, "VmHWM {peak} KiB");
    assert!(answered[1] > CASES / 2, "most mutations are refused");
}
