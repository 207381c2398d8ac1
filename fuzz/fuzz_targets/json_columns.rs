//! Arbitrary bytes as the JSON body of `POST /envelopes`: columns or a 4xx
//! error, no panic, no allocation beyond a few times the body.
//!
//!     cargo +nightly fuzz run json_columns fuzz/seeds/json_columns -- -max_total_time=600 -malloc_limit_mb=64
#![no_main]

use libfuzzer_sys::fuzz_target;
use swinging_spring::http::internals::decode_states;
use swinging_spring::http::internals::Encoding;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = decode_states(Encoding::Json, data) {
        let status = e.status.as_u16();
        assert!((400..500).contains(&status), "{status}: {}", e.message);
    }
});
