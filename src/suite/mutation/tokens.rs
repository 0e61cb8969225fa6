//! GLSL source as tokens, each with its byte span and line, and whether the
//! plain compile (no macros defined) sees it: a token inside
//! `#ifdef MUTANT_X … #else` is not compiled, so mutating it would make a
//! mutant that cannot differ.

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A name: a variable, a function, a type, a keyword.
    Ident,
    /// A number literal.
    Number,
    /// An operator or punctuation, one to three characters.
    Symbol,
}

/// One token of a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Token {
    /// Its kind.
    pub kind: Kind,
    /// Its text.
    pub text: String,
    /// Its byte range in the file.
    pub start: usize,
    /// One past its last byte.
    pub end: usize,
    /// Its line, from 1.
    pub line: usize,
}

/// The operators GLSL spells with more than one character, longest first.
const SYMBOLS: [&str; 19] = [
    "<<=", ">>=", "&&", "||", "==", "!=", "<=", ">=", "+=", "-=", "*=", "/=", "++", "--", "<<",
    ">>", "^^", "%=", "&=",
];

/// The tokens of `source` that the plain compile sees: comments,
/// preprocessor lines and the lines of inactive `#ifdef`/`#ifndef`/`#if`
/// branches left out (an `#if` expression counts as inactive, so its code
/// is never mutated).
#[must_use]
pub fn active_tokens(source: &str) -> Vec<Token> {
    let mut tokens = Vec::new();
    // Per open conditional: (this branch active, any enclosing active).
    let mut stack: Vec<(bool, bool)> = Vec::new();
    let mut offset = 0;
    let mut in_block_comment = false;
    for (index, raw) in source.split_inclusive('\n').enumerate() {
        let line = index + 1;
        let start = offset;
        offset += raw.len();
        let trimmed = raw.trim_start();
        if !in_block_comment && trimmed.starts_with('#') {
            let words: Vec<&str> = trimmed[1..].split_whitespace().collect();
            let outer = stack.iter().all(|&(a, o)| a && o);
            match words.first().copied() {
                Some("ifdef") => stack.push((false, outer)),
                Some("ifndef") => stack.push((true, outer)),
                Some("if") => stack.push((false, outer)),
                Some("else") => {
                    if let Some(top) = stack.last_mut() {
                        top.0 = !top.0;
                    }
                }
                Some("endif") => {
                    stack.pop();
                }
                _ => {}
            }
            continue;
        }
        let active = stack.iter().all(|&(a, o)| a && o);
        let (found, still_open) = line_tokens(raw, start, line, in_block_comment);
        in_block_comment = still_open;
        if active {
            tokens.extend(found);
        }
    }
    tokens
}

/// The tokens of one line starting at byte `base`, and whether a block
/// comment is still open at its end.
fn line_tokens(raw: &str, base: usize, line: usize, mut in_comment: bool) -> (Vec<Token>, bool) {
    let bytes = raw.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    let token = |kind: Kind, from: usize, to: usize| Token {
        kind,
        text: raw[from..to].to_string(),
        start: base + from,
        end: base + to,
        line,
    };
    while i < bytes.len() {
        if in_comment {
            match raw[i..].find("*/") {
                Some(k) => {
                    i += k + 2;
                    in_comment = false;
                }
                None => return (tokens, true),
            }
            continue;
        }
        let c = bytes[i];
        let rest = &raw[i..];
        if rest.starts_with("//") {
            break;
        }
        if rest.starts_with("/*") {
            in_comment = true;
            i += 2;
        } else if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let n = rest
                .find(|ch: char| !(ch.is_ascii_alphanumeric() || ch == '_'))
                .unwrap_or(rest.len());
            tokens.push(token(Kind::Ident, i, i + n));
            i += n;
        } else if c.is_ascii_digit()
            || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let mut n = 0;
            let b = rest.as_bytes();
            while n < b.len() {
                let ch = b[n];
                let exponent_sign =
                    (ch == b'+' || ch == b'-') && n > 0 && matches!(b[n - 1], b'e' | b'E');
                if ch.is_ascii_alphanumeric() || ch == b'.' || exponent_sign {
                    n += 1;
                } else {
                    break;
                }
            }
            tokens.push(token(Kind::Number, i, i + n));
            i += n;
        } else {
            let n = SYMBOLS
                .iter()
                .find(|s| rest.starts_with(**s))
                .map_or(1, |s| s.len());
            tokens.push(token(Kind::Symbol, i, i + n));
            i += n;
        }
    }
    (tokens, in_comment)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inactive_branches_comments_and_directives_have_no_tokens() {
        let src = "float a = 1.5e-2; // b\n#ifdef M\nfloat b;\n#else\nc *= 2.0;\n#endif\n/* d\n e */ x >= y\n";
        let t: Vec<String> = active_tokens(src).into_iter().map(|t| t.text).collect();
        assert_eq!(
            t,
            ["float", "a", "=", "1.5e-2", ";", "c", "*=", "2.0", ";", "x", ">=", "y"]
        );
    }

    #[test]
    fn spans_and_lines_point_into_the_source() {
        let src = "a\n  bb + 3.0\n";
        let t = active_tokens(src);
        assert_eq!((t[1].line, &src[t[1].start..t[1].end]), (2, "bb"));
        assert_eq!((t[3].line, &src[t[3].start..t[3].end]), (2, "3.0"));
    }
}
