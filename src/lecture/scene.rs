//! What to render: meshes placed by model transforms, seen by a camera, lit
//! by the lecture's light, in one or more panels of one image.
//!
//! The default job is [`Scene::lecture`]: the lecture's comparison panels in
//! one picture.

use ash::vk;
use glam::DVec3;

use crate::error::{Error, Result};
use crate::lecture::lighting::{LectureBlock, LectureUniforms, Lighting, Mode};
use crate::mesh::Mesh;
use crate::transform::{normal_matrix, Camera, ModelTransform};
use crate::vulkan::offscreen::Rect;

/// One mesh placed in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Index into [`Scene::meshes`].
    pub mesh: usize,
    /// Model → world.
    pub transform: ModelTransform,
}

/// A part of the image with its own camera and lighting.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Where in the image (viewport and scissor).
    pub viewport: Rect,
    /// The camera; its aspect is the viewport's.
    pub camera: Camera,
    /// The lecture's parameters for this panel.
    pub lighting: Lighting,
    /// What it shows.
    pub objects: Vec<Object>,
    /// Its caption, which the default job draws in the panel's top-left
    /// corner ([`crate::lecture::caption`]); ASCII, as the bitmap font has
    /// no other characters.
    pub label: String,
}

/// A whole image to render.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Clear colour, as stored (0..1 per channel).
    pub background: DVec3,
    /// The meshes objects refer to.
    pub meshes: Vec<Mesh>,
    /// The panels, drawn in order.
    pub panels: Vec<Panel>,
}

impl Scene {
    /// One mesh, one camera, one light, filling the image.
    #[must_use]
    pub fn single(
        width: u32,
        height: u32,
        mesh: Mesh,
        transform: ModelTransform,
        camera: Camera,
        lighting: Lighting,
        background: DVec3,
    ) -> Self {
        Scene {
            width,
            height,
            background,
            meshes: vec![mesh],
            panels: vec![Panel {
                viewport: Rect {
                    x: 0,
                    y: 0,
                    width,
                    height,
                },
                camera,
                lighting,
                objects: vec![Object { mesh: 0, transform }],
                label: String::new(),
            }],
        }
    }

    /// The lecture's comparison panels in a 2×2 grid, each labelled with its
    /// caption (in quotes):
    ///
    /// | | left | right |
    /// |---|---|---|
    /// | top | Blinn–Phong, shininess 16: "Blinn-Phong, s = 16" | Phong, shininess 16, so the exponent is s/4 = 4: "Phong, s/4" |
    /// | bottom | Blinn–Phong, shininess 64: "Blinn-Phong, s = 64" | flat (left sphere) vs smooth (right sphere), 8×16: "flat \| smooth normals" |
    ///
    /// Every panel uses the lecture's defaults otherwise: camera at (0, 0, 3),
    /// light at view-space (1, 1, 1), red material, gamma 2.2.
    pub fn lecture(width: u32, height: u32) -> Result<Self> {
        let smooth = Mesh::uv_sphere(96, 192)?;
        let coarse = Mesh::uv_sphere(8, 16)?;
        let faceted = coarse.with_flat_normals();
        let (left, top) = (width / 2, height / 2);
        let rect = |col: u32, row: u32| Rect {
            x: col * left,
            y: row * top,
            width: if col == 0 { left } else { width - left },
            height: if row == 0 { top } else { height - top },
        };
        if left == 0 || top == 0 {
            return Err(Error::InvalidParameter(format!(
                "the lecture scene needs at least 2x2 pixels, got {width}x{height}"
            )));
        }
        let lit = |mode, shininess| Lighting {
            mode,
            shininess,
            ..Lighting::default()
        };
        let sphere = |mesh| {
            vec![Object {
                mesh,
                transform: ModelTransform::default(),
            }]
        };
        let half = |mesh, x| Object {
            mesh,
            transform: ModelTransform {
                scale: DVec3::splat(0.5),
                translate: DVec3::new(x, 0.0, 0.0),
                ..Default::default()
            },
        };
        let panel = |viewport, lighting, objects, label: &str| Panel {
            viewport,
            camera: Camera::default(),
            lighting,
            objects,
            label: label.to_string(),
        };
        Ok(Scene {
            width,
            height,
            background: DVec3::ZERO,
            meshes: vec![smooth, faceted, coarse],
            panels: vec![
                panel(
                    rect(0, 0),
                    lit(Mode::BlinnPhong, 16.0),
                    sphere(0),
                    "Blinn-Phong, s = 16",
                ),
                panel(rect(1, 0), lit(Mode::Phong, 16.0), sphere(0), "Phong, s/4"),
                panel(
                    rect(0, 1),
                    lit(Mode::BlinnPhong, 64.0),
                    sphere(0),
                    "Blinn-Phong, s = 64",
                ),
                panel(
                    rect(1, 1),
                    lit(Mode::BlinnPhong, 16.0),
                    vec![half(1, -0.55), half(2, 0.55)],
                    "flat | smooth normals",
                ),
            ],
        })
    }

