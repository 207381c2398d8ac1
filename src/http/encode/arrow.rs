//! The Arrow IPC stream encoding of a [`Table`] (answers), and the float64
//! columns of an Arrow IPC stream (requests), with Arrow's own crates
//! (`arrow-ipc`, `arrow-array`).

use crate::http::encode::arrow_framing;
use crate::http::encode::size;
use crate::http::encode::table::{sparse_rows, Table, Values};
use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use arrow_array::types::Int8Type;
use arrow_array::{
    Array, ArrayRef, DictionaryArray, Float64Array, Int8Array, RecordBatch, StringArray,
};
use arrow_buffer::{BooleanBuffer, NullBuffer, ScalarBuffer};
use arrow_ipc::reader::StreamReader;
use arrow_ipc::writer::StreamWriter;
use arrow_schema::{ArrowError, DataType, Field, Schema};
use std::collections::HashMap;
use std::sync::Arc;

/// An Apache Arrow IPC stream (`application/vnd.apache.arrow.stream`).
#[derive(Debug, Clone, utoipa::ToSchema)]
#[schema(value_type = String, format = Binary)]
#[allow(
    dead_code,
    reason = "a schema for the document: utoipa reads its shape, no answer is built from it"
)]
pub struct ArrowStream(pub Vec<u8>);

/// The table as an Arrow IPC stream: one record batch, numbers as nullable
/// `float64` (null where the JSON answer has `null`), labels as a dictionary
/// of `utf8` names with `int8` keys (pandas reads it as a categorical), text
/// as nullable `utf8`, the metadata as the schema's.
pub fn encode(table: Table) -> Result<Vec<u8>, ArrowError> {
    // The stream's size, so that its buffer is allocated once (growing it by
    // doubling would hold up to three times the answer while it is written).
    let capacity = encoded_bytes(&table);
    let mut fields = Vec::with_capacity(table.columns.len());
    let mut arrays: Vec<ArrayRef> = Vec::with_capacity(table.columns.len());
    for column in table.columns {
        let (data_type, array): (DataType, ArrayRef) = match column.values {
            Values::Numbers(v) => {
                let valid = BooleanBuffer::collect_bool(v.len(), |i| v[i].is_finite());
                let nulls = NullBuffer::new(valid);
                let nulls = (nulls.null_count() > 0).then_some(nulls);
                let array = Float64Array::new(ScalarBuffer::from(v), nulls);
                (DataType::Float64, Arc::new(array))
            }
            Values::Labels(v) => {
                let array = dictionary(&v)?;
                (array.data_type().clone(), Arc::new(array))
            }
            Values::Sparse { rows, entries } => (
                DataType::Utf8,
                Arc::new(StringArray::from_iter(sparse_rows(rows, &entries))),
            ),
        };
        fields.push(Field::new(column.name, data_type, true));
        arrays.push(array);
    }
    let metadata: HashMap<String, String> = table.metadata.into_iter().collect();
    let schema = Arc::new(Schema::new_with_metadata(fields, metadata));
    let batch = RecordBatch::try_new(schema.clone(), arrays)?;
    let mut writer = StreamWriter::try_new(Vec::with_capacity(capacity), &schema)?;
    writer.write(&batch)?;
    writer.finish()?;
    writer.into_inner()
}

