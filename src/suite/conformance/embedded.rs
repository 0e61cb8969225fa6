//! The catalog built into the binary, so that `phongvk conformance` runs
//! from any directory and after `cargo install`: every file of
//! `tests/conformance/` (the cases and the per-driver baselines) and the
//! models and textures of `tests/scenes/` the cases name (`build.rs` lists
//! them).
//!
//! A run writes it out beside its reports, in `OUT/catalog/`, with the
//! layout of `tests/` (a case names `../scenes/textures/test-card.png`), so
//! the cases a run judged stay with its reports and every repro line points
//! at a file that exists.

use std::path::{Path, PathBuf};

use super::io;
use crate::error::{Error, Result};

include!(concat!(env!("OUT_DIR"), "/catalog.rs"));

/// The file that marks a folder as one [`write_out`] wrote, so that a later
/// run replaces it and nothing else.
const MARK: &str = ".phongvk-catalog";

/// Writes the embedded catalog under `dir` (replacing what an earlier run
/// left there) and returns the folder of its cases. A `dir` that exists
/// without the mark of an earlier run is left alone, with an error.
pub fn write_out(dir: &Path) -> Result<PathBuf> {
    if dir.exists() {
        if !dir.join(MARK).exists() {
            return Err(Error::InvalidParameter(format!(
                "{} exists and is not a catalog phongvk wrote; the built-in catalog is \
                 written there, so choose another --out (or run a folder with --catalog DIR)",
                dir.display()
            )));
        }
        std::fs::remove_dir_all(dir).map_err(io(dir))?;
    }
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    std::fs::write(dir.join(MARK), "written by phongvk conformance\n").map_err(io(dir))?;
    for (name, bytes) in CATALOG {
        let path = dir.join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(io(parent))?;
        }
        std::fs::write(&path, bytes).map_err(io(&path))?;
    }
    Ok(dir.join("conformance"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_catalog_is_the_source_tree_s() {
        let tests = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
        let cases = CATALOG
            .iter()
            .filter(|(n, _)| n.starts_with("conformance/") && n.ends_with(".toml"))
            .count();
        assert!(cases >= 60, "{cases} cases embedded");
        for (name, bytes) in CATALOG {
            let on_disk = std::fs::read(tests.join(name)).expect(name);
            assert_eq!(&on_disk[..], *bytes, "{name}");
        }
        assert!(CATALOG
            .iter()
            .any(|(n, _)| *n == "scenes/textures/test-card.png"));
    }
}
