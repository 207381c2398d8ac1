//! The batch bodies the memory tests send (`tests/memory/`,
//! `tests/process/memory_limit.rs`). Shared by the test binaries with
//! `#[path]`.

// Shared by several test binaries, each using a different subset.
#![allow(dead_code)]

use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_ipc::writer::StreamWriter;
use arrow_schema::{DataType, Field, Schema};
use std::sync::Arc;

/// A JSON batch of `rows` states by their invariants, each number written
/// with all its digits (`fields` as given).
pub fn json_batch(rows: usize, fields: &str, valid: bool) -> Vec<u8> {
    let (n, j, h) = states(rows, valid);
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    format!(
        r#"{{"n":[{}],"j":[{}],"h":[{}]{fields}}}"#,
        list(&n),
        list(&j),
        list(&h)
    )
    .into_bytes()
}

/// An Arrow stream of `rows` states by their invariants, in batches of 65 536.
pub fn arrow_batch(rows: usize) -> Vec<u8> {
    let (n, j, h) = states(rows, true);
    let schema = Arc::new(Schema::new(
        ["n", "j", "h"]
            .iter()
            .map(|name| Field::new(*name, DataType::Float64, false))
            .collect::<Vec<_>>(),
    ));
    let mut writer = StreamWriter::try_new(Vec::new(), &schema).expect("writer");
    for at in (0..rows).step_by(65_536) {
        let end = rows.min(at + 65_536);
        let arrays: Vec<ArrayRef> = [&n, &j, &h]
            .iter()
            .map(|c| Arc::new(Float64Array::from(c[at..end].to_vec())) as ArrayRef)
            .collect();
        let batch = RecordBatch::try_new(schema.clone(), arrays).expect("batch");
        writer.write(&batch).expect("write");
    }
    writer.finish().expect("finish");
    writer.into_inner().expect("bytes")
}

/// States spread over `|j| ≤ 0.5`, `0 ≤ h ≤ 0.05` (inside the domain), or
/// with `|j| > n` (every row refused, with its message).
pub fn states(rows: usize, valid: bool) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t = |i: usize, k: f64| ((i as f64 + 0.5) * k).fract();
    let n = vec![1.0; rows];
    let j = (0..rows)
        .map(|i| {
            if valid {
                t(i, 0.618_033_988_749_895) - 0.5
            } else {
                1.5
            }
        })
        .collect();
    let h = (0..rows)
        .map(|i| 0.05 * t(i, 0.754_877_666_246_693))
        .collect();
    (n, j, h)
}
