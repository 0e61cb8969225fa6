//! Which operations of a compiled shader are `RelaxedPrecision`, read from
//! its SPIR-V, so the interval verdict takes the half-precision column of
//! the Vulkan precision table exactly where the module allows it
//! ([`crate::reference::interval::with_relaxed`]).
//!
//! glslang decorates the result of every `mediump` operation (and every
//! `mediump` variable) with `RelaxedPrecision` (SPIR-V §2.14). The twin is
//! written per GLSL expression, not per SPIR-V instruction, so the mapping is
//! by kind and conservative: if any instruction of a kind is relaxed, every
//! operation of that kind is bounded by the half column.
//!
//! The module is read as words (SPIR-V §2.3 and §2.4): a five-word header,
//! then instructions whose first word holds the word count (high 16 bits)
//! and the opcode (low 16 bits).

use std::collections::HashSet;

use crate::error::{Error, Result};
use crate::reference::interval::{Op, Relaxed};

const OP_EXT_INST_IMPORT: u32 = 11;
const OP_EXT_INST: u32 = 12;
const OP_VARIABLE: u32 = 59;
const OP_LOAD: u32 = 61;
const OP_DECORATE: u32 = 71;
const DECORATION_RELAXED_PRECISION: u32 = 0;
const STORAGE_CLASS_INPUT: u32 = 1;

/// The core opcodes the twin models, and the kinds they map to.
fn core_kinds(opcode: u32) -> &'static [Op] {
    match opcode {
        129 | 131 => &[Op::Add],       // OpFAdd, OpFSub
        133 | 142 | 143 => &[Op::Mul], // OpFMul, OpVectorTimesScalar, OpMatrixTimesScalar
        // OpVectorTimesMatrix, OpMatrixTimesVector, OpMatrixTimesMatrix: products and sums.
        144..=146 => &[Op::Mul, Op::Add],
        136 => &[Op::Div], // OpFDiv
        148 => &[Op::Dot], // OpDot
        _ => &[],
    }
}

/// The GLSL.std.450 instructions the twin models (numbers from the
/// extended instruction set's specification).
fn glsl_kinds(instruction: u32) -> &'static [Op] {
    match instruction {
        26 => &[Op::Pow],
        29 => &[Op::Exp2],
        30 => &[Op::Log2],
        31 => &[Op::Sqrt],
        32 => &[Op::InverseSqrt],
        66 | 67 => &[Op::Length], // Length, Distance
        69 => &[Op::Normalize],
        71 => &[Op::Reflect],
        _ => &[],
    }
}

/// The kinds of operation `spirv` relaxes; `name` is for errors.
pub fn relaxed_kinds(spirv: &[u8], name: &str) -> Result<Relaxed> {
    let bad = |reason: String| Error::InvalidParameter(format!("{name}: not SPIR-V: {reason}"));
    let words = super::spirv_words::words(spirv).map_err(bad)?;
    let instructions = super::spirv_words::instructions(&words).map_err(bad)?;
    let relaxed_ids: HashSet<u32> = instructions
        .iter()
        .filter(|(op, operands)| {
            *op == OP_DECORATE && operands.get(1) == Some(&DECORATION_RELAXED_PRECISION)
        })
        .filter_map(|(_, operands)| operands.first().copied())
        .collect();
    let glsl_set: HashSet<u32> = instructions
        .iter()
        .filter(|(op, operands)| {
            *op == OP_EXT_INST_IMPORT && operands.len() > 1 && {
                let bytes: Vec<u8> = operands[1..].iter().flat_map(|w| w.to_le_bytes()).collect();
                bytes.starts_with(b"GLSL.std.450")
            }
        })
        .map(|(_, operands)| operands[0])
        .collect();
    let input_variables: HashSet<u32> = instructions
        .iter()
        .filter(|(op, operands)| {
            *op == OP_VARIABLE && operands.get(2) == Some(&STORAGE_CLASS_INPUT)
        })
        .map(|(_, operands)| operands[1])
        .collect();
    let mut relaxed = Relaxed::NONE;
    for (opcode, operands) in &instructions {
        // Result-producing instructions: operand 0 the type, 1 the result.
        let Some(result) = operands.get(1) else {
            continue;
        };
        let kinds: &[Op] = match *opcode {
            OP_EXT_INST if operands.len() > 3 && glsl_set.contains(&operands[2]) => {
                if relaxed_ids.contains(result) {
                    glsl_kinds(operands[3])
                } else {
                    &[]
                }
            }
            // A relaxed input variable, or a relaxed load of one.
            OP_VARIABLE if input_variables.contains(result) && relaxed_ids.contains(result) => {
                &[Op::Inputs]
            }
            OP_LOAD
                if operands.len() > 2
                    && input_variables.contains(&operands[2])
                    && relaxed_ids.contains(result) =>
            {
                &[Op::Inputs]
            }
            op if relaxed_ids.contains(result) => core_kinds(op),
            _ => &[],
        };
        for kind in kinds {
            relaxed = relaxed.with(*kind);
        }
    }
    Ok(relaxed)
}

