//! The full model put to work: a [`ModelScene`] in, a frame out.
//!
//! [`ModelRenderer`] is the model *program*: a pipeline layout with the
//! per-draw `Object` block (dynamic uniform buffer, binding 0) and the
//! per-frame `Frame` block of lights (binding 1), one pipeline per shading
//! the scene uses (the `SHADING` specialization constant: only those are
//! built), and the scene's meshes, recorded into an [`Offscreen`] frame.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use crate::error::{Error, Result};
use crate::model::params::{FrameBlock, ObjectBlock, Shading, Transfer, UniformBlock};
use crate::model::scene::{ModelScene, Prepared};
use crate::model::texture::Texture;
use crate::reference::texture::{Precision, SampledTexture};
use crate::trace;
use crate::vulkan::descriptors::{DescriptorSet, UniformBinding, UniformSlots};
use crate::vulkan::device::Device;
use crate::vulkan::draw::{record_draws, DrawCall};
use crate::vulkan::mesh_buffers::MeshBuffers;
use crate::vulkan::offscreen::{Frame, Offscreen, Rect};
use crate::vulkan::pipeline::{
    Outputs, Pipeline, PipelineDesc, PipelineLayout, COLOR_FORMAT, FLOAT_FORMAT, MODEL_DIAG,
    MODEL_TAPS,
};
use crate::vulkan::shaders;
use crate::vulkan::texture_image::TextureImage;

/// The 8-bit target that encodes sRGB on store.
pub const SRGB_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// What the renderer writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// 8-bit codes (UNORM, or `_SRGB` for [`Transfer::SrgbTarget`]).
    Codes,
    /// The shader's f32 output.
    Float,
    /// 8-bit codes plus the cross-check's taps.
    Taps,
    /// 8-bit codes plus light 0's intermediates (the DIAG variant), to name
    /// the first operation of a failing pixel that left its interval.
    Diagnostics,
}

/// The exact skips a build makes (each changes no output code).
#[derive(Clone, Copy, Debug)]
struct Skips {
    /// Light each object only by the lights that can move its codes
    /// ([`ModelScene::object_lights`]); the pipelines are specialized on it.
    lights: bool,
    /// Cull the back faces of closed meshes seen from outside
    /// ([`crate::visibility::culling`]): dynamic state, decided each frame.
    closed_back_faces: bool,
}

impl Skips {
    const ALL: Skips = Skips {
        lights: true,
        closed_back_faces: true,
    };
    /// The scene exactly as written: the generic pipelines' reference.
    const NONE: Skips = Skips {
        lights: false,
        closed_back_faces: false,
    };
    /// A batch's camera moves: which lights matter may change, and the
    /// pipelines cannot, but the cull mode can.
    const BATCH: Skips = Skips {
        lights: false,
        closed_back_faces: true,
    };
}

/// A scene's meshes and the model program on the device, and the frame it
/// renders into. Fields drop in reverse creation order.
pub struct ModelRenderer {
    meshes: Vec<MeshBuffers>,
    texture_sets: Vec<DescriptorSet>,
    textures: Vec<(TextureImage, SampledTexture)>,
    /// One set of uniform blocks per frame in flight: the host rewrites a
    /// slot's blocks only after that slot's frame was collected.
    uniforms: Vec<Uniforms>,
    pipelines: Vec<(Variant, Pipeline)>,
    /// Each draw's variant (the key of its pipeline in `pipelines`), found
    /// once; a batch frame must keep them.
    variants: Vec<Variant>,
    /// Whether the pipelines are specialized (or generic).
    specialized: bool,
    /// The frame's part of the specialization, which a batch may not change.
    frame_constants: FrameConstants,
    /// Whether objects are lit only by the lights that can move their codes.
    cull_lights: bool,
    layout: PipelineLayout,
    offscreen: Offscreen,
    prepared: Prepared,
}

