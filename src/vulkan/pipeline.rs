//! Step 5: the graphics pipeline, built for dynamic rendering.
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
use super::shaders::ShaderModule;
use crate::error::{Error, Result, VkResultExt};
use crate::mesh::Vertex;
use crate::trace;

/// The depth attachment's format.
pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// The 8-bit colour attachment's format (UNORM: the shader does the gamma).
pub const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// The float attachments' format (float output and the cross-check taps).
pub const FLOAT_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;

/// The lecture TAPS shader's float attachments: colour, `vertPos`, `normalInterp`.
pub const LECTURE_TAPS: usize = 3;
/// The model TAPS shader's: linear colour, `vertPos`, `normalInterp`, `texCoord`.
pub const MODEL_TAPS: usize = 4;
/// The model DIAG shader's: N, L, V, H with light 0's scalars, and the linear colour.
pub const MODEL_DIAG: usize = 5;

/// What the fragment shader writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outputs {
    /// `fragColor` only, into one attachment of this format.
    Color(vk::Format),
    /// The TAPS variants: `fragColor` into this format, then this many float
    /// attachments of the shader's inputs and unquantised colour.
    Taps(vk::Format, usize),
}

impl Outputs {
    /// The colour attachment formats, in location order.
    #[must_use]
    pub fn formats(self) -> Vec<vk::Format> {
        match self {
            Outputs::Color(format) => vec![format],
            Outputs::Taps(format, taps) => std::iter::once(format)
                .chain(std::iter::repeat_n(FLOAT_FORMAT, taps))
                .collect(),
        }
    }
}

/// The descriptor set layouts (set 0, 1, …) and the pipeline layout built on
/// them, shared by every pipeline of one program.
pub struct PipelineLayout {
    /// The pipeline layout.
    pub layout: vk::PipelineLayout,
    /// Set 0.
    pub set_layout: vk::DescriptorSetLayout,
    /// Every set's layout, set 0 first.
    pub set_layouts: Vec<vk::DescriptorSetLayout>,
    device: Arc<Device>,
}

