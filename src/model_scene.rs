//! A scene for the full model: lights, materials, objects with their own
//! shading, one camera, one output transfer, and what the GPU draws of it.

use glam::{DMat3, DVec3};

use ash::vk;

use crate::error::{Error, Result};
use crate::lighting::Mode;
use crate::mesh::Mesh;
use crate::model::{FrameBlock, Light, Material, ObjectBlock, Shading, Transfer};
use crate::reference::model::srgb_decode;
use crate::texture::Texture;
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
    /// The lights (at most [`crate::model::MAX_LIGHTS`]).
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
    /// The clear colour given to the colour attachments (for an `_SRGB`
    /// target, the linear value that encodes to [`ModelScene::background`]).
    pub clear: [f32; 3],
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
        crate::scene::validate_background(self.background)?;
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
        if self.lights.len() > crate::model::MAX_LIGHTS {
            return Err(Error::InvalidParameter(format!(
                "{} lights; at most {} are supported",
                self.lights.len(),
                crate::model::MAX_LIGHTS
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

    /// Validates the scene and builds what the GPU draws.
    pub fn prepare(&self) -> Result<Prepared> {
        self.validate()?;
        let view = self.camera.view();
        let (blocks, frame) = self.blocks()?;
        let mut meshes: Vec<Mesh> = Vec::new();
        let mut uploaded: Vec<((usize, bool), usize)> = Vec::new();
        let mut draws = Vec::with_capacity(self.objects.len());
        for (object, block) in self.objects.iter().zip(blocks) {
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
            let modelview = view * object.transform.matrix();
            // A mirroring transform turns counter-clockwise triangles clockwise.
            let mirrored = DMat3::from_mat4(modelview).determinant() < 0.0;
            let front_face = if mirrored {
                vk::FrontFace::CLOCKWISE
            } else {
                vk::FrontFace::COUNTER_CLOCKWISE
            };
            let cull = if object.cull_back_faces {
                vk::CullModeFlags::BACK
            } else {
                vk::CullModeFlags::NONE
            };
            draws.push(PreparedDraw {
                mesh,
                block,
                shading: object.shading,
                culling: (cull, front_face),
                texture: object.material.texture,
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
            clear: DVec3::from_array(clear).as_vec3().to_array(),
        })
    }

    /// The uniform blocks alone, per object and for the frame, from the
    /// current camera and lights: what a batch rewrites between frames
    /// ([`crate::model_render::ModelRenderer::update`]).
    pub fn blocks(&self) -> Result<(Vec<ObjectBlock>, FrameBlock)> {
        let view = self.camera.view();
        let projection = self
            .camera
            .projection(f64::from(self.width) / f64::from(self.height));
        let objects = self
            .objects
            .iter()
            .enumerate()
            .map(|(index, object)| {
                let modelview = view * object.transform.matrix();
                ObjectBlock::new(
                    projection,
                    modelview,
                    normal_matrix(modelview),
                    &object.material,
                    object.mode,
                    object.two_sided,
                    index as u32,
                )
            })
            .collect();
        let frame = FrameBlock::new(
            &self.lights,
            view,
            self.transfer,
            self.camera.ortho_height.is_some(),
        )?;
        Ok((objects, frame))
    }
}

/// The shadings a prepared scene uses, each once, in a fixed order.
#[must_use]
pub fn shadings_used(prepared: &Prepared) -> Vec<Shading> {
    [Shading::Flat, Shading::Gouraud, Shading::Phong]
        .into_iter()
        .filter(|s| prepared.draws.iter().any(|d| d.shading == *s))
        .collect()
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
    })
}
