//! What the reviewed list of equivalent mutants ([`super::equivalents`])
//! calls a mutant: `file: mutation in context`, the context being the
//! mutated token's source line with the token marked `«…»`, e.g.
//!
//! ```text
//! model.vert: `-` inserted before `flags` in back = «flags».y != 0 ? shade(vertPos, -normal) : front;
//! ```
//!
//! **Why the line's text, not its number.** A `file:line:column` key goes
//! stale at any edit above the token, silently, or comes to name another
//! mutant; the line's own tokens change only when that line does, which is
//! when its review should be redone. Text is what a reviewer reads and
//! greps for, so no hash.
//!
//! The context is built from the tokens the plain compile sees
//! ([`super::tokens::active_tokens`]): comments, indentation and runs of
//! white space do not count (two tokens are written apart by one space
//! where the source separates them at all, together where it does not), so
//! a comment added or realigned on the line leaves the key alone.
//!
//! **Unique over every generated mutant.** Where two mutants of a set would
//! get the same key (the same change on two identical lines), their
//! contexts widen by one line that has tokens above and below at a time,
//! until the keys differ; [`keys`] refuses a set in which even whole files
//! cannot tell two apart. So an entry names at most one mutant, and one
//! that names none is a stale review ([`super::Equivalents::check`]).

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::error::{Error, Result};

use super::operators::Edit;
use super::tokens::{active_tokens, Token};

/// The marks around the mutated token in a context: not GLSL, whose code
/// is ASCII, so the mark cannot be mistaken for source.
pub const MARK: (char, char) = ('«', '»');

/// A file's tokens and the lines that have any, to build contexts from.
struct FileTokens {
    tokens: Vec<Token>,
    /// The lines with at least one token, ascending.
    lines: Vec<usize>,
}

impl FileTokens {
    fn of(text: &str) -> Self {
        let tokens = active_tokens(text);
        let mut lines: Vec<usize> = tokens.iter().map(|t| t.line).collect();
        lines.dedup();
        FileTokens { tokens, lines }
    }
}

/// Where one edit's key is built from: its file, its token and the line
/// (an index into [`FileTokens::lines`]) the token is on.
struct Site {
    file: usize,
    token: usize,
    line: usize,
}

/// The key of each of `edits` (an edit of file `edits[i].0` of `files`, as
/// `(name, text)`), in order, each unique among them.
///
/// # Errors
/// An edit that does not replace exactly one token (the operators never
/// make one), or two edits that no context within their file tells apart
/// (only a set with the same file twice has those), named both.
pub fn keys(files: &[(String, String)], edits: &[(usize, Edit)]) -> Result<Vec<String>> {
    let tokens: Vec<FileTokens> = files.iter().map(|(_, text)| FileTokens::of(text)).collect();
    let sites = edits
        .iter()
        .map(|(f, e)| site(&files[*f].0, &tokens[*f], *f, e))
        .collect::<Result<Vec<Site>>>()?;
    // Lines of context added above and below, per edit.
    let mut widths = vec![0usize; edits.len()];
    loop {
        let keys: Vec<String> = edits
            .iter()
            .zip(&sites)
            .zip(&widths)
            .map(|(((_, e), s), &w)| key(&files[s.file].0, &tokens[s.file], s, w, e))
            .collect();
        let mut by_key: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
        for (i, k) in keys.iter().enumerate() {
            by_key.entry(k).or_default().push(i);
        }
        let clashes: Vec<Vec<usize>> = by_key.into_values().filter(|v| v.len() > 1).collect();
        if clashes.is_empty() {
            return Ok(keys);
        }
        for clash in clashes {
            let mut widened = false;
            for &i in &clash {
                let s = &sites[i];
                let last = tokens[s.file].lines.len() - 1;
                if widths[i] < s.line || s.line + widths[i] < last {
                    widths[i] += 1;
                    widened = true;
                }
            }
            if !widened {
                let (a, b) = (clash[0], clash[1]);
                let at = |i: usize| {
                    let s = &sites[i];
                    format!(
                        "#{i} ({}:{})",
                        files[s.file].0, tokens[s.file].tokens[s.token].line
                    )
                };
                return Err(Error::SceneFile {
                    path: PathBuf::from(&files[sites[a].file].0),
                    line: Some(tokens[sites[a].file].tokens[sites[a].token].line),
                    reason: format!(
                        "mutants {} and {} would have the same equivalent-list key even with \
                         their whole files as context: {}",
                        at(a),
                        at(b),
                        keys[a]
                    ),
                });
            }
        }
    }
}

