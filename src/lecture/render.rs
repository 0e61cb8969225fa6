//! The lecture's shaders, put to work: a [`Scene`] in, a frame out.
//!
//! [`Renderer`] is the lecture *program*: the pipeline layout with its one
//! dynamic uniform buffer, the lecture pipeline, one `Lecture` block per draw,
//! and the scene's meshes, recorded into an [`Offscreen`] frame. All of it is
//! reused for every further frame of the same size.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use crate::error::{Error, Result};
use crate::lecture::lighting::LectureBlock;
use crate::lecture::scene::Scene;
use crate::mesh::Mesh;
use crate::trace;
use crate::vulkan::descriptors::{DescriptorSet, UniformBinding, UniformSlots};
use crate::vulkan::device::Device;
use crate::vulkan::draw::{record_draws, DrawCall};
use crate::vulkan::mesh_buffers::MeshBuffers;
use crate::vulkan::offscreen::{check_viewport, Frame, Offscreen};
use crate::vulkan::pipeline::{Outputs, Pipeline, PipelineDesc, PipelineLayout};
use crate::vulkan::shaders;

/// A scene's meshes and the lecture program on the device, and the frame it
/// renders into. Fields drop in reverse creation order.
pub struct Renderer {
    /// Per scene mesh, whether it is closed: its back faces are culled
    /// wherever it is seen from outside ([`Scene::culling`]).
    closed: Vec<bool>,
    meshes: Vec<MeshBuffers>,
    set: DescriptorSet,
    uniforms: UniformSlots,
    pipeline: Pipeline,
    layout: PipelineLayout,
    offscreen: Offscreen,
}

impl Renderer {
    /// Validates `scene`, creates the frame for `outputs`, the lecture
    /// pipeline, one uniform slot per draw, and uploads the meshes.
    pub fn new(device: &Arc<Device>, scene: &Scene, outputs: Outputs) -> Result<Self> {
        scene.validate()?;
        let draws = scene.panels.iter().map(|p| p.objects.len()).sum::<usize>();
        let offscreen = Offscreen::new(
            device,
            scene.width,
            scene.height,
            outputs,
            vk::SampleCountFlags::TYPE_1,
        )?;
        // Set 0, binding 0: the `Lecture` block, one slot per draw.
        let binding = vk::DescriptorSetLayoutBinding::default()
            .binding(0)
            .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
            .descriptor_count(1)
            .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT);
        let layout = PipelineLayout::new(device, std::slice::from_ref(&binding))?;
        let fragment = match outputs {
            Outputs::Color(_) => shaders::LECTURE_FRAG,
            Outputs::Taps(..) => shaders::LECTURE_TAPS_FRAG,
        };
        let pipeline = Pipeline::new(
            device,
            &layout,
            &PipelineDesc {
                name: "lecture",
                vertex: shaders::LECTURE_VERT,
                fragment,
                color_formats: &outputs.formats(),
                specialization: &[],
                dynamic_culling: true,
                samples: vk::SampleCountFlags::TYPE_1,
            },
        )?;
        let block_size = std::mem::size_of::<LectureBlock>() as u64;
        let uniforms = UniformSlots::new(device, block_size, draws as u32, "Lecture block")?;
        let set = DescriptorSet::new(
            device,
            layout.set_layout,
            &[UniformBinding {
                binding: 0,
                descriptor_type: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                buffer: &uniforms.buffer,
                range: block_size,
            }],
        )?;
        let started = Instant::now();
        let meshes = scene
            .meshes
            .iter()
            .map(|m| MeshBuffers::new(device, m))
            .collect::<Result<Vec<_>>>()?;
        let triangles: usize = scene.meshes.iter().map(|m| m.triangle_count()).sum();
        trace::step(
            started,
            "upload meshes",
            format_args!("{} meshes, {triangles} triangles", meshes.len()),
        );
        let started = Instant::now();
        let closed: Vec<bool> = scene.meshes.iter().map(Mesh::is_closed).collect();
        trace::step(
            started,
            "find closed meshes",
            format_args!(
                "{} of {} closed: their back faces are culled where seen from outside",
                closed.iter().filter(|c| **c).count(),
                closed.len()
            ),
        );
        Ok(Renderer {
            closed,
            meshes,
            set,
            uniforms,
            pipeline,
            layout,
            offscreen,
        })
    }

    /// Renders `scene`, which must have the meshes and size this renderer
    /// was made for (its transforms, cameras and lighting may change).
    pub fn render(&mut self, scene: &Scene) -> Result<Frame> {
        let mut offsets = Vec::new();
        let mut meshes = Vec::new();
        let mut viewports = Vec::new();
        let culling = scene.culling(&self.closed);
        for (i, (mesh, block, viewport)) in scene.draws().into_iter().enumerate() {
            let mesh = self.meshes.get(mesh).ok_or_else(|| {
                Error::InvalidParameter(format!(
                    "mesh {mesh} was not uploaded ({} meshes)",
                    self.meshes.len()
                ))
            })?;
            check_viewport(viewport, self.offscreen.extent())?;
            offsets.push([self.uniforms.write(i as u32, block.as_bytes())?]);
            meshes.push(mesh);
            viewports.push(viewport);
        }
        let calls: Vec<DrawCall<'_>> = (0..offsets.len())
            .map(|i| DrawCall {
                pipeline: self.pipeline.pipeline,
                layout: self.layout.layout,
                set: self.set.set,
                texture_set: None,
                dynamic_offsets: &offsets[i],
                mesh: meshes[i],
                viewport: viewports[i],
                culling: culling.get(i).copied(),
            })
            .collect();
        let background = scene.background.as_vec3().to_array();
        self.offscreen.render(background, |d, cmd| {
            record_draws(d, cmd, &calls);
            Ok(())
        })
    }

    /// The device.
    #[must_use]
    pub fn device(&self) -> &Arc<Device> {
        self.offscreen.device()
    }
}
