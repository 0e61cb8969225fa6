//! A case's scene: a unit sphere (or, for one exact case, a square) lit by
//! one light and seen from +Z, which the case's hazard then pushes to its
//! range — one step per hazard — and its perturbed twin for the stability
//! check.

use glam::DVec3;

use crate::error::Result;
use crate::mesh::Mesh;
use crate::model::params::{Light, LightSpace, Material, Transfer};
use crate::model::scene::{ModelObject, ModelScene};
use crate::transform::{Camera, ModelTransform};

use super::degrade::degrade;
use super::{Hazard, StressCase, SIZE};

/// The scene of `case`; `variant` 1 is its perturbed twin (the stability
/// check): a light moved by a relative 2⁻²⁰, or an offset scene moved back
/// to the origin.
pub fn of(case: &StressCase, variant: u8) -> Result<ModelScene> {
    let mut setup = Setup::plain()?;
    match case.hazard {
        Hazard::LightAtSurface => light_at_surface(case, &mut setup),
        Hazard::Shininess => shininess(case, &mut setup)?,
        Hazard::Scale => scale(case, &mut setup),
        Hazard::FarOffset => far_offset(case, variant, &mut setup),
        Hazard::Intensity => intensity(case, &mut setup),
        Hazard::DegenerateMesh => degenerate_mesh(case, &mut setup),
        Hazard::Grazing => grazing(case, &mut setup),
    }
    if variant == 1 {
        perturb(case.hazard, &mut setup.light);
    }
    Ok(assemble(case, setup))
}

/// What a hazard's step sets, before the scene is put together.
struct Setup {
    mesh: Mesh,
    scale: DVec3,
    rotate: DVec3,
    offset: DVec3,
    material: Material,
    /// In units of the object's size, relative to it (a point light).
    light: Light,
    /// The camera looks at the object from −Z instead of +Z.
    behind: bool,
}

impl Setup {
    /// The unit sphere, unscaled at the origin, with the lecture's material
    /// and light, the light up and to the right in front of it.
    fn plain() -> Result<Self> {
        let mut light = Light {
            space: LightSpace::World,
            ..Light::lecture()
        };
        light.position = DVec3::new(1.5, 1.0, 1.5).extend(1.0);
        Ok(Setup {
            mesh: Mesh::uv_sphere(8, 16)?,
            scale: DVec3::ONE,
            rotate: DVec3::ZERO,
            offset: DVec3::ZERO,
            material: Material::lecture(),
            light,
            behind: false,
        })
    }
}

/// `10^(lo + (hi − lo)·(k + 1)/2)` for a knob k in [−1, 1].
fn log_range(k: f64, lo: f64, hi: f64) -> f64 {
    10f64.powf(lo + (hi - lo) * (k + 1.0) / 2.0)
}

/// A unit direction facing the camera (z ≥ 0.2) from a drawn vector.
fn facing(d: [f64; 3]) -> DVec3 {
    let v = DVec3::new(d[0], d[1], d[2].abs() + 0.2);
    v.normalize()
}

/// The light's height above (+) or below (−) the unit sphere, relative to
/// its radius: exactly 0 at a mesh vertex, or 10⁻⁷..10⁻¹.
fn light_at_surface(case: &StressCase, setup: &mut Setup) {
    let [k0, k1, _] = case.knobs;
    let (u, h) = if case.exact {
        let facing_vertices: Vec<DVec3> = setup
            .mesh
            .vertices
            .iter()
            .map(|v| DVec3::from(glam::Vec3::from(v.position)))
            .filter(|p| p.z > 0.3)
            .collect();
        let i = ((k0 + 1.0) / 2.0 * (facing_vertices.len() - 1) as f64) as usize;
        (facing_vertices[i], 0.0)
    } else {
        (
            facing(case.direction),
            k0.signum() * log_range(k1, -7.0, -1.0),
        )
    };
    setup.light.position = (u * (1.0 + h)).extend(1.0);
}

/// Shininess from 10⁻⁶ to 10⁵, or exactly 0.
fn shininess(case: &StressCase, setup: &mut Setup) -> Result<()> {
    let [k0, k1, k2] = case.knobs;
    setup.material.shininess = if case.exact {
        0.0
    } else {
        log_range(k0, -6.0, 5.0)
    };
    if case.exact && k1 > 0.0 {
        // Shininess 0 where pow's base is exactly 0: a square lit
        // from its front by a grazing light and seen from behind
        // (one-sided), so H·N < 0 < L·N — pow(0, 0) itself.
        setup.mesh = Mesh::grid(4)?;
        setup.behind = true;
        let light = &mut setup.light;
        light.position = DVec3::new(1.0, 0.0, 0.05 + 0.1 * (k2 + 1.0)).extend(0.0);
        light.power = 1.0;
        light.attenuation = DVec3::new(1.0, 0.0, 0.0);
    }
    Ok(())
}

