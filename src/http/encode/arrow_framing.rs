//! The framing of an Arrow IPC stream checked against the bytes present,
//! before `arrow-ipc` reads it.
//!
//! Why this guard exists: `arrow_ipc::reader::StreamReader` (59.x) sizes its
//! buffers from lengths the stream *declares* — the metadata length prefix
//! (`Vec::resize`) and the message's `bodyLength` (`MutableBuffer::from_len_zeroed`)
//! — before it reads the bytes, so four bytes `00 1b 00 48` made it allocate
//! 1.2 GB, and a flipped bit in a valid stream could ask for 2⁵⁹ bytes and
//! abort the process. (arrow-ipc 60.2 caps the first allocation at 64 MiB per
//! declared length, which is bounded but still not proportional to a small
//! body.) Here every length is compared with the bytes that are actually in
//! the body, and the schema and each record batch with what this service
//! accepts (float64 columns of one form, uncompressed, one validity and one
//! values buffer per column inside the batch's body), so that the reader is
//! only ever handed a stream whose every allocation is bounded by the body:
//! decoding then needs at most about three times the body (the reader's copy
//! of one message, the arrays' alignment copy, the columns).
//!
//! No crate offers this check: the flatbuffer messages are read with
//! `arrow-ipc`'s own generated accessors (`root_as_message`, whose verifier
//! bounds depth and table count); only the walk over the frames is written here.
//!
//! Framing (Arrow columnar format, "Encapsulated message format"): each
//! message is `0xFFFFFFFF`, an `i32` metadata length, the flatbuffer
//! `Message` (padded to 8 bytes), then `bodyLength` bytes of body; the stream
//! ends with a length of 0 (or at the end of the bytes). Streams written
//! before Arrow 0.15 omit the `0xFFFFFFFF`.

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use arrow_ipc::{root_as_message, MessageHeader, Precision, Type};

/// Most columns a schema may declare before it is refused without reading
/// them (the service's forms have 3 or 6).
const MAX_COLUMNS: usize = 64;

/// Most key-value pairs of metadata a schema or a column may carry.
const MAX_METADATA_ENTRIES: usize = 1024;

/// What the framing check found: which of the forms the schema holds, and
/// the rows over all record batches (each backed by 8 bytes a column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CheckedStream {
    /// The index of the form (in the `forms` given) whose columns the schema has.
    pub form: usize,
    /// Rows over all record batches.
    pub rows: usize,
}

