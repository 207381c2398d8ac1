//! Valid request bodies that the mutation harness and the process test
//! start from (and that seed the `cargo fuzz` corpora): Arrow IPC streams
//! written by arrow-ipc's own writer, and JSON batch bodies.
#![allow(dead_code)] // each test binary uses a part of it

use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_ipc::writer::{IpcWriteOptions, StreamWriter};
use arrow_schema::{DataType, Field, Schema};
use std::sync::Arc;

/// A valid stream of the invariant or amplitude columns: `batches` record
/// batches of `rows` rows each, some values null.
pub fn valid_stream(names: &[&str], batches: usize, rows: usize, legacy: bool) -> Vec<u8> {
    let schema = Arc::new(Schema::new(
        names
            .iter()
            .map(|n| Field::new(*n, DataType::Float64, true))
            .collect::<Vec<_>>(),
    ));
    let options = if legacy {
        IpcWriteOptions::try_new(8, true, arrow_ipc::MetadataVersion::V4).expect("legacy options")
    } else {
        IpcWriteOptions::default()
    };
    let mut writer =
        StreamWriter::try_new_with_options(Vec::new(), &schema, options).expect("writer");
    for b in 0..batches {
        let arrays: Vec<ArrayRef> = (0..names.len())
            .map(|c| {
                let values: Vec<Option<f64>> = (0..rows)
                    .map(|r| {
                        let x = 0.01 * (b * rows + r) as f64 + 0.001 * c as f64;
                        (r % 7 != 3 || c != 1).then_some(x)
                    })
                    .collect();
                Arc::new(Float64Array::from(values)) as ArrayRef
            })
            .collect();
        let batch = RecordBatch::try_new(schema.clone(), arrays).expect("batch");
        writer.write(&batch).expect("write");
    }
    writer.finish().expect("finish");
    writer.into_inner().expect("bytes")
}

pub const INVARIANTS: [&str; 3] = ["n", "j", "h"];
pub const AMPLITUDES: [&str; 6] = ["a_re", "a_im", "b_re", "b_im", "c_re", "c_im"];

pub fn arrow_seeds() -> Vec<Vec<u8>> {
    vec![
        valid_stream(&INVARIANTS, 4, 16, false),
        valid_stream(&AMPLITUDES, 2, 5, false),
        valid_stream(&INVARIANTS, 1, 1, true),
        valid_stream(&["j", "h", "n"], 3, 40, false),
        valid_stream(&INVARIANTS, 0, 0, false),
    ]
}

pub fn json_seeds() -> Vec<Vec<u8>> {
    [
        r#"{"n":[1,1,2.5e0,1e-3],"j":[0.3,-0.5,0,1e-3],"h":[0.05,null,0.1,0]}"#,
        r#"{"a_re":[0.6,1],"a_im":[0,0],"b_re":[0.3,0],"b_im":[0.1,0],"c_re":[0.2,0],"c_im":[-0.1,0],"alpha":0.3,"fields":["p","regime"]}"#,
        r#"{"n": [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1], "j": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], "h": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}"#,
        r#"{"n":[],"j":[],"h":[]}"#,
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .chain(std::iter::once(densest_json(600)))
    .collect()
}

/// The densest JSON columns: `rows` single-digit numbers a column, 2 bytes
/// each, so that 8 bytes a number come closest to the 4-bytes-a-byte bound.
pub fn densest_json(rows: usize) -> Vec<u8> {
    let column = vec!["0"; rows].join(",");
    format!(r#"{{"n":[{column}],"j":[{column}],"h":[{column}]}}"#).into_bytes()
}
