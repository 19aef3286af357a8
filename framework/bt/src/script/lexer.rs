//! Splits a script's source into tokens, each with its byte span.
//!
//! The rules are BehaviorTree.CPP's tokenizer's: names start with a letter, `_` or `@` and go
//! on with letters, digits and `_`; numbers are decimal integers, hexadecimal integers
//! (`0x1F`), or reals with a fraction and/or an exponent (`3.14`, `3e-2`); `65..66` is `65`,
//! `..`, `66`; strings sit between single quotes and have no escapes; whitespace is space,
//! tab, CR and LF. A malformed token does not stop the lexer with an error: it becomes an
//! [`Tok::Invalid`] token, the last one, so the parser reports whichever error comes first
//! in the source.

/// What a token is. Literal payloads are decoded here; names and strings are read back from
/// the source through the token's span.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Tok {
    Int(i64),
    Real(f64),
    /// A single-quoted string; its text is `source[start + 1..end - 1]`.
    Str,
    /// A variable or enum name; its text is `source[start..end]`.
    Name,
    True,
    False,
    Plus,
    Minus,
    Star,
    Slash,
    DotDot,
    Amp,
    Pipe,
    Caret,
    Tilde,
    Bang,
    AmpAmp,
    PipePipe,
    EqEq,
    BangEq,
    Lt,
    Gt,
    LtEq,
    GtEq,
    ColonEq,
    Eq,
    PlusEq,
    MinusEq,
    StarEq,
    SlashEq,
    Question,
    Colon,
    LParen,
    RParen,
    Semicolon,
    End,
    /// A malformed token; the message says what was expected.
    Invalid(Box<str>),
}

/// A token and its byte span `start..end` in the source.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Token {
    pub tok: Tok,
    pub start: usize,
    pub end: usize,
}

fn is_name_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_' || b == b'@'
}

fn is_name_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// Tokenizes `src`. The result always ends with one `End` or one `Invalid` token.
#[cfg(test)]
pub(super) fn tokenize(src: &str) -> Vec<Token> {
    let mut tokens = Vec::new();
    tokenize_into(src, &mut tokens);
    tokens
}

/// Tokenizes `src` into `tokens` (emptied first), which ends with one `End` or one `Invalid`
/// token: the parser hands the same vector to every script it parses.
pub(super) fn tokenize_into(src: &str, tokens: &mut Vec<Token>) {
    let bytes = src.as_bytes();
    tokens.clear();
    tokens.reserve(src.len() / 2 + 1);
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if matches!(c, b' ' | b'\t' | b'\n' | b'\r') {
            i += 1;
            continue;
        }
        let start = i;
        let tok = if c == b'\'' {
            match src[i + 1..].find('\'') {
                Some(len) => {
                    i += len + 2;
                    Tok::Str
                }
                None => {
                    i = bytes.len();
                    Tok::Invalid("unterminated string: expected a closing `'`".into())
                }
            }
        } else if c.is_ascii_digit() {
            let (tok, end) = scan_number(src, i);
            i = end;
            tok
        } else if is_name_start(c) {
            i += 1;
            while i < bytes.len() && is_name_char(bytes[i]) {
                i += 1;
            }
            match &src[start..i] {
                "true" => Tok::True,
                "false" => Tok::False,
                _ => Tok::Name,
            }
        } else if let Some(tok) = bytes.get(i + 1).and_then(|&n| two_char_operator(c, n)) {
            i += 2;
            tok
        } else if let Some(tok) = one_char_operator(c) {
            i += 1;
            tok
        } else {
            // `src[i..]` starts at a char boundary: every branch above advances over ASCII
            // bytes or a whole string literal.
            let ch = src[i..].chars().next().unwrap_or('\u{FFFD}');
            i += ch.len_utf8();
            Tok::Invalid(unexpected_character_message(ch).into())
        };
        let invalid = matches!(tok, Tok::Invalid(_));
        tokens.push(Token { tok, start, end: i });
        if invalid {
            return;
        }
    }
    tokens.push(Token {
        tok: Tok::End,
        start: bytes.len(),
        end: bytes.len(),
    });
}

fn unexpected_character_message(ch: char) -> String {
    let hint = match ch {
        '"' => "; strings are written in single quotes: 'text'",
        '.' => "; did you mean the concatenation operator `..`?",
        ',' => "; statements are separated by `;`",
        _ => "",
    };
    format!("unexpected character `{}`{hint}", ch.escape_debug())
}

