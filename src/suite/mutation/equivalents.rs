//! The reviewed list of equivalent mutants: survivors that a person read
//! and found no input could tell apart from the original (`x * 1.0`, a
//! guard's threshold moved where both sides compute the same bits). The
//! model shaders' list is `tests/conformance/mutation/equivalent.txt`,
//! built into the binary; a port brings its own (`--equivalents FILE`).
//!
//! The format is the baselines' (`baseline.rs`): one mutant per line as
//! [`super::Mutant::key`] names it, `file:line:column: mutation`, each
//! under the `#` comment that gives the reason (a comment is the reason of
//! every entry below it up to the next blank line). An entry is honoured
//! only for a mutant that rendered every case bit for bit like the
//! original: one that renders differently is not equivalent, whatever the
//! list says, and stays a survivor with a note.

use std::collections::BTreeMap;
use std::path::Path;

use crate::error::{Error, Result};

/// The model shaders' reviewed list.
pub const MODEL_EQUIVALENTS: &str =
    include_str!("../../../tests/conformance/mutation/equivalent.txt");

/// Each reviewed mutant's key and the reason it is equivalent.
#[derive(Clone, Debug, Default)]
pub struct Equivalents {
    /// Key → reason.
    pub reasons: BTreeMap<String, String>,
}

impl Equivalents {
    /// Reads the list in `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses a list's `text`; errors name `path` and the line.
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let mut reasons = BTreeMap::new();
        let mut reason = String::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() {
                reason.clear();
            } else if let Some(comment) = line.strip_prefix('#') {
                if !reason.is_empty() && !reason.ends_with(' ') {
                    reason.push(' ');
                }
                reason.push_str(comment.trim());
            } else {
                let bad = |why: &str| Error::SceneFile {
                    path: path.to_path_buf(),
                    line: Some(n + 1),
                    reason: why.into(),
                };
                if reason.is_empty() {
                    return Err(bad(
                        "an equivalent mutant needs a # comment above it saying why",
                    ));
                }
                if line.splitn(4, ':').count() < 4 {
                    return Err(bad("expected file:line:column: mutation"));
                }
                if reasons.insert(line.to_string(), reason.clone()).is_some() {
                    return Err(bad("this mutant is listed twice"));
                }
            }
        }
        Ok(Equivalents { reasons })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_model_list_parses_and_each_entry_has_a_reason() {
        let list = Equivalents::parse(MODEL_EQUIVALENTS, Path::new("equivalent.txt"))
            .expect("the shipped list parses");
        assert!(list.reasons.values().all(|r| !r.is_empty()));
    }

    #[test]
    fn an_entry_without_a_reason_is_refused_with_its_line() {
        let e = Equivalents::parse("# ok\na.glsl:1:2: x\n\nb.glsl:3:4: y\n", Path::new("l.txt"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("l.txt") && e.contains('4') && e.contains("comment"),
            "{e}"
        );
    }
}
