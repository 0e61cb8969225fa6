//! One pixel that failed a check: what every check reports (the lecture's
//! cross-check and both verdicts of the suite), with where it is and why.

use std::fmt;

/// One pixel that failed, with everything needed to reproduce it.
#[derive(Clone, Debug)]
pub struct PixelFailure {
    /// Column.
    pub x: u32,
    /// Row (0 at the top).
    pub y: u32,
    /// What failed.
    pub reason: String,
}

impl fmt::Display for PixelFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {}): {}", self.x, self.y, self.reason)
    }
}
