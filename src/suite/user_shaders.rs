//! `phongvk conformance --shaders DIR`: the user's own GLSL port of one of
//! phongvk's programs, compiled at run time with shaderc — the same glslang
//! build as `build.rs` uses (one build of it: see the `build-override`
//! profile in `Cargo.toml`), with the same options
//! ([`crate::glsl_compiler`]).
//!
//! The files `DIR` holds pick the program: `model.vert` and `model.frag`
//! the full model's, `lecture.vert` and `lecture.frag` the lecture's
//! ([`Contract`]). The port must keep that program's interface (locations,
//! descriptors, blocks, specialization constants:
//! [`crate::suite::interface`]), which is checked before anything runs; the
//! lighting inside is theirs to write. Their colour is judged by the raster
//! verdict ([`crate::suite::raster_verdict`]), which needs no taps.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
pub use crate::suite::interface::Contract;

/// A compiled pair of user shaders whose interface is phongvk's.
#[derive(Clone, Debug)]
pub struct UserShaders {
    /// Where they came from.
    pub dir: PathBuf,
    /// Which program they port (picked by their file names).
    pub contract: Contract,
    /// The vertex shader (`model.vert` or `lecture.vert`) as SPIR-V.
    pub vertex: Vec<u8>,
    /// The fragment shader as SPIR-V.
    pub fragment: Vec<u8>,
    /// The kinds of operation their SPIR-V decorates `RelaxedPrecision`.
    pub relaxed: crate::suite::relaxed_precision::Stages,
}

/// Which contract the files in `dir` select: exactly one complete pair.
pub fn contract_of(dir: &Path) -> Result<Contract> {
    std::fs::read_dir(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let present = |name: &str| dir.join(name).is_file();
    let found: Vec<&str> = Contract::ALL
        .iter()
        .flat_map(|c| c.files())
        .filter(|f| present(f))
        .collect();
    let complete: Vec<Contract> = Contract::ALL
        .into_iter()
        .filter(|c| c.files().iter().all(|f| present(f)))
        .collect();
    let expected = Contract::ALL
        .iter()
        .map(|c| {
            let [v, f] = c.files();
            format!("{v} and {f}")
        })
        .collect::<Vec<_>>()
        .join(", or ");
    let reason = match (complete.as_slice(), found.len()) {
        ([one], 2) => return Ok(*one),
        (_, 0) => format!("holds none of the shaders --shaders takes: expected {expected}"),
        ([_, _], _) => format!(
            "holds both pairs ({}): --shaders takes one, {expected}",
            found.join(", ")
        ),
        _ => format!(
            "holds {} but not a pair: expected {expected}",
            found.join(", ")
        ),
    };
    Err(Error::ShaderPort {
        dir: dir.to_path_buf(),
        summary: reason,
        lines: Vec::new(),
    })
}

impl UserShaders {
    /// Picks the contract by the files in `dir`, compiles the pair (an
    /// error names the file, the line and glslang's reason) and checks its
    /// interface (an error lists every mismatch), before anything runs.
    pub fn compile(dir: &Path) -> Result<Self> {
        let contract = contract_of(dir)?;
        let compiler = shaderc::Compiler::new()
            .map_err(|e| Error::Unsupported(format!("shaderc: cannot create a compiler: {e}")))?;
        let stage = |name: &str| -> Result<Vec<u8>> {
            let path = dir.join(name);
            let source = std::fs::read_to_string(&path).map_err(|source| Error::Io {
                path: path.clone(),
                source,
            })?;
            crate::glsl_compiler::compile(&compiler, &path, &source, &[]).map_err(|reason| {
                Error::SceneFile {
                    path: path.clone(),
                    line: None,
                    reason,
                }
            })
        };
        let [vertex_file, fragment_file] = contract.files();
        let vertex = stage(vertex_file)?;
        let fragment = stage(fragment_file)?;
        contract.check(dir, &vertex, &fragment)?;
        let relaxed = crate::suite::relaxed_precision::Stages::of(&vertex, &fragment)?;
        Ok(UserShaders {
            dir: dir.to_path_buf(),
            contract,
            vertex,
            fragment,
            relaxed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder_with(name: &str, files: &[&str]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("phongvk-pair-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        for f in files {
            std::fs::write(dir.join(f), "").unwrap();
        }
        dir
    }

    #[test]
    fn the_files_pick_the_contract() {
        for (files, expected) in [
            (&["model.vert", "model.frag"][..], Some(Contract::Model)),
            (
                &["lecture.frag", "lecture.vert"][..],
                Some(Contract::Lecture),
            ),
            (&["model.vert"][..], None),
            (&["model.vert", "model.frag", "lecture.vert"][..], None),
            (&[][..], None),
        ] {
            let dir = folder_with(&files.len().to_string(), files);
            assert_eq!(contract_of(&dir).ok(), expected, "{files:?}");
            std::fs::remove_dir_all(&dir).ok();
        }
    }

    #[test]
    fn half_a_pair_names_what_was_found_and_what_is_expected() {
        let dir = folder_with("half", &["lecture.frag", "notes.txt"]);
        let message = contract_of(&dir).unwrap_err().to_string();
        assert!(
            message.ends_with(
                "holds lecture.frag but not a pair: expected model.vert and model.frag, or lecture.vert and lecture.frag"
            ),
            "{message}"
        );
        std::fs::remove_dir_all(&dir).ok();
        let both = folder_with(
            "both",
            &["model.vert", "model.frag", "lecture.vert", "lecture.frag"],
        );
        let message = contract_of(&both).unwrap_err().to_string();
        assert!(message.contains("holds both pairs"), "{message}");
        std::fs::remove_dir_all(&both).ok();
    }
}
