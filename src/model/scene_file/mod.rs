//! Scene files: a documented TOML format for [`ModelScene`], read with serde.
//!
//! Every table and key is optional except `object.mesh`; unknown keys are
//! rejected with the key and its line, and every semantic error (a missing
//! mesh or material, a negative shininess, NaN, too many lights) names the
//! file, the line of the table it is in, and the value. The manual shows a
//! complete example ([`crate::manual::scene_files`]); `tests/scenes/` holds more.
//!
//! [`parse`] reads the tables in order, one step each; the serde
//! description of the format is in `desc.rs`, the objects and their meshes
//! in `objects.rs`.
//!
//! ```toml
//! [output]
//! width = 512                  # pixels (default 1024)
//! height = 512
//! background = [0, 0, 0]       # as stored in the image, 0..1
//! transfer = "gamma"           # "gamma" (the lecture's pow(c, 1/gamma)), "srgb" (exact curve),
//!                              # "srgb-target" (an _SRGB image encodes), "linear"
//! gamma = 2.2
//! msaa = 1                     # 1, or 4: multisampled, resolved (averaged) on the GPU
//! alpha = "opaque"             # or "coverage": a transparent background, alpha the fraction
//!                              # of each pixel covered (straight in a PNG, premultiplied in
//!                              # an EXR; src/model/alpha.rs); refused beside a background
//!
//! [camera]
//! eye = [0, 0, 3]              # right-handed; looks from eye to target
//! target = [0, 0, 0]
//! up = [0, 1, 0]
//! fov_y = 45                   # degrees; or ortho_height = 2.5 for an orthographic camera
//! near = 0.1
//! far = 100
//! infinite_viewer = false       # true: the view direction is +Z everywhere (OpenGL's
//!                               # LOCAL_VIEWER = false), H once per directional light
//! frame = "as-given"           # or "auto": keep the view direction, move the eye (and,
//!                               # orthographic, the height) until every object's bounding
//!                               # sphere fills the view with a 5 % margin; near/far follow
//!
//! [[light]]                    # up to 32; the defaults are the lecture's light
//! position = [1, 1, 1, 1]      # homogeneous: w = 1 point, w = 0 directional ([x, y, z] means w = 1)
//! space = "view"               # "view" (fixed to the camera) or "world"
//! color = [1, 1, 1]            # sets ambient, diffuse and specular; each may be given apart
//! power = 40                   # attenuation = power / (c + l·d + q·d²)
//! attenuation = [0, 0, 1]      # c, l, q: the lecture's 40 / d²
//! spot_direction = [0, 0, -1]  # with spot_cutoff < 180: a spot light
//! spot_cutoff = 180            # degrees, 0..=90, or 180 for none
//! spot_exponent = 0
//!
//! [material.red]               # defaults: the lecture's red
//! ambient = [0.1, 0, 0]
//! diffuse = [0.5, 0, 0]
//! specular = [1, 1, 1]
//! emission = [0, 0, 0]
//! shininess = 16
//! texture = "wood.png"         # PNG or JPEG (sRGB), or "checker"; modulates diffuse
//! filter = "linear"            # "nearest", "linear", "trilinear" (mipmaps built on the GPU)
//! wrap = "repeat"              # "repeat", "clamp", "mirror"
//!
//! [[object]]
//! name = "ball"
//! mesh = "sphere"              # "sphere", "cube", or an OBJ path relative to this file
//! stacks = 64                  # sphere only
//! slices = 128
//! translate = [0, 0, 0]
//! rotate = [0, 30, 0]          # degrees about X, then Y, then Z
//! scale = [1, 1, 1]            # non-uniform and negative (mirroring) allowed
//! material = "red"
//! shading = "phong"            # "flat", "gouraud" or "phong"
//! mode = "blinn-phong"         # or "phong": the lecture's specular models
//! normals = "mesh"             # "mesh" (as given), "flat", "smooth", or "crease"
//! crease_angle = 30            # degrees, for normals = "crease"
//! two_sided = false            # light the back of each triangle too
//! cull = "none"                # or "back"
//! fit = false                  # true: centred and scaled into the unit sphere (a model in
//!                               # file units), before the transform above
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use glam::DVec3;
use toml::Spanned;

use crate::error::{Error, Result};
use crate::model::alpha::Alpha;
use crate::model::params::{Material, Transfer};
use crate::model::scene::ModelScene;
use crate::shader_interface::texture::{Filter, Texture, Wrap};
use crate::transform::Camera;
use crate::warning::Warnings;