/// Scans the number starting at `start` (a digit); returns its token and where it ends.
fn scan_number(src: &str, start: usize) -> (Tok, usize) {
    let bytes = src.as_bytes();
    let len = bytes.len();
    let mut i = start;
    let at = |i: usize| bytes.get(i).copied().unwrap_or(0);
    // Consume the rest of a malformed number so the message can quote all of it.
    let skip_garbage = |mut i: usize| {
        while i < len && (is_name_char(bytes[i]) || bytes[i] == b'.') {
            i += 1;
        }
        i
    };
    let invalid = |end: usize, why: &str| {
        let text = &src[start..end];
        (
            Tok::Invalid(format!("invalid number `{text}`: {why}").into()),
            end,
        )
    };

    if at(i) == b'0' && matches!(at(i + 1), b'x' | b'X') {
        i += 2;
        let digits = i;
        while at(i).is_ascii_hexdigit() {
            i += 1;
        }
        if i == digits {
            return invalid(skip_garbage(i), "expected hexadecimal digits after `0x`");
        }
        if at(i) == b'.' || is_name_char(at(i)) || at(i) == b'@' {
            return invalid(
                skip_garbage(i),
                "a hexadecimal number has no fraction, exponent or letters after its digits",
            );
        }
        return match i64::from_str_radix(&src[digits..i], 16) {
            Ok(v) => (Tok::Int(v), i),
            Err(_) => invalid(i, "it does not fit in a signed 64-bit integer"),
        };
    }

    while at(i).is_ascii_digit() {
        i += 1;
    }
    let mut is_real = false;
    if at(i) == b'.' && at(i + 1) != b'.' {
        if at(i + 1).is_ascii_digit() {
            is_real = true;
            i += 1;
            while at(i).is_ascii_digit() {
                i += 1;
            }
        } else {
            return invalid(
                skip_garbage(i + 1),
                "expected digits after the decimal point",
            );
        }
    }
    if matches!(at(i), b'e' | b'E') {
        is_real = true;
        i += 1;
        if matches!(at(i), b'+' | b'-') {
            i += 1;
        }
        if !at(i).is_ascii_digit() {
            return invalid(skip_garbage(i), "expected digits in the exponent");
        }
        while at(i).is_ascii_digit() {
            i += 1;
        }
    }
    if is_name_start(at(i)) {
        return invalid(
            skip_garbage(i),
            "a number can't be followed by letters (names start with a letter or `_`)",
        );
    }
    let text = &src[start..i];
    if is_real {
        match text.parse::<f64>() {
            Ok(v) => (Tok::Real(v), i),
            Err(_) => invalid(i, "not a valid real number"),
        }
    } else {
        match text.parse::<i64>() {
            Ok(v) => (Tok::Int(v), i),
            Err(_) => invalid(i, "it does not fit in a signed 64-bit integer"),
        }
    }
}

fn two_char_operator(c: u8, next: u8) -> Option<Tok> {
    Some(match (c, next) {
        (b'.', b'.') => Tok::DotDot,
        (b'&', b'&') => Tok::AmpAmp,
        (b'|', b'|') => Tok::PipePipe,
        (b'=', b'=') => Tok::EqEq,
        (b'!', b'=') => Tok::BangEq,
        (b'<', b'=') => Tok::LtEq,
        (b'>', b'=') => Tok::GtEq,
        (b':', b'=') => Tok::ColonEq,
        (b'+', b'=') => Tok::PlusEq,
        (b'-', b'=') => Tok::MinusEq,
        (b'*', b'=') => Tok::StarEq,
        (b'/', b'=') => Tok::SlashEq,
        _ => return None,
    })
}

fn one_char_operator(c: u8) -> Option<Tok> {
    Some(match c {
        b'+' => Tok::Plus,
        b'-' => Tok::Minus,
        b'*' => Tok::Star,
        b'/' => Tok::Slash,
        b'&' => Tok::Amp,
        b'|' => Tok::Pipe,
        b'^' => Tok::Caret,
        b'~' => Tok::Tilde,
        b'!' => Tok::Bang,
        b'<' => Tok::Lt,
        b'>' => Tok::Gt,
        b'=' => Tok::Eq,
        b'?' => Tok::Question,
        b':' => Tok::Colon,
        b'(' => Tok::LParen,
        b')' => Tok::RParen,
        b';' => Tok::Semicolon,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<Tok> {
        tokenize(src).into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn numbers_follow_bt_cpp_rules() {
        assert_eq!(kinds("0x100"), vec![Tok::Int(256), Tok::End]);
        assert_eq!(kinds("3e-2"), vec![Tok::Real(0.03), Tok::End]);
        assert_eq!(
            kinds("65..66"),
            vec![Tok::Int(65), Tok::DotDot, Tok::Int(66), Tok::End]
        );
        for bad in [
            "0X100g", "0X100.", "3foo", "65.", "65.43foo", "0x", "0xG", "3e", "3e+",
        ] {
            let toks = kinds(bad);
            assert!(
                matches!(toks.as_slice(), [Tok::Invalid(_)]),
                "{bad}: {toks:?}"
            );
        }
    }

    #[test]
    fn spans_are_byte_offsets() {
        let toks = tokenize("é := 'ü'");
        // `é` is two bytes and not a name character: the lexer stops there.
        assert_eq!(toks.len(), 1);
        assert_eq!((toks[0].start, toks[0].end), (0, 2));
        let toks = tokenize("x := 'ü' ;");
        assert_eq!(toks[2].tok, Tok::Str);
        assert_eq!((toks[2].start, toks[2].end), (5, 9));
        assert_eq!(toks[3].start, 10);
    }
}