/// What one draw's pipeline is specialized on, beside the frame's
/// [`FrameConstants`]: only the variants the scene's objects use are built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Variant {
    /// `SHADING` (constant 0).
    pub shading: Shading,
    /// `LIGHT_COUNT` (constant 1): the lights the object is lit by; −1 generic.
    pub lights: i32,
    /// `MODE` (constant 4): 1 Blinn–Phong, 2 Phong; −1 generic.
    pub mode: i32,
    /// `SPECULAR` (constant 5): whether any k_s channel is non-zero.
    pub specular: bool,
    /// `TEXTURED` (constant 6): whether the material has a texture.
    pub textured: bool,
    /// `POSITIONAL`, `SPOT`, `ATTENUATED` (constants 8–10): bit n describes
    /// the n-th light the object is lit by.
    pub kinds: [u32; 3],
    /// `LIST_IS_PREFIX` (constant 11): the object's lights are 0, 1, …, so
    /// the shader need not look them up in `lightList`.
    pub prefix: bool,
}

impl Variant {
    /// The variant `draw` needs in `frame`; `specialize = false` gives the
    /// generic pipeline of its shading, which reads everything from the blocks.
    #[must_use]
    pub fn of(
        draw: &crate::model::scene::PreparedDraw,
        frame: &FrameBlock,
        specialize: bool,
    ) -> Self {
        if !specialize {
            return Variant {
                shading: draw.shading,
                lights: -1,
                mode: -1,
                specular: true,
                textured: true,
                kinds: [0; 3],
                prefix: false,
            };
        }
        let o = crate::reference::model::ObjectU::from_block(&draw.block);
        let count = (frame.counts[0].max(0) as usize).min(crate::model::params::MAX_LIGHTS);
        let lit = o.lights(count);
        let mut kinds = [0u32; 3];
        for (n, &j) in lit.iter().enumerate() {
            let light = &frame.lights[j];
            let bit = 1u32 << n;
            if light.position[3] != 0.0 {
                kinds[0] |= bit;
                let k = light.attenuation;
                if k[1] != 0.0 || k[2] != 0.0 {
                    kinds[2] |= bit;
                }
            }
            if light.spot_params[1] != 0.0 {
                kinds[1] |= bit;
            }
        }
        Variant {
            shading: draw.shading,
            lights: lit.len() as i32,
            mode: draw.block.flags[0],
            specular: draw.block.spec_color[..3].iter().any(|&k| k != 0.0),
            textured: draw.texture.is_some(),
            kinds,
            prefix: lit.iter().enumerate().all(|(n, &j)| n == j),
        }
    }
}

/// The frame's specialization constants 2, 3 and 7 (transfer, orthographic
/// camera, whether the light kinds are fixed), from the `Frame` block; −1
/// and unknown for the generic pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameConstants {
    transfer: i32,
    orthographic: i32,
    kinds_known: i32,
    infinite_viewer: i32,
}

impl FrameConstants {
    /// What `frame` lets the pipeline fix.
    #[must_use]
    pub fn of(frame: &FrameBlock, specialize: bool) -> Self {
        if specialize {
            FrameConstants {
                transfer: frame.counts[1],
                orthographic: frame.counts[2],
                kinds_known: 1,
                infinite_viewer: frame.counts[3],
            }
        } else {
            FrameConstants {
                transfer: -1,
                orthographic: -1,
                kinds_known: 0,
                infinite_viewer: -1,
            }
        }
    }

    /// Constants 0–11 for `variant`, in `constant_id` order (the masks are
    /// GLSL ints: the bit patterns travel unchanged).
    fn constants(&self, variant: &Variant) -> [i32; 13] {
        [
            variant.shading.constant(),
            variant.lights,
            self.transfer,
            self.orthographic,
            variant.mode,
            i32::from(variant.specular),
            i32::from(variant.textured),
            self.kinds_known,
            variant.kinds[0] as i32,
            variant.kinds[1] as i32,
            variant.kinds[2] as i32,
            i32::from(variant.prefix),
            self.infinite_viewer,
        ]
    }
}

