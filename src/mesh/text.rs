//! How an OBJ or MTL file's bytes become text.
//!
//! Files are written by a hundred exporters, many on Windows, many old. The
//! reader takes what the widely used loaders take:
//!
//! - **UTF-8**, with or without a byte-order mark (the mark is dropped);
//! - **UTF-16** (big- or little-endian) when the file starts with its
//!   byte-order mark; a warning says so, since few tools expect it;
//! - **bytes that are not UTF-8** on a line (a material name `Terraind\xe6k`
//!   from a Latin-1 system): that line is read as **Windows-1252**, the
//!   superset of Latin-1 that Windows wrote. The rule is the same for the OBJ
//!   and for its MTL files, so a name written in one encoding in both still
//!   matches. Each file warns once, at its first such line.
//!
//! Lines end at `\n`, `\r\n` or a lone `\r` (classic Mac OS); the text given
//! back ends each line with `\n` or `\r\n` (a file wholly UTF-8 without a
//! lone `\r` is given back as it is) and keeps the line count, so line
//! numbers in messages are the file's own.

use std::borrow::Cow;

/// A file's text, and how it was decoded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Decoded<'a> {
    /// The lines, each ending in `\n` or `\r\n` (the last may have no end):
    /// the file's own bytes where they are already that (no copy).
    pub text: Cow<'a, str>,
    /// `"UTF-8"`, `"UTF-16BE"` or `"UTF-16LE"`.
    pub encoding: &'static str,
    /// The 1-based lines that were not UTF-8 and were read as Windows-1252.
    pub legacy_lines: Vec<usize>,
}

impl Decoded<'_> {
    /// What a warning should say about the decoding, if anything: the line
    /// and the sentence.
    #[must_use]
    pub fn warning(&self) -> Option<(Option<usize>, String)> {
        if self.encoding != "UTF-8" {
            return Some((
                None,
                format!(
                    "read as {} (the file starts with its byte-order mark)",
                    self.encoding
                ),
            ));
        }
        let first = *self.legacy_lines.first()?;
        let others = self.legacy_lines.len() - 1;
        Some((
            Some(first),
            format!(
                "not UTF-8; read as Windows-1252 (Latin-1){}",
                match others {
                    0 => String::new(),
                    n => format!(", as are {n} later line(s) with the same bytes"),
                }
            ),
        ))
    }
}

/// Decodes a whole file (see the module docs). Never fails: UTF-16 with an
/// unpaired surrogate gets U+FFFD there, as every decoder does.
#[must_use]
pub fn decode(bytes: &[u8]) -> Decoded<'_> {
    if let Some((encoding, bom)) = encoding_rs::Encoding::for_bom(bytes) {
        if encoding != encoding_rs::UTF_8 {
            let (text, _) = encoding.decode_without_bom_handling(&bytes[bom..]);
            return Decoded {
                text: Cow::Owned(normalise_line_ends(&text)),
                encoding: encoding.name(),
                legacy_lines: Vec::new(),
            };
        }
        return decode_lines(&bytes[bom..]);
    }
    decode_lines(bytes)
}

/// UTF-8 line by line, a line that is not UTF-8 read as Windows-1252.
fn decode_lines(bytes: &[u8]) -> Decoded<'_> {
    // The common case in one pass: all UTF-8 and no lone `\r`. `\n` and
    // `\r\n` are both line ends to every reader after this one.
    if let Ok(text) = std::str::from_utf8(bytes) {
        // Most files have no `\r` at all: one fast search settles it.
        let lone_cr = memchr::memchr_iter(b'\r', bytes).any(|i| bytes.get(i + 1) != Some(&b'\n'));
        if !lone_cr {
            return Decoded {
                text: Cow::Borrowed(text),
                encoding: "UTF-8",
                legacy_lines: Vec::new(),
            };
        }
    }
    let mut text = String::with_capacity(bytes.len() + 1);
    let mut legacy_lines = Vec::new();
    for (index, line) in split_lines(bytes).enumerate() {
        let decoded: Cow<str> = match std::str::from_utf8(line) {
            Ok(line) => Cow::Borrowed(line),
            Err(_) => {
                legacy_lines.push(index + 1);
                encoding_rs::WINDOWS_1252
                    .decode_without_bom_handling(line)
                    .0
            }
        };
        text.push_str(&decoded);
        text.push('\n');
    }
    Decoded {
        text: Cow::Owned(text),
        encoding: "UTF-8",
        legacy_lines,
    }
}

