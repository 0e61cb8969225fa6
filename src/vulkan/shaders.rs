//! Step 6a: the SPIR-V that build.rs compiled from `glsl/`, embedded in the
//! binary, and the shader modules made from it.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use super::device::Device;
use crate::error::{Error, Result, VkResultExt};
use crate::trace;

/// `glsl/lecture.vert`.
pub const LECTURE_VERT: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/lecture.vert.spv"));
/// `glsl/lecture.frag`.
pub const LECTURE_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/lecture.frag.spv"));
/// `glsl/lecture.frag` compiled with `-DTAPS` (the cross-check's variant).
pub const LECTURE_TAPS_FRAG: &[u8] =
    include_bytes!(concat!(env!("OUT_DIR"), "/lecture.taps.frag.spv"));

/// A shader module; only needed until the pipeline that uses it exists.
pub struct ShaderModule {
    /// The module handle.
    pub module: vk::ShaderModule,
    device: Arc<Device>,
}

impl ShaderModule {
    /// `vkCreateShaderModule` from SPIR-V bytes.
    ///
    /// `include_bytes!` gives no alignment guarantee, so the bytes are read
    /// into `u32` words with `ash::util::read_spv` (which also checks the magic
    /// number) instead of being cast.
    pub fn new(device: &Arc<Device>, spirv: &[u8], name: &str) -> Result<Self> {
        let started = Instant::now();
        let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv))
            .map_err(|e| Error::Unsupported(format!("{name}: not valid SPIR-V: {e}")))?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        // SAFETY: `words` is SPIR-V produced by shaderc for Vulkan 1.3.
        let module = unsafe { device.device.create_shader_module(&info, None) }
            .vk("vkCreateShaderModule")?;
        trace::step(
            started,
            "vkCreateShaderModule",
            format_args!("{name}: {} words", words.len()),
        );
        Ok(ShaderModule {
            module,
            device: Arc::clone(device),
        })
    }
}

impl Drop for ShaderModule {
    fn drop(&mut self) {
        // SAFETY: a module may be destroyed once the pipelines using it exist.
        unsafe { self.device.device.destroy_shader_module(self.module, None) };
    }
}

/// `glsl/model.vert` (the full model).
pub const MODEL_VERT: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/model.vert.spv"));
/// `glsl/model.frag`.
pub const MODEL_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/model.frag.spv"));
/// `glsl/constant.frag`: one constant colour, the benchmark's floor.
pub const CONSTANT_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/constant.frag.spv"));
/// `glsl/model.frag` compiled with `-DDIAG`: light 0's intermediates to float targets.
pub const MODEL_DIAG_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/model.diag.frag.spv"));
/// `glsl/model.frag` compiled with `-DTAPS`.
pub const MODEL_TAPS_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/model.taps.frag.spv"));

/// A deliberately wrong variant of the model shaders, for the conformance
/// self-test: its name, what it breaks, its vertex and TAPS fragment SPIR-V.
pub struct Mutant {
    /// The macro, e.g. `MUTANT_EXPONENT`.
    pub name: &'static str,
    /// The bug it plants.
    pub bug: &'static str,
    /// Words the self-test's diagnosis must name for it (the operation).
    pub operation: &'static str,
    /// `model.vert` with the macro.
    pub vertex: &'static [u8],
    /// `model.frag` with `TAPS` and the macro.
    pub fragment_taps: &'static [u8],
    /// `model.frag` with `DIAG` and the macro.
    pub fragment_diag: &'static [u8],
}

/// The SPIR-V build.rs wrote as `OUT_DIR/NAME` (NAME given in parts).
macro_rules! spv {
    ($($part:literal),+) => {
        include_bytes!(concat!(env!("OUT_DIR"), "/", $($part),+))
    };
}

macro_rules! mutant {
    ($name:literal, $file:literal, $bug:literal, $operation:literal) => {
        Mutant {
            name: $name,
            bug: $bug,
            operation: $operation,
            vertex: spv!("model.", $file, ".vert.spv"),
            fragment_taps: spv!("model.taps-", $file, ".frag.spv"),
            fragment_diag: spv!("model.diag-", $file, ".frag.spv"),
        }
    };
}

/// A guard of `glsl/model_lighting.glsl` taken out again: the stress
/// suite's self-test must fail on the hazard it guards.
pub struct Unguarded {
    /// The macro, e.g. `UNGUARDED_POW`.
    pub name: &'static str,
    /// The guard it removes.
    pub guard: &'static str,
    /// `model.vert` with the macro.
    pub vertex: &'static [u8],
    /// `model.frag` with `TAPS` and the macro.
    pub fragment_taps: &'static [u8],
}

macro_rules! unguarded {
    ($name:literal, $file:literal, $guard:literal) => {
        Unguarded {
            name: $name,
            guard: $guard,
            vertex: spv!("model.", $file, ".vert.spv"),
            fragment_taps: spv!("model.taps-", $file, ".frag.spv"),
        }
    };
}

/// Every guard that has an `UNGUARDED_*` variant.
pub const UNGUARDED: &[Unguarded] = &[
    unguarded!(
        "UNGUARDED_POW",
        "unguarded_pow",
        "safePow: pow(0, 0) left to the driver"
    ),
    unguarded!(
        "UNGUARDED_ATTENUATION",
        "unguarded_attenuation",
        "the attenuation divisor not kept ≥ 1e-4"
    ),
    unguarded!(
        "UNGUARDED_NEGATIVE",
        "unguarded_negative",
        "the linear colour not clamped at 0 before the transfer"
    ),
];

/// Every mutant `glsl/model*.{vert,frag,glsl}` defines.
pub const MUTANTS: &[Mutant] = &[
    mutant!(
        "MUTANT_EXPONENT",
        "mutant_exponent",
        "Phong mode uses shininess instead of shininess/4",
        "pow(specAngle"
    ),
    mutant!(
        "MUTANT_NO_NORMALIZE",
        "mutant_no_normalize",
        "the interpolated normal is not renormalised",
        "normalize(normalInterp)"
    ),
    mutant!(
        "MUTANT_REFLECT_SIGN",
        "mutant_reflect_sign",
        "reflect(lightDir, N) instead of reflect(-lightDir, N)",
        "specAngle"
    ),
    mutant!(
        "MUTANT_MODELVIEW_NORMALS",
        "mutant_modelview_normals",
        "normals transformed by the modelview, not the normal matrix",
        "vertex shader outputs"
    ),
    mutant!(
        "MUTANT_NO_CLAMP",
        "mutant_no_clamp",
        "lambertian without max(…, 0)",
        "lambertian"
    ),
    mutant!(
        "MUTANT_GAMMA_TWICE",
        "mutant_gamma_twice",
        "gamma applied twice",
        "output encoding"
    ),
    mutant!(
        "MUTANT_ATTENUATION_DISTANCE",
        "mutant_attenuation_distance",
        "quadratic attenuation by distance, not distance²",
        "`attenuation`"
    ),
];
