//! The run's reports in the report folder: `summary.txt` (the text the
//! command prints), `report.json` (the [`Run`]: the device, the baseline and
//! every case) and `junit.xml` (for CI).

use std::path::Path;

use crate::error::{Error, Result};

use super::junit;
use super::summary;
use super::{io, Run};

/// Writes the three reports of `run` into `out`.
pub fn write(out: &Path, run: &Run) -> Result<()> {
    let text = summary::summary(run);
    std::fs::write(out.join("summary.txt"), &text).map_err(io(out))?;
    let json = serde_json::to_string_pretty(run).map_err(|e| Error::Encode {
        path: out.join("report.json"),
        reason: e.to_string(),
    })?;
    std::fs::write(out.join("report.json"), json).map_err(io(out))?;
    std::fs::write(out.join("junit.xml"), junit::xml(run)).map_err(io(out))?;
    Ok(())
}
