//! `phongvk conformance --shaders DIR`: the user's own GLSL port of the
//! model's shaders, compiled at run time with shaderc — the same glslang
//! build as `build.rs` uses (one build of it: see the `build-override`
//! profile in `Cargo.toml`), with the same options
//! ([`crate::glsl_compiler`]).
//!
//! `DIR` holds `model.vert` and `model.frag`, which must keep the interface
//! of `glsl/model.vert` and `glsl/model.frag` (locations, set 0 bindings 0
//! and 1 with the `Object` and `Frame` blocks, set 1 binding 0 the texture,
//! specialization constant 0 = shading); the lighting inside is theirs to
//! write. Their colour is judged by the raster verdict
//! ([`crate::suite::raster_verdict`]), which needs no taps.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// A compiled pair of user shaders.
#[derive(Clone, Debug)]
pub struct UserShaders {
    /// Where they came from.
    pub dir: PathBuf,
    /// Which interface they keep.
    pub contract: crate::suite::interface::Contract,
    /// `model.vert` as SPIR-V.
    pub vertex: Vec<u8>,
    /// `model.frag` as SPIR-V.
    pub fragment: Vec<u8>,
    /// The kinds of operation their SPIR-V decorates `RelaxedPrecision`.
    pub relaxed: crate::suite::relaxed_precision::Stages,
}

impl UserShaders {
    /// Compiles `dir/model.vert` and `dir/model.frag`; an error names the
    /// file, the line and glslang's reason.
    pub fn compile(dir: &Path) -> Result<Self> {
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
        let contract = if dir.join("lecture.vert").exists() {
            crate::suite::interface::Contract::Lecture
        } else {
            crate::suite::interface::Contract::Model
        };
        let (vertex, fragment) = match contract {
            crate::suite::interface::Contract::Lecture => {
                (stage("lecture.vert")?, stage("lecture.frag")?)
            }
            crate::suite::interface::Contract::Model => {
                (stage("model.vert")?, stage("model.frag")?)
            }
        };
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