/// The token `edit` replaces, in `file`'s `tokens`.
fn site(name: &str, tokens: &FileTokens, file: usize, edit: &Edit) -> Result<Site> {
    let token = tokens
        .tokens
        .iter()
        .position(|t| t.start == edit.start && t.end == edit.end)
        .ok_or_else(|| Error::SceneFile {
            path: PathBuf::from(name),
            line: Some(edit.line),
            reason: format!(
                "the mutation {} does not replace one whole token, so it has no context to be \
                 listed by",
                edit.description
            ),
        })?;
    let line = tokens
        .lines
        .binary_search(&tokens.tokens[token].line)
        .unwrap_or_default();
    Ok(Site { file, token, line })
}

/// `file: mutation in context`, the context `width` lines with tokens
/// above and below the site's line and the site's token marked.
fn key(name: &str, tokens: &FileTokens, site: &Site, width: usize, edit: &Edit) -> String {
    let first = tokens.lines[site.line.saturating_sub(width)];
    let last = tokens.lines[(site.line + width).min(tokens.lines.len() - 1)];
    let mut context = String::new();
    let mut previous: Option<&Token> = None;
    for (i, t) in tokens.tokens.iter().enumerate() {
        if t.line < first || t.line > last {
            continue;
        }
        // Apart in the source (white space, a comment, a line break): one
        // space; touching: none.
        if previous.is_some_and(|p| p.end != t.start) {
            context.push(' ');
        }
        if i == site.token {
            context.push(MARK.0);
            context.push_str(&t.text);
            context.push(MARK.1);
        } else {
            context.push_str(&t.text);
        }
        previous = Some(t);
    }
    format!("{name}: {} in {context}", edit.description)
}

#[cfg(test)]
mod tests {
    use super::super::generate;
    use super::*;

    /// The keys of every mutant of `files` (`(name, text)`), as a run
    /// builds them.
    fn keys_of(files: &[(&str, &str)]) -> Result<Vec<String>> {
        let files: Vec<(String, String)> = files
            .iter()
            .map(|(n, t)| ((*n).to_string(), (*t).to_string()))
            .collect();
        generate(&files).map(|g| g.keys)
    }

    #[test]
    fn a_key_is_the_line_with_the_token_marked_and_spacing_normalised() {
        let keys = keys_of(&[("a.frag", "x =  b+c;   // why\ny = d;\n")]).expect("keys");
        assert!(
            keys.contains(&"a.frag: `+` → `-` in x = b«+»c;".to_string()),
            "{keys:?}"
        );
    }

    #[test]
    fn identical_lines_widen_until_their_keys_differ() {
        let keys =
            keys_of(&[("a.frag", "u = 1;\nx = b + c;\nv = 2;\nx = b + c;\n")]).expect("keys");
        let plus: Vec<&String> = keys.iter().filter(|k| k.contains("«+»")).collect();
        assert_eq!(
            plus,
            [
                "a.frag: `+` → `-` in u = 1; x = b «+» c; v = 2;",
                "a.frag: `+` → `-` in v = 2; x = b «+» c;",
            ],
            "{keys:?}"
        );
        // The others keep their one line.
        assert!(keys.contains(&"a.frag: `1` → `2` in u = «1»;".to_string()));
    }

    #[test]
    fn two_mutants_no_context_tells_apart_are_refused_naming_both() {
        let e = keys_of(&[("a.frag", "x = b + c;\n"), ("a.frag", "x = b + c;\n")])
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("a.frag:1:") && e.contains("(a.frag:1) and #") && e.contains("«"),
            "{e}"
        );
    }
}