mod desc;
mod lights;
mod objects;

pub use desc::CaseDesc;
use desc::{
    AlphaDesc, CameraDesc, FilterDesc, FrameDesc, MaterialDesc, OutputDesc, SceneDesc,
    TransferDesc, WrapDesc,
};
use lights::lights;
use objects::objects;

/// The largest image side a scene may ask for before any device is asked.
const MAX_SIDE: u32 = 65_536;

/// Reads a conformance case: its `[case]` table and its scene.
pub fn load_case(path: &Path) -> Result<(CaseDesc, ModelScene)> {
    let text = read(path)?;
    let scene = parse(&text, path)?;
    let desc = Source { text: &text, path }.desc()?;
    let case = desc.case.ok_or_else(|| Error::SceneFile {
        path: path.to_path_buf(),
        line: None,
        reason: "a conformance case needs a [case] table (topic, description)".into(),
    })?;
    // The verdicts judge every uncovered pixel against the background,
    // alpha 255, and the taps' clear against the background too.
    if scene.alpha != Alpha::Opaque {
        return Err(Error::SceneFile {
            path: path.to_path_buf(),
            line: desc.output.as_ref().map(|o| line_of(&text, o.span().start)),
            reason: "alpha = \"coverage\" in a conformance case: the verdicts judge an opaque \
                     frame (the background drawn, alpha 1); coverage alpha is an output of \
                     `phongvk render`"
                .into(),
        });
    }
    Ok((case, scene))
}

/// Reads and checks a scene file; OBJ paths are relative to its folder.
/// Strict: anything [`load_with_warnings`] would warn of is an error.
pub fn load(path: &Path) -> Result<ModelScene> {
    parse(&read(path)?, path)
}

/// Reads and checks a scene file, and says what its OBJ and MTL files had
/// to have repaired or dropped (the render goes on without it).
pub fn load_with_warnings(path: &Path) -> Result<(ModelScene, Warnings)> {
    parse_with_warnings(&read(path)?, path)
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Parses scene text strictly (a warning is an error, see [`load`]).
pub fn parse(text: &str, path: &Path) -> Result<ModelScene> {
    let (scene, warnings) = parse_with_warnings(text, path)?;
    crate::mesh::strict(&warnings)?;
    Ok(scene)
}

/// Parses scene text; `path` names the file in errors and anchors OBJ paths.
///
/// The tables are read in order — output, camera, lights, materials,
/// objects — each checked as it is read, so the first error is reported
/// with its table's line; the whole scene is checked last.
pub fn parse_with_warnings(text: &str, path: &Path) -> Result<(ModelScene, Warnings)> {
    let source = Source { text, path };
    let mut warnings = Warnings::new();
    let desc = source.desc()?;
    let output = output(&source, desc.output.as_ref())?;
    let camera = camera(&source, desc.camera.as_ref())?;
    let lights = lights(&source, &desc.light, &mut warnings)?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let mut textures = Library::new();
    let materials = materials(&source, &desc.material, folder, &mut textures)?;
    let (meshes, objects) = objects(
        &source,
        &desc.object,
        &materials,
        folder,
        &mut textures,
        &mut warnings,
    )?;
    if objects.is_empty() {
        return Err(source.error(None, "the scene has no [[object]]".into()));
    }
    let scene = ModelScene {
        width: output.width,
        height: output.height,
        background: output.background,
        camera,
        lights,
        meshes: meshes.items,
        objects,
        transfer: output.transfer,
        textures: textures.items,
        msaa: output.msaa,
        alpha: output.alpha,
    };
    let mut scene = scene;
    if let Some(c) = desc
        .camera
        .as_ref()
        .filter(|c| c.get_ref().frame == Some(FrameDesc::Auto))
    {
        let aspect = f64::from(scene.width) / f64::from(scene.height);
        scene.camera = crate::model::framing::auto_frame(
            &scene.camera,
            &crate::model::framing::scene_spheres(&scene),
            aspect,
        )
        .ok_or_else(|| {
            source.error(
                source.line(c),
                "frame = \"auto\": no object has a finite bounding sphere to frame".into(),
            )
        })?;
    }
    let output_line = desc.output.as_ref().and_then(|o| source.line(o));
    scene.validate().map_err(source.at_line(output_line))?;
    Ok((scene, warnings))
}

/// The scene text and the file it came from, which every error names.
struct Source<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Source<'_> {
    /// The text as its tables; a TOML or serde error names its line.
    fn desc(&self) -> Result<SceneDesc> {
        toml::from_str(self.text).map_err(|e| {
            let line = e.span().map(|s| line_of(self.text, s.start));
            self.error(line, e.message().to_string())
        })
    }

    fn error(&self, line: Option<usize>, reason: String) -> Error {
        Error::SceneFile {
            path: self.path.to_path_buf(),
            line,
            reason,
        }
    }

    /// The line `table` starts on.
    fn line<T>(&self, table: &Spanned<T>) -> Option<usize> {
        Some(line_of(self.text, table.span().start))
    }

    /// A parameter's error, as one of this file at `line`.
    fn at_line(&self, line: Option<usize>) -> impl Fn(Error) -> Error + '_ {
        move |e: Error| self.error(line, e.to_string())
    }
}