/// The `Object` and `Frame` blocks of one frame slot and the descriptor set
/// that points at them. Fields drop in reverse creation order.
struct Uniforms {
    set: DescriptorSet,
    objects: UniformSlots,
    frame: UniformSlots,
    /// Which draws may make a fragment with these blocks (frustum culling).
    visible: Vec<bool>,
    /// Each draw's cull mode and front face with these blocks' camera.
    culling: Vec<(vk::CullModeFlags, vk::FrontFace)>,
}

impl Uniforms {
    fn new(
        device: &Arc<Device>,
        layout: vk::DescriptorSetLayout,
        objects: &[ObjectBlock],
        frame: &FrameBlock,
    ) -> Result<Self> {
        let object_size = std::mem::size_of::<ObjectBlock>() as u64;
        let frame_size = std::mem::size_of::<FrameBlock>() as u64;
        let object_slots =
            UniformSlots::new(device, object_size, objects.len() as u32, "Object block")?;
        let frame_slot = UniformSlots::new(device, frame_size, 1, "Frame block")?;
        let set = DescriptorSet::new(
            device,
            layout,
            &[
                UniformBinding {
                    binding: 0,
                    descriptor_type: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                    buffer: &object_slots.buffer,
                    range: object_size,
                },
                UniformBinding {
                    binding: 1,
                    descriptor_type: vk::DescriptorType::UNIFORM_BUFFER,
                    buffer: &frame_slot.buffer,
                    range: frame_size,
                },
            ],
        )?;
        let mut this = Uniforms {
            set,
            objects: object_slots,
            frame: frame_slot,
            visible: vec![true; objects.len()],
            culling: vec![
                (vk::CullModeFlags::NONE, vk::FrontFace::COUNTER_CLOCKWISE);
                objects.len()
            ],
        };
        this.write(objects, frame)?;
        Ok(this)
    }

    /// Host writes to coherent memory; the next submit makes them visible
    /// to the device (`vkQueueSubmit`'s implicit host-write ordering).
    fn write(&mut self, objects: &[ObjectBlock], frame: &FrameBlock) -> Result<()> {
        self.frame.write(0, frame.as_bytes())?;
        for (i, block) in objects.iter().enumerate() {
            self.objects.write(i as u32, block.as_bytes())?;
        }
        Ok(())
    }
}

impl ModelRenderer {
    /// Prepares `scene`, creates the frame, the pipelines its objects need,
    /// the uniform blocks, and uploads the meshes.
    pub fn new(device: &Arc<Device>, scene: &ModelScene, target: Target) -> Result<Self> {
        Self::with_shaders(device, scene, target, None)
    }

    /// For a batch of frames of `scene` whose camera or lights move: two
    /// frames in flight ([`ModelRenderer::submit`], [`ModelRenderer::collect`]),
    /// each with its own uniform blocks and readback buffers.
    /// A batch keeps every light for every object: which lights can move
    /// an object's codes may change from frame to frame, and the pipelines
    /// are specialized on it. Back faces of closed meshes seen from outside
    /// are culled, decided again each frame (the cull mode is dynamic state).
    pub fn for_batch(device: &Arc<Device>, scene: &ModelScene, target: Target) -> Result<Self> {
        Self::build(device, scene, target, None, 2, true, Skips::BATCH)
    }

    /// With the generic pipelines, which read the light count, transfer,
    /// mode and light kinds from the uniform blocks, and every light kept for
    /// every object: the scene exactly as written, what every specialized
    /// pipeline must match (and the benchmark's comparison).
    pub fn unspecialized(device: &Arc<Device>, scene: &ModelScene, target: Target) -> Result<Self> {
        Self::with_shaders_unspecialized(device, scene, target, None)
    }

