//! The reviewed list of equivalent mutants: survivors that a person read
//! and found no input could tell apart from the original (`x * 1.0`, a
//! guard's threshold moved where both sides compute the same bits). The
//! model shaders' list is `tests/conformance/mutation/equivalent.txt`,
//! built into the binary; a port brings its own (`--equivalents FILE`).
//!
//! The format is the baselines' (`baseline.rs`): one mutant per line as
//! [`super::key`] names it, `file: mutation in context` (the mutated
//! token's line with the token marked `«…»`), each under the `#` comment
//! that gives the reason (a comment is the reason of every entry below it
//! up to the next blank line). An entry is honoured only for a mutant that
//! rendered every case bit for bit like the original: one that renders
//! differently is not equivalent, whatever the list says, and stays a
//! survivor with a note. An entry that names no mutant the operators
//! generate for the set is refused before any mutant runs
//! ([`Equivalents::check`]): its line changed, and its review with it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

use super::key::MARK;

/// The model shaders' reviewed list.
pub const MODEL_EQUIVALENTS: &str =
    include_str!("../../../tests/conformance/mutation/equivalent.txt");

/// Where the model's list is, as its errors name it.
pub const MODEL_EQUIVALENTS_PATH: &str = "tests/conformance/mutation/equivalent.txt";

/// One reviewed mutant.
#[derive(Clone, Debug)]
pub struct Entry {
    /// Why it is equivalent.
    pub reason: String,
    /// Its line in the list, from 1.
    pub line: usize,
}

/// Each reviewed mutant's key and why it is equivalent.
#[derive(Clone, Debug, Default)]
pub struct Equivalents {
    /// The list's file, for errors.
    pub path: PathBuf,
    /// Key ([`super::key`]) → entry.
    pub entries: BTreeMap<String, Entry>,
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
        let mut entries = BTreeMap::new();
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
                if !well_formed(line) {
                    return Err(bad(&format!(
                        "expected `file: mutation in context`, the context the mutated token's \
                         line with the token marked {}…{} (as a run prints a candidate \
                         equivalent)",
                        MARK.0, MARK.1
                    )));
                }
                let entry = Entry {
                    reason: reason.clone(),
                    line: n + 1,
                };
                if entries.insert(line.to_string(), entry).is_some() {
                    return Err(bad("this mutant is listed twice"));
                }
            }
        }
        Ok(Equivalents {
            path: path.to_path_buf(),
            entries,
        })
    }

    /// Refuses the list if an entry names none of `keys`, every generated
    /// mutant's: the first such entry by line is named, with the unlisted
    /// mutants making the same change in its file, where its review may
    /// belong now.
    ///
    /// # Errors
    /// [`Error::SceneFile`] with the list's path and the entry's line.
    pub fn check(&self, keys: &[String]) -> Result<()> {
        let known: BTreeSet<&str> = keys.iter().map(String::as_str).collect();
        let mut unmatched: Vec<(&String, &Entry)> = self
            .entries
            .iter()
            .filter(|(k, _)| !known.contains(k.as_str()))
            .collect();
        unmatched.sort_by_key(|(_, e)| e.line);
        let Some((key, entry)) = unmatched.first() else {
            return Ok(());
        };
        // `file: mutation`, what a mutant with another context shares; the
        // ones not listed already are where the review may belong now.
        let change = key.split_once(" in ").map_or(key.as_str(), |(c, _)| c);
        let alike: Vec<&str> = keys
            .iter()
            .filter(|k| k.starts_with(change) && k[change.len()..].starts_with(" in "))
            .filter(|k| !self.entries.contains_key(*k))
            .map(String::as_str)
            .collect();
        let mut reason = format!(
            "`{key}` names no mutant the operators generate for these shaders (its line \
             changed: review it again and list it anew, or drop it)"
        );
        if unmatched.len() > 1 {
            reason.push_str(&format!(
                "; {} more entries of the list name none either",
                unmatched.len() - 1
            ));
        }
        if !alike.is_empty() {
            reason.push_str(&format!(
                "; the mutants making that change now: {}",
                alike
                    .iter()
                    .take(4)
                    .copied()
                    .collect::<Vec<_>>()
                    .join(" | ")
            ));
        }
        Err(Error::SceneFile {
            path: self.path.clone(),
            line: Some(entry.line),
            reason,
        })
    }
}

