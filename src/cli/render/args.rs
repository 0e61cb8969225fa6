//! `phongvk render`'s arguments (clap): each flag with its default and what
//! it means.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use glam::DVec3;

use phongvk::model::alpha::Alpha;
use phongvk::output::{self};

use crate::cli::values::{parse_finite, parse_pair, parse_vec3};

#[derive(Clone, Copy, ValueEnum)]
pub enum ShadingArg {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MaterialArg {
    File,
    Lecture,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum ModeArg {
    BlinnPhong,
    Phong,
}

/// `--alpha`: what the alpha channel holds.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AlphaArg {
    /// 1 everywhere, the background drawn (the default).
    Opaque,
    /// A transparent background; alpha the fraction of each pixel covered.
    Coverage,
}

impl AlphaArg {
    /// The scene's value it sets.
    #[must_use]
    pub fn alpha(self) -> Alpha {
        match self {
            AlphaArg::Opaque => Alpha::Opaque,
            AlphaArg::Coverage => Alpha::Coverage,
        }
    }
}

/// `--transfer`: how the linear colour becomes the stored value.
#[derive(Clone, Copy, ValueEnum)]
pub enum TransferArg {
    /// The lecture's `pow(c, 1/gamma)` (`--gamma`, or the scene's).
    Gamma,
    /// The exact sRGB curve, in the shader.
    Srgb,
    /// An `_SRGB` target that encodes on store.
    SrgbTarget,
    /// No encoding (for EXR).
    Linear,
}

#[derive(Args)]
#[command(
    after_help = "Beside a scene file, these flags override the scene's value: --width, \
--height, --eye, --target, --up, --fov-y, --near, --far, --background, --shading, --mode, --msaa, \
--transfer, --gamma (the gamma of the gamma transfer), --alpha. The flags that build a render \
without a scene (--obj, --sphere, --cube and their --scale, --rotate-y, --translate, --shininess, \
--light-pos, --light-power) are refused beside one."
)]
pub struct RenderArgs {
    /// A scene file (TOML, see the manual: `phongvk::manual::scene_files`): lights, materials, objects, camera.
    /// The mesh, camera, model and lighting flags below are for rendering
    /// without one.
    #[arg(value_name = "SCENE", conflicts_with_all = ["obj", "sphere", "cube"])]
    pub scene: Option<PathBuf>,
    /// Shading for every object: flat, gouraud or phong. Without a scene file
    /// it renders with the full model (the lecture's light and material).
    #[arg(long, value_enum)]
    pub shading: Option<ShadingArg>,
    /// An OBJ file (triangulated; normals computed when absent).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["sphere", "cube"])]
    pub obj: Option<PathBuf>,
    /// Keep the OBJ's own coordinates. By default an OBJ is centred and scaled
    /// into the unit sphere, and (without --eye) the camera moved along its
    /// view direction until the model fills the frame with a 5 % margin.
    #[arg(long, requires = "obj")]
    pub no_fit: bool,
    /// The OBJ's materials: `file` (its MTL materials and textures, drawn
    /// with the full model; the lecture's material where it has none) or
    /// `lecture` (the lecture's red plastic everywhere, the lecture program).
    #[arg(long, value_enum, default_value = "file", requires = "obj")]
    pub material: MaterialArg,
    /// Print what was read from the OBJ (parts, materials, textures, counts,
    /// bounds, warnings) and render nothing; the same as `phongvk info FILE`.
    #[arg(long, requires = "obj")]
    pub list: bool,
    /// Turn every warning (a repaired file, an image with nothing in it) into
    /// an error: exit 1, and write no image.
    #[arg(long)]
    pub strict: bool,
    /// A UV sphere of radius 1 (the default, 64,128).
    #[arg(long, value_name = "STACKS,SLICES", value_parser = parse_pair)]
    pub sphere: Option<(u32, u32)>,
    /// The cube [-1, 1]^3 with flat face normals.
    #[arg(long, conflicts_with = "sphere")]
    pub cube: bool,
    /// Camera position (default 0,0,3; a fitted OBJ moves the camera along
    /// this direction until it fills the frame, unless --eye is given).
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", value_parser = parse_vec3)]
    pub eye: Option<DVec3>,
    /// Point the camera looks at.
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "0,0,0", value_parser = parse_vec3)]
    pub target: DVec3,
    /// Up direction.
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "0,1,0", value_parser = parse_vec3)]
    pub up: DVec3,
    /// Vertical field of view in degrees.
    #[arg(long, allow_hyphen_values = true, value_name = "DEGREES", default_value_t = 45.0, value_parser = parse_finite)]
    pub fov_y: f64,
    /// Near clip distance.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.1, value_parser = parse_finite)]
    pub near: f64,
    /// Far clip distance.
    #[arg(long, allow_hyphen_values = true, default_value_t = 100.0, value_parser = parse_finite)]
    pub far: f64,
    /// Model scale per axis (non-uniform and negative allowed).
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "1,1,1", value_parser = parse_vec3)]
    pub scale: DVec3,
    /// Model rotation about Y, in degrees.
    #[arg(long, allow_hyphen_values = true, value_name = "DEGREES", default_value_t = 0.0, value_parser = parse_finite)]
    pub rotate_y: f64,
    /// Model translation.
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "0,0,0", value_parser = parse_vec3)]
    pub translate: DVec3,
    /// Image width.
    #[arg(long, default_value_t = 1024)]
    pub width: u32,
    /// Image height.
    #[arg(long, default_value_t = 1024)]
    pub height: u32,
    /// Specular model (the lecture's `mode`).
    #[arg(long, value_enum, default_value = "blinn-phong")]
    pub mode: ModeArg,
    /// The lecture's `shininess`.
    #[arg(long, allow_hyphen_values = true, default_value_t = 16.0, value_parser = parse_finite)]
    pub shininess: f64,
    /// Light position in view space.
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "1,1,1", value_parser = parse_vec3)]
    pub light_pos: DVec3,
    /// The lecture's `lightPower`.
    #[arg(long, allow_hyphen_values = true, default_value_t = 40.0, value_parser = parse_finite)]
    pub light_power: f64,
    /// The lecture's `screenGamma`.
    #[arg(long, allow_hyphen_values = true, default_value_t = 2.2, value_parser = parse_finite)]
    pub gamma: f64,
    /// Clear colour, as stored (0..1 per channel); refused beside
    /// `--alpha coverage`, whose background is transparent.
    #[arg(long, allow_hyphen_values = true, value_name = "R,G,B", default_value = "0,0,0", value_parser = parse_vec3)]
    pub background: DVec3,
    /// Output file: .png (8-bit) or .exr (32-bit float of the shader's output).
    /// Default: render.png, or the scene file's name with .png.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Render a turntable of N frames (one full turn of the camera about its
    /// target), written as NAME-0000.png, NAME-0001.png, ...
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Only frames START..END of the turntable (END excluded), named as in the
    /// whole batch: processes rendering slices write the same files.
    #[arg(long, value_name = "START..END", requires = "frames", value_parser = phongvk::model::batch::parse_range)]
    pub frame_range: Option<std::ops::Range<u32>>,
    /// PNG compression of the image or of each frame: fast (the default: fdeflate, Paeth rows), default (zlib's) or best.
    #[arg(long, value_enum, default_value = "fast")]
    pub png_compression: CompressionArg,
    /// Batch: render, wait, encode, one frame at a time (no overlap), for comparison.
    #[arg(long, requires = "frames")]
    pub sequential: bool,
    /// Render SCENE (a scene file or a conformance case) with your own port
    /// of the shaders instead of phongvk's, as `phongvk conformance
    /// --shaders DIR` judges it: DIR/model.{vert,frag} or
    /// DIR/lecture.{vert,frag} (the manual: `phongvk::manual::port_contract`). One PNG.
    #[arg(
        long,
        value_name = "DIR",
        requires = "scene",
        conflicts_with = "frames"
    )]
    pub shaders: Option<PathBuf>,
    /// Beside a scene file: samples per pixel, 1 or 4 (`[output] msaa`).
    #[arg(long, value_name = "N", requires = "scene")]
    pub msaa: Option<u32>,
    /// Beside a scene file: the output transfer (`[output] transfer`).
    #[arg(long, value_enum, requires = "scene")]
    pub transfer: Option<TransferArg>,
    /// What the alpha channel holds (`[output] alpha`): `opaque`, alpha 1
    /// and the background drawn (the default), or `coverage`, a transparent
    /// background and alpha the fraction of each pixel covered (of its
    /// samples, with --msaa 4). A PNG stores it straight (an edge keeps its
    /// own colour), an EXR premultiplied, as OpenEXR does. A batch's frames too.
    #[arg(long, value_enum)]
    pub alpha: Option<AlphaArg>,
    /// The ids of the flags given on the command line (filled by `main`
    /// from clap's matches): what overrides a scene's value, since a flag
    /// left at its default must not.
    #[arg(skip)]
    pub given: Vec<String>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum CompressionArg {
    Fast,
    Default,
    Best,
}

impl CompressionArg {
    pub(super) fn level(self) -> output::PngCompression {
        match self {
            CompressionArg::Fast => output::PngCompression::Fast,
            CompressionArg::Default => output::PngCompression::Default,
            CompressionArg::Best => output::PngCompression::Best,
        }
    }
}