    /// [`ModelRenderer::with_shaders`], unoptimized as [`ModelRenderer::unspecialized`]
    /// (every light, every back face): the benchmark's generic
    /// configurations, and their floors.
    pub fn with_shaders_unspecialized(
        device: &Arc<Device>,
        scene: &ModelScene,
        target: Target,
        replacement: Option<(&[u8], &[u8])>,
    ) -> Result<Self> {
        // The generic build keeps every light and back face too.
        Self::build(device, scene, target, replacement, 1, false, Skips::NONE)
    }

    /// The same with other shaders: `Some((vertex, fragment))` SPIR-V in place
    /// of the embedded `model.vert` and `model.frag` (or its TAPS variant) —
    /// the conformance self-test's mutants.
    pub fn with_shaders(
        device: &Arc<Device>,
        scene: &ModelScene,
        target: Target,
        replacement: Option<(&[u8], &[u8])>,
    ) -> Result<Self> {
        Self::build(device, scene, target, replacement, 1, true, Skips::ALL)
    }

    fn build(
        device: &Arc<Device>,
        scene: &ModelScene,
        target: Target,
        replacement: Option<(&[u8], &[u8])>,
        frames: u32,
        specialize: bool,
        skips: Skips,
    ) -> Result<Self> {
        let prepared = scene.prepare_with(skips.lights, skips.closed_back_faces)?;
        let color = match (target, scene.transfer) {
            (Target::Float, _) => FLOAT_FORMAT,
            (_, Transfer::SrgbTarget) => SRGB_FORMAT,
            _ => COLOR_FORMAT,
        };
        let outputs = match target {
            Target::Taps => Outputs::Taps(color, MODEL_TAPS),
            Target::Diagnostics => Outputs::Taps(color, MODEL_DIAG),
            Target::Codes | Target::Float => Outputs::Color(color),
        };
        if matches!(target, Target::Taps | Target::Diagnostics)
            && !device.physical.has_geometry_shader
        {
            return Err(Error::Unsupported(format!(
                "{}: the taps read gl_PrimitiveID in the fragment shader, which needs geometryShader",
                device.physical.name
            )));
        }
        let samples = match scene.msaa {
            1 => vk::SampleCountFlags::TYPE_1,
            4 => vk::SampleCountFlags::TYPE_4,
            n => {
                return Err(Error::InvalidParameter(format!(
                    "msaa = {n}: only 1 and 4 are supported"
                )))
            }
        };
        if matches!(target, Target::Taps | Target::Diagnostics) && scene.msaa != 1 {
            return Err(Error::InvalidParameter(
                "the cross-check's taps need msaa = 1: a resolve would average positions and primitive IDs".into(),
            ));
        }
        let offscreen = Offscreen::with_frames_in_flight(
            device,
            scene.width,
            scene.height,
            outputs,
            samples,
            frames,
        )?;
        let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        let bindings = [
            vk::DescriptorSetLayoutBinding::default()
                .binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
                .descriptor_count(1)
                .stage_flags(stages),
            vk::DescriptorSetLayoutBinding::default()
                .binding(1)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .descriptor_count(1)
                .stage_flags(stages),
        ];
        // Set 1: the material's texture.
        let texture_binding = vk::DescriptorSetLayoutBinding::default()
            .binding(0)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .descriptor_count(1)
            .stage_flags(vk::ShaderStageFlags::FRAGMENT);
        let layout = PipelineLayout::with_sets(
            device,
            &[&bindings, std::slice::from_ref(&texture_binding)],
        )?;
        let default_fragment = match target {
            Target::Taps => shaders::MODEL_TAPS_FRAG,
            Target::Diagnostics => shaders::MODEL_DIAG_FRAG,
            Target::Codes | Target::Float => shaders::MODEL_FRAG,
        };
        let (vertex, fragment) = replacement.unwrap_or((shaders::MODEL_VERT, default_fragment));
        let formats = outputs.formats();
        // One pipeline per variant the draws use, and no other.
        let frame_constants = FrameConstants::of(&prepared.frame, specialize);
        let variants: Vec<Variant> = prepared
            .draws
            .iter()
            .map(|draw| Variant::of(draw, &prepared.frame, specialize))
            .collect();
        let mut pipelines: Vec<(Variant, Pipeline)> = Vec::new();
        for &variant in &variants {
            if pipelines.iter().any(|(v, _)| *v == variant) {
                continue;
            }
            let constants = frame_constants.constants(&variant);
            let desc = PipelineDesc {
                name: &format!("model {variant:?}"),
                vertex,
                fragment,
                color_formats: &formats,
                specialization: &constants,
                dynamic_culling: true,
                samples,
            };
            pipelines.push((variant, Pipeline::new(device, &layout, &desc)?));
        }
        let blocks: Vec<ObjectBlock> = prepared.draws.iter().map(|d| d.block).collect();
        let mut uniforms = (0..offscreen.frames_in_flight())
            .map(|_| Uniforms::new(device, layout.set_layout, &blocks, &prepared.frame))
            .collect::<Result<Vec<_>>>()?;
        for u in &mut uniforms {
            u.visible = prepared.draws.iter().map(|d| d.visible).collect();
            u.culling = prepared.draws.iter().map(|d| d.culling).collect();
        }
        // Slot 0 is the white texture of untextured materials; slot i + 1 is
        // the scene's texture i.
        let mut textures = Vec::with_capacity(scene.textures.len() + 1);
        for texture in std::iter::once(&Texture::white()).chain(&scene.textures) {
            let image = TextureImage::new(device, texture)?;
            let sampled = SampledTexture {
                levels: image.levels.clone(),
                filter: texture.filter,
                wrap: texture.wrap,
            };
            textures.push((image, sampled));
        }
        let texture_sets = textures
            .iter()
            .map(|(image, _)| {
                DescriptorSet::with_texture(
                    device,
                    layout.set_layouts[1],
                    image.image.view,
                    image.sampler,
                )
            })
            .collect::<Result<Vec<_>>>()?;
        let started = Instant::now();
        let meshes = prepared
            .meshes
            .iter()
            .map(|m| MeshBuffers::new(device, m))
            .collect::<Result<Vec<_>>>()?;
        let triangles: usize = prepared.meshes.iter().map(|m| m.triangle_count()).sum();
        trace::step(
            started,
            "upload meshes",
            format_args!("{} meshes, {triangles} triangles", meshes.len()),
        );
        Ok(ModelRenderer {
            meshes,
            texture_sets,
            textures,
            uniforms,
            pipelines,
            variants,
            specialized: specialize,
            frame_constants,
            cull_lights: skips.lights,
            layout,
            offscreen,
            prepared,
        })
    }