/// The kinds relaxed in each stage of a vertex + fragment pair: the vertex
/// stage's bound the vertex-shader side of the twin (positions, normals,
/// flat and Gouraud light), the fragment stage's the rest.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stages {
    /// The vertex shader's.
    pub vertex: Relaxed,
    /// The fragment shader's.
    pub fragment: Relaxed,
}

impl Stages {
    /// Reads both modules.
    pub fn of(vertex: &[u8], fragment: &[u8]) -> Result<Self> {
        Ok(Stages {
            vertex: relaxed_kinds(vertex, "vertex shader")?,
            fragment: relaxed_kinds(fragment, "fragment shader")?,
        })
    }

    /// For reports: e.g. `["fragment: pow", "fragment: normalize"]`.
    #[must_use]
    pub fn names(&self) -> Vec<String> {
        let stage = |name: &str, r: Relaxed| {
            r.names()
                .into_iter()
                .map(|op| format!("{name} {op}"))
                .collect::<Vec<_>>()
        };
        let mut all = stage("vertex", self.vertex);
        all.extend(stage("fragment", self.fragment));
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phongvk_shaders_are_all_single_precision() {
        use crate::vulkan::shaders;
        for (name, spirv) in [
            ("model.vert", shaders::MODEL_VERT),
            ("model.frag", shaders::MODEL_FRAG),
            ("model.taps.vert", shaders::MODEL_TAPS_VERT),
            ("model.taps.frag", shaders::MODEL_TAPS_FRAG),
        ] {
            assert!(relaxed_kinds(spirv, name).unwrap().is_empty(), "{name}");
        }
    }

    #[test]
    fn a_mediump_shader_is_read_as_relaxed() {
        // phongvk's own fragment shader with `precision mediump float;`
        // added after its #extension line, compiled at run time.
        let dir = std::env::temp_dir().join(format!("phongvk-mediump-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let glsl = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("glsl");
        for name in ["model.vert", "model_lighting.glsl"] {
            std::fs::copy(glsl.join(name), dir.join(name)).unwrap();
        }
        let frag = std::fs::read_to_string(glsl.join("model.frag"))
            .unwrap()
            .replacen(
                "#extension GL_GOOGLE_include_directive : require\n",
                "#extension GL_GOOGLE_include_directive : require\nprecision mediump float;\n",
                1,
            );
        std::fs::write(dir.join("model.frag"), frag).unwrap();
        let shaders = crate::suite::user_shaders::UserShaders::compile(&dir).unwrap();
        let relaxed = relaxed_kinds(&shaders.fragment, "mediump").unwrap();
        for op in [
            Op::Pow,
            Op::Normalize,
            Op::Dot,
            Op::Mul,
            Op::Add,
            Op::Inputs,
        ] {
            assert!(
                relaxed.contains(op),
                "{op:?} not found in {:?}",
                relaxed.names()
            );
        }
        assert!(relaxed_kinds(&shaders.vertex, "vertex").unwrap().is_empty());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn garbage_is_refused() {
        assert!(relaxed_kinds(&[1, 2, 3], "x").is_err());
        assert!(relaxed_kinds(&[0; 24], "x").is_err());
    }
}
