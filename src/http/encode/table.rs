//! A table of named columns, the one shape of the column answers
//! (`POST /envelopes`, the Arrow form of `GET /map`), and its JSON encoding;
//! [`crate::http::encode::arrow`] is its Arrow encoding. Both encode the same columns,
//! so the two answers of a request hold the same values.

use crate::http::encode::size;

/// A column's values.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Numbers; NaN marks a row without a value (sent as `null`), which no
    /// value of the service is.
    Numbers(Vec<f64>),
    /// Names from a fixed set (regimes, error codes); `None` is `null`.
    Labels(Vec<Option<&'static str>>),
    /// Text in a few rows (the errors of a batch's failed rows), `null` in
    /// every other: `rows` rows, the `(row, text)` entries in increasing row
    /// order. Kept apart so that a million fine rows cost nothing here.
    Sparse {
        /// Rows of the column.
        rows: usize,
        /// The rows that have text, in increasing order, and their text.
        entries: Vec<(usize, String)>,
    },
}

impl Values {
    /// Rows of the column.
    pub fn len(&self) -> usize {
        match self {
            Values::Numbers(v) => v.len(),
            Values::Labels(v) => v.len(),
            Values::Sparse { rows, .. } => *rows,
        }
    }

    /// Bytes the column's JSON text takes at most.
    fn json_bytes(&self) -> usize {
        match self {
            // `-1.2345678901234567e-100,`
            Values::Numbers(v) => size::JSON_NUMBER_MAX * v.len(),
            Values::Labels(v) => size::JSON_LABEL_MAX * v.len(),
            // `null,` in most rows; escapes at most double a text (`\uXXXX`
            // is 6 bytes for 1, but the messages are printable text).
            Values::Sparse { rows, entries } => {
                5 * rows + entries.iter().map(|(_, t)| 2 * t.len() + 2).sum::<usize>()
            }
        }
    }
}

/// A named column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The column's name in both encodings.
    pub name: String,
    /// Its values.
    pub values: Values,
}

impl Column {
    /// A column of `values` named `name`.
    pub fn new(name: impl Into<String>, values: Values) -> Column {
        Column {
            name: name.into(),
            values,
        }
    }
}

/// Columns of equal length and the table's metadata (key/value text: Arrow's
/// schema metadata; the JSON answers carry the same facts as their own keys).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// The columns, in order.
    pub columns: Vec<Column>,
    /// Schema metadata of the Arrow encoding.
    pub metadata: Vec<(String, String)>,
}

impl Table {
    /// Rows of the table.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    /// An upper bound of the bytes of [`Table::write_json_columns`].
    pub fn json_bytes_bound(&self) -> usize {
        let values: usize = self.columns.iter().map(|c| c.values.json_bytes()).sum();
        values + 64 * self.columns.len() + 2
    }

    /// The columns as one JSON object, `{"name": [v, …], …}`, numbers in the
    /// shortest form that reads back as the same double (`ryu`, as
    /// `serde_json` writes them), `null` where a row has no value.
    pub fn write_json_columns(&self, out: &mut Vec<u8>) {
        out.push(b'{');
        for (c, column) in self.columns.iter().enumerate() {
            if c > 0 {
                out.push(b',');
            }
            write_json_string(out, &column.name);
            out.extend_from_slice(b":[");
            match &column.values {
                Values::Numbers(v) => {
                    let mut buffer = ryu::Buffer::new();
                    for (i, x) in v.iter().enumerate() {
                        if i > 0 {
                            out.push(b',');
                        }
                        write_json_number(out, &mut buffer, Some(*x));
                    }
                }
                Values::Labels(v) => write_json_strings(out, v.iter().copied()),
                Values::Sparse { rows, entries } => {
                    write_json_strings(out, sparse_rows(*rows, entries))
                }
            }
            out.push(b']');
        }
        out.push(b'}');
    }
}

/// Every row of a sparse column: its text or `None`.
pub fn sparse_rows(rows: usize, entries: &[(usize, String)]) -> impl Iterator<Item = Option<&str>> {
    let mut next = entries.iter().peekable();
    (0..rows).map(move |row| match next.peek() {
        Some((at, text)) if *at == row => {
            next.next();
            Some(text.as_str())
        }
        _ => None,
    })
}

fn write_json_strings<'a>(out: &mut Vec<u8>, values: impl Iterator<Item = Option<&'a str>>) {
    for (i, value) in values.enumerate() {
        if i > 0 {
            out.push(b',');
        }
        match value {
            Some(s) => write_json_string(out, s),
            None => out.extend_from_slice(b"null"),
        }
    }
}

/// A JSON string literal, escaped by `serde_json`.
fn write_json_string(out: &mut Vec<u8>, s: &str) {
    // Writing a `&str` into a `Vec` cannot fail.
    let _ = serde_json::to_writer(&mut *out, s);
}

/// `ryu`'s text of a finite double, for metadata values.
pub fn number_text(x: f64) -> String {
    ryu::Buffer::new().format(x).to_string()
}

/// `x` as serde_json writes an `Option<f64>`: the shortest digits that
/// round-trip (ryu), `null` for `None` or a value that is not finite.
pub fn write_json_number(out: &mut Vec<u8>, buffer: &mut ryu::Buffer, x: Option<f64>) {
    match x {
        Some(x) if x.is_finite() => out.extend_from_slice(buffer.format_finite(x).as_bytes()),
        _ => out.extend_from_slice(b"null"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_columns_read_back_as_the_same_values() {
        let table = Table {
            columns: vec![
                Column::new("x", Values::Numbers(vec![0.1, f64::NAN, -2.5e-300, 1.0])),
                Column::new(
                    "r",
                    Values::Labels(vec![Some("cup"), None, Some("cap"), None]),
                ),
                Column::new(
                    "e",
                    Values::Sparse {
                        rows: 4,
                        entries: vec![(1, "h \"quoted\"\n".into()), (3, "last".into())],
                    },
                ),
            ],
            metadata: vec![],
        };
        let mut out = Vec::new();
        table.write_json_columns(&mut out);
        assert!(out.len() <= table.json_bytes_bound());
        let value: serde_json::Value = serde_json::from_slice(&out).expect("JSON");
        assert_eq!(value["x"], serde_json::json!([0.1, null, -2.5e-300, 1.0]));
        assert_eq!(value["r"], serde_json::json!(["cup", null, "cap", null]));
        assert_eq!(
            value["e"],
            serde_json::json!([null, "h \"quoted\"\n", null, "last"])
        );
    }
}
