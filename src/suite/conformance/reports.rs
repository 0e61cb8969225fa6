//! The run's reports in the report folder: `summary.txt` (the text the
//! command prints), `report.json` (every [`CaseOutcome`]) and `junit.xml`
//! (for CI).

use std::path::Path;

use crate::error::{Error, Result};

use super::junit;
use super::summary;
use super::{io, CaseOutcome};

/// Writes the three reports of `outcomes` into `out`.
pub fn write(out: &Path, outcomes: &[CaseOutcome]) -> Result<()> {
    let text = summary::summary(outcomes);
    std::fs::write(out.join("summary.txt"), &text).map_err(io(out))?;
    let json = serde_json::to_string_pretty(outcomes).map_err(|e| Error::Encode {
        path: out.join("report.json"),
        reason: e.to_string(),
    })?;
    std::fs::write(out.join("report.json"), json).map_err(io(out))?;
    std::fs::write(out.join("junit.xml"), junit::xml(outcomes)).map_err(io(out))?;
    Ok(())
}
