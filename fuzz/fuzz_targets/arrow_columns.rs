//! Arbitrary bytes as the Arrow IPC stream body of `POST /envelopes`: the
//! decoder answers columns or a 4xx error, never panics (the hook below
//! aborts even on a panic the decoder would catch), and never allocates
//! what the stream declares but does not hold (libFuzzer's `-rss_limit_mb`
//! and `-malloc_limit_mb` turn such an allocation into a crash).
//!
//!     cargo +nightly fuzz run arrow_columns fuzz/seeds/arrow_columns -- -max_total_time=600 -malloc_limit_mb=64
#![no_main]

use libfuzzer_sys::fuzz_target;
use swinging_spring::http::internals::decode_states;
use swinging_spring::http::internals::Encoding;

fuzz_target!(|data: &[u8]| {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            eprintln!("panic: {info}");
            std::process::abort();
        }))
    });
    if let Err(e) = decode_states(Encoding::Arrow, data) {
        let status = e.status.as_u16();
        assert!((400..500).contains(&status), "{status}: {}", e.message);
    }
});
