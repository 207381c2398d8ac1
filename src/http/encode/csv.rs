//! The CSV encoding of a [`Table`]: a header row of the column names, then
//! one row per table row (RFC 4180, `\n` line ends). Numbers in the shortest
//! form that reads back as the same double, as in the JSON answers; a row
//! without a value (NaN, `null` in JSON) is an empty field.
//!
//! The quoting is the `csv` crate's; the numbers are `ryu`'s text.

use crate::http::encode::size;
use crate::http::encode::table::{sparse_rows, Table, Values};

/// The table as CSV.
pub fn encode(table: &Table) -> Result<Vec<u8>, csv::Error> {
    let rows = table.rows();
    let capacity = (rows + 1) * table.columns.len() * size::JSON_NUMBER_TYPICAL;
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::with_capacity(capacity));
    writer.write_record(table.columns.iter().map(|c| c.name.as_bytes()))?;
    let sparse: Vec<Vec<Option<&str>>> = table
        .columns
        .iter()
        .map(|column| match &column.values {
            Values::Sparse { rows, entries } => sparse_rows(*rows, entries).collect(),
            _ => Vec::new(),
        })
        .collect();
    let mut number = ryu::Buffer::new();
    for row in 0..rows {
        for (c, column) in table.columns.iter().enumerate() {
            let field: &[u8] = match &column.values {
                Values::Numbers(v) => match v.get(row).filter(|x| x.is_finite()) {
                    Some(x) => number.format_finite(*x).as_bytes(),
                    None => b"",
                },
                Values::Labels(v) => v.get(row).copied().flatten().unwrap_or("").as_bytes(),
                Values::Sparse { .. } => sparse[c]
                    .get(row)
                    .copied()
                    .flatten()
                    .unwrap_or("")
                    .as_bytes(),
            };
            writer.write_field(field)?;
        }
        writer.write_record(None::<&[u8]>)?;
    }
    writer.into_inner().map_err(|e| e.into_error().into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::http::encode::table::Column;

    #[test]
    fn rows_read_back_as_the_same_values() {
        let table = Table {
            columns: vec![
                Column::new("t", Values::Numbers(vec![0.1, 2.5e-300, -1.0])),
                Column::new(
                    "x",
                    Values::Numbers(vec![1.0, f64::NAN, 0.5689191823211712]),
                ),
                Column::new("r", Values::Labels(vec![Some("cup"), None, Some("a,b")])),
                Column::new(
                    "e",
                    Values::Sparse {
                        rows: 3,
                        entries: vec![(1, "say \"no\"".into())],
                    },
                ),
            ],
            metadata: vec![],
        };
        let text = String::from_utf8(encode(&table).expect("CSV")).expect("UTF-8");
        assert_eq!(
            text,
            "t,x,r,e\n0.1,1.0,cup,\n2.5e-300,,,\"say \"\"no\"\"\"\n-1.0,0.5689191823211712,\"a,b\",\n"
        );
    }
}
