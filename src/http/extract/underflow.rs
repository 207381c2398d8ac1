//! Number literals too small to read at full precision (`1e-400`, `5e-324`):
//! refused with 422 `out_of_range` naming the field, never read as 0 or as a
//! subnormal with fewer digits than the caller wrote.
//!
//! serde_json and `str::parse` round such a literal to 0 (or to a subnormal)
//! without a word, so the request's text is scanned after it has parsed:
//! JSON bodies ([`json`]) and query strings ([`query`]). The scan is written
//! here because no JSON crate reports underflow; it allocates nothing beyond
//! the path of object keys it is in (at most serde_json's nesting limit of
//! 128 once the body has parsed).

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;

/// The smallest magnitude a nonzero number is read at (the smallest normal
/// `f64`, 2.2250738585072014e-308).
pub const SMALLEST_MAGNITUDE: f64 = f64::MIN_POSITIVE;

/// Literals with no exponent and at most this many bytes are at least
/// `1e-300` in magnitude when nonzero: only longer ones, or ones with an
/// exponent, are parsed to be checked.
const PLAIN_SAFE_LEN: usize = 300;

/// A JSON text that has parsed: the first number literal that underflows,
/// refused with the dotted path of the object keys it sits under.
pub fn json(text: &[u8]) -> Result<(), ApiError> {
    // Each open container: whether it is an object, and its current key.
    let mut open: Vec<(bool, &[u8])> = Vec::new();
    let mut expect_key = false;
    let mut at = 0;
    while at < text.len() {
        match text[at] {
            open_byte @ (b'{' | b'[') => {
                expect_key = open_byte == b'{';
                open.push((expect_key, b""));
                at += 1;
            }
            b'}' | b']' => {
                open.pop();
                at += 1;
            }
            b',' => {
                expect_key = open.last().is_some_and(|(object, _)| *object);
                at += 1;
            }
            b'"' => {
                let end = string_end(text, at);
                if expect_key {
                    if let Some((_, key)) = open.last_mut() {
                        *key = &text[at + 1..(end - 1).max(at + 1)];
                    }
                    expect_key = false;
                }
                at = end;
            }
            b'-' | b'0'..=b'9' => {
                let end = number_end(text, at);
                check(&text[at..end], || json_path(&open))?;
                at = end;
            }
            _ => at += 1,
        }
    }
    Ok(())
}

/// A query string's values: the first that underflows, named by its key.
pub fn query(query: &str) -> Result<(), ApiError> {
    for (key, value) in form_urlencoded::parse(query.as_bytes()) {
        if value.parse::<f64>().is_ok() {
            check(value.as_bytes(), || key.to_string())?;
        }
    }
    Ok(())
}

/// The end of the string literal opening at `start` (past its closing quote,
/// or the text's end).
fn string_end(text: &[u8], start: usize) -> usize {
    let mut at = start + 1;
    while at < text.len() {
        match text[at] {
            b'\\' => at += 2,
            b'"' => return at + 1,
            _ => at += 1,
        }
    }
    text.len()
}

/// The end of the number literal starting at `start`.
fn number_end(text: &[u8], start: usize) -> usize {
    let mut at = start + 1;
    while at < text.len() && matches!(text[at], b'0'..=b'9' | b'.' | b'e' | b'E' | b'+' | b'-') {
        at += 1;
    }
    at
}

/// The keys of the objects a value sits in, dotted (`state.invariants.n`).
fn json_path(open: &[(bool, &[u8])]) -> String {
    let keys: Vec<String> = open
        .iter()
        .filter(|(object, key)| *object && !key.is_empty())
        .map(|(_, key)| String::from_utf8_lossy(key).into_owned())
        .collect();
    keys.join(".")
}

/// Refuse `literal` if it is nonzero but reads below [`SMALLEST_MAGNITUDE`].
fn check(literal: &[u8], field: impl FnOnce() -> String) -> Result<(), ApiError> {
    let has_exponent = literal.iter().any(|&b| b == b'e' || b == b'E');
    if !has_exponent && literal.len() <= PLAIN_SAFE_LEN {
        return Ok(());
    }
    let mantissa = literal
        .split(|&b| b == b'e' || b == b'E')
        .next()
        .unwrap_or(literal);
    if !mantissa.iter().any(|b| (b'1'..=b'9').contains(b)) {
        return Ok(()); // a zero, however written
    }
    let Some(value) = std::str::from_utf8(literal)
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
    else {
        return Ok(()); // not a number: the parser has said so, or it is text
    };
    if value.abs() >= SMALLEST_MAGNITUDE {
        return Ok(());
    }
    let field = field();
    let shown = match std::str::from_utf8(literal) {
        Ok(text) if text.len() <= 24 => format!("{field} = {text}"),
        _ => format!("{field}, a literal of {} characters,", literal.len()),
    };
    let message = format!(
        "{shown} is nonzero but smaller in magnitude than {SMALLEST_MAGNITUDE:e}, the smallest a number is read at full precision: give 0 or a larger magnitude"
    );
    let error = ApiError::new(ErrorCode::OutOfRange, message)
        .with_details(serde_json::json!({"smallest_magnitude": SMALLEST_MAGNITUDE}));
    Err(if field.is_empty() {
        error
    } else {
        error.with_field(field)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused_field(text: &str) -> Option<String> {
        json(text.as_bytes())
            .err()
            .map(|e| e.field.map(|f| f.to_string()).unwrap_or_default())
    }

    #[test]
    fn a_literal_below_the_smallest_normal_is_refused_under_its_path() {
        let nested = r#"{"state": {"invariants": {"n": 1, "j": 0.3, "h": 1e-320}}, "t_end": 5}"#;
        assert_eq!(refused_field(nested).as_deref(), Some("state.invariants.h"));
        let column = r#"{"n": [1, 1], "j": [0.5, -2.2e-308], "fields": ["p"]}"#;
        assert_eq!(refused_field(column).as_deref(), Some("j"));
        assert_eq!(refused_field("[1e-400]").as_deref(), Some(""));
    }

    #[test]
    fn zeros_normal_numbers_and_text_are_read() {
        for text in [
            r#"{"n": 0e-400, "j": -0.000E+9999, "h": 0.0}"#,
            r#"{"n": 2.2250738585072014e-308, "j": -1e-300, "h": 1e300}"#,
            r#"{"note": "1e-400", "n\"1e-400": [1, 2.5]}"#,
        ] {
            assert_eq!(refused_field(text), None, "{text}");
        }
        let error = json(br#"{"a": {"b": 1e5, "c": [{"d": 3}]}, "e": 1e-999}"#).expect_err("e");
        assert_eq!(
            error.field.as_deref(),
            Some("e"),
            "keys of closed objects are left behind"
        );
        assert_eq!(
            error.details,
            Some(serde_json::json!({"smallest_magnitude": f64::MIN_POSITIVE}))
        );
    }

    #[test]
    fn query_values_are_checked_by_their_key() {
        assert!(query("n=1&j=0e-400&h=1e-300&fields=p").is_ok());
        let error = query("n=1&j=0.5&h=%2D1e-400").expect_err("h");
        assert_eq!(error.field.as_deref(), Some("h"));
        assert_eq!(error.status.as_u16(), 422);
    }
}
