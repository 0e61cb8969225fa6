//! Baselines of expected failures, as Mesa's CI keeps them for deqp-runner:
//! a run on a driver with known bugs stays green while every new failure,
//! and every fixed one, still fails it.
//!
//! A baseline file (`--baseline FILE`) holds one line per case expected not
//! to pass, `case-name,Fail` or `case-name,Crash`, each under a `#` comment
//! that gives the reason, the spec clause and the repro; blank lines and
//! other comments are free. A case the file does not name is expected to
//! pass. Each case's [`Status`] is its result beside its expectation, and
//! the run passes only when every status [`Status::matches`]: an unexpected
//! pass fails it too, since the baseline is then stale.
//!
//! A **Crash** is a case that stopped before its verdict: an error from the
//! driver or the run (the device lost, a file unreadable) or a panic. A
//! **Fail** is a verdict that found failing pixels, validation messages or
//! renders that differ. A **NotSupported** case (deqp's status for it) needs
//! an optional feature or a limit the device lacks, named in its details:
//! it is counted apart and never fails the run, as on every conformant
//! device a case that cannot run is no verdict on the device.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};

/// What a case did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Outcome {
    /// Every check held.
    #[default]
    Pass,
    /// A check failed.
    Fail,
    /// The case stopped before its verdict.
    Crash,
    /// The device lacks a feature or limit the case needs (named).
    NotSupported,
}

/// A case's result beside its expectation, in deqp-runner's words.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Status {
    /// Expected to pass, and passed.
    #[default]
    Pass,
    /// Expected to pass (or to crash), and failed.
    Fail,
    /// Expected to pass (or to fail), and crashed.
    Crash,
    /// Expected to fail, and failed; or expected to crash, and crashed.
    ExpectedFail,
    /// Expected to fail or crash, and passed: the baseline is stale.
    UnexpectedPass,
    /// The device cannot run the case (a feature or limit it lacks):
    /// counted apart, whatever the baseline expects.
    NotSupported,
}

impl Status {
    /// The status of a case whose result was `outcome` where the baseline
    /// expects `expected`.
    #[must_use]
    pub fn of(outcome: Outcome, expected: Outcome) -> Self {
        match (outcome, expected) {
            (Outcome::NotSupported, _) => Status::NotSupported,
            (Outcome::Pass, Outcome::Pass) => Status::Pass,
            (Outcome::Pass, _) => Status::UnexpectedPass,
            (a, b) if a == b => Status::ExpectedFail,
            (Outcome::Fail, _) => Status::Fail,
            (Outcome::Crash, _) => Status::Crash,
        }
    }

    /// Whether the result is what the baseline expects.
    #[must_use]
    pub fn matches(self) -> bool {
        matches!(
            self,
            Status::Pass | Status::ExpectedFail | Status::NotSupported
        )
    }
}

/// One entry of a baseline.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    /// What the case is expected to do.
    pub expected: Outcome,
    /// The comment above the entry: the reason, clause and repro.
    pub reason: String,
    /// Its line in the file.
    pub line: usize,
}

/// A parsed baseline file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Baseline {
    /// The cases expected not to pass.
    pub entries: BTreeMap<String, Entry>,
}

impl Baseline {
    /// Reads `path`; every case it names must be one of `cases`.
    pub fn read(path: &Path, cases: &[String]) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(path, &text, cases)
    }

    /// Parses `text`, read from `path`.
    pub fn parse(path: &Path, text: &str, cases: &[String]) -> Result<Self> {
        let bad = |line: usize, reason: String| Error::SceneFile {
            path: path.to_path_buf(),
            line: Some(line),
            reason,
        };
        let mut entries = BTreeMap::new();
        let mut comment: Vec<&str> = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let trimmed = raw.trim();
            if trimmed.is_empty() {
                comment.clear();
                continue;
            }
            if let Some(c) = trimmed.strip_prefix('#') {
                comment.push(c.trim());
                continue;
            }
            let Some((name, status)) = trimmed.split_once(',') else {
                return Err(bad(
                    line,
                    format!("`{trimmed}` is not `case-name,Fail` or `case-name,Crash`"),
                ));
            };
            let (name, status) = (name.trim(), status.trim());
            let expected = match status {
                "Fail" => Outcome::Fail,
                "Crash" => Outcome::Crash,
                other => {
                    return Err(bad(
                        line,
                        format!("`{name}`: status `{other}` is not `Fail` or `Crash`"),
                    ))
                }
            };
            if !cases.iter().any(|c| c == name) {
                return Err(bad(line, format!("no case `{name}` in the catalog")));
            }
            if comment.is_empty() {
                return Err(bad(
                    line,
                    format!(
                        "`{name},{status}` has no `#` comment above it giving the reason, \
                         the spec clause and the repro"
                    ),
                ));
            }
            let entry = Entry {
                expected,
                reason: comment.join(" "),
                line,
            };
            if let Some(first) = entries.insert(name.to_string(), entry) {
                return Err(bad(
                    line,
                    format!("`{name}` is already named on line {}", first.line),
                ));
            }
            comment.clear();
        }
        Ok(Baseline { entries })
    }

    /// What the baseline expects of `case`, and why.
    #[must_use]
    pub fn expected(&self, case: &str) -> (Outcome, Option<&str>) {
        match self.entries.get(case) {
            Some(e) => (e.expected, Some(e.reason.as_str())),
            None => (Outcome::Pass, None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cases() -> Vec<String> {
        vec!["a".into(), "b".into(), "c".into()]
    }

    fn parse(text: &str) -> Result<Baseline> {
        Baseline::parse(Path::new("base.txt"), text, &cases())
    }

    #[test]
    fn entries_carry_their_comment() {
        let b =
            parse("# header\n\n# why a fails\n# clause\na,Fail\n# b crashes\nb,Crash\n").unwrap();
        assert_eq!(b.expected("a"), (Outcome::Fail, Some("why a fails clause")));
        assert_eq!(b.expected("b"), (Outcome::Crash, Some("b crashes")));
        assert_eq!(b.expected("c"), (Outcome::Pass, None));
    }

    #[test]
    fn malformed_lines_name_the_file_and_line() {
        for (text, line, words) in [
            ("# x\na Fail\n", 2, "is not `case-name,Fail`"),
            ("# x\na,Flake\n", 2, "status `Flake`"),
            ("# x\nzz,Fail\n", 2, "no case `zz`"),
            ("\n\na,Fail\n", 3, "no `#` comment"),
            ("# x\na,Fail\n# y\na,Crash\n", 4, "already named on line 2"),
        ] {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(&format!("base.txt:{line}")), "{e}");
            assert!(e.contains(words), "{e}");
        }
    }

    #[test]
    fn every_result_beside_every_expectation() {
        use Outcome::{Crash, Fail, Pass};
        let table = [
            (Pass, Pass, Status::Pass),
            (Fail, Pass, Status::Fail),
            (Crash, Pass, Status::Crash),
            (Fail, Fail, Status::ExpectedFail),
            (Crash, Crash, Status::ExpectedFail),
            (Pass, Fail, Status::UnexpectedPass),
            (Pass, Crash, Status::UnexpectedPass),
            (Crash, Fail, Status::Crash),
            (Fail, Crash, Status::Fail),
        ];
        for (outcome, expected, status) in table {
            assert_eq!(
                Status::of(outcome, expected),
                status,
                "{outcome:?} vs {expected:?}"
            );
            let ok = matches!(status, Status::Pass | Status::ExpectedFail);
            assert_eq!(status.matches(), ok);
        }
    }
}
