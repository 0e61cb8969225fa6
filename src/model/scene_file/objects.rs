//! The `[[object]]`s of a scene file: each one mesh ("sphere", "cube" or an
//! OBJ file) with its normals, transform, material and shading, or, for an
//! OBJ drawn with its own MTL materials, one object per material.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use glam::DVec3;
use toml::Spanned;

use super::desc::{CullDesc, ModeDesc, NormalsDesc, ObjectDesc, ShadingDesc};
use super::{Library, Source};
use crate::error::Result;
use crate::mesh::{read_obj, Materials, Mesh, MtlMaterial};
use crate::model::mtl_material::from_mtl;
use crate::model::params::Material;
use crate::model::scene::ModelObject;
use crate::shader_interface::texture::Texture;
use crate::transform::ModelTransform;
use crate::warning::Warnings;

/// The `[[object]]`s, in order; an OBJ drawn with its MTL materials becomes
/// one object per material. Returns the meshes they share and the objects;
/// what the OBJ and MTL files had odd goes into `warnings`.
pub(super) fn objects(
    source: &Source,
    descs: &[Spanned<ObjectDesc>],
    materials: &BTreeMap<String, Material>,
    folder: &Path,
    textures: &mut Library<Texture>,
    warnings: &mut Warnings,
) -> Result<(Library<Mesh>, Vec<ModelObject>)> {
    let mut meshes = Library::new();
    let mut objects = Vec::with_capacity(descs.len());
    for (i, o) in descs.iter().enumerate() {
        let line = source.line(o);
        let d = o.get_ref();
        let name = d
            .name
            .clone()
            .unwrap_or_else(|| format!("object {}", i + 1));
        let fail = |reason: String| source.error(line, format!("object {name:?}: {reason}"));
        let normals = Normals::of(d).map_err(fail)?;
        let named = match &d.material {
            None => None,
            Some(m) => Some(*materials.get(m).ok_or_else(|| {
                let known: Vec<&str> = materials.keys().map(String::as_str).collect();
                fail(format!(
                    "material {m:?} is not defined (defined: {known:?})"
                ))
            })?),
        };
        let is_obj = d.mesh != "sphere" && d.mesh != "cube";
        let parts = match named {
            // An OBJ without a named material is drawn with its MTL
            // materials, one part per material.
            None if is_obj => obj_parts(d, &name, normals, folder, &mut meshes, textures, warnings)
                .map_err(fail)?,
            named => {
                let mesh = object_mesh(d, normals, folder, &mut meshes, warnings).map_err(fail)?;
                vec![(mesh, named.unwrap_or_else(Material::lecture), name.clone())]
            }
        };
        let transform = ModelTransform {
            scale: d.scale.map_or(DVec3::ONE, DVec3::from),
            rotate_degrees: d.rotate.map_or(DVec3::ZERO, DVec3::from),
            translate: d.translate.map_or(DVec3::ZERO, DVec3::from),
        };
        transform.validate().map_err(source.at_line(line))?;
        for (mesh, material, name) in parts {
            if is_obj && material.texture.is_some() && !has_tex_coords(&meshes.items[mesh]) {
                let material_name = d.material.as_deref().unwrap_or(&name);
                warnings.push(
                    source.path,
                    line,
                    format!(
                        "object {name:?}: material {material_name:?} has a texture, but the OBJ {:?} gives its faces no texture coordinates (`vt`): every pixel samples the texture at (0, 0)",
                        d.mesh
                    ),
                );
            }
            objects.push(ModelObject {
                name,
                mesh,
                transform,
                material,
                shading: d.shading.unwrap_or(ShadingDesc::Phong).into(),
                mode: d.mode.unwrap_or(ModeDesc::BlinnPhong).into(),
                two_sided: d.two_sided.unwrap_or(false),
                cull_back_faces: d.cull == Some(CullDesc::Back),
            });
        }
    }
    Ok((meshes, objects))
}

/// Whether a mesh read from an OBJ has texture coordinates: the reader
/// gives every vertex (0, 0) where the faces name no `vt`, and a file whose
/// every `vt` is the corner samples one texel all the same.
fn has_tex_coords(mesh: &Mesh) -> bool {
    mesh.vertices.iter().any(|v| v.tex_coord != [0.0, 0.0])
}

/// How an object's normals are made (`normals`, `crease_angle`).
#[derive(Clone, Copy)]
struct Normals {
    kind: NormalsDesc,
    crease_degrees: f64,
}

