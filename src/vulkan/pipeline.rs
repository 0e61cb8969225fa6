//! Step 6b: the graphics pipeline, built for dynamic rendering.
//!
//! Vulkan 1.3 dynamic rendering is used instead of a `VkRenderPass` and
//! `VkFramebuffer`: a single-pass offscreen render gains nothing from a
//! render-pass object, and without it the attachment formats are named once
//! (here, in `VkPipelineRenderingCreateInfo`) and the attachments once (at
//! `vkCmdBeginRendering`), with every layout change an explicit barrier in
//! [`super::barriers`] instead of being hidden in subpass dependencies.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use super::device::Device;
use super::shaders::{self, ShaderModule};
use crate::error::{Error, Result, VkResultExt};
use crate::mesh::Vertex;
use crate::trace;

/// The depth attachment's format.
pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// The 8-bit colour attachment's format (UNORM: the shader does the gamma).
pub const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// The float attachments' format (float output and the cross-check taps).
pub const FLOAT_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;

/// What the fragment shader writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outputs {
    /// `fragColor` only, into one attachment of this format.
    Color(vk::Format),
    /// The TAPS variant: `fragColor` (UNORM), then `tapColor`, `tapVertPos`,
    /// `tapNormalInterp` (float).
    Taps,
}

impl Outputs {
    /// The colour attachment formats, in location order.
    #[must_use]
    pub fn formats(self) -> Vec<vk::Format> {
        match self {
            Outputs::Color(format) => vec![format],
            Outputs::Taps => vec![COLOR_FORMAT, FLOAT_FORMAT, FLOAT_FORMAT, FLOAT_FORMAT],
        }
    }
}

/// The descriptor set layout, pipeline layout and pipeline of the lecture shaders.
pub struct Pipeline {
    /// The pipeline.
    pub pipeline: vk::Pipeline,
    /// Its layout (one set: the `Lecture` block).
    pub layout: vk::PipelineLayout,
    /// Set 0: binding 0 is the `Lecture` block as a dynamic uniform buffer,
    /// one slot per draw, chosen by the offset given at bind time.
    pub set_layout: vk::DescriptorSetLayout,
    /// What it writes.
    pub outputs: Outputs,
    device: Arc<Device>,
}

impl Pipeline {
    /// Builds the pipeline for `outputs`.
    pub fn new(device: &Arc<Device>, outputs: Outputs) -> Result<Self> {
        let started = Instant::now();
        let d = &device.device;
        let formats = outputs.formats();
        for &format in &formats {
            device.require_format(format, vk::FormatFeatureFlags::COLOR_ATTACHMENT)?;
        }
        device.require_format(
            DEPTH_FORMAT,
            vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT,
        )?;

        let binding = vk::DescriptorSetLayoutBinding::default()
            .binding(0)
            .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
            .descriptor_count(1)
            .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT);
        let set_layout_info =
            vk::DescriptorSetLayoutCreateInfo::default().bindings(std::slice::from_ref(&binding));
        // SAFETY: valid device and create infos throughout.
        let set_layout = unsafe { d.create_descriptor_set_layout(&set_layout_info, None) }
            .vk("vkCreateDescriptorSetLayout")?;
        let mut this = Pipeline {
            pipeline: vk::Pipeline::null(),
            layout: vk::PipelineLayout::null(),
            set_layout,
            outputs,
            device: Arc::clone(device),
        };
        let layout_info =
            vk::PipelineLayoutCreateInfo::default().set_layouts(std::slice::from_ref(&set_layout));
        this.layout =
            unsafe { d.create_pipeline_layout(&layout_info, None) }.vk("vkCreatePipelineLayout")?;

        let vert = ShaderModule::new(device, shaders::LECTURE_VERT, "lecture.vert")?;
        let frag = match outputs {
            Outputs::Color(_) => ShaderModule::new(device, shaders::LECTURE_FRAG, "lecture.frag")?,
            Outputs::Taps => {
                ShaderModule::new(device, shaders::LECTURE_TAPS_FRAG, "lecture.taps.frag")?
            }
        };
        let stages = [
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::VERTEX)
                .module(vert.module)
                .name(c"main"),
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::FRAGMENT)
                .module(frag.module)
                .name(c"main"),
        ];
        let vertex_binding = vk::VertexInputBindingDescription {
            binding: 0,
            stride: std::mem::size_of::<Vertex>() as u32,
            input_rate: vk::VertexInputRate::VERTEX,
        };
        let attribute = |location, format, offset| vk::VertexInputAttributeDescription {
            location,
            binding: 0,
            format,
            offset: offset as u32,
        };
        let attributes = [
            attribute(
                0,
                vk::Format::R32G32B32_SFLOAT,
                std::mem::offset_of!(Vertex, position),
            ),
            attribute(
                1,
                vk::Format::R32G32_SFLOAT,
                std::mem::offset_of!(Vertex, tex_coord),
            ),
            attribute(
                2,
                vk::Format::R32G32B32_SFLOAT,
                std::mem::offset_of!(Vertex, normal),
            ),
        ];
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(std::slice::from_ref(&vertex_binding))
            .vertex_attribute_descriptions(&attributes);
        let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
            .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        // Viewport and scissor are dynamic: each draw of the lecture scene
        // renders one panel of the image.
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let rasterization = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            // No culling: the lecture shader lights only what faces the light,
            // and an open OBJ must show its inside.
            .cull_mode(vk::CullModeFlags::NONE)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            .rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth_stencil = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(true)
            .depth_write_enable(true)
            .depth_compare_op(vk::CompareOp::LESS);
        let blend_attachments: Vec<_> = formats
            .iter()
            .map(|_| {
                vk::PipelineColorBlendAttachmentState::default()
                    .color_write_mask(vk::ColorComponentFlags::RGBA)
            })
            .collect();
        let color_blend =
            vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(&formats)
            .depth_attachment_format(DEPTH_FORMAT);
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&rasterization)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth_stencil)
            .color_blend_state(&color_blend)
            .dynamic_state(&dynamic)
            .layout(this.layout)
            .push_next(&mut rendering);
        let pipelines = unsafe {
            d.create_graphics_pipelines(
                vk::PipelineCache::null(),
                std::slice::from_ref(&info),
                None,
            )
        }
        .map_err(|(_, result)| Error::Vulkan {
            call: "vkCreateGraphicsPipelines",
            result,
        })?;
        this.pipeline = pipelines[0];
        trace::step(
            started,
            "vkCreateGraphicsPipelines",
            format_args!(
                "{outputs:?}: attachments {formats:?} + depth {DEPTH_FORMAT:?}, dynamic rendering, \
                 triangle list, no culling, depth test LESS"
            ),
        );
        Ok(this)
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        // SAFETY: the caller waited for every submit that used the pipeline.
        unsafe {
            let d = &self.device.device;
            d.destroy_pipeline(self.pipeline, None);
            d.destroy_pipeline_layout(self.layout, None);
            d.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}
