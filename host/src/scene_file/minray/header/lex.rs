//! The header's tokens: comments, whitespace and line continuations dropped, and C integer
//! and floating constants (`.5`, `5.`, `1e-3`, `2.5f`, `10`, `0x1F`, `010` is octal).

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind<'a> {
    /// An end of line outside any comment (it ends a `#` directive).
    Newline,
    /// `#`.
    Hash,
    /// A name.
    Ident(&'a str),
    /// A C "preprocessing number": digits, letters, dots and exponent signs.
    Number(&'a str),
    /// Any other single character.
    Punct(char),
}

/// A token and the line it starts on.
#[derive(Clone, Copy, Debug)]
pub(super) struct Token<'a> {
    pub(super) kind: Kind<'a>,
    pub(super) line: u32,
}

pub(super) type LineError = (u32, String);

/// Splits the header into tokens, dropping comments, whitespace and line continuations.
pub(super) fn lex(text: &str) -> Result<Vec<Token<'_>>, LineError> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut line = 1u32;
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let next = bytes.get(i + 1).copied();
        let start_line = line;
        let mut push = |kind, end: usize| {
            tokens.push(Token {
                kind,
                line: start_line,
            });
            end
        };
        i = match c {
            b'\n' => {
                line += 1;
                push(Kind::Newline, i + 1)
            }
            b' ' | b'\t' | b'\r' | 0x0b | 0x0c => i + 1,
            b'\\' if next == Some(b'\n') => {
                line += 1;
                i + 2
            }
            b'\\' if next == Some(b'\r') && bytes.get(i + 2) == Some(&b'\n') => {
                line += 1;
                i + 3
            }
            b'/' if next == Some(b'*') => {
                let Some(len) = text[i + 2..].find("*/") else {
                    return Err((line, "this /* comment is never closed with */".to_owned()));
                };
                let body = &bytes[i + 2..i + 2 + len];
                line += count_newlines(body);
                i + 2 + len + 2
            }
            b'/' if next == Some(b'/') => text[i..].find('\n').map_or(bytes.len(), |n| i + n),
            b'0'..=b'9' | b'.' if c != b'.' || next.is_some_and(|n| n.is_ascii_digit()) => {
                let end = number_end(bytes, i);
                push(Kind::Number(&text[i..end]), end)
            }
            b'a'..=b'z' | b'A'..=b'Z' | b'_' => {
                let end = i + bytes[i..]
                    .iter()
                    .position(|b| !(b.is_ascii_alphanumeric() || *b == b'_'))
                    .unwrap_or(bytes.len() - i);
                push(Kind::Ident(&text[i..end]), end)
            }
            b'#' => push(Kind::Hash, i + 1),
            c if c.is_ascii() => push(Kind::Punct(char::from(c)), i + 1),
            _ => {
                let ch = text[i..].chars().next().unwrap_or('?');
                return Err((
                    line,
                    format!("unexpected character `{ch}` (only comments may hold non-ASCII text)"),
                ));
            }
        };
    }
    Ok(tokens)
}

fn count_newlines(bytes: &[u8]) -> u32 {
    let n = bytes.iter().filter(|&&b| b == b'\n').count();
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// The end of the C preprocessing number starting at `start`.
fn number_end(bytes: &[u8], start: usize) -> usize {
    let mut i = start;
    while let Some(&b) = bytes.get(i) {
        let exponent_sign = (b == b'+' || b == b'-')
            && i > start
            && matches!(bytes[i - 1], b'e' | b'E' | b'p' | b'P');
        if b.is_ascii_alphanumeric() || b == b'.' || b == b'_' || exponent_sign {
            i += 1;
        } else {
            break;
        }
    }
    i
}

/// A C constant's value; `integer` is set for integer constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct CNumber {
    pub(super) value: f64,
    pub(super) integer: Option<u64>,
}