/// Meshes or textures, each made once per key and shared by every object
/// or material that asks for the same; an item made without a key is its
/// asker's own.
struct Library<T> {
    items: Vec<T>,
    keys: Vec<Option<String>>,
}

impl<T> Library<T> {
    fn new() -> Self {
        Library {
            items: Vec::new(),
            keys: Vec::new(),
        }
    }

    /// The index of the item made for `key`, made by `make` the first time.
    fn shared<E>(
        &mut self,
        key: String,
        make: impl FnOnce() -> std::result::Result<T, E>,
    ) -> std::result::Result<usize, E> {
        if let Some(index) = self.keys.iter().position(|k| k.as_ref() == Some(&key)) {
            return Ok(index);
        }
        let item = make()?;
        self.keys.push(Some(key));
        self.items.push(item);
        Ok(self.items.len() - 1)
    }

    /// Adds an item no other asker shares; its index.
    fn own(&mut self, item: T) -> usize {
        self.keys.push(None);
        self.items.push(item);
        self.items.len() - 1
    }
}

/// `[output]`, read.
struct Output {
    width: u32,
    height: u32,
    background: DVec3,
    transfer: Transfer,
    msaa: u32,
    alpha: Alpha,
}

/// `[output]`: the samples first, then the size and the transfer.
fn output(source: &Source, desc: Option<&Spanned<OutputDesc>>) -> Result<Output> {
    let msaa = desc.and_then(|o| o.get_ref().msaa).unwrap_or(1);
    if msaa != 1 && msaa != 4 {
        let line = desc.and_then(|o| source.line(o));
        return Err(source.error(
            line,
            format!("msaa = {msaa}: only 1 and 4 are supported (lavapipe offers those)"),
        ));
    }
    let Some(o) = desc else {
        return Ok(Output {
            width: 1024,
            height: 1024,
            background: DVec3::ZERO,
            transfer: Transfer::Gamma(2.2),
            msaa,
            alpha: Alpha::Opaque,
        });
    };
    let line = source.line(o);
    let o = o.get_ref();
    let (width, height) = (o.width.unwrap_or(1024), o.height.unwrap_or(1024));
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(source.error(
            line,
            format!("output size {width}x{height}: each side must be 1..={MAX_SIDE}"),
        ));
    }
    let gamma = o.gamma.unwrap_or(2.2);
    if o.gamma.is_some() && o.transfer.is_some_and(|t| t != TransferDesc::Gamma) {
        return Err(source.error(line, "gamma is given but transfer is not \"gamma\"".into()));
    }
    let alpha = match o.alpha.unwrap_or(AlphaDesc::Opaque) {
        AlphaDesc::Opaque => Alpha::Opaque,
        AlphaDesc::Coverage => Alpha::Coverage,
    };
    // As gamma beside another transfer: a background the file gives would
    // not be drawn, so the file contradicts itself.
    if alpha == Alpha::Coverage && o.background.is_some() {
        return Err(source.error(
            line,
            "background is given but alpha is \"coverage\": the background is transparent".into(),
        ));
    }
    let transfer = match o.transfer.unwrap_or(TransferDesc::Gamma) {
        TransferDesc::Gamma => Transfer::Gamma(gamma),
        TransferDesc::Srgb => Transfer::Srgb,
        TransferDesc::SrgbTarget => Transfer::SrgbTarget,
        TransferDesc::Linear => Transfer::Linear,
    };
    Ok(Output {
        width,
        height,
        background: DVec3::from(o.background.unwrap_or([0.0; 3])),
        transfer,
        msaa,
        alpha,
    })
}

