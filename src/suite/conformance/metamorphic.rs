//! The metamorphic relations: a second render of a changed scene whose
//! linear colour must follow from the first one's exactly, with no
//! reference at all. They catch what a shared mistake of the GLSL and its
//! Rust twin would hide from the verdicts.

use std::sync::Arc;

use glam::DVec3;

use crate::error::Result;
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::ModelScene;
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::{Frame, Pixels};

/// A change of the scene and what it must do to the linear-colour tap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    /// Rotating the RGB channels of every light, material, texture and the
    /// background rotates every output channel, bit for bit (each channel
    /// is the same arithmetic on its own values).
    ChannelPermutation,
    /// Doubling every light intensity and emission doubles the linear
    /// colour, bit for bit (scaling by 2 commutes with every rounding),
    /// except where a product passed through the denormal range, which a
    /// driver may flush to zero: an absolute 2⁻¹⁰⁰ covers those.
    Doubling,
}

/// Every relation, in the order they are checked.
pub const RELATIONS: [Relation; 2] = [Relation::ChannelPermutation, Relation::Doubling];

impl Relation {
    /// The relation's name in a failure message.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Relation::ChannelPermutation => "channel permutation",
            Relation::Doubling => "doubling",
        }
    }

    /// `scene`, changed as the relation says.
    #[must_use]
    pub fn changed(self, scene: &ModelScene) -> ModelScene {
        match self {
            Relation::ChannelPermutation => permuted(scene),
            Relation::Doubling => doubled(scene),
        }
    }

    /// Whether the linear colour `after` of a pixel (RGB) follows from its
    /// colour `before` as the relation says.
    #[must_use]
    pub fn holds(self, before: &[f32], after: &[f32]) -> bool {
        match self {
            Relation::ChannelPermutation => after == [before[1], before[2], before[0]],
            // No channel off by more than 2⁻¹⁰⁰ (a NaN compares false: it
            // is left to the verdicts).
            Relation::Doubling => !(0..3).any(|k| {
                (f64::from(after[k]) - 2.0 * f64::from(before[k])).abs() > 2f64.powi(-100)
            }),
        }
    }
}

/// The scene with the RGB channels of every colour rotated (R ← G ← B ← R).
fn permuted(scene: &ModelScene) -> ModelScene {
    let rotate = |v: DVec3| DVec3::new(v.y, v.z, v.x);
    let mut permuted = scene.clone();
    permuted.background = rotate(scene.background);
    for light in &mut permuted.lights {
        light.ambient = rotate(light.ambient);
        light.diffuse = rotate(light.diffuse);
        light.specular = rotate(light.specular);
    }
    for object in &mut permuted.objects {
        let m = &mut object.material;
        m.ambient = rotate(m.ambient);
        m.diffuse = rotate(m.diffuse);
        m.specular = rotate(m.specular);
        m.emission = rotate(m.emission);
    }
    // The texels' channels rotate as they are written for upload.
    for texture in &mut permuted.textures {
        let c = texture.channels;
        texture.channels = [c[1], c[2], c[0], c[3]];
    }
    permuted
}

/// The scene with every light intensity and emission doubled.
fn doubled(scene: &ModelScene) -> ModelScene {
    let mut doubled = scene.clone();
    for light in &mut doubled.lights {
        light.ambient *= 2.0;
        light.diffuse *= 2.0;
        light.specular *= 2.0;
    }
    for object in &mut doubled.objects {
        object.material.emission *= 2.0;
    }
    doubled
}

/// Renders `scene` and every relation's changed scene, each exactly as
/// written ([`ModelRenderer::as_written`]: the light lists of one scene are
/// not its twin's), and compares their linear colours on the covered
/// pixels. Returns one message per relation that fails, naming the first
/// pixel.
pub fn check(device: &Arc<Device>, scene: &ModelScene) -> Result<Vec<String>> {
    let frame = ModelRenderer::as_written(device, scene, Target::Taps)?.render()?;
    let base = linear(&frame);
    let mask = covered(&frame);
    let width = frame.width as usize;
    let mut failures = Vec::new();
    for relation in RELATIONS {
        let mut renderer =
            ModelRenderer::as_written(device, &relation.changed(scene), Target::Taps)?;
        let other = linear(&renderer.render()?);
        drop(renderer);
        let bad = (0..mask.len())
            .filter(|&i| mask[i])
            .find(|&i| !relation.holds(&base[4 * i..4 * i + 3], &other[4 * i..4 * i + 3]));
        if let Some(i) = bad {
            failures.push(format!(
                "metamorphic {} fails at ({}, {}): {:?} then {:?}",
                relation.name(),
                i % width,
                i / width,
                &base[4 * i..4 * i + 3],
                &other[4 * i..4 * i + 3]
            ));
        }
    }
    Ok(failures)
}

/// The linear-colour tap (attachment 1), RGBA per pixel.
fn linear(frame: &Frame) -> Vec<f32> {
    match frame.attachments.get(1) {
        Some(Pixels::Float(v)) => v.clone(),
        _ => Vec::new(),
    }
}

/// Per pixel, whether a triangle covers it (the position tap's w, attachment 2).
fn covered(frame: &Frame) -> Vec<bool> {
    match frame.attachments.get(2) {
        Some(Pixels::Float(v)) => v.chunks_exact(4).map(|p| p[3] != 0.0).collect(),
        _ => Vec::new(),
    }
}