/// Check every frame of `body` against the bytes present, its schema against
/// `forms` (each a list of column names, every column `float64`), and each
/// record batch's nodes and buffers against its body.
///
/// A stream that is not well framed is a 400 `malformed_arrow`; a schema with
/// other columns, or a column that is not `float64`, a 422 `invalid_body`.
pub fn check(body: &[u8], forms: &[&[&'static str]]) -> Result<CheckedStream, ApiError> {
    let mut at = 0usize;
    let mut schema: Option<(usize, usize)> = None; // (form, columns)
    let mut rows = 0usize;
    let mut message_index = 0usize;
    while at < body.len() {
        let (prefix, declared) = metadata_length(&body[at..])?;
        if declared == 0 {
            at += prefix;
            if at != body.len() {
                return Err(malformed(format!(
                    "{} bytes follow the end-of-stream marker at byte {}",
                    body.len() - at,
                    at - prefix
                )));
            }
            break;
        }
        let start = at + prefix;
        let remaining = body.len() - start;
        let metadata_len = usize::try_from(declared).map_err(|_| {
            malformed(format!(
                "message {message_index} declares a negative metadata length ({declared})"
            ))
        })?;
        if metadata_len > remaining {
            return Err(malformed(format!(
                "message {message_index} declares {metadata_len} bytes of metadata; {remaining} remain"
            )));
        }
        let metadata = &body[start..start + metadata_len];
        let message = root_as_message(metadata).map_err(|e| {
            malformed(format!(
                "message {message_index}'s metadata is not an Arrow message: {e}"
            ))
        })?;
        let remaining = remaining - metadata_len;
        let body_len = usize::try_from(message.bodyLength())
            .ok()
            .filter(|&n| n <= remaining)
            .ok_or_else(|| {
                malformed(format!(
                    "message {message_index} declares a body of {} bytes; {remaining} remain",
                    message.bodyLength()
                ))
            })?;
        match message.header_type() {
            MessageHeader::Schema => {
                if schema.is_some() {
                    return Err(malformed(format!(
                        "message {message_index} is a second schema"
                    )));
                }
                let fb = message.header_as_schema().ok_or_else(|| {
                    malformed(format!("message {message_index} has no schema header"))
                })?;
                schema = Some(check_schema(fb, forms)?);
            }
            MessageHeader::RecordBatch => {
                let Some((_, columns)) = schema else {
                    return Err(malformed(format!(
                        "message {message_index} is a record batch before the schema"
                    )));
                };
                let batch = message.header_as_record_batch().ok_or_else(|| {
                    malformed(format!(
                        "message {message_index} has no record batch header"
                    ))
                })?;
                rows += check_batch(batch, body_len, columns, message_index)?;
            }
            MessageHeader::DictionaryBatch => {
                return Err(malformed(format!(
                    "message {message_index} is a dictionary batch, but no column is dictionary-encoded"
                )))
            }
            other => {
                return Err(malformed(format!(
                    "message {message_index} is a {} message, not part of a record batch stream",
                    other.variant_name().unwrap_or("unknown")
                )))
            }
        }
        at = start + metadata_len + body_len;
        message_index += 1;
    }
    let (form, _) = schema.ok_or_else(|| malformed("the stream has no schema".to_string()))?;
    Ok(CheckedStream { form, rows })
}

/// The size of the length prefix (4, or 8 with the continuation marker) and
/// the metadata length it holds.
fn metadata_length(rest: &[u8]) -> Result<(usize, i32), ApiError> {
    let word = |at: usize| -> Result<[u8; 4], ApiError> {
        rest.get(at..at + 4)
            .and_then(|b| b.try_into().ok())
            .ok_or_else(|| malformed("the stream ends inside a message's length".to_string()))
    };
    let first = word(0)?;
    if first == [0xff; 4] {
        Ok((8, i32::from_le_bytes(word(4)?)))
    } else {
        Ok((4, i32::from_le_bytes(first)))
    }
}

/// The form whose columns the schema holds, and how many columns it has.
fn check_schema(
    schema: arrow_ipc::Schema<'_>,
    forms: &[&[&'static str]],
) -> Result<(usize, usize), ApiError> {
    let listed = || {
        forms
            .iter()
            .map(|form| form.join(", "))
            .collect::<Vec<_>>()
            .join("; or ")
    };
    // Counted before anything is collected: the flatbuffer's vector of
    // fields may be long (or repeat one field) for its bytes.
    let declared = schema.fields().map_or(0, |f| f.len());
    if declared > MAX_COLUMNS {
        return Err(ApiError::new(
            ErrorCode::InvalidBody,
            format!(
                "the stream has {declared} columns; expected exactly one set of: {}",
                listed()
            ),
        ));
    }
    let fields: Vec<_> = schema
        .fields()
        .map_or_else(Vec::new, |f| f.iter().collect());
    if schema
        .custom_metadata()
        .is_some_and(|m| m.len() > MAX_METADATA_ENTRIES)
    {
        return Err(malformed(format!(
            "the schema carries more than {MAX_METADATA_ENTRIES} metadata entries"
        )));
    }
    let names: Vec<&str> = fields.iter().map(|f| f.name().unwrap_or("")).collect();
    let form = forms
        .iter()
        .position(|form| form.len() == names.len() && form.iter().all(|n| names.contains(n)))
        .ok_or_else(|| {
            ApiError::new(
                ErrorCode::InvalidBody,
                format!(
                    "the stream's columns are [{}]; expected exactly one set of: {}",
                    names.join(", "),
                    listed()
                ),
            )
        })?;
    for (field, name) in fields.iter().zip(&names) {
        let not_float64 = |what: String| {
            ApiError::new(
                ErrorCode::InvalidBody,
                format!("column {name} is {what}; every state column must be float64"),
            )
            .with_field(name.to_string())
        };
        if field.children().is_some_and(|c| !c.is_empty()) {
            return Err(not_float64(format!(
                "a nested type ({})",
                field.type_type().variant_name().unwrap_or("unknown")
            )));
        }
        if field.dictionary().is_some() {
            return Err(not_float64("dictionary-encoded".to_string()));
        }
        if field
            .custom_metadata()
            .is_some_and(|m| m.len() > MAX_METADATA_ENTRIES)
        {
            return Err(malformed(format!(
                "column {name} carries more than {MAX_METADATA_ENTRIES} metadata entries"
            )));
        }
        let is_float64 = field.type_type() == Type::FloatingPoint
            && field
                .type_as_floating_point()
                .is_some_and(|f| f.precision() == Precision::DOUBLE);
        if !is_float64 {
            // Named from the flatbuffer: arrow-ipc's conversion of a field
            // panics on type parameters it does not know.
            let what = match field.type_as_floating_point() {
                Some(float) => format!(
                    "FloatingPoint of precision {}",
                    float.precision().variant_name().unwrap_or("unknown")
                ),
                None => field
                    .type_type()
                    .variant_name()
                    .unwrap_or("unknown")
                    .to_string(),
            };
            return Err(not_float64(what));
        }
    }
    Ok((form, fields.len()))
}

/// Check a record batch of `columns` float64 columns against its body of
/// `body_len` bytes; its rows.
fn check_batch(
    batch: arrow_ipc::RecordBatch<'_>,
    body_len: usize,
    columns: usize,
    message_index: usize,
) -> Result<usize, ApiError> {
    let bad = |what: String| malformed(format!("record batch (message {message_index}): {what}"));
    if batch.compression().is_some() {
        return Err(bad(
            "its buffers are compressed; send the stream uncompressed".to_string(),
        ));
    }
    if batch.variadicBufferCounts().is_some_and(|v| !v.is_empty()) {
        return Err(bad(
            "it declares variadic buffers, which float64 columns have none of".to_string(),
        ));
    }
    let rows = usize::try_from(batch.length())
        .map_err(|_| bad(format!("a negative row count ({})", batch.length())))?;
    let nodes = batch.nodes();
    let buffers = batch.buffers();
    let (node_count, buffer_count) = (nodes.map_or(0, |n| n.len()), buffers.map_or(0, |b| b.len()));
    if node_count != columns || buffer_count != 2 * columns {
        return Err(bad(format!(
            "{node_count} field nodes and {buffer_count} buffers for {columns} float64 columns (expected {columns} and {})",
            2 * columns
        )));
    }
    // The counts are checked; with no columns no row is backed by anything.
    let (Some(nodes), Some(buffers)) = (nodes, buffers) else {
        return Ok(0);
    };
    let extent = |i: usize| -> Result<usize, ApiError> {
        let b = buffers.get(i);
        let (Ok(offset), Ok(length)) = (usize::try_from(b.offset()), usize::try_from(b.length()))
        else {
            return Err(bad(format!(
                "buffer {i} has a negative offset or length ({}, {})",
                b.offset(),
                b.length()
            )));
        };
        match offset.checked_add(length) {
            Some(end) if end <= body_len => Ok(length),
            _ => Err(bad(format!(
                "buffer {i} ({length} bytes at {offset}) lies outside the body of {body_len} bytes"
            ))),
        }
    };
    for (column, node) in nodes.iter().enumerate() {
        if usize::try_from(node.length()).ok() != Some(rows) {
            return Err(bad(format!(
                "column {column} declares {} rows, the batch {rows}",
                node.length()
            )));
        }
        if node.null_count() < 0 || node.null_count() > node.length() {
            return Err(bad(format!(
                "column {column} declares {} nulls in {rows} rows",
                node.null_count()
            )));
        }
        let validity = extent(2 * column)?;
        let values = extent(2 * column + 1)?;
        if node.null_count() > 0 && validity < rows.div_ceil(8) {
            return Err(bad(format!(
                "column {column}'s validity buffer has {validity} bytes for {rows} rows"
            )));
        }
        if rows.checked_mul(8).is_none_or(|needed| values < needed) {
            return Err(bad(format!(
                "column {column}'s values buffer has {values} bytes for {rows} float64 rows"
            )));
        }
    }
    Ok(rows)
}

fn malformed(message: String) -> ApiError {
    ApiError::new(
        ErrorCode::MalformedArrow,
        format!("the body is not a readable Arrow IPC stream: {message}"),
    )
}
