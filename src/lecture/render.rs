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
use crate::vulkan::offscreen::{check_viewport, Frame, Offscreen, Rect};
use crate::vulkan::pipeline::{Outputs, Pipeline, PipelineDesc, PipelineLayout};
use crate::vulkan::shaders;

/// A scene's meshes and the lecture program on the device, and the frame it
/// renders into. Fields drop in reverse creation order.
pub struct Renderer {
    /// Per scene mesh, whether it is closed (its back faces are culled
    /// wherever it is seen from outside, [`Scene::culling`]), once found:
    /// only for a mesh some draw sees from outside.
    closed: Vec<Option<bool>>,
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
        let mut renderer = Self::program(device, scene.width, scene.height, outputs, draws)?;
        renderer.upload(scene)?;
        Ok(renderer)
    }

    /// Everything but the meshes: the frame, the lecture pipeline and `draws`
    /// uniform slots. It needs only the frame's size and outputs, so a caller
    /// can make it (and [`prime`](Renderer::prime) it) while the meshes are
    /// still being read; [`upload`](Renderer::upload) then adds them.
    pub fn program(
        device: &Arc<Device>,
        width: u32,
        height: u32,
        outputs: Outputs,
        draws: usize,
    ) -> Result<Self> {
        let fragment = match outputs {
            Outputs::Color(_) => shaders::LECTURE_FRAG,
            Outputs::Taps(..) => shaders::LECTURE_TAPS_FRAG,
        };
        Self::program_with(
            device,
            width,
            height,
            outputs,
            draws,
            (shaders::LECTURE_VERT, fragment),
        )
    }

    /// [`program`](Renderer::program) with other SPIR-V for the two stages:
    /// a user's port of the lecture's shaders (`phongvk conformance
    /// --shaders DIR`), whose interface `crate::suite::interface` has
    /// checked against the `Lecture` contract before this is called.
    pub fn program_with(
        device: &Arc<Device>,
        width: u32,
        height: u32,
        outputs: Outputs,
        draws: usize,
        (vertex, fragment): (&[u8], &[u8]),
    ) -> Result<Self> {
        let offscreen = Offscreen::new(device, width, height, outputs)?;
        // Set 0, binding 0: the `Lecture` block, one slot per draw.
        let binding = vk::DescriptorSetLayoutBinding::default()
            .binding(0)
            .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
            .descriptor_count(1)
            .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT);
        let layout = PipelineLayout::new(device, std::slice::from_ref(&binding))?;
        let pipeline = Pipeline::new(
            device,
            &layout,
            &PipelineDesc {
                name: "lecture",
                vertex,
                fragment,
                color_formats: &outputs.formats(),
                specialization: &[],
                dynamic_culling: true,
                samples: vk::SampleCountFlags::TYPE_1,
            },
        )?;
        let block_size = std::mem::size_of::<LectureBlock>() as u64;
        // At least one slot, for `prime`.
        let uniforms = UniformSlots::new(device, block_size, draws.max(1) as u32, "Lecture block")?;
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
        Ok(Renderer {
            closed: Vec::new(),
            meshes: Vec::new(),
            set,
            uniforms,
            pipeline,
            layout,
            offscreen,
        })
    }

    /// Uploads `scene`'s meshes (in place of any before).
    pub fn upload(&mut self, scene: &Scene) -> Result<()> {
        scene.validate()?;
        self.upload_meshes(&scene.meshes)
    }

    /// Uploads `meshes` (in place of any before), which the draws of
    /// [`render_draws`](Renderer::render_draws) index.
    pub fn upload_meshes(&mut self, meshes: &[Mesh]) -> Result<()> {
        let device = self.offscreen.device().clone();
        let started = Instant::now();
        self.meshes = meshes
            .iter()
            .map(|m| MeshBuffers::new(&device, m))
            .collect::<Result<Vec<_>>>()?;
        let triangles: usize = meshes.iter().map(|m| m.triangle_count()).sum();
        trace::step(
            started,
            "upload meshes",
            format_args!("{} meshes, {triangles} triangles", self.meshes.len()),
        );
        self.closed = vec![None; meshes.len()];
        Ok(())
    }

    /// Draws one triangle that covers no pixel (it lies outside the view
    /// volume) into a 1×1 frame of the same formats, and waits. lavapipe
    /// compiles a pipeline's shaders for its state at the first draw, not at
    /// `vkCreateGraphicsPipelines`: about 20 ms of a 1024² render's first
    /// frame on 2 cores. Priming moves that work to wherever `prime` runs;
    /// `phongvk render` runs it beside the OBJ read. The compiled variant
    /// depends on the formats and the fixed state, not on the frame's size,
    /// so the 1×1 frame is enough, and the real frame's 12 MiB of
    /// attachments and readback stay untouched (not yet resident) until the
    /// real render.
    pub fn prime(&mut self) -> Result<()> {
        let started = Instant::now();
        let device = self.offscreen.device().clone();
        // Outside the clip volume whatever the transform's scale: x = 2 w.
        let outside = crate::mesh::Vertex {
            position: [2.0, 0.0, 0.0],
            tex_coord: [0.0, 0.0],
            normal: [0.0, 0.0, 1.0],
        };
        let triangle = Mesh {
            vertices: vec![outside; 3],
            indices: vec![0, 1, 2],
        };
        let mesh = MeshBuffers::new(&device, &triangle)?;
        let identity = glam::Mat4::IDENTITY.to_cols_array();
        let block = LectureBlock {
            projection: identity,
            modelview: identity,
            normal_mat: identity,
            light_pos: [0.0; 3],
            light_power: 0.0,
            light_color: [0.0; 3],
            shininess: 1.0,
            ambient_color: [0.0; 3],
            screen_gamma: 1.0,
            diffuse_color: [0.0; 3],
            mode: 1,
            spec_color: [0.0; 4],
        };
        let offsets = [self.uniforms.write(0, block.as_bytes())?];
        let mut frame = Offscreen::new(&device, 1, 1, self.offscreen.outputs())?;
        let extent = frame.extent();
        let call = DrawCall {
            pipeline: self.pipeline.pipeline,
            layout: self.layout.layout,
            set: self.set.set,
            texture_set: None,
            dynamic_offsets: &offsets,
            mesh: &mesh,
            viewport: crate::vulkan::offscreen::Rect {
                x: 0,
                y: 0,
                width: extent.width,
                height: extent.height,
            },
            culling: Some((vk::CullModeFlags::NONE, vk::FrontFace::COUNTER_CLOCKWISE)),
        };
        // The 1×1 frame read back is of no use: only the compile counts.
        frame.render([0.0, 0.0, 0.0, 1.0], |d, cmd| {
            record_draws(d, cmd, std::slice::from_ref(&call));
            Ok(())
        })?;
        trace::step(
            started,
            "prime the pipeline",
            "one draw that covers no pixel: lavapipe compiles the shaders for this state",
        );
        Ok(())
    }

    /// Renders `scene`, which must have the meshes and size this renderer
    /// was made for (its transforms, cameras and lighting may change).
    pub fn render(&mut self, scene: &Scene) -> Result<Frame> {
        let closed = &mut self.closed;
        let culling = scene.culling_where(|m| {
            *closed[m].get_or_insert_with(|| {
                let started = Instant::now();
                let is_closed = scene.meshes[m].is_closed();
                trace::step(
                    started,
                    "find a closed mesh",
                    format_args!(
                        "mesh {m}, seen from outside: {}",
                        if is_closed {
                            "closed, its back faces are culled"
                        } else {
                            "not closed, nothing culled"
                        }
                    ),
                );
                is_closed
            })
        });
        // The lecture program draws opaque: `render --alpha coverage` is the
        // full model's.
        let [r, g, b] = scene.background.as_vec3().to_array();
        self.render_draws(&scene.draws(), &culling, [r, g, b, 1.0])
    }

    /// Renders `draws` (mesh, `Lecture` block, viewport), each with its
    /// `culling`, over `clear` (RGBA, the colour as stored, as
    /// [`Offscreen::render`] takes it): [`render`](Renderer::render)
    /// once the scene is turned into blocks, and the way in for blocks made
    /// elsewhere — the conformance suite's lecture ports get the very f32
    /// values the model's blocks hold, which its verdict reads.
    pub fn render_draws(
        &mut self,
        draws: &[(usize, LectureBlock, Rect)],
        culling: &[(vk::CullModeFlags, vk::FrontFace)],
        clear: [f32; 4],
    ) -> Result<Frame> {
        let mut offsets = Vec::new();
        let mut meshes = Vec::new();
        let mut viewports = Vec::new();
        for (i, &(mesh, block, viewport)) in draws.iter().enumerate() {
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
        self.offscreen.render(clear, |d, cmd| {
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
