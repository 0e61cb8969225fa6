//! The specialization of the model's pipelines: what the scene analysis
//! knows when it builds one, so the JIT never sees a branch the scene
//! cannot take.
//!
//! [`Variant`] is one draw's part (constants 0, 1, 4–6 and 8–11),
//! [`FrameConstants`] the frame's (2, 3, 7 and 12): together the
//! `constant_id`s of `glsl/model_lighting.glsl` and `glsl/model.vert` /
//! `.frag`, in [`FrameConstants::constants`]. With every constant at its
//! default the pipeline is generic and reads everything from the uniform
//! blocks; each specialized pipeline must match it bit for bit
//! (`tests/specialization.rs`).

use crate::model::blocks::FrameBlock;
use crate::model::params::{Shading, MAX_LIGHTS};
use crate::model::scene::PreparedDraw;
use crate::reference::model::ObjectU;
use crate::shader_interface::light_kind::MASKS;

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
    pub kinds: [u32; MASKS.len()],
    /// `LIST_IS_PREFIX` (constant 11): the object's lights are 0, 1, …, so
    /// the shader need not look them up in `lightList`.
    pub prefix: bool,
}

impl Variant {
    /// The variant `draw` needs in `frame`; `specialize = false` gives the
    /// generic pipeline of its shading, which reads everything from the blocks.
    #[must_use]
    pub fn of(draw: &PreparedDraw, frame: &FrameBlock, specialize: bool) -> Self {
        if !specialize {
            return Variant {
                shading: draw.shading,
                lights: -1,
                mode: -1,
                specular: true,
                textured: true,
                kinds: [0; MASKS.len()],
                prefix: false,
            };
        }
        let o = ObjectU::from_block(&draw.block);
        let count = (frame.counts[0].max(0) as usize).min(MAX_LIGHTS);
        let lit = o.lights(count);
        let mut kinds = [0u32; MASKS.len()];
        for (n, &j) in lit.iter().enumerate() {
            let kind = frame.lights[j].kind();
            for (bits, mask) in kinds.iter_mut().zip(&MASKS) {
                if (mask.of)(kind) {
                    *bits |= 1u32 << n;
                }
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

/// The frame's specialization constants 2, 3, 7 and 12 (transfer,
/// orthographic camera, whether the light kinds are fixed, infinite viewer),
/// from the `Frame` block; −1 and unknown for the generic pipeline.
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

    /// Constants 0–12 for `variant`, in `constant_id` order; the light-kind
    /// masks go where [`MASKS`] declares them (they are GLSL ints: the bit
    /// patterns travel unchanged).
    #[must_use]
    pub fn constants(&self, variant: &Variant) -> [i32; 13] {
        let mut constants = [
            variant.shading.constant(),
            variant.lights,
            self.transfer,
            self.orthographic,
            variant.mode,
            i32::from(variant.specular),
            i32::from(variant.textured),
            self.kinds_known,
            0,
            0,
            0,
            i32::from(variant.prefix),
            self.infinite_viewer,
        ];
        for (mask, bits) in MASKS.iter().zip(variant.kinds) {
            constants[mask.constant_id as usize] = bits as i32;
        }
        constants
    }
}