    /// What the GPU was given (the cross-check reads the same).
    #[must_use]
    pub fn prepared(&self) -> &Prepared {
        &self.prepared
    }

    /// The device's filtering precision (`subTexelPrecisionBits`, `mipmapPrecisionBits`).
    #[must_use]
    pub fn precision(&self) -> Precision {
        let limits = &self.offscreen.device().physical.limits;
        Precision {
            sub_texel: 0.5f64.powi(limits.sub_texel_precision_bits as i32),
            mipmap: 0.5f64.powi(limits.mipmap_precision_bits as i32),
        }
    }

    /// The framebuffer and the device's rasterization precision, for the
    /// raster verdict ([`crate::suite::raster_verdict`]); `samples` as rendered.
    #[must_use]
    pub fn raster_setup(&self, samples: u32) -> crate::reference::raster::Setup {
        let extent = self.offscreen.extent();
        crate::reference::raster::Setup {
            width: extent.width,
            height: extent.height,
            samples,
            sub_pixel_bits: self
                .offscreen
                .device()
                .physical
                .limits
                .sub_pixel_precision_bits,
        }
    }

    /// The texture each draw samples, as the GPU holds it (levels read back).
    #[must_use]
    pub fn draw_textures(&self) -> Vec<SampledTexture> {
        self.prepared
            .draws
            .iter()
            .map(|d| self.textures[d.texture.map_or(0, |t| t + 1)].1.clone())
            .collect()
    }