    /// Checks every parameter before anything is sent to the GPU.
    pub fn validate(&self) -> Result<()> {
        validate_background(self.background)?;
        for panel in &self.panels {
            panel.camera.validate()?;
            panel.lighting.validate()?;
            for object in &panel.objects {
                object.transform.validate()?;
                if object.mesh >= self.meshes.len() {
                    return Err(Error::InvalidParameter(format!(
                        "object refers to mesh {} of {}",
                        object.mesh,
                        self.meshes.len()
                    )));
                }
            }
        }
        Ok(())
    }

    /// The f64 uniforms of one object in one panel.
    #[must_use]
    pub fn uniforms(&self, panel: &Panel, object: &Object) -> LectureUniforms {
        let aspect = f64::from(panel.viewport.width) / f64::from(panel.viewport.height);
        let modelview = panel.camera.view() * object.transform.matrix();
        LectureUniforms {
            projection: panel.camera.projection(aspect),
            modelview,
            normal_mat: normal_matrix(modelview),
            lighting: panel.lighting,
        }
    }

    /// Every draw of the scene in order: (mesh index, the uploaded block, viewport).
    #[must_use]
    pub fn draws(&self) -> Vec<(usize, LectureBlock, Rect)> {
        self.panels
            .iter()
            .flat_map(|panel| {
                panel.objects.iter().map(move |object| {
                    (
                        object.mesh,
                        LectureBlock::new(&self.uniforms(panel, object)),
                        panel.viewport,
                    )
                })
            })
            .collect()
    }

    /// Each draw's cull mode and front face, in [`Scene::draws`]' order:
    /// the back faces of a closed mesh seen from outside are culled
    /// ([`crate::transform::visibility::culling`]). `closed[mesh]`: whether that mesh
    /// is closed ([`Mesh::is_closed`]).
    #[must_use]
    pub fn culling(&self, closed: &[bool]) -> Vec<(vk::CullModeFlags, vk::FrontFace)> {
        self.culling_where(|mesh| closed.get(mesh).copied().unwrap_or(false))
    }

    /// [`Scene::culling`], asking `is_closed(mesh)` only for a mesh some draw
    /// sees wholly from in front of the near plane
    /// ([`crate::transform::visibility::seen_from_outside`]): elsewhere the answer
    /// changes nothing, and finding it welds the whole mesh.
    pub fn culling_where(
        &self,
        mut is_closed: impl FnMut(usize) -> bool,
    ) -> Vec<(vk::CullModeFlags, vk::FrontFace)> {
        let mut out = Vec::new();
        for panel in &self.panels {
            for object in &panel.objects {
                let modelview = panel.camera.view() * object.transform.matrix();
                // A pass over the vertices; the weld of closedness costs more.
                let bounds =
                    crate::transform::visibility::view_bounds(&self.meshes[object.mesh], modelview);
                let outside =
                    crate::transform::visibility::seen_from_outside(bounds, panel.camera.near);
                let closed_bounds = (outside && is_closed(object.mesh)).then_some(bounds);
                out.push(crate::transform::visibility::culling(
                    false,
                    closed_bounds,
                    modelview,
                    panel.camera.near,
                ));
            }
        }
        out
    }
}

/// A clear colour is stored as given: each channel finite and within 0..1.
pub fn validate_background(background: DVec3) -> Result<()> {
    if background.is_finite() && background.min_element() >= 0.0 && background.max_element() <= 1.0
    {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!(
            "background {:?} must be finite and within 0..1",
            background.to_array()
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn back_faces_are_culled_only_on_closed_meshes_seen_from_outside() {
        let scene = |mesh: Mesh, scale: f64| {
            Scene::single(
                8,
                8,
                mesh,
                ModelTransform {
                    scale: DVec3::splat(scale),
                    ..ModelTransform::default()
                },
                Camera::default(),
                Lighting::default(),
                DVec3::ZERO,
            )
        };
        let sphere = Mesh::uv_sphere(8, 16).unwrap();
        let closed = [true];
        let outside = scene(sphere.clone(), 1.0);
        assert_eq!(outside.culling(&closed)[0].0, vk::CullModeFlags::BACK);
        // The camera at distance 3 inside a sphere of radius 10 sees its back faces.
        let inside = scene(sphere, 10.0);
        assert_eq!(inside.culling(&closed)[0].0, vk::CullModeFlags::NONE);
        // An open mesh keeps both sides.
        let grid = scene(Mesh::grid(2).unwrap(), 1.0);
        assert_eq!(grid.culling(&[false])[0].0, vk::CullModeFlags::NONE);
        // A mirror turns the winding: the front face is then clockwise.
        let mut mirrored = outside.clone();
        mirrored.panels[0].objects[0].transform.scale.x = -1.0;
        assert_eq!(
            mirrored.culling(&closed)[0],
            (vk::CullModeFlags::BACK, vk::FrontFace::CLOCKWISE)
        );
    }
}
