//! The full model put to work: a [`ModelScene`] in, a frame out.
//!
//! [`ModelRenderer`] is the model *program*: a pipeline layout with the
//! per-draw `Object` block (dynamic uniform buffer, binding 0) and the
//! per-frame `Frame` block of lights (binding 1), one pipeline per variant
//! the scene's draws use ([`crate::model::variant`]: only those are built),
//! and the scene's meshes, recorded into an [`Offscreen`] frame.

use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result};
use crate::model::alpha::Alpha;
use crate::model::implementation::Arithmetic;
use crate::model::params::Transfer;
use crate::model::scene::{ModelScene, Prepared, PreparedDraw};
use crate::model::uniforms::Uniforms;
use crate::model::uploads::{upload_meshes, upload_textures, DeviceTexture, Stream};
use crate::model::variant::{FrameConstants, Variant};
use crate::reference::texture::{Precision, SampledTexture};
use crate::vulkan::descriptors::DescriptorSet;
use crate::vulkan::device::Device;
use crate::vulkan::draw::{record_draws, DrawCall};
use crate::vulkan::mesh_buffers::MeshBuffers;
use crate::vulkan::offscreen::{Frame, Offscreen, Rect};
use crate::vulkan::pipeline::{
    Outputs, Pipeline, PipelineDesc, PipelineLayout, COLOR_FORMAT, FLOAT_FORMAT, MODEL_DIAG,
    MODEL_TAPS,
};
use crate::vulkan::shaders;

/// The 8-bit target that encodes sRGB on store.
pub const SRGB_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// What the renderer writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// 8-bit codes (UNORM, or `_SRGB` for [`Transfer::SrgbTarget`]).
    Codes,
    /// The shader's f32 output.
    Float,
    /// 8-bit codes plus the cross-check's taps, each fragment's triangle
    /// from a flat integer on the unwelded vertex stream
    /// ([`crate::mesh::Mesh::unwelded`]): every
    /// Vulkan device can give it.
    Taps,
    /// The same taps with the triangle from `gl_PrimitiveID`, on the indexed
    /// stream, as they were read before: needs `geometryShader`. Kept only as
    /// the witness that [`Target::Taps`] gives the same taps
    /// (`tests/taps_stream.rs`).
    TapsByPrimitiveId,
    /// 8-bit codes plus light 0's intermediates (the DIAG variant), to name
    /// the first operation of a failing pixel that left its interval.
    Diagnostics,
}

impl Target {
    /// Whether the frame holds taps beside its codes (one fragment's inputs
    /// per pixel, so only single-sampled and opaque).
    #[must_use]
    pub fn has_taps(self) -> bool {
        matches!(
            self,
            Target::Taps | Target::TapsByPrimitiveId | Target::Diagnostics
        )
    }

    /// phongvk's own shaders for this target: (vertex, fragment).
    #[must_use]
    pub fn shaders(self) -> (&'static [u8], &'static [u8]) {
        match self {
            Target::Codes | Target::Float => (shaders::MODEL_VERT, shaders::MODEL_FRAG),
            Target::Taps => (shaders::MODEL_TAPS_VERT, shaders::MODEL_TAPS_FRAG),
            Target::TapsByPrimitiveId => {
                (shaders::MODEL_VERT, shaders::MODEL_TAPS_PRIMITIVE_ID_FRAG)
            }
            Target::Diagnostics => (shaders::MODEL_TAPS_VERT, shaders::MODEL_DIAG_FRAG),
        }
    }

    /// The vertex stream the target's vertex shader reads.
    #[must_use]
    pub(crate) fn stream(self) -> Stream {
        match self {
            Target::Taps | Target::Diagnostics => Stream::Unwelded,
            Target::Codes | Target::Float | Target::TapsByPrimitiveId => Stream::Indexed,
        }
    }
}

/// Which pipelines a build uses: the ones specialized on what the scene
/// analysis knows ([`crate::model::variant`]), or the generic ones, which
/// read the light count, kinds, transfer and mode from the uniform blocks.
/// Both must give the same codes (tests/specialization.rs); the suite can
/// judge either, so a port's generic branches are tested too.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum Pipelines {
    /// Specialized, every exact skip made: what `render` and batches use.
    #[default]
    Specialized,
    /// Generic, every light and back face kept: the scene exactly as written.
    Generic,
}

