//! A scene for the full model: lights, materials, objects with their own
//! shading, one camera, one output transfer, and what the GPU draws of it.

use glam::DVec3;

use ash::vk;

use crate::error::{Error, Result};
use crate::lecture::lighting::Mode;
use crate::mesh::Mesh;
use crate::model::alpha::Alpha;
use crate::model::blocks::{FrameBlock, ObjectBlock};
use crate::model::params::{Light, Material, Shading, Transfer};
use crate::reference::model::srgb_decode;
use crate::shader_interface::texture::Texture;
use crate::transform::visibility::{in_frustum, view_bounds};
use crate::transform::{normal_matrix, Camera, ModelTransform};

/// One mesh placed in the world, with how it is lit.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelObject {
    /// A name for messages and reports.
    pub name: String,
    /// Index into [`ModelScene::meshes`].
    pub mesh: usize,
    /// Model → world.
    pub transform: ModelTransform,
    /// Its material.
    pub material: Material,
    /// Flat, Gouraud or Phong.
    pub shading: Shading,
    /// Blinn–Phong or Phong specular.
    pub mode: Mode,
    /// Light the back of each triangle with the normal flipped.
    pub two_sided: bool,
    /// Do not draw triangles facing away from the camera.
    pub cull_back_faces: bool,
}

/// A whole image for the full model.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelScene {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Clear colour, as stored in the image (0..1).
    pub background: DVec3,
    /// The camera; its aspect is the image's.
    pub camera: Camera,
    /// The lights (at most [`crate::model::params::MAX_LIGHTS`]).
    pub lights: Vec<Light>,
    /// The meshes objects refer to.
    pub meshes: Vec<Mesh>,
    /// The objects, drawn in order.
    pub objects: Vec<ModelObject>,
    /// How colours are stored.
    pub transfer: Transfer,
    /// The diffuse textures materials refer to.
    pub textures: Vec<Texture>,
    /// Samples per pixel: 1, or 4 (multisampling resolved on the GPU).
    pub msaa: u32,
    /// Opaque (the background drawn), or coverage alpha over a transparent
    /// background ([`crate::model::alpha`]), beside which `background`
    /// must be left black ([`Alpha::validate`]).
    pub alpha: Alpha,
}

/// One draw as the GPU records it.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedDraw {
    /// Index into [`Prepared::meshes`].
    pub mesh: usize,
    /// Its `Object` block.
    pub block: ObjectBlock,
    /// Its pipeline's shading.
    pub shading: Shading,
    /// Cull mode and front face (dynamic state).
    pub culling: (vk::CullModeFlags, vk::FrontFace),
    /// Its material's texture as an index into [`ModelScene::textures`], or
    /// `None` for the 1×1 white texture.
    pub texture: Option<usize>,
    /// Whether its bounding sphere reaches into the view frustum; a draw
    /// that cannot make a fragment is not recorded ([`crate::transform::visibility::in_frustum`]).
    pub visible: bool,
}

/// The uniform blocks of one frame, and which objects may be seen in it.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameBlocks {
    /// One `Object` block per object.
    pub objects: Vec<ObjectBlock>,
    /// Whether each object's bounding sphere reaches into the view frustum.
    pub visible: Vec<bool>,
    /// Each object's cull mode and front face in this frame
    /// ([`crate::transform::visibility::culling`]).
    pub culling: Vec<(vk::CullModeFlags, vk::FrontFace)>,
    /// The `Frame` block.
    pub frame: FrameBlock,
}

/// Everything the GPU is given for a [`ModelScene`]; the cross-check reads
/// the same, so both sides see one set of f32 values.
#[derive(Clone, Debug, PartialEq)]
pub struct Prepared {
    /// The meshes as drawn: a flat-shaded object's mesh has its vertices
    /// unshared and the face normal at each, so the provoking vertex carries it.
    pub meshes: Vec<Mesh>,
    /// The draws, in order; `flags.z` of each block is its index.
    pub draws: Vec<PreparedDraw>,
    /// The `Frame` block.
    pub frame: FrameBlock,
    /// The clear value given to the colour attachments, RGBA: the
    /// background with alpha 1 (for an `_SRGB` target, the linear value
    /// that encodes to [`ModelScene::background`]), or transparent black
    /// for coverage alpha ([`Alpha::clear`]).
    pub clear: [f32; 4],
    /// Per scene mesh, whether its back faces may be culled where it is seen
    /// from outside: it is closed ([`Mesh::is_closed`]), and culling was asked
    /// for. A batch re-decides the culling each frame from this.
    pub closed: Vec<bool>,
}

