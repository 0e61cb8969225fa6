//! The interface of a user's shader port (`phongvk conformance --shaders
//! DIR`), checked against what phongvk provides before anything runs.
//!
//! A port with the wrong interface otherwise crashes the driver (a
//! descriptor the pipeline layout lacks), fails every case with raw
//! validation messages (an input no output writes), or renders and fails
//! with pixel codes only (a reordered block). Here every mismatch is one
//! line in the user's words, all of them together, and the run stops
//! before a pipeline exists.
//!
//! - [`types`]: the interface's types, spelled as GLSL spells them;
//! - [`reflect`]: the interface read out of SPIR-V words;
//! - [`contract`]: what phongvk's two programs provide and expect;
//! - [`compare`]: the one against the other, one line per mismatch.

pub mod compare;
pub mod contract;
pub mod reflect;
pub mod types;

use std::path::Path;

use crate::error::{Error, Result};

/// Which of phongvk's programs a port is a port of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contract {
    /// The full model: `model.vert`, `model.frag` (`glsl/model.*`).
    Model,
    /// The lecture program: `lecture.vert`, `lecture.frag` (`glsl/lecture.*`).
    Lecture,
}

impl Contract {
    /// Both, in the order a folder is searched.
    pub const ALL: [Contract; 2] = [Contract::Model, Contract::Lecture];

    /// What the run says it found.
    #[must_use]
    pub fn describe(&self) -> &'static str {
        match self {
            Contract::Model => "the model's interface (model.vert, model.frag)",
            Contract::Lecture => "the lecture's interface (lecture.vert, lecture.frag)",
        }
    }

    /// The interface itself.
    #[must_use]
    pub fn interface(&self) -> &'static contract::Interface {
        match self {
            Contract::Model => &contract::MODEL,
            Contract::Lecture => &contract::LECTURE_PROGRAM,
        }
    }

    /// The vertex and fragment shaders' file names.
    #[must_use]
    pub fn files(&self) -> [&'static str; 2] {
        let i = self.interface();
        [i.vertex_file, i.fragment_file]
    }

    /// Every mismatch of the SPIR-V pair with this contract, one line each;
    /// empty when the port keeps the interface.
    #[must_use]
    pub fn mismatches(&self, vertex: &[u8], fragment: &[u8]) -> Vec<String> {
        let [vert_file, frag_file] = self.files();
        let (v, f) = (reflect::read(vertex), reflect::read(fragment));
        match (v, f) {
            (Ok(v), Ok(f)) => compare::mismatches(self.interface(), &v, &f),
            (v, f) => [(vert_file, v.err()), (frag_file, f.err())]
                .into_iter()
                .filter_map(|(file, e)| e.map(|e| format!("{file}: not SPIR-V: {e}")))
                .collect(),
        }
    }

    /// [`mismatches`](Self::mismatches) as the error that stops the run,
    /// naming `dir`.
    pub fn check(&self, dir: &Path, vertex: &[u8], fragment: &[u8]) -> Result<()> {
        let lines = self.mismatches(vertex, fragment);
        if lines.is_empty() {
            return Ok(());
        }
        Err(Error::ShaderPort {
            dir: dir.to_path_buf(),
            summary: format!(
                "the shaders do not keep {}: {} mismatch(es), so no case was run",
                self.describe(),
                lines.len()
            ),
            lines,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vulkan::shaders;

    /// The contract cannot drift from phongvk's own shaders: the plain
    /// (not TAPS or DIAG) SPIR-V `build.rs` embeds keeps both.
    #[test]
    fn phongvks_own_shaders_keep_both_contracts() {
        assert_eq!(
            Contract::Model.mismatches(shaders::MODEL_VERT, shaders::MODEL_FRAG),
            Vec::<String>::new()
        );
        assert_eq!(
            Contract::Lecture.mismatches(shaders::LECTURE_VERT, shaders::LECTURE_FRAG),
            Vec::<String>::new()
        );
    }

    /// The table of constants is the host's: as many as
    /// `FrameConstants::constants` writes, ids 0.., and named and typed as
    /// phongvk's shaders declare them.
    #[test]
    fn the_constants_are_the_ones_the_host_writes() {
        let specs = contract::MODEL.spec_constants;
        assert_eq!(specs.len(), contract::host_constant_count());
        for (i, s) in specs.iter().enumerate() {
            assert_eq!(s.id as usize, i);
        }
        let mut declared: Vec<(u32, String, String)> = [shaders::MODEL_VERT, shaders::MODEL_FRAG]
            .iter()
            .flat_map(|m| reflect::read(m).unwrap().spec_constants)
            .map(|c| (c.id, c.name, c.ty.to_string()))
            .collect();
        declared.sort();
        declared.dedup();
        let expected: Vec<(u32, String, String)> = specs
            .iter()
            .map(|s| (s.id, s.name.to_string(), "int".to_string()))
            .collect();
        assert_eq!(declared, expected);
    }

    /// Every member phongvk's shaders declare is in the table, and every
    /// member of the table is declared: the check above would let a
    /// member the table lacks through as "renamed", never silently.
    #[test]
    fn the_block_tables_are_complete() {
        for (contract, vert) in [
            (Contract::Model, shaders::MODEL_VERT),
            (Contract::Lecture, shaders::LECTURE_VERT),
        ] {
            let module = reflect::read(vert).unwrap();
            for r in contract.interface().resources {
                let contract::ResourceKind::UniformBlock(specs) = r.kind else {
                    continue;
                };
                let v = module
                    .variables
                    .iter()
                    .find(|v| v.set.unwrap_or(0) == r.set && v.binding == Some(r.binding))
                    .unwrap_or_else(|| panic!("{} not declared", r.name));
                let types::Type::Struct { name, members, .. } = &v.ty else {
                    panic!("{v:?}");
                };
                assert_eq!(name, r.name);
                let names: Vec<&str> = members.iter().map(|m| m.name.as_str()).collect();
                let table: Vec<&str> = specs.iter().map(|s| s.name).collect();
                assert_eq!(names, table, "{}", r.name);
            }
        }
    }

    #[test]
    fn the_contracts_name_their_files() {
        assert_eq!(Contract::Model.files(), ["model.vert", "model.frag"]);
        assert_eq!(Contract::Lecture.files(), ["lecture.vert", "lecture.frag"]);
        for c in Contract::ALL {
            for f in c.files() {
                assert!(c.describe().contains(f));
            }
        }
    }

    /// The shaders swapped: the lecture's pair is not the model's.
    #[test]
    fn the_lecture_shaders_do_not_keep_the_models_contract() {
        let lines = Contract::Model.mismatches(shaders::LECTURE_VERT, shaders::LECTURE_FRAG);
        assert!(
            lines.iter().any(|l| l
                == "model.vert: binding (0, 0) is uniform block Lecture, but phongvk binds the uniform block Object there (block and member names are compared)"),
            "{lines:#?}"
        );
        assert!(
            lines.contains(
                &"model.vert: Lecture.ambientColor is vec3, phongvk writes vec4 there".to_string()
            ),
            "{lines:#?}"
        );
        assert!(
            lines
                .iter()
                .any(|l| l
                    .starts_with("model.frag: declares no specialization constant 0 (SHADING)")),
            "{lines:#?}"
        );
    }
}
