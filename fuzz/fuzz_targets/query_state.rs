//! Arbitrary bytes as the query string of the GET forms: each query type's
//! decoder (`parse_query`, behind the `ApiQuery` extractor), the POST body a
//! GET form stands for (`body()`), and the state parser of `GET /envelope` and
//! `GET /precession`, answer a value or a 4xx error and never panic.
//!
//!     cargo +nightly fuzz run query_state fuzz/seeds/query_state -- -max_total_time=600
#![no_main]

use libfuzzer_sys::fuzz_target;
use swinging_spring::http::internals::{
    parse_query, ApiError, EnvelopesQuery, InverseQuery, MapQuery, PlotMapQuery, PlotStateQuery,
    StateQuery, TrajectoryQuery,
};

fn four_hundred<T>(result: Result<T, ApiError>) -> Option<T> {
    match result {
        Ok(value) => Some(value),
        Err(e) => {
            let status = e.status.as_u16();
            assert!((400..500).contains(&status), "{status}: {}", e.message);
            None
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(query) = std::str::from_utf8(data) else {
        return;
    };
    if let Some(state) = four_hundred(parse_query::<StateQuery>(query)) {
        if let Some(body) = four_hundred(state.body()) {
            four_hundred(body.parse());
        }
    }
    four_hundred(parse_query::<EnvelopesQuery>(query));
    if let Some(inverse) = four_hundred(parse_query::<InverseQuery>(query)) {
        four_hundred(inverse.body());
    }
    four_hundred(parse_query::<MapQuery>(query));
    four_hundred(parse_query::<PlotStateQuery>(query));
    four_hundred(parse_query::<PlotMapQuery>(query));
    if let Some(trajectory) = four_hundred(parse_query::<TrajectoryQuery>(query)) {
        four_hundred(trajectory.body());
    }
});