impl Normals {
    /// The object's normals; also refuses the keys that do not fit its mesh
    /// or normals.
    fn of(d: &ObjectDesc) -> std::result::Result<Self, String> {
        let kind = d.normals.unwrap_or(NormalsDesc::Mesh);
        if d.crease_angle.is_some() && kind != NormalsDesc::Crease {
            return Err("crease_angle is given but normals is not \"crease\"".into());
        }
        let crease_degrees = d.crease_angle.unwrap_or(30.0);
        if !(crease_degrees.is_finite() && (0.0..=180.0).contains(&crease_degrees)) {
            return Err(format!(
                "crease_angle {crease_degrees} must be within 0..=180 degrees"
            ));
        }
        if (d.stacks.is_some() || d.slices.is_some()) && d.mesh != "sphere" {
            return Err("stacks and slices apply only to mesh = \"sphere\"".into());
        }
        Ok(Normals {
            kind,
            crease_degrees,
        })
    }

    fn apply(self, base: Mesh) -> Mesh {
        match self.kind {
            NormalsDesc::Mesh => base,
            NormalsDesc::Flat => base.with_flat_normals(),
            NormalsDesc::Smooth => base.with_crease_normals(180.0),
            NormalsDesc::Crease => base.with_crease_normals(self.crease_degrees),
        }
    }
}

/// The one mesh of an object ("sphere", "cube" or an OBJ file), made once
/// per source, tessellation, normals and fitting.
fn object_mesh(
    d: &ObjectDesc,
    normals: Normals,
    folder: &Path,
    meshes: &mut Library<Mesh>,
    warnings: &mut Warnings,
) -> std::result::Result<usize, String> {
    let fit = d.fit.unwrap_or(false);
    let key = format!(
        "{}|{:?}|{:?}|{:?}|{}|{fit}",
        d.mesh, d.stacks, d.slices, normals.kind as u8, normals.crease_degrees
    );
    meshes.shared(key, || {
        let base = match d.mesh.as_str() {
            "sphere" => Mesh::uv_sphere(d.stacks.unwrap_or(64), d.slices.unwrap_or(128))
                .map_err(|e| e.to_string())?,
            "cube" => Mesh::cube(),
            file => {
                // The scene names the material, so the file's MTL is not opened.
                let obj =
                    read_obj(&folder.join(file), Materials::Ignore).map_err(|e| e.to_string())?;
                warnings.extend(obj.warnings.clone());
                obj.merged()
            }
        };
        let base = if fit {
            base.fitted_to_unit_sphere()
        } else {
            base
        };
        Ok(normals.apply(base))
    })
}

/// The parts of an OBJ drawn with its MTL materials: (mesh index, material,
/// name) for each, every part a mesh of its own. With `fit`, the whole model
/// (every part by the same move and scale) is fitted into the unit sphere.
fn obj_parts(
    d: &ObjectDesc,
    name: &str,
    normals: Normals,
    folder: &Path,
    meshes: &mut Library<Mesh>,
    textures: &mut Library<Texture>,
    warnings: &mut Warnings,
) -> std::result::Result<Vec<(usize, Material, String)>, String> {
    let obj: PathBuf = folder.join(&d.mesh);
    let file = read_obj(&obj, Materials::Read).map_err(|e| e.to_string())?;
    warnings.extend(file.warnings.clone());
    let fit = d.fit.unwrap_or(false).then(|| file.bounding_sphere());
    let mut parts = Vec::with_capacity(file.parts.len());
    for (k, part) in file.parts.into_iter().enumerate() {
        let material = match &part.material {
            None => Material::lecture(),
            Some(mtl) => mtl_material(mtl, textures, warnings)?,
        };
        let label = part
            .material
            .as_ref()
            .map_or(format!("{name} part {k}"), |m| format!("{name}/{}", m.name));
        let mesh = match fit {
            Some((centre, radius)) => part.mesh.fitted_by(centre, radius),
            None => part.mesh,
        };
        parts.push((meshes.own(normals.apply(mesh)), material, label));
    }
    Ok(parts)
}

/// A material from an MTL file ([`crate::model::mtl_material`]), its texture
/// kept as one of the scene's own.
fn mtl_material(
    mtl: &MtlMaterial,
    textures: &mut Library<Texture>,
    warnings: &mut Warnings,
) -> std::result::Result<Material, String> {
    let (mut material, texture) = from_mtl(mtl, warnings)?;
    material.texture = texture.map(|t| textures.own(t));
    Ok(material)
}
