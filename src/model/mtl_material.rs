//! An MTL material ([`crate::mesh::MtlMaterial`], as the file says it) as
//! the model's [`Material`]: the model's ranges, the illumination models it
//! can draw, the texture loaded. Scene files and `render --obj` both use it.

use glam::DVec3;

use crate::mesh::{At, MtlMaterial};
use crate::model::params::{Material, INTENSITY_MAX, SHININESS_MAX};
use crate::shader_interface::texture::{Filter, Texture, Wrap};
use crate::warning::Warnings;

/// A material from an MTL file; what the file leaves out is the lecture's.
///
/// Values outside the model's range are clamped to it, with a warning naming
/// the MTL line: a negative colour to 0, a colour above [`INTENSITY_MAX`] to
/// it, `Ns` to 0..=[`SHININESS_MAX`] (`Ns 0` is the guarded x⁰ = 1). `illum
/// 0` is a constant colour (`Kd` as emission, nothing lit), `illum 1` has no
/// highlight (`Ks` 0). `map_Kd` is loaded as a linear-filtered, repeating
/// (or, with `-clamp on`, clamped) texture of its own; one that cannot be
/// decoded is a warning, and the material is drawn untextured.
///
/// Returns the material (its `texture` unset) and the texture to give it.
///
/// # Errors
///
/// The material's file, line and name, if it still fails
/// [`Material::validate`] (it cannot, once clamped; checked anyway).
pub fn from_mtl(
    mtl: &MtlMaterial,
    warnings: &mut Warnings,
) -> Result<(Material, Option<Texture>), String> {
    let lecture = Material::lecture();
    let file = mtl.file.as_path();
    let mut clamp = |what: &str, at: Option<At<f32>>, max: f64, default: f64| {
        let Some(at) = at else { return default };
        let value = f64::from(at.value);
        let clamped = value.clamp(0.0, max);
        if clamped != value {
            warnings.push(
                file,
                Some(at.line),
                format!(
                    "material {:?}: {what} {value} is outside 0..={max:e}; clamped to {clamped}",
                    mtl.name
                ),
            );
        }
        clamped
    };
    let mut colour = |what: &str, at: Option<At<[f32; 3]>>, default: DVec3| {
        let Some(at) = at else { return default };
        let c = at.value.map(|x| {
            clamp(
                what,
                Some(At {
                    value: x,
                    line: at.line,
                }),
                INTENSITY_MAX,
                0.0,
            )
        });
        DVec3::from(c)
    };
    let mut texture = None;
    let mut material = Material {
        ambient: colour("Ka", mtl.ambient, lecture.ambient),
        diffuse: colour("Kd", mtl.diffuse, lecture.diffuse),
        specular: colour("Ks", mtl.specular, lecture.specular),
        emission: colour("Ke", mtl.emission, lecture.emission),
        shininess: clamp("Ns", mtl.shininess, SHININESS_MAX, lecture.shininess),
        texture: None,
    };
    match mtl.illum.map(|i| i.value) {
        Some(0) => {
            material.emission = material.diffuse;
            material.ambient = DVec3::ZERO;
            material.diffuse = DVec3::ZERO;
            material.specular = DVec3::ZERO;
        }
        Some(1) => material.specular = DVec3::ZERO,
        _ => {}
    }
    let constant = mtl.illum.is_some_and(|i| i.value == 0);
    if let (Some(map), true) = (&mtl.diffuse_texture, constant) {
        warnings.push(
            file,
            Some(map.line),
            format!(
                "material {:?}: illum 0 is a constant colour; map_Kd is not drawn",
                mtl.name
            ),
        );
    }
    if let Some(map) = mtl.diffuse_texture.as_ref().filter(|_| !constant) {
        let wrap = if map.clamp { Wrap::Clamp } else { Wrap::Repeat };
        match Texture::load(&map.path, Filter::Linear, wrap) {
            Ok(loaded) => texture = Some(loaded),
            Err(e) => warnings.push(
                file,
                Some(map.line),
                format!(
                    "material {:?}: map_Kd cannot be read ({e}); drawn untextured",
                    mtl.name
                ),
            ),
        }
    }
    let where_ = format!("{}:{} (material {:?})", file.display(), mtl.line, mtl.name);
    material.validate(&where_).map_err(|e| e.to_string())?;
    Ok((material, texture))
}