/// Reads a C integer or floating constant (no sign; that is a separate token in C).
pub(super) fn c_number(text: &str) -> Result<CNumber, String> {
    let not_a_number = || format!("not a number: `{text}`");
    let lower = text.to_ascii_lowercase();
    if let Some(hex) = lower.strip_prefix("0x") {
        if hex.contains(['.', 'p']) {
            return Err(format!(
                "hexadecimal floating constants are not supported: `{text}`"
            ));
        }
        let digits = strip_integer_suffix(hex).ok_or_else(not_a_number)?;
        return integer(text, digits, 16);
    }
    let is_float = lower.contains(['.', 'e']);
    if !is_float {
        let digits = strip_integer_suffix(&lower).ok_or_else(not_a_number)?;
        if digits.len() > 1 && digits.starts_with('0') {
            if !digits.bytes().all(|b| (b'0'..=b'7').contains(&b)) {
                return Err(format!(
                    "`{text}` is not a valid octal constant (in C a leading 0 means octal)"
                ));
            }
            return integer(text, &digits[1..], 8);
        }
        return integer(text, digits, 10);
    }
    let body = lower.strip_suffix(['f', 'l']).unwrap_or(&lower);
    if !is_decimal_float(body) {
        return Err(not_a_number());
    }
    let value: f64 = body.parse().map_err(|_| not_a_number())?;
    if value.is_infinite() {
        return Err(format!("`{text}` is too large for a double"));
    }
    Ok(CNumber {
        value,
        integer: None,
    })
}

/// `digits` without a C integer suffix (`u`, `l`, `ul`, `ll`, `ull`, ...), if it is only
/// ASCII alphanumerics followed by a valid suffix.
fn strip_integer_suffix(lower: &str) -> Option<&str> {
    let digits_end = lower
        .find(|c: char| !c.is_ascii_hexdigit())
        .unwrap_or(lower.len());
    // Hex digits include `b`..`f`; for decimal/octal those are caught when parsing.
    let (digits, suffix) = lower.split_at(digits_end);
    let valid = matches!(suffix, "" | "u" | "l" | "ul" | "lu" | "ll" | "ull" | "llu");
    (valid && !digits.is_empty()).then_some(digits)
}

fn integer(text: &str, digits: &str, radix: u32) -> Result<CNumber, String> {
    match u64::from_str_radix(if digits.is_empty() { "0" } else { digits }, radix) {
        Ok(n) => Ok(CNumber {
            value: n as f64,
            integer: Some(n),
        }),
        Err(e) if *e.kind() == std::num::IntErrorKind::PosOverflow => {
            Err(format!("integer constant `{text}` is too large"))
        }
        Err(_) => Err(format!("not a number: `{text}`")),
    }
}

/// `digits [. digits] [e [+-] digits]` with at least one mantissa digit (lower case).
fn is_decimal_float(s: &str) -> bool {
    let (mantissa, exponent) = match s.split_once('e') {
        Some((m, e)) => (m, Some(e)),
        None => (s, None),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
    let mantissa_ok = digits(int) && digits(frac) && !(int.is_empty() && frac.is_empty());
    let exponent_ok = exponent.is_none_or(|e| {
        let e = e.strip_prefix(['+', '-']).unwrap_or(e);
        !e.is_empty() && digits(e)
    });
    mantissa_ok && exponent_ok
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c_number_values_and_refusals() {
        let n = |t| c_number(t).map(|n| n.value);
        assert_eq!(n("010"), Ok(8.0));
        assert_eq!(n("0x1F"), Ok(31.0));
        assert_eq!(n("5."), Ok(5.0));
        assert_eq!(n("1e-999"), Ok(0.0));
        assert_eq!(n("12u"), Ok(12.0));
        assert!(n("09").unwrap_err().contains("octal"));
        assert!(n("1.2.3").unwrap_err().starts_with("not a number"));
        assert!(n("1e").unwrap_err().starts_with("not a number"));
        assert!(n("5x").unwrap_err().starts_with("not a number"));
        assert!(n("0x1p3").unwrap_err().contains("hexadecimal floating"));
        assert!(n("99999999999999999999").unwrap_err().contains("too large"));
    }
}