/// The columns of an Arrow IPC stream, in the order of the form its schema
/// holds, concatenated over its record batches, nulls as NaN (refused, per
/// row, as not finite); and which of `forms` that is.
///
/// The stream's schema must hold exactly the columns of one of `forms` (each a
/// list of names), each `float64`; anything else is a 400 `malformed_arrow`
/// (not a well-framed stream) or a 422 `invalid_body` naming the column.
///
/// Memory: the framing is checked against the body first
/// ([`arrow_framing::check`]), so nothing is sized from a length the stream
/// declares but does not hold; then the columns are allocated once for the
/// rows found, and the record batches are read one at a time. Beyond the body
/// itself, decoding holds at most the columns (8 bytes a value, each backed by
/// 8 bytes of the body), one message's copy and its alignment copy: under
/// three times the body.
pub fn decode_columns(
    body: &[u8],
    forms: &[&[&'static str]],
) -> Result<(usize, Vec<Vec<f64>>), ApiError> {
    // The guard and the reader validate what they read; a panic on a hostile
    // stream would still be a bug of the reader, answered as a malformed
    // body, not a 500.
    std::panic::catch_unwind(|| read_columns(body, forms)).unwrap_or_else(|_| {
        Err(ApiError::new(
            ErrorCode::MalformedArrow,
            "the body could not be read as an Arrow IPC stream",
        ))
    })
}

fn read_columns(
    body: &[u8],
    forms: &[&[&'static str]],
) -> Result<(usize, Vec<Vec<f64>>), ApiError> {
    let checked = arrow_framing::check(body, forms)?;
    let names = forms[checked.form];
    let mut columns: Vec<Vec<f64>> = names
        .iter()
        .map(|_| Vec::with_capacity(checked.rows))
        .collect();
    let reader = StreamReader::try_new(body, None).map_err(malformed)?;
    for batch in reader {
        let batch = batch.map_err(malformed)?;
        for (name, values) in names.iter().zip(columns.iter_mut()) {
            let array = batch
                .column_by_name(name)
                .and_then(|a| a.as_any().downcast_ref::<Float64Array>())
                .ok_or_else(|| ApiError::internal(format!("column {name} vanished")))?;
            match array.nulls() {
                None => values.extend_from_slice(array.values()),
                Some(nulls) => {
                    values.extend(array.values().iter().zip(nulls.iter()).map(|(&v, valid)| {
                        if valid {
                            v
                        } else {
                            f64::NAN
                        }
                    }))
                }
            }
        }
    }
    Ok((checked.form, columns))
}

/// About the bytes of the table's stream: each column's buffers (values,
/// validity, offsets, text) padded to 64 bytes, the schema and the messages.
fn encoded_bytes(table: &Table) -> usize {
    let rows = table.rows();
    let pad = |n: usize| n.div_ceil(64) * 64;
    let body: usize = table
        .columns
        .iter()
        .map(|c| match &c.values {
            Values::Numbers(_) => pad(size::F64 * rows) + pad(rows.div_ceil(8)),
            Values::Labels(_) => pad(rows) + pad(rows.div_ceil(8)) + 1024,
            Values::Sparse { entries, .. } => {
                pad(4 * (rows + 1))
                    + pad(rows.div_ceil(8))
                    + pad(entries.iter().map(|(_, t)| t.len()).sum())
            }
        })
        .sum();
    let metadata: usize = table
        .metadata
        .iter()
        .map(|(k, v)| k.len() + v.len() + 16)
        .sum();
    body + metadata + 256 * table.columns.len() + 1024
}

/// Labels as a dictionary: the distinct names in the order they first
/// appear, and each row's key (null where the row has none).
fn dictionary(labels: &[Option<&'static str>]) -> Result<DictionaryArray<Int8Type>, ArrowError> {
    let mut names: Vec<&str> = Vec::new();
    let keys: Vec<Option<i8>> = labels
        .iter()
        .map(|label| {
            label.map(|name| {
                let at = names.iter().position(|n| *n == name).unwrap_or_else(|| {
                    names.push(name);
                    names.len() - 1
                });
                // Labels come from small fixed sets (7 regimes, 22 codes).
                i8::try_from(at).unwrap_or(i8::MAX)
            })
        })
        .collect();
    if names.len() > i8::MAX as usize {
        return Err(ArrowError::InvalidArgumentError(
            "more than 127 distinct labels".to_string(),
        ));
    }
    DictionaryArray::try_new(Int8Array::from(keys), Arc::new(StringArray::from(names)))
}

fn malformed(e: ArrowError) -> ApiError {
    ApiError::new(
        ErrorCode::MalformedArrow,
        format!("the body is not a readable Arrow IPC stream: {e}"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::http::encode::table::Column;

    #[test]
    fn a_table_reads_back_through_the_stream_reader() {
        let table = Table {
            columns: vec![
                Column::new("n", Values::Numbers(vec![1.0, 2.0, f64::NAN])),
                Column::new("j", Values::Numbers(vec![0.5, -0.25, 0.0])),
                Column::new("h", Values::Numbers(vec![0.0, 1e-300, 3.0])),
            ],
            metadata: vec![("rows".into(), "3".into())],
        };
        let bytes = encode(table).expect("encode");
        let (form, columns) = decode_columns(&bytes, &[&["a"], &["h", "n", "j"]]).expect("decode");
        assert_eq!(form, 1);
        assert_eq!(columns[0], vec![0.0, 1e-300, 3.0]);
        assert_eq!(columns[1][..2], [1.0, 2.0]);
        assert!(columns[1][2].is_nan());
    }

    #[test]
    fn other_bodies_are_refused_with_the_reason() {
        let err = decode_columns(b"{\"n\": [1]}", &[&["n"]]).expect_err("not arrow");
        assert_eq!(err.code, ErrorCode::MalformedArrow);
        let table = Table {
            columns: vec![Column::new("x", Values::Numbers(vec![1.0]))],
            metadata: vec![],
        };
        let bytes = encode(table).expect("encode");
        let err = decode_columns(&bytes, &[&["n"]]).expect_err("wrong columns");
        assert_eq!(err.code, ErrorCode::InvalidBody);
        let text = Table {
            columns: vec![Column::new("n", Values::Labels(vec![Some("1")]))],
            metadata: vec![],
        };
        let err = decode_columns(&encode(text).expect("encode"), &[&["n"]]).expect_err("utf8");
        assert_eq!(err.field.as_deref(), Some("n"));
    }
}
