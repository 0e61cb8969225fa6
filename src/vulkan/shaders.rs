//! Steps 0 and 5: the SPIR-V that build.rs compiled from `glsl/`, embedded in the
//! binary, and the shader modules made from it.

use std::sync::Arc;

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
    /// Which stage of which program, as the trace names it.
    name: String,
    device: Arc<Device>,
}

impl ShaderModule {
    /// `vkCreateShaderModule` from SPIR-V bytes.
    ///
    /// `include_bytes!` gives no alignment guarantee, so the bytes are read
    /// into `u32` words with `ash::util::read_spv` (which also checks the magic
    /// number) instead of being cast.
    pub fn new(device: &Arc<Device>, spirv: &[u8], name: &str) -> Result<Self> {
        let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv))
            .map_err(|e| Error::InvalidParameter(format!("{name}: not valid SPIR-V: {e}")))?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        // SAFETY: `words` is SPIR-V produced by shaderc for Vulkan 1.3.
        let module = trace::call(
            "vkCreateShaderModule",
            format_args!("{name}: {} words", words.len()),
            || unsafe { device.device.create_shader_module(&info, None) },
        )
        .vk("vkCreateShaderModule")?;
        Ok(ShaderModule {
            module,
            name: name.to_owned(),
            device: Arc::clone(device),
        })
    }
}

impl Drop for ShaderModule {
    fn drop(&mut self) {
        // SAFETY: a module may be destroyed once the pipelines using it exist.
        trace::call("vkDestroyShaderModule", &self.name, || unsafe {
            self.device.device.destroy_shader_module(self.module, None)
        });
    }
}

/// `glsl/model.vert` (the full model).
pub const MODEL_VERT: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/model.vert.spv"));
/// `glsl/model.vert` compiled with `-DTAPS`: also each vertex's triangle
/// (`tapPrimitive`), for the taps' unwelded vertex stream.
pub const MODEL_TAPS_VERT: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/model.taps.vert.spv"));
/// `glsl/model.frag`.
pub const MODEL_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/model.frag.spv"));
/// `glsl/constant.frag`: one constant colour, the benchmark's floor.
pub const CONSTANT_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/constant.frag.spv"));
/// `glsl/model.frag` compiled with `-DDIAG`: light 0's intermediates to float targets.
pub const MODEL_DIAG_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/model.diag.frag.spv"));
/// `glsl/model.frag` compiled with `-DTAPS`.
pub const MODEL_TAPS_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/model.taps.frag.spv"));
/// `glsl/model.frag` compiled with `-DTAPS -DPRIMITIVE_ID`: the taps with the
/// triangle from `gl_PrimitiveID` (needs `geometryShader`), beside the plain
/// `model.vert`; only the witness `tests/taps_stream.rs` runs it.
pub const MODEL_TAPS_PRIMITIVE_ID_FRAG: &[u8] = include_bytes!(concat!(
    env!("OUT_DIR"),
    "/model.taps-primitive_id.frag.spv"
));