impl Prepared {
    /// Every draw's `Object` block as the reference reads it (f64).
    #[must_use]
    pub fn object_uniforms(&self) -> Vec<crate::reference::model::ObjectU> {
        self.draws
            .iter()
            .map(|d| crate::reference::model::ObjectU::from_block(&d.block))
            .collect()
    }
}

impl ModelScene {
    /// Checks every parameter before anything is sent to the GPU.
    pub fn validate(&self) -> Result<()> {
        crate::lecture::scene::validate_background(self.background)?;
        self.alpha
            .validate(self.background.to_array(), self.transfer, self.msaa)?;
        self.camera.validate()?;
        if self.msaa != 1 && self.msaa != 4 {
            return Err(Error::InvalidParameter(format!(
                "msaa = {}: lavapipe offers 1 and 4 samples, and phongvk supports those",
                self.msaa
            )));
        }
        if let Transfer::Gamma(g) = self.transfer {
            if !(g.is_finite() && g > 0.0) {
                return Err(Error::InvalidParameter(format!(
                    "gamma {g} must be finite and > 0"
                )));
            }
        }
        for (i, light) in self.lights.iter().enumerate() {
            light.validate(&format!("light {}", i + 1))?;
        }
        if self.lights.len() > crate::model::params::MAX_LIGHTS {
            return Err(Error::InvalidParameter(format!(
                "{} lights; at most {} are supported",
                self.lights.len(),
                crate::model::params::MAX_LIGHTS
            )));
        }
        for object in &self.objects {
            object.transform.validate()?;
            object
                .material
                .validate(&format!("object {:?}", object.name))?;
            if let Some(t) = object
                .material
                .texture
                .filter(|&t| t >= self.textures.len())
            {
                return Err(Error::InvalidParameter(format!(
                    "object {:?} refers to texture {t} of {}",
                    object.name,
                    self.textures.len()
                )));
            }
            if object.mesh >= self.meshes.len() {
                return Err(Error::InvalidParameter(format!(
                    "object {:?} refers to mesh {} of {}",
                    object.name,
                    object.mesh,
                    self.meshes.len()
                )));
            }
        }
        Ok(())
    }

    /// Validates the scene and builds what the GPU draws, each object lit
    /// only by the lights that can move one of its output codes
    /// ([`ModelScene::object_lights`]).
    pub fn prepare(&self) -> Result<Prepared> {
        self.prepare_with(true, true)
    }

    /// [`ModelScene::prepare`], with `cull_lights = false` keeping every
    /// light for every object and `cull_closed = false` every back face:
    /// both false, the scene exactly as written. With `cull_lights`, objects
    /// are lit only by the lights that can move their codes; with
    /// `cull_closed`, the back faces of closed meshes seen from outside are
    /// culled ([`crate::transform::visibility::culling`]).
    pub fn prepare_with(&self, cull_lights: bool, cull_closed: bool) -> Result<Prepared> {
        self.validate()?;
        // Closedness is a property of the mesh, found once (it welds the
        // vertices): a batch keeps it and re-decides the culling each frame.
        // It is found only where it can change a decision: for an object
        // that does not cull its back faces anyway and is seen from outside
        // ([`crate::transform::visibility::seen_from_outside`]). `false` elsewhere is
        // always safe: not culling never changes a pixel, only the time.
        let mut closed = vec![false; self.meshes.len()];
        if cull_closed {
            let view = self.camera.view();
            let mut found = vec![false; self.meshes.len()];
            for object in &self.objects {
                let bounds =
                    view_bounds(&self.meshes[object.mesh], view * object.transform.matrix());
                let decides = !object.cull_back_faces
                    && crate::transform::visibility::seen_from_outside(bounds, self.camera.near);
                if decides && !found[object.mesh] {
                    found[object.mesh] = true;
                    closed[object.mesh] = self.meshes[object.mesh].is_closed();
                }
            }
        }
        let FrameBlocks {
            objects: blocks,
            visible,
            culling,
            frame,
        } = self.blocks(cull_lights, &closed)?;
        let mut meshes: Vec<Mesh> = Vec::new();
        let mut uploaded: Vec<((usize, bool), usize)> = Vec::new();
        let mut draws = Vec::with_capacity(self.objects.len());
        for (((object, block), visible), culling) in
            self.objects.iter().zip(blocks).zip(visible).zip(culling)
        {
            let flat = object.shading == Shading::Flat;
            let key = (object.mesh, flat);
            let mesh = match uploaded.iter().find(|(k, _)| *k == key) {
                Some(&(_, i)) => i,
                None => {
                    let source = &self.meshes[object.mesh];
                    meshes.push(if flat {
                        source.with_flat_normals()
                    } else {
                        source.clone()
                    });
                    uploaded.push((key, meshes.len() - 1));
                    meshes.len() - 1
                }
            };
            draws.push(PreparedDraw {
                mesh,
                block,
                shading: object.shading,
                culling,
                texture: object.material.texture,
                visible,
            });
        }
        let clear = if self.transfer == Transfer::SrgbTarget {
            self.background.to_array().map(srgb_decode)
        } else {
            self.background.to_array()
        };
        Ok(Prepared {
            meshes,
            draws,
            frame,
            clear: self
                .alpha
                .clear(DVec3::from_array(clear).as_vec3().to_array()),
            closed,
        })
    }

