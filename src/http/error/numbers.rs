//! Numbers in error messages, at most 17 significant digits.
//!
//! Rust's `{}` of an `f64` writes the shortest digits that round-trip but
//! never an exponent, so `5e-324` prints as a decimal of 324 places and
//! `1e300` as 301 digits; serde's own messages (`invalid type: floating
//! point …`) do the same. Every message passes through [`shortened`] in
//! [`ApiError::new`](super::ApiError::new), the one place the rule lives:
//! a number written with more than 17 significant digits, or longer than
//! [`LONGEST_PLAIN`] characters, is rewritten in the shortest exponent form
//! of the same `f64` (`5e-324`, `1e300`), which round-trips and has at most 17
//! significant digits.

/// The longest number kept as written: `-0.0001234567890123456` (a sign,
/// `0.000` and 17 digits) and 16-digit integers fit.
pub const LONGEST_PLAIN: usize = 22;

/// The most significant digits a number in a message has.
pub const SIGNIFICANT_DIGITS: usize = 17;

/// `message` with its over-long numbers in exponent form.
pub fn shortened(message: String) -> String {
    let bytes = message.as_bytes();
    let mut out: Option<String> = None;
    let mut copied = 0;
    let mut at = 0;
    while at < bytes.len() {
        let starts_number = bytes[at].is_ascii_digit() && (at == 0 || !is_word_byte(bytes[at - 1]));
        if !starts_number {
            at += 1;
            continue;
        }
        let end = number_end(bytes, at);
        let token = &message[at..end];
        if needs_shortening(token) {
            if let Ok(value) = token.parse::<f64>() {
                let text = out.get_or_insert_with(|| String::with_capacity(message.len()));
                text.push_str(&message[copied..at]);
                text.push_str(&format!("{value:e}"));
                copied = end;
            }
        }
        at = end;
    }
    match out {
        Some(mut text) => {
            text.push_str(&message[copied..]);
            text
        }
        None => message,
    }
}

fn is_word_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_' || b == b'.'
}

/// The end of the number starting at `start`: digits with at most one `.`
/// between digits, then an exponent if one follows.
fn number_end(bytes: &[u8], start: usize) -> usize {
    let digits = |mut i: usize| {
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut end = digits(start);
    if end + 1 < bytes.len() && bytes[end] == b'.' && bytes[end + 1].is_ascii_digit() {
        end = digits(end + 1);
    }
    if end < bytes.len() && (bytes[end] == b'e' || bytes[end] == b'E') {
        let mut i = end + 1;
        if i < bytes.len() && (bytes[i] == b'+' || bytes[i] == b'-') {
            i += 1;
        }
        if i < bytes.len() && bytes[i].is_ascii_digit() {
            end = digits(i);
        }
    }
    end
}

fn needs_shortening(token: &str) -> bool {
    let mantissa = token.split(['e', 'E']).next().unwrap_or(token);
    let significant = mantissa
        .trim_start_matches(['0', '.'])
        .bytes()
        .filter(u8::is_ascii_digit)
        .count();
    significant > SIGNIFICANT_DIGITS || token.len() > LONGEST_PLAIN
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shown(x: f64) -> String {
        shortened(format!("n = {x} is outside [1e-12, 1e12]"))
    }

    #[test]
    fn long_decimals_are_written_in_exponent_form() {
        assert_eq!(shown(5e-324), "n = 5e-324 is outside [1e-12, 1e12]");
        assert_eq!(shown(1e300), "n = 1e300 is outside [1e-12, 1e12]");
        assert_eq!(
            shown(-1.2345e-200),
            "n = -1.2345e-200 is outside [1e-12, 1e12]"
        );
        assert_eq!(
            shortened("got 123456789012345678".to_string()),
            "got 1.2345678901234568e17"
        );
    }

    #[test]
    fn ordinary_numbers_and_names_stay_as_written() {
        for message in [
            "h = 0.2 exceeds h_max(n=1, j=0.5) = 0.09931",
            "n = 0.00012345678901234567 is small",
            "the batch has 1000001 states, more than 1000000",
            "x = 1234567890123456.8",
            "a_re2 = 3, omega_z = 1e-5, v1.2.3",
            "t = 12345678901234567e3",
            "an exponent mark ends it: 12e",
        ] {
            assert_eq!(shortened(message.to_string()), message);
        }
    }

    #[test]
    fn every_f64_is_shown_round_trip_in_at_most_17_significant_digits() {
        let mut x = 5e-324_f64;
        while x.is_finite() {
            for value in [x, -x, x * 1.234_567_890_123_456_7] {
                let text = shortened(format!("{value}"));
                assert_eq!(text.parse::<f64>(), Ok(value), "{text}");
                let mantissa = text.split('e').next().unwrap_or(&text);
                let significant = mantissa
                    .trim_start_matches(['-', '0', '.'])
                    .bytes()
                    .filter(u8::is_ascii_digit)
                    .count();
                assert!(significant <= SIGNIFICANT_DIGITS, "{text}");
                assert!(text.len() <= LONGEST_PLAIN + 3, "{text}");
            }
            x *= 7.0;
        }
    }
}