impl PipelineLayout {
    /// `vkCreateDescriptorSetLayout` for set 0 with `bindings`, then `vkCreatePipelineLayout`.
    pub fn new(
        device: &Arc<Device>,
        bindings: &[vk::DescriptorSetLayoutBinding<'_>],
    ) -> Result<Self> {
        Self::with_sets(device, &[bindings])
    }

    /// One `vkCreateDescriptorSetLayout` per set, then `vkCreatePipelineLayout`.
    pub fn with_sets(
        device: &Arc<Device>,
        sets: &[&[vk::DescriptorSetLayoutBinding<'_>]],
    ) -> Result<Self> {
        let d = &device.device;
        let mut this = PipelineLayout {
            layout: vk::PipelineLayout::null(),
            set_layout: vk::DescriptorSetLayout::null(),
            set_layouts: Vec::with_capacity(sets.len()),
            device: Arc::clone(device),
        };
        for bindings in sets {
            let set_layout_info = vk::DescriptorSetLayoutCreateInfo::default().bindings(bindings);
            // SAFETY: valid device and create infos.
            let set_layout = trace::call(
                "vkCreateDescriptorSetLayout",
                trace::lazy(|f| {
                    write!(f, "set {}:", this.set_layouts.len())?;
                    for b in *bindings {
                        write!(
                            f,
                            " binding {} {:?} for {:?};",
                            b.binding, b.descriptor_type, b.stage_flags
                        )?;
                    }
                    Ok(())
                }),
                || unsafe { d.create_descriptor_set_layout(&set_layout_info, None) },
            )
            .vk("vkCreateDescriptorSetLayout")?;
            this.set_layouts.push(set_layout);
        }
        this.set_layout = this.set_layouts.first().copied().unwrap_or_default();
        let layout_info = vk::PipelineLayoutCreateInfo::default().set_layouts(&this.set_layouts);
        this.layout = trace::call(
            "vkCreatePipelineLayout",
            format_args!(
                "{} set layout(s), no push constants",
                this.set_layouts.len()
            ),
            || unsafe { d.create_pipeline_layout(&layout_info, None) },
        )
        .vk("vkCreatePipelineLayout")?;
        Ok(this)
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        // SAFETY: the pipelines using this layout were destroyed first.
        let d = &self.device.device;
        if self.layout != vk::PipelineLayout::null() {
            trace::call(
                "vkDestroyPipelineLayout",
                "its sets' layouts follow",
                || unsafe { d.destroy_pipeline_layout(self.layout, None) },
            );
        }
        for (set, &set_layout) in self.set_layouts.iter().enumerate().rev() {
            trace::call(
                "vkDestroyDescriptorSetLayout",
                format_args!("set {set}"),
                || unsafe { d.destroy_descriptor_set_layout(set_layout, None) },
            );
        }
    }
}

/// What one graphics pipeline is built from.
pub struct PipelineDesc<'a> {
    /// For `--trace` and errors.
    pub name: &'a str,
    /// Vertex shader SPIR-V.
    pub vertex: &'a [u8],
    /// Fragment shader SPIR-V.
    pub fragment: &'a [u8],
    /// Colour attachment formats, in location order.
    pub color_formats: &'a [vk::Format],
    /// Specialization constants: `constant_id = i` gets value `[i]`, in both stages.
    pub specialization: &'a [i32],
    /// Whether cull mode and front face are set per draw (dynamic state,
    /// core in Vulkan 1.3) instead of fixed to "no culling".
    pub dynamic_culling: bool,
    /// Rasterization samples (1, or 4 for MSAA); must match the attachments.
    pub samples: vk::SampleCountFlags,
}

/// A graphics pipeline for dynamic rendering.
pub struct Pipeline {
    /// The pipeline.
    pub pipeline: vk::Pipeline,
    /// The program it runs, as the trace names it.
    name: String,
    device: Arc<Device>,
}

impl Pipeline {
    /// Builds the pipeline `desc` describes on `layout`.
    pub fn new(
        device: &Arc<Device>,
        layout: &PipelineLayout,
        desc: &PipelineDesc<'_>,
    ) -> Result<Self> {
        let d = &device.device;
        for &format in desc.color_formats {
            device.require_format(format, vk::FormatFeatureFlags::COLOR_ATTACHMENT)?;
        }
        device.require_format(
            DEPTH_FORMAT,
            vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT,
        )?;

        let vert = ShaderModule::new(device, desc.vertex, &format!("{} vertex", desc.name))?;
        let frag = ShaderModule::new(device, desc.fragment, &format!("{} fragment", desc.name))?;
        let entries: Vec<vk::SpecializationMapEntry> = (0..desc.specialization.len() as u32)
            .map(|i| vk::SpecializationMapEntry {
                constant_id: i,
                offset: 4 * i,
                size: 4,
            })
            .collect();
        let data: Vec<u8> = desc
            .specialization
            .iter()
            .flat_map(|v| v.to_ne_bytes())
            .collect();
        let specialization = vk::SpecializationInfo::default()
            .map_entries(&entries)
            .data(&data);
        let stage = |stage, module| {
            let info = vk::PipelineShaderStageCreateInfo::default()
                .stage(stage)
                .module(module)
                .name(c"main");
            if desc.specialization.is_empty() {
                info
            } else {
                info.specialization_info(&specialization)
            }
        };
        let stages = [
            stage(vk::ShaderStageFlags::VERTEX, vert.module),
            stage(vk::ShaderStageFlags::FRAGMENT, frag.module),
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
        // Viewport and scissor are dynamic: a frame may render several panels.
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let rasterization = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            // Without dynamic culling nothing is culled: the lecture shader
            // lights only what faces the light, and an open OBJ must show its inside.
            .cull_mode(vk::CullModeFlags::NONE)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            // Without sample shading the fragment shader still runs once per
            // pixel; only coverage and depth are per sample.
            .rasterization_samples(desc.samples);
        let depth_stencil = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(true)
            .depth_write_enable(true)
            .depth_compare_op(vk::CompareOp::LESS);
        let blend_attachments: Vec<_> = desc
            .color_formats
            .iter()
            .map(|_| {
                vk::PipelineColorBlendAttachmentState::default()
                    .color_write_mask(vk::ColorComponentFlags::RGBA)
            })
            .collect();
        let color_blend =
            vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
        let mut dynamic_states = vec![vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        if desc.dynamic_culling {
            dynamic_states.extend([vk::DynamicState::CULL_MODE, vk::DynamicState::FRONT_FACE]);
        }
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(desc.color_formats)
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
            .layout(layout.layout)
            .push_next(&mut rendering);
        let started = Instant::now();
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
        trace::step(
            started,
            "vkCreateGraphicsPipelines",
            format_args!(
                "{}: attachments {:?} + depth {DEPTH_FORMAT:?}, {:?}, dynamic rendering, \
                 triangle list, culling {}, depth test LESS{}",
                desc.name,
                desc.color_formats,
                desc.samples,
                if desc.dynamic_culling {
                    "per draw"
                } else {
                    "none"
                },
                trace::lazy(|f| if desc.specialization.is_empty() {
                    Ok(())
                } else {
                    write!(f, ", specialization constants {:?}", desc.specialization)
                }),
            ),
        );
        Ok(Pipeline {
            pipeline: pipelines[0],
            name: desc.name.to_owned(),
            device: Arc::clone(device),
        })
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        // SAFETY: the caller waited for every submit that used the pipeline.
        trace::call("vkDestroyPipeline", &self.name, || unsafe {
            self.device.device.destroy_pipeline(self.pipeline, None)
        });
    }
}