    /// The uniform blocks alone, per object and for the frame, from the
    /// current camera and lights: what a batch rewrites between frames
    /// ([`crate::model::render::ModelRenderer::update`]). `closed[mesh]`:
    /// whether that mesh's back faces may be culled where it is seen from
    /// outside ([`Prepared::closed`]).
    pub fn blocks(&self, cull_lights: bool, closed: &[bool]) -> Result<FrameBlocks> {
        let view = self.camera.view();
        let projection = self
            .camera
            .projection(f64::from(self.width) / f64::from(self.height));
        let frame = FrameBlock::new(
            &self.lights,
            view,
            self.transfer,
            self.camera.ortho_height.is_some(),
            self.camera.infinite_viewer && self.camera.ortho_height.is_none(),
        )?;
        let mut visible = Vec::with_capacity(self.objects.len());
        let mut culling = Vec::with_capacity(self.objects.len());
        let objects = self
            .objects
            .iter()
            .enumerate()
            .map(|(index, object)| -> Result<ObjectBlock> {
                let modelview = view * object.transform.matrix();
                let (centre, radius) = view_bounds(&self.meshes[object.mesh], modelview);
                let reach = centre.abs().max_element() + radius;
                if reach.is_nan() || reach > crate::model::params::VIEW_DISTANCE_MAX {
                    return Err(Error::InvalidParameter(format!(
                        "object {:?} reaches {:e} from the camera in view space, beyond {:e} (f32 lighting needs d² to fit)",
                        object.name,
                        reach,
                        crate::model::params::VIEW_DISTANCE_MAX
                    )));
                }
                visible.push(in_frustum(projection, centre, radius));
                let is_closed = closed.get(object.mesh).copied().unwrap_or(false);
                culling.push(crate::transform::visibility::culling(
                    object.cull_back_faces,
                    is_closed.then_some((centre, radius)),
                    modelview,
                    self.camera.near,
                ));
                let mut block = ObjectBlock::new(
                    projection,
                    modelview,
                    normal_matrix(modelview),
                    &object.material,
                    object.mode,
                    object.two_sided,
                    index as u32,
                );
                if cull_lights {
                    let kept = self.object_lights(&frame, &block, centre, radius);
                    if kept.len() < frame.counts[0].max(0) as usize {
                        block.flags[3] = kept.len() as i32;
                        for (n, j) in kept.into_iter().enumerate() {
                            block.light_list[n / 4][n % 4] = j as i32;
                        }
                    }
                }
                Ok(block)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(FrameBlocks {
            objects,
            visible,
            culling,
            frame,
        })
    }

    /// The largest change of a linear colour channel that moves its encoded
    /// value by at most half a code, whatever the colour: then rounding moves
    /// the 8-bit code by at most 1.
    ///
    /// - gamma g ≥ 1: `c^(1/g)` is concave, so `(c + δ)^(1/g) − c^(1/g) ≤ δ^(1/g)`:
    ///   δ = (0.5/255)^g;
    /// - gamma g < 1: the slope on [0, 1] is at most 1/g: δ = g·0.5/255;
    /// - the sRGB curve (in the shader or the `_SRGB` target): the slope is at
    ///   most 12.92 (its linear segment): δ = 0.5/255/12.92;
    /// - none: δ = 0.5/255.
    #[must_use]
    pub fn code_slack(&self) -> f64 {
        let half_code: f64 = 0.5 / 255.0;
        match self.transfer {
            Transfer::Gamma(g) if g >= 1.0 => half_code.powf(g),
            Transfer::Gamma(g) => half_code * g,
            Transfer::Srgb | Transfer::SrgbTarget => half_code / 12.92,
            Transfer::Linear => half_code,
        }
    }

    /// The lights that light one object, ascending (its `lightList`): every
    /// light whose contribution, summed with the others dropped, cannot
    /// exceed [`ModelScene::code_slack`] anywhere on the object (its bounding
    /// sphere `centre`, `radius` in view space, [`crate::transform::visibility::view_bounds`]) is dropped,
    /// the weakest first.
    ///
    /// A light adds `k_a·I_a + att·spot·(k_s·spec·I_s + λ·k_d·texel·I_d)`
    /// per channel with `λ, spot, texel ≤ 1` and `spec = pow(N·H, n) ≤
    /// (1 + 4u)^n` (N·H ≤ 1 up to f32 rounding), so it is at most
    /// `k_a·I_a + att_max·((1 + 4u)^n·k_s·I_s + k_d·I_d)`, where `att_max` is
    /// the attenuation at the sphere's nearest point to the light.
    #[must_use]
    pub fn object_lights(
        &self,
        frame: &FrameBlock,
        block: &ObjectBlock,
        centre: DVec3,
        radius: f64,
    ) -> Vec<usize> {
        let d3 = |v: [f32; 4]| DVec3::new(v[0].into(), v[1].into(), v[2].into());
        let (ka, kd, ks) = (
            d3(block.ambient_color),
            d3(block.diffuse_color),
            d3(block.spec_color),
        );
        let shininess = f64::from(block.spec_color[3]);
        let spec_max = (shininess * 4.0 / 16_777_216.0).exp();
        let count = (frame.counts[0].max(0) as usize).min(crate::model::params::MAX_LIGHTS);
        let mut bounds: Vec<(f64, usize)> = frame.lights[..count]
            .iter()
            .enumerate()
            .map(|(j, light)| {
                let k = light.attenuation.map(f64::from);
                let att = if light.kind().positional() {
                    let d = ((d3(light.position) - centre).length() - radius).max(0.0);
                    let denominator = k[0] + k[1] * d + k[2] * d * d;
                    if denominator > 0.0 {
                        k[3] / denominator
                    } else {
                        f64::INFINITY
                    }
                } else {
                    k[3]
                };
                let bound = ka * d3(light.ambient)
                    + att.abs() * (spec_max * ks * d3(light.specular) + kd * d3(light.diffuse));
                (bound.max_element(), j)
            })
            .collect();
        bounds.sort_by(|a, b| a.0.total_cmp(&b.0));
        let slack = self.code_slack();
        let mut dropped = 0.0;
        let mut kept: Vec<usize> = Vec::with_capacity(count);
        for (bound, j) in bounds {
            // NaN bounds (a broken light) are never dropped.
            if kept.is_empty() && !bound.is_nan() && dropped + bound <= slack {
                dropped += bound;
            } else {
                kept.push(j);
            }
        }
        kept.sort_unstable();
        kept
    }
}

/// The lecture's sphere as a one-object model scene (a test and an example).
pub fn lecture_sphere(width: u32, height: u32, shading: Shading) -> Result<ModelScene> {
    Ok(ModelScene {
        width,
        height,
        background: DVec3::ZERO,
        camera: Camera::default(),
        lights: vec![Light::lecture()],
        meshes: vec![Mesh::uv_sphere(48, 96)?],
        objects: vec![ModelObject {
            name: "sphere".into(),
            mesh: 0,
            transform: ModelTransform::default(),
            material: Material::lecture(),
            shading,
            mode: Mode::BlinnPhong,
            two_sided: false,
            cull_back_faces: false,
        }],
        transfer: Transfer::Gamma(2.2),
        textures: Vec::new(),
        msaa: 1,
        alpha: Alpha::Opaque,
    })
}

#[cfg(test)]
mod frustum_tests {
    use super::*;

    #[test]
    fn an_object_behind_the_camera_is_marked_invisible() {
        let mut scene = lecture_sphere(32, 32, Shading::Phong).unwrap();
        let mut behind = scene.objects[0].clone();
        behind.transform.translate = DVec3::new(0.0, 0.0, 10.0);
        scene.objects.push(behind);
        let prepared = scene.prepare().unwrap();
        assert_eq!(
            prepared.draws.iter().map(|d| d.visible).collect::<Vec<_>>(),
            [true, false]
        );
    }
}