/// `[camera]`: what it leaves out is [`Camera::default`]'s.
fn camera(source: &Source, desc: Option<&Spanned<CameraDesc>>) -> Result<Camera> {
    let mut camera = Camera::default();
    let mut line = None;
    if let Some(c) = desc {
        line = source.line(c);
        let c = c.get_ref();
        camera = Camera {
            eye: c.eye.map_or(camera.eye, DVec3::from),
            target: c.target.map_or(camera.target, DVec3::from),
            up: c.up.map_or(camera.up, DVec3::from),
            fov_y_degrees: c.fov_y.unwrap_or(camera.fov_y_degrees),
            ortho_height: c.ortho_height,
            near: c.near.unwrap_or(camera.near),
            far: c.far.unwrap_or(camera.far),
            infinite_viewer: c.infinite_viewer.unwrap_or(false),
        };
        if c.fov_y.is_some() && c.ortho_height.is_some() {
            return Err(source.error(
                line,
                "fov_y and ortho_height are both given; choose one".into(),
            ));
        }
    }
    camera.validate().map_err(source.at_line(line))?;
    Ok(camera)
}

/// The line of `key = …` in the table whose header or first key is on
/// `table` (1-based): the first line from there, before the next header,
/// that starts with the key. `None` for a table written inline.
pub(super) fn key_line(text: &str, table: usize, key: &str) -> Option<usize> {
    for (k, line) in text.lines().enumerate().skip(table - 1) {
        let line = line.trim_start();
        if line.starts_with('[') && k + 1 > table {
            return None;
        }
        if let Some(rest) = line.strip_prefix(key) {
            let rest = rest.trim_start();
            if rest.starts_with('=') {
                return Some(k + 1);
            }
        }
    }
    None
}

/// The `[material.NAME]`s, in name order, each checked; their textures
/// go into `textures`, one per file, filter and wrap.
fn materials(
    source: &Source,
    descs: &BTreeMap<String, Spanned<MaterialDesc>>,
    folder: &Path,
    textures: &mut Library<Texture>,
) -> Result<BTreeMap<String, Material>> {
    let mut materials = BTreeMap::new();
    for (name, m) in descs {
        let line = source.line(m);
        let d = m.get_ref();
        let lecture = Material::lecture();
        let mut material = Material {
            ambient: d.ambient.map_or(lecture.ambient, DVec3::from),
            diffuse: d.diffuse.map_or(lecture.diffuse, DVec3::from),
            specular: d.specular.map_or(lecture.specular, DVec3::from),
            emission: d.emission.map_or(lecture.emission, DVec3::from),
            shininess: d.shininess.unwrap_or(lecture.shininess),
            texture: None,
        };
        if (d.filter.is_some() || d.wrap.is_some()) && d.texture.is_none() {
            return Err(source.error(
                line,
                format!("material {name:?}: filter and wrap need a texture"),
            ));
        }
        if let Some(file) = &d.texture {
            let texture = material_texture(file, d, folder, textures)
                .map_err(|e| source.error(line, format!("material {name:?}: {e}")))?;
            material.texture = Some(texture);
        }
        material
            .validate(&format!("material {name:?}"))
            .map_err(source.at_line(line))?;
        materials.insert(name.clone(), material);
    }
    Ok(materials)
}

/// A material's texture `file` (or the built-in "checker") with its filter
/// and wrap (linear, repeat unless given), loaded the first time.
fn material_texture(
    file: &str,
    d: &MaterialDesc,
    folder: &Path,
    textures: &mut Library<Texture>,
) -> Result<usize> {
    let filter: Filter = d.filter.unwrap_or(FilterDesc::Linear).into();
    let wrap: Wrap = d.wrap.unwrap_or(WrapDesc::Repeat).into();
    textures.shared(format!("{file}|{filter:?}|{wrap:?}"), || {
        if file == "checker" {
            Ok(Texture::checker(
                8,
                8,
                [0.9, 0.9, 0.9],
                [0.05, 0.05, 0.05],
                filter,
                wrap,
            ))
        } else {
            Texture::load(&folder.join(file), filter, wrap)
        }
    })
}

/// The 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

#[cfg(test)]
mod tests;