/// Whether `line` reads `file: mutation in context`, the context with one
/// marked token.
fn well_formed(line: &str) -> bool {
    let Some((file, rest)) = line.split_once(": ") else {
        return false;
    };
    let Some((_, context)) = rest.split_once(" in ") else {
        return false;
    };
    let marked = |c: char| context.matches(c).count() == 1;
    !file.is_empty()
        && !file.contains(char::is_whitespace)
        && marked(MARK.0)
        && marked(MARK.1)
        && context.find(MARK.0) < context.find(MARK.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_model_list_parses_and_each_entry_has_a_reason() {
        let list = Equivalents::parse(MODEL_EQUIVALENTS, Path::new(MODEL_EQUIVALENTS_PATH))
            .expect("the shipped list parses");
        assert!(list.entries.values().all(|e| !e.reason.is_empty()));
    }

    #[test]
    fn an_entry_without_a_reason_is_refused_with_its_line() {
        let e = Equivalents::parse(
            "# ok\na.glsl: `+` → `-` in x = b«+»c;\n\nb.glsl: `*` → `/` in y = b«*»c;\n",
            Path::new("l.txt"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("l.txt:4:") && e.contains("comment"), "{e}");
    }

    #[test]
    fn an_entry_without_its_marked_context_is_refused() {
        for entry in [
            // The former `file:line:column: mutation` form.
            "model.vert:54:16: `-` inserted before `flags`",
            "a.glsl: `+` → `-` in x = b+c;",
            "a.glsl: `+` → `-` in x = «b»«+»c;",
            "a.glsl: `+` → `-`",
        ] {
            let e = Equivalents::parse(&format!("# why\n{entry}\n"), Path::new("l.txt"))
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("l.txt:2:") && e.contains("«"), "{entry}: {e}");
        }
    }

    #[test]
    fn a_mutant_listed_twice_is_refused() {
        let entry = "a.glsl: `+` → `-` in x = b«+»c;";
        let e = Equivalents::parse(
            &format!("# r\n{entry}\n\n# s\n{entry}\n"),
            Path::new("l.txt"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("l.txt:5:") && e.contains("twice"), "{e}");
    }

    #[test]
    fn an_entry_naming_no_generated_mutant_is_refused_with_its_line() {
        let list = Equivalents::parse(
            "# r\na.glsl: `+` → `-` in x = b«+»c;\nz.glsl: `+` → `-` in w«+»c;\n\n# s\n\
             a.glsl: `+` → `-` in x = d«+»c;\n",
            Path::new("l.txt"),
        )
        .expect("parses");
        let generated = [
            "a.glsl: `+` → `-` in x = d«+»c;".to_string(),
            "a.glsl: `+` → `-` in y = b«+»c;".to_string(),
            "a.glsl: `-` inserted before `b` in y = «b»+c;".to_string(),
        ];
        let e = list.check(&generated).unwrap_err().to_string();
        assert!(
            e.starts_with("l.txt:2: `a.glsl: `+` → `-` in x = b«+»c;`")
                && e.contains("1 more entries")
                && e.contains("now: a.glsl: `+` → `-` in y = b«+»c;")
                && !e.contains("inserted"),
            "{e}"
        );
        // With the mutants it names generated, it stands.
        let mut all = generated.to_vec();
        all.push("a.glsl: `+` → `-` in x = b«+»c;".into());
        all.push("z.glsl: `+` → `-` in w«+»c;".into());
        list.check(&all).expect("every entry names one");
    }
}
