//! Arbitrary bytes as the query string of the GET forms: each query type's
//! decoder (`parse_query`, behind the `ApiQuery` extractor), and the state
//! parser of `GET /envelope` and `GET /precession`, answer a value or a 4xx
//! error and never panic.
//!
//!     cargo +nightly fuzz run query_state fuzz/seeds/query_state -- -max_total_time=600
#![no_main]

use libfuzzer_sys::fuzz_target;
use swinging_spring::http::internals::StateQuery;
use swinging_spring::http::internals::EnvelopesQuery;
use swinging_spring::http::internals::ApiError;
use swinging_spring::http::internals::parse_query;
use swinging_spring::http::internals::InverseQuery;
use swinging_spring::http::internals::MapQuery;
use swinging_spring::http::internals::{PlotMapQuery, PlotStateQuery};
use swinging_spring::http::internals::TrajectoryQuery;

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
        four_hundred(state.parse());
    }
    four_hundred(parse_query::<EnvelopesQuery>(query));
    four_hundred(parse_query::<InverseQuery>(query));
    four_hundred(parse_query::<MapQuery>(query));
    four_hundred(parse_query::<PlotStateQuery>(query));
    four_hundred(parse_query::<PlotMapQuery>(query));
    four_hundred(parse_query::<TrajectoryQuery>(query));
});