/// Scales from 10⁻⁶ to 10⁶ per axis, mirrored where the direction is
/// negative, and rotated.
fn scale(case: &StressCase, setup: &mut Setup) {
    let [k0, k1, k2] = case.knobs;
    setup.scale = DVec3::new(
        case.direction[0].signum() * log_range(k0, -6.0, 6.0),
        case.direction[1].signum() * log_range(k1, -6.0, 6.0),
        case.direction[2].signum() * log_range(k2, -6.0, 6.0),
    );
    setup.rotate = DVec3::from_array(case.direction) * 180.0;
    // The light keeps its distance in units of the object's size;
    // constant attenuation, so the picture does not fade with it.
    setup.light.attenuation = DVec3::new(1.0, 0.0, 0.0);
    setup.light.power = 1.0;
}

/// The object and camera 10³ to 10⁷ from the origin; the twin (`variant`
/// 1) is the same scene at the origin.
fn far_offset(case: &StressCase, variant: u8, setup: &mut Setup) {
    if variant == 0 {
        setup.offset = DVec3::from_array(case.direction).normalize_or(DVec3::X)
            * log_range(case.knobs[0], 3.0, 7.0);
    }
}

/// Diffuse and specular intensity and the power from 1 to 10⁶, ambient
/// from 10⁻³ to 10⁶ (HDR before the transfer).
fn intensity(case: &StressCase, setup: &mut Setup) {
    let [k0, k1, k2] = case.knobs;
    let light = &mut setup.light;
    let i = log_range(k0, 0.0, 6.0);
    light.diffuse = DVec3::splat(i);
    light.specular = DVec3::splat(i);
    light.ambient = DVec3::splat(log_range(k1, -3.0, 6.0));
    light.power = log_range(k2, 0.0, 6.0);
}

/// Up to 24 triangles of the sphere broken ([`degrade`]).
fn degenerate_mesh(case: &StressCase, setup: &mut Setup) {
    let [k0, k1, _] = case.knobs;
    degrade(&mut setup.mesh, ((k0 + 1.0) * 12.0) as usize, k1);
}

/// A directional light from +X, tilted by ±10⁻⁸..10⁻²: the terminator runs
/// down the middle of the disc, where N·L is within rounding of 0.
fn grazing(case: &StressCase, setup: &mut Setup) {
    let [k0, k1, k2] = case.knobs;
    let tilt = k0.signum() * log_range(k1, -8.0, -2.0);
    let light = &mut setup.light;
    light.position = DVec3::new(1.0, 0.0, tilt).extend(0.0);
    light.power = 1.0;
    light.attenuation = DVec3::new(1.0, 0.0, 0.0);
    setup.material.shininess = log_range(k2, 0.0, 2.0);
}

/// The perturbed twin's change: the light moved by a relative 2⁻²⁰ along
/// the coordinate that matters for the hazard.
fn perturb(hazard: Hazard, light: &mut Light) {
    let perturb = 1.0 + 2f64.powi(-20);
    match hazard {
        // Its twin is the same scene at the origin (`far_offset`).
        Hazard::FarOffset => {}
        // The tilt is what grazes.
        Hazard::Grazing => light.position.z *= perturb,
        Hazard::LightAtSurface
        | Hazard::Shininess
        | Hazard::Scale
        | Hazard::Intensity
        | Hazard::DegenerateMesh => light.position.x *= perturb,
    }
}

/// The scene: the object at its offset, the camera 3 sizes in front of it
/// (or behind), a point light placed relative to the object.
fn assemble(case: &StressCase, setup: Setup) -> ModelScene {
    let Setup {
        mesh,
        scale,
        rotate,
        offset,
        material,
        mut light,
        behind,
    } = setup;
    let size = scale.abs().max_element();
    let translate = offset;
    // A light at a position is placed relative to the object: it moves
    // with it and keeps its distance in units of the object's size.
    if light.kind().positional() {
        light.position = (light.position.truncate() * size + translate).extend(1.0);
    }
    let transfer = match case.transfer {
        0 => Transfer::Gamma(2.2),
        1 => Transfer::Srgb,
        _ => Transfer::Linear,
    };
    ModelScene {
        width: SIZE,
        height: SIZE,
        background: DVec3::ZERO,
        camera: Camera {
            eye: translate + DVec3::new(0.0, 0.0, if behind { -3.0 } else { 3.0 } * size),
            target: translate,
            near: 0.5 * size,
            far: 10.0 * size,
            ..Camera::default()
        },
        lights: vec![light],
        meshes: vec![mesh],
        objects: vec![ModelObject {
            name: format!("{:?}", case.hazard),
            mesh: 0,
            transform: ModelTransform {
                scale,
                rotate_degrees: rotate,
                translate,
            },
            material,
            shading: case.shading,
            mode: case.mode,
            two_sided: case.two_sided,
            cull_back_faces: false,
        }],
        transfer,
        textures: Vec::new(),
        msaa: 1,
        alpha: crate::model::alpha::Alpha::Opaque,
    }
}