/// The skips a build makes: culled back faces change no pixel but the ties
/// a back face won by rounding; a dropped light moves no code by more than
/// 1 (it moves the encoded value by at most half a code), and the
/// reference drops it too.
#[derive(Clone, Copy, Debug)]
struct Skips {
    /// Light each object only by the lights that can move its codes
    /// ([`ModelScene::object_lights`]); the pipelines are specialized on it.
    lights: bool,
    /// Cull the back faces of closed meshes seen from outside
    /// ([`crate::transform::visibility::culling`]): dynamic state, decided each frame.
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
    textures: Vec<DeviceTexture>,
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

    /// Specialized like [`ModelRenderer::new`], but with every light kept for
    /// every object and every back face drawn: the scene exactly as written.
    /// For relations between renders of two scenes (the metamorphic checks):
    /// the skips change no code, but they do change the linear colour, and
    /// a light dropped below half a code in one scene may be kept in its
    /// doubled twin.
    pub fn as_written(device: &Arc<Device>, scene: &ModelScene, target: Target) -> Result<Self> {
        Self::build(device, scene, target, None, 1, true, Skips::NONE)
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

    /// [`ModelRenderer::with_shaders`] or [`ModelRenderer::with_shaders_unspecialized`],
    /// as `pipelines` says.
    pub fn with_pipelines(
        device: &Arc<Device>,
        scene: &ModelScene,
        target: Target,
        replacement: Option<(&[u8], &[u8])>,
        pipelines: Pipelines,
    ) -> Result<Self> {
        match pipelines {
            Pipelines::Specialized => Self::with_shaders(device, scene, target, replacement),
            Pipelines::Generic => {
                Self::with_shaders_unspecialized(device, scene, target, replacement)
            }
        }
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
        let (outputs, samples) = attachments(device, scene, target)?;
        let mut offscreen =
            Offscreen::multisampled(device, scene.width, scene.height, outputs, samples)?;
        if frames > 1 {
            offscreen.add_second_frame()?;
        }
        let layout = model_layout(device)?;
        let shaders = replacement.unwrap_or(target.shaders());
        let frame_constants = FrameConstants::of(&prepared.frame, specialize);
        let variants: Vec<Variant> = prepared
            .draws
            .iter()
            .map(|draw| Variant::of(draw, &prepared.frame, specialize))
            .collect();
        let pipelines = variant_pipelines(
            device,
            &layout,
            shaders,
            &outputs.formats(),
            samples,
            frame_constants,
            &variants,
        )?;
        let uniforms = (0..offscreen.frames_in_flight())
            .map(|_| Uniforms::for_prepared(device, layout.set_layout, &prepared))
            .collect::<Result<Vec<_>>>()?;
        let (textures, texture_sets) = upload_textures(device, &layout, &scene.textures)?;
        let meshes = upload_meshes(device, &prepared, target.stream())?;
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

    /// The device's filtering and snapping precision (`subTexelPrecisionBits`,
    /// `mipmapPrecisionBits`, `subPixelPrecisionBits`), and the snapping of
    /// its named model of arithmetic ([`Arithmetic`]).
    #[must_use]
    pub fn precision(&self) -> Precision {
        let physical = &self.offscreen.device().physical;
        let limits = &physical.limits;
        Precision {
            sub_texel: 0.5f64.powi(limits.sub_texel_precision_bits as i32),
            mipmap: 0.5f64.powi(limits.mipmap_precision_bits as i32),
            sub_pixel_bits: limits.sub_pixel_precision_bits,
            snapping: Arithmetic::of(physical).snapping,
        }
    }

    /// The framebuffer and the device's rasterization precision, for the
    /// raster verdict ([`crate::suite::raster_verdict`]); `samples` as rendered.
    #[must_use]
    pub fn raster_setup(&self, samples: u32) -> crate::reference::raster::Setup {
        let extent = self.offscreen.extent();
        let precision = self.precision();
        crate::reference::raster::Setup {
            width: extent.width,
            height: extent.height,
            samples,
            sub_pixel_bits: precision.sub_pixel_bits,
            snapping: precision.snapping,
        }
    }

    /// The texture each draw samples, as the GPU holds it: its levels read
    /// back (the first time only; a plain render never asks). Call between
    /// frames, not while one is in flight.
    pub fn draw_textures(&self) -> Result<Vec<SampledTexture>> {
        self.prepared
            .draws
            .iter()
            .map(|d| {
                self.textures[d.texture.map_or(0, |t| t + 1)]
                    .sampled()
                    .cloned()
            })
            .collect()
    }

    /// Renders the scene: records, submits, waits and reads back one frame.
    pub fn render(&mut self) -> Result<Frame> {
        self.with_draws(0, |offscreen, clear, calls| {
            offscreen.render(clear, |d, cmd| {
                record_draws(d, cmd, calls);
                Ok(())
            })
        })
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
                    let moved = PreparedDraw {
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

    /// Records and submits a batch's frame `slot` with its uniform blocks;
    /// returns without waiting.
    pub fn submit(&mut self, slot: usize) -> Result<()> {
        self.with_draws(slot, |offscreen, clear, calls| {
            offscreen.submit(slot, clear, |d, cmd| {
                record_draws(d, cmd, calls);
                Ok(())
            })
        })
    }

    /// Gives `frame` the offscreen frame, the clear colour and the draws of
    /// the visible objects with frame `slot`'s uniform blocks.
    fn with_draws<T>(
        &mut self,
        slot: usize,
        frame: impl FnOnce(&mut Offscreen, [f32; 4], &[DrawCall<'_>]) -> Result<T>,
    ) -> Result<T> {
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
        frame(&mut self.offscreen, self.prepared.clear, &calls)
    }
}

/// The colour attachments `target` writes and the samples per pixel;
/// refused where the device or the scene cannot give them.
fn attachments(
    device: &Device,
    scene: &ModelScene,
    target: Target,
) -> Result<(Outputs, vk::SampleCountFlags)> {
    let color = match (target, scene.transfer) {
        (Target::Float, _) => FLOAT_FORMAT,
        (_, Transfer::SrgbTarget) => SRGB_FORMAT,
        _ => COLOR_FORMAT,
    };
    let outputs = match target {
        Target::Taps | Target::TapsByPrimitiveId => Outputs::Taps(color, MODEL_TAPS),
        Target::Diagnostics => Outputs::Taps(color, MODEL_DIAG),
        Target::Codes | Target::Float => Outputs::Color(color),
    };
    if target == Target::TapsByPrimitiveId && !device.geometry_shader {
        return Err(Error::Unsupported(format!(
            "{}: geometryShader (the witness taps read gl_PrimitiveID in the fragment shader; \
             the device lacks it, or was made without it)",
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
    if target.has_taps() && scene.msaa != 1 {
        return Err(Error::InvalidParameter(
            "the cross-check's taps need msaa = 1: a resolve would average positions and primitive IDs".into(),
        ));
    }
    if target.has_taps() && scene.alpha != Alpha::Opaque {
        return Err(Error::InvalidParameter(
            "the cross-check's taps judge an opaque frame: its uncovered pixels must be the background, alpha 1".into(),
        ));
    }
    Ok((outputs, samples))
}

/// The model program's pipeline layout: set 0 the `Object` block (dynamic:
/// one slot per draw, binding 0) and the `Frame` block (binding 1), set 1
/// the material's texture.
fn model_layout(device: &Arc<Device>) -> Result<PipelineLayout> {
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
    PipelineLayout::with_sets(device, &[&bindings, std::slice::from_ref(&texture_binding)])
}

/// One pipeline per variant the draws use, and no other, with the
/// `(vertex, fragment)` shaders.
fn variant_pipelines(
    device: &Arc<Device>,
    layout: &PipelineLayout,
    (vertex, fragment): (&[u8], &[u8]),
    formats: &[vk::Format],
    samples: vk::SampleCountFlags,
    frame_constants: FrameConstants,
    variants: &[Variant],
) -> Result<Vec<(Variant, Pipeline)>> {
    let mut pipelines: Vec<(Variant, Pipeline)> = Vec::new();
    for &variant in variants {
        if pipelines.iter().any(|(v, _)| *v == variant) {
            continue;
        }
        let constants = frame_constants.constants(&variant);
        let desc = PipelineDesc {
            name: &format!("model {variant:?}"),
            vertex,
            fragment,
            color_formats: formats,
            specialization: &constants,
            dynamic_culling: true,
            samples,
        };
        pipelines.push((variant, Pipeline::new(device, layout, &desc)?));
    }
    Ok(pipelines)
}
