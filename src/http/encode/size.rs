//! The bytes a value takes in each encoding, written once: the response
//! budget's predictions, the table encoders' first allocations and the
//! batch's cost estimate all read them from here.

/// Longest text of a double in JSON or CSV as the service writes it
/// (shortest round trip, e.g. `-2.2250738585072014e-308`), plus its
/// separator.
pub const JSON_NUMBER_MAX: usize = 25;

/// Text of a double in JSON or CSV on average (e.g. `0.5689191823211712,`):
/// the first allocation of a body, which grows if needed.
pub const JSON_NUMBER_TYPICAL: usize = 20;

/// Longest label in JSON (a regime or error code in quotes), plus its
/// separator.
pub const JSON_LABEL_MAX: usize = 28;

/// A double in memory and in an Arrow `float64` column.
pub const F64: usize = 8;