    /// Renders the scene.
    pub fn render(&mut self) -> Result<Frame> {
        self.submit(0)?;
        self.offscreen.collect(0)
    }

    /// Rewrites frame slot `slot`'s uniform blocks for `scene`, which must be
    /// the scene this renderer was made for with another camera or lights
    /// (same objects, meshes and materials). The slot's last frame must have
    /// been collected.
    pub fn update(&mut self, slot: usize, scene: &ModelScene) -> Result<()> {
        if scene.objects.len() != self.prepared.draws.len() {
            return Err(Error::InvalidParameter(format!(
                "a batch frame has {} objects, the renderer was made for {}",
                scene.objects.len(),
                self.prepared.draws.len()
            )));
        }
        let blocks = scene.blocks(self.cull_lights, &self.prepared.closed)?;
        let same = FrameConstants::of(&blocks.frame, self.specialized) == self.frame_constants
            && self
                .prepared
                .draws
                .iter()
                .zip(&blocks.objects)
                .zip(&self.variants)
                .all(|((draw, block), variant)| {
                    let moved = crate::model::scene::PreparedDraw {
                        block: *block,
                        ..draw.clone()
                    };
                    Variant::of(&moved, &blocks.frame, self.specialized) == *variant
                });
        if !same {
            return Err(Error::InvalidParameter(
                "a batch frame changes the number or kinds of lights, or the transfer, that the pipelines were specialized on".into(),
            ));
        }
        let uniforms = self
            .uniforms
            .get_mut(slot)
            .ok_or_else(|| Error::InvalidParameter(format!("frame slot {slot} does not exist")))?;
        uniforms.visible = blocks.visible;
        uniforms.culling = blocks.culling;
        uniforms.write(&blocks.objects, &blocks.frame)
    }

    /// How many frames may be in flight (1, or 2 for [`ModelRenderer::for_batch`]).
    #[must_use]
    pub fn frames_in_flight(&self) -> usize {
        self.uniforms.len()
    }

    /// Waits for the frame in `slot` and reads it back.
    pub fn collect(&mut self, slot: usize) -> Result<Frame> {
        self.offscreen.collect(slot)
    }

    /// Records and submits a frame in `slot` with its uniform blocks; returns
    /// without waiting.
    pub fn submit(&mut self, slot: usize) -> Result<()> {
        let extent = self.offscreen.extent();
        let viewport = Rect {
            x: 0,
            y: 0,
            width: extent.width,
            height: extent.height,
        };
        let uniforms = self
            .uniforms
            .get(slot)
            .ok_or_else(|| Error::InvalidParameter(format!("frame slot {slot} does not exist")))?;
        let (set, stride) = (uniforms.set.set, uniforms.objects.stride);
        let offsets: Vec<[u32; 1]> = (0..self.prepared.draws.len())
            .map(|i| [(i as u64 * stride) as u32])
            .collect();
        let mut calls = Vec::with_capacity(self.prepared.draws.len());
        for ((((draw, offset), variant), &culling), _) in self
            .prepared
            .draws
            .iter()
            .zip(&offsets)
            .zip(&self.variants)
            .zip(&uniforms.culling)
            .zip(&uniforms.visible)
            .filter(|(_, seen)| **seen)
        {
            let pipeline = self
                .pipelines
                .iter()
                .find(|(v, _)| v == variant)
                .map(|(_, p)| p.pipeline)
                .ok_or_else(|| Error::InvalidParameter(format!("no pipeline for {variant:?}")))?;
            calls.push(DrawCall {
                pipeline,
                layout: self.layout.layout,
                set,
                texture_set: Some(self.texture_sets[draw.texture.map_or(0, |t| t + 1)].set),
                dynamic_offsets: offset,
                mesh: &self.meshes[draw.mesh],
                viewport,
                culling: Some(culling),
            });
        }
        self.offscreen.submit(slot, self.prepared.clear, |d, cmd| {
            record_draws(d, cmd, &calls);
            Ok(())
        })
    }
}