/// The lines of `bytes`, split at `\n`, `\r\n` or a lone `\r`, without their
/// ends. A final line end does not start another line.
fn split_lines(bytes: &[u8]) -> impl Iterator<Item = &[u8]> {
    let mut rest = bytes;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        let end = rest.iter().position(|&b| b == b'\n' || b == b'\r');
        let Some(end) = end else {
            let line = rest;
            rest = &[];
            return Some(line);
        };
        let line = &rest[..end];
        let width = if rest[end] == b'\r' && rest.get(end + 1) == Some(&b'\n') {
            2
        } else {
            1
        };
        rest = &rest[end + width..];
        Some(line)
    })
}

/// The same line split for text already decoded (UTF-16).
fn normalise_line_ends(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 1);
    for line in split_lines(text.as_bytes()) {
        // Splitting at ASCII bytes keeps every piece valid UTF-8.
        out.push_str(std::str::from_utf8(line).unwrap_or_default());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf8_with_and_without_its_mark_reads_the_same() {
        let plain = decode(b"v 1 2 3\r\nf 1 1 1");
        let marked = decode(b"\xEF\xBB\xBFv 1 2 3\r\nf 1 1 1");
        assert_eq!(plain, marked);
        // Wholly UTF-8 with no lone `\r`: the text as it is.
        assert_eq!(plain.text, "v 1 2 3\r\nf 1 1 1");
        assert_eq!(plain.warning(), None);
    }

    #[test]
    fn utf16_with_a_mark_is_decoded_and_said() {
        let text = "# Vertices\r\nv 0.5 -0.5 1\r\nusemtl Terraindæk\r\n";
        let be: Vec<u8> = [0xFE, 0xFF]
            .into_iter()
            .chain(text.encode_utf16().flat_map(u16::to_be_bytes))
            .collect();
        let le: Vec<u8> = [0xFF, 0xFE]
            .into_iter()
            .chain(text.encode_utf16().flat_map(u16::to_le_bytes))
            .collect();
        for (bytes, name) in [(be, "UTF-16BE"), (le, "UTF-16LE")] {
            let d = decode(&bytes);
            assert_eq!(d.text, "# Vertices\nv 0.5 -0.5 1\nusemtl Terraindæk\n");
            assert_eq!(d.encoding, name);
            assert!(d.warning().is_some_and(|(_, w)| w.contains(name)));
        }
    }

    #[test]
    fn latin1_lines_read_as_windows_1252_and_match_their_utf8_spelling() {
        // regr01.obj: `usemtl Terraind\xe6k`; 0x80 is the euro sign in 1252.
        let d = decode(b"g a\nusemtl Terraind\xe6k\n# \x80 \x93q\x94\nusemtl Terraind\xc3\xa6k\n");
        assert_eq!(
            d.text,
            "g a\nusemtl Terraindæk\n# € “q”\nusemtl Terraindæk\n"
        );
        assert_eq!(d.legacy_lines, vec![2, 3]);
        let (line, message) = d.warning().expect("a warning");
        assert_eq!(line, Some(2));
        assert!(
            message.contains("Windows-1252") && message.contains("1 later"),
            "{message}"
        );
    }

    #[test]
    fn line_ends_of_every_system_keep_the_line_numbers() {
        assert_eq!(decode(b"a\rb\r\nc\nd").text, "a\nb\nc\nd\n");
        assert_eq!(decode(b"a\n\n").text, "a\n\n");
        assert_eq!(decode(b"").text, "");
    }
}
