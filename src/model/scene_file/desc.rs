//! The serde description of a scene file: one struct per TOML table, one
//! enum per string choice, exactly as written (every key optional but
//! `object.mesh`; `deny_unknown_fields` names an unknown key and its line).
//! The keys are documented at the top of [`super`], which turns these into
//! a [`crate::model::scene::ModelScene`].

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

use crate::lecture::lighting::Mode;
use crate::model::params::{LightSpace, Shading};
use crate::shader_interface::texture::{Filter, Wrap};

/// A whole scene file: its tables, as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneDesc {
    /// Present in conformance cases: what the case is about (see [`crate::suite::conformance`]).
    pub case: Option<CaseDesc>,
    pub output: Option<Spanned<OutputDesc>>,
    pub camera: Option<Spanned<CameraDesc>>,
    #[serde(default)]
    pub light: Vec<Spanned<LightDesc>>,
    #[serde(default)]
    pub material: BTreeMap<String, Spanned<MaterialDesc>>,
    #[serde(default)]
    pub object: Vec<Spanned<ObjectDesc>>,
}

/// The `[case]` table of a conformance case file.
#[derive(Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CaseDesc {
    /// The lecture topic it covers, e.g. "exponent".
    pub topic: String,
    /// One line saying what it renders.
    pub description: String,
    /// "shading" (the default: every pixel against the reference) or "msaa"
    /// (interior pixels of the 4× resolve equal the 1× render).
    pub expect: Option<String>,
}

/// `[output]`: the image and how colours are stored.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputDesc {
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub background: Option<[f64; 3]>,
    pub transfer: Option<TransferDesc>,
    pub gamma: Option<f64>,
    pub msaa: Option<u32>,
    pub alpha: Option<AlphaDesc>,
}

/// `output.alpha`.
#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
pub enum AlphaDesc {
    Opaque,
    Coverage,
}

/// `output.transfer`.
#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
pub enum TransferDesc {
    Gamma,
    Srgb,
    SrgbTarget,
    Linear,
}

/// `[camera]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraDesc {
    pub eye: Option<[f64; 3]>,
    pub target: Option<[f64; 3]>,
    pub up: Option<[f64; 3]>,
    pub fov_y: Option<f64>,
    pub ortho_height: Option<f64>,
    pub near: Option<f64>,
    pub far: Option<f64>,
    pub infinite_viewer: Option<bool>,
    pub frame: Option<FrameDesc>,
}

/// `camera.frame`.
#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
pub enum FrameDesc {
    /// The camera as given.
    AsGiven,
    /// Moved along its view direction until every object fills the view.
    Auto,
}

/// One `[[light]]`; what it leaves out is the lecture's light.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightDesc {
    pub position: Option<Vec<f64>>,
    pub space: Option<SpaceDesc>,
    pub color: Option<[f64; 3]>,
    pub ambient: Option<[f64; 3]>,
    pub diffuse: Option<[f64; 3]>,
    pub specular: Option<[f64; 3]>,
    pub power: Option<f64>,
    pub attenuation: Option<[f64; 3]>,
    pub spot_direction: Option<[f64; 3]>,
    pub spot_cutoff: Option<f64>,
    pub spot_exponent: Option<f64>,
}

/// `light.space`.
#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "kebab-case")]
pub enum SpaceDesc {
    View,
    World,
}

/// One `[material.NAME]`; what it leaves out is the lecture's red.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialDesc {
    pub ambient: Option<[f64; 3]>,
    pub diffuse: Option<[f64; 3]>,
    pub specular: Option<[f64; 3]>,
    pub emission: Option<[f64; 3]>,
    pub shininess: Option<f64>,
    pub texture: Option<String>,
    pub filter: Option<FilterDesc>,
    pub wrap: Option<WrapDesc>,
}

/// `material.filter`.
#[derive(Deserialize, Clone, Copy, PartialEq, Debug)]
#[serde(rename_all = "kebab-case")]
pub enum FilterDesc {
    Nearest,
    Linear,
    Trilinear,
}

/// `material.wrap`.
#[derive(Deserialize, Clone, Copy, PartialEq, Debug)]
#[serde(rename_all = "kebab-case")]
pub enum WrapDesc {
    Repeat,
    Clamp,
    Mirror,
}

/// One `[[object]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectDesc {
    pub name: Option<String>,
    pub mesh: String,
    pub stacks: Option<u32>,
    pub slices: Option<u32>,
    pub translate: Option<[f64; 3]>,
    pub rotate: Option<[f64; 3]>,
    pub scale: Option<[f64; 3]>,
    pub material: Option<String>,
    pub shading: Option<ShadingDesc>,
    pub mode: Option<ModeDesc>,
    pub normals: Option<NormalsDesc>,
    pub crease_angle: Option<f64>,
    pub two_sided: Option<bool>,
    pub cull: Option<CullDesc>,
    pub fit: Option<bool>,
}

/// `object.shading`.
#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "kebab-case")]
pub enum ShadingDesc {
    Flat,
    Gouraud,
    Phong,
}

/// `object.mode`.
#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "kebab-case")]
pub enum ModeDesc {
    BlinnPhong,
    Phong,
}

/// `object.normals`.
#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
pub enum NormalsDesc {
    Mesh,
    Flat,
    Smooth,
    Crease,
}

/// `object.cull`.
#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
pub enum CullDesc {
    None,
    Back,
}

impl From<SpaceDesc> for LightSpace {
    fn from(space: SpaceDesc) -> Self {
        match space {
            SpaceDesc::View => LightSpace::View,
            SpaceDesc::World => LightSpace::World,
        }
    }
}

impl From<FilterDesc> for Filter {
    fn from(filter: FilterDesc) -> Self {
        match filter {
            FilterDesc::Nearest => Filter::Nearest,
            FilterDesc::Linear => Filter::Linear,
            FilterDesc::Trilinear => Filter::Trilinear,
        }
    }
}

impl From<WrapDesc> for Wrap {
    fn from(wrap: WrapDesc) -> Self {
        match wrap {
            WrapDesc::Repeat => Wrap::Repeat,
            WrapDesc::Clamp => Wrap::Clamp,
            WrapDesc::Mirror => Wrap::Mirror,
        }
    }
}

impl From<ShadingDesc> for Shading {
    fn from(shading: ShadingDesc) -> Self {
        match shading {
            ShadingDesc::Flat => Shading::Flat,
            ShadingDesc::Gouraud => Shading::Gouraud,
            ShadingDesc::Phong => Shading::Phong,
        }
    }
}

impl From<ModeDesc> for Mode {
    fn from(mode: ModeDesc) -> Self {
        match mode {
            ModeDesc::BlinnPhong => Mode::BlinnPhong,
            ModeDesc::Phong => Mode::Phong,
        }
    }
}
