//! One point of the sweep: the surface, the program and its knobs
//! ([`Config`]), and the model scene it draws ([`scene`], with the light
//! sets of [`lights`]).

use glam::{DVec3, DVec4};
use serde::Serialize;

use crate::error::Result;
use crate::lecture::lighting::Mode;
use crate::mesh::Mesh;
use crate::model::params::{Light, LightSpace, Material, Shading, Transfer};
use crate::model::scene::{ModelObject, ModelScene};
use crate::transform::{Camera, ModelTransform};

/// The surface with a known exact answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Shape {
    /// The unit sphere, a UV sphere of `stacks × slices`.
    Sphere,
    /// The square [−1, 1]², tilted 60° back about X, a grid of `stacks × stacks` cells.
    Plane,
}

/// Which program draws it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Program {
    /// The full model (`glsl/model.*`).
    Model,
    /// The lecture's own shaders (`glsl/lecture.*`), Blinn–Phong.
    Lecture,
    /// The floor: `model.vert` + `constant.frag`.
    Floor,
}

/// One point of the sweep.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Config {
    /// The surface.
    pub shape: Shape,
    /// The program.
    pub program: Program,
    /// Shading (the model only).
    pub shading: Shading,
    /// Tessellation: sphere stacks × slices, or grid cells per side (twice).
    pub tessellation: (u32, u32),
    /// Samples per pixel.
    pub msaa: u32,
    /// Blinn–Phong or Phong.
    pub mode: Mode,
    /// The transfer function.
    pub transfer: Transfer,
    /// Back-face culling on.
    pub cull: bool,
    /// Width = height.
    pub size: u32,
    /// The generic pipeline (light count, kinds, transfer, mode read from
    /// the uniform blocks, every light kept) instead of the specialized one.
    pub generic: bool,
    /// 1: the lecture's light; 2: [`lights`]' two that matter; 16: those
    /// and the fourteen that cannot move an output code; 0: one directional
    /// light.
    pub lights: u32,
    /// The opt-in infinite viewer (the ground truth keeps the local one).
    pub infinite_viewer: bool,
}

impl Config {
    /// The sweep's base point: the unit sphere, 64×128, the model with the
    /// lecture's light, Phong shading, Blinn–Phong, gamma 2.2, 1×, 512².
    pub const BASE: Config = Config {
        shape: Shape::Sphere,
        program: Program::Model,
        shading: Shading::Phong,
        tessellation: (64, 128),
        msaa: 1,
        mode: Mode::BlinnPhong,
        transfer: Transfer::Gamma(2.2),
        cull: false,
        size: 512,
        generic: false,
        lights: 1,
        infinite_viewer: false,
    };

    /// A short label for tables.
    #[must_use]
    pub fn label(&self) -> String {
        let program = match self.program {
            Program::Model => format!("{:?}", self.shading).to_lowercase(),
            Program::Lecture => "lecture".into(),
            Program::Floor => "floor".into(),
        };
        let transfer = match self.transfer {
            Transfer::Gamma(g) => format!("gamma{g}"),
            Transfer::Srgb => "srgb".into(),
            Transfer::SrgbTarget => "srgb-target".into(),
            Transfer::Linear => "linear".into(),
        };
        format!(
            "{:?} {program} {}x{} msaa{} {} {transfer}{} {}px",
            self.shape,
            self.tessellation.0,
            self.tessellation.1,
            self.msaa,
            match self.mode {
                Mode::BlinnPhong => "blinn",
                Mode::Phong => "phong",
            },
            if self.cull { " cull" } else { "" },
            self.size
        )
        .to_lowercase()
            + match self.lights {
                1 => String::new(),
                0 => " directional".into(),
                n => format!(" {n}lights"),
            }
            .as_str()
            + if self.generic { " generic" } else { "" }
            + if self.infinite_viewer {
                " infinite-viewer"
            } else {
                ""
            }
    }

    /// The same geometry drawn by the floor program.
    #[must_use]
    pub fn floor(&self) -> Config {
        Config {
            program: Program::Floor,
            shading: Shading::Phong,
            // Both programs cull the back faces of a closed mesh seen from
            // outside, the generic build keeps them: the floor draws what
            // the program draws.
            generic: self.generic,
            ..*self
        }
    }
}

/// The model scene of a configuration.
pub fn scene(config: &Config) -> Result<ModelScene> {
    let (mesh, transform) = match config.shape {
        Shape::Sphere => (
            Mesh::uv_sphere(config.tessellation.0, config.tessellation.1)?,
            ModelTransform::default(),
        ),
        Shape::Plane => (
            Mesh::grid(config.tessellation.0)?,
            ModelTransform {
                rotate_degrees: DVec3::new(-60.0, 0.0, 0.0),
                ..ModelTransform::default()
            },
        ),
    };
    Ok(ModelScene {
        width: config.size,
        height: config.size,
        background: DVec3::ZERO,
        camera: Camera {
            infinite_viewer: config.infinite_viewer,
            ..Camera::default()
        },
        lights: lights(config.lights),
        meshes: vec![mesh],
        objects: vec![ModelObject {
            name: format!("{:?}", config.shape).to_lowercase(),
            mesh: 0,
            transform,
            material: Material::lecture(),
            shading: config.shading,
            mode: config.mode,
            two_sided: false,
            cull_back_faces: config.cull,
        }],
        transfer: config.transfer,
        textures: Vec::new(),
        msaa: config.msaa,
        alpha: crate::model::alpha::Alpha::Opaque,
    })
}

/// The bench's light sets: `1` the lecture's light; `2` that and a dim blue
/// directional one; `16` those two and fourteen white point lights 10⁵
/// units away (no ambient), whose `40/d²` = 4·10⁻⁹ each cannot move a code
/// through gamma 2.2 even all together ([`ModelScene::object_lights`] drops them).
#[must_use]
pub fn lights(count: u32) -> Vec<Light> {
    if count == 0 {
        return vec![Light {
            position: DVec4::new(1.0, 1.0, 1.0, 0.0),
            power: 1.0,
            ..Light::lecture()
        }];
    }
    let mut out = vec![Light::lecture()];
    if count >= 2 {
        out.push(Light {
            position: DVec4::new(-1.0, 0.5, 1.0, 0.0),
            ambient: DVec3::ZERO,
            diffuse: DVec3::new(0.1, 0.2, 0.6),
            specular: DVec3::new(0.1, 0.2, 0.6),
            power: 1.0,
            ..Light::lecture()
        });
    }
    for i in 2..count.min(32) {
        let angle = f64::from(i) * 0.7;
        out.push(Light {
            position: DVec4::new(1e5 * angle.cos(), 3e4, 1e5 * angle.sin(), 1.0),
            space: LightSpace::World,
            ambient: DVec3::ZERO,
            ..Light::lecture()
        });
    }
    out
}
