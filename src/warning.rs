//! Warnings: what a reader or a render had to guess, repair or drop, and
//! what it did instead. The work goes on; the CLI prints each warning as one
//! line on stderr, and `--strict` turns the first into an error.
//!
//! A file with the same oddity on many lines (a thousand `l` lines, every
//! material's `Ns 0.0` clamped) gets one warning, at the first line, with the
//! count of the others: [`Warnings::push`] merges by file and message.

use std::fmt;
use std::path::{Path, PathBuf};

/// One thing that was odd, where it was, and what was done about it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// The file it is about (or the output file, for a render's warnings).
    pub file: PathBuf,
    /// The 1-based line of its first occurrence, where there is one.
    pub line: Option<usize>,
    /// What was odd and what was done, e.g. "`l` (a polyline) is not drawn; ignored".
    pub message: String,
    /// How many more lines had the same oddity.
    pub more: usize,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}: {}", self.file.display(), self.message)?,
            None => write!(f, "{}: {}", self.file.display(), self.message)?,
        }
        match self.more {
            0 => Ok(()),
            1 => write!(f, " (and on 1 more line)"),
            n => write!(f, " (and on {n} more lines)"),
        }
    }
}

/// The warnings of one piece of work, in the order they arose.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Warnings(Vec<Warning>);

impl Warnings {
    /// No warnings yet.
    #[must_use]
    pub fn new() -> Self {
        Warnings(Vec::new())
    }

    /// Adds a warning; one with the same file and message as an earlier one
    /// only counts as one more line of it.
    pub fn push(&mut self, file: &Path, line: Option<usize>, message: impl Into<String>) {
        self.add(Warning {
            file: file.to_path_buf(),
            line,
            message: message.into(),
            more: 0,
        });
    }

    /// Appends another list's warnings, merged as [`Warnings::push`] does.
    pub fn extend(&mut self, other: Warnings) {
        other.0.into_iter().for_each(|w| self.add(w));
    }

    /// The one merging rule: the same file and message count as more lines
    /// of the first (the new one's own repeats included).
    fn add(&mut self, w: Warning) {
        match self
            .0
            .iter_mut()
            .find(|s| s.file == w.file && s.message == w.message)
        {
            Some(seen) => seen.more += 1 + w.more,
            None => self.0.push(w),
        }
    }

    /// The warnings, in order.
    #[must_use]
    pub fn as_slice(&self) -> &[Warning] {
        &self.0
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// How many distinct warnings.
    #[must_use]
    pub fn len(&self) -> usize {
        self.0.len()
    }
}

impl<'a> IntoIterator for &'a Warnings {
    type Item = &'a Warning;
    type IntoIter = std::slice::Iter<'a, Warning>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeats_merge_into_the_first_line_with_a_count() {
        let mut w = Warnings::new();
        let f = Path::new("a.obj");
        w.push(f, Some(3), "`l` is not drawn");
        w.push(f, Some(9), "`l` is not drawn");
        w.push(f, Some(10), "`l` is not drawn");
        w.push(Path::new("b.obj"), Some(1), "`l` is not drawn");
        w.push(f, None, "other");
        assert_eq!(w.len(), 3);
        assert_eq!(
            w.as_slice()[0].to_string(),
            "a.obj:3: `l` is not drawn (and on 2 more lines)"
        );
        assert_eq!(w.as_slice()[1].to_string(), "b.obj:1: `l` is not drawn");
        assert_eq!(w.as_slice()[2].to_string(), "a.obj: other");
        let mut all = Warnings::new();
        all.push(f, Some(1), "`l` is not drawn");
        all.extend(w);
        assert_eq!(all.as_slice()[0].more, 3);
    }
}
