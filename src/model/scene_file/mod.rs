//! Scene files: a documented TOML format for [`ModelScene`], read with serde.
//!
//! Every table and key is optional except `object.mesh`; unknown keys are
//! rejected with the key and its line, and every semantic error (a missing
//! mesh or material, a negative shininess, NaN, too many lights) names the
//! file, the line of the table it is in, and the value. The README shows a
//! complete example; `tests/scenes/` holds more.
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
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use glam::{DVec3, DVec4};
use toml::Spanned;

use crate::error::{Error, Result};
use crate::lecture::lighting::Mode;
use crate::mesh::Mesh;
use crate::model::params::{Light, LightSpace, Material, Shading, Transfer};
use crate::model::scene::{ModelObject, ModelScene};
use crate::model::texture::{Filter, Texture, Wrap};
use crate::transform::{Camera, ModelTransform};

mod desc;

pub use desc::CaseDesc;
use desc::{
    CullDesc, FilterDesc, LightDesc, ModeDesc, NormalsDesc, SceneDesc, ShadingDesc, SpaceDesc,
    TransferDesc, WrapDesc,
};

/// The largest image side a scene may ask for before any device is asked.
const MAX_SIDE: u32 = 65_536;

/// Reads a conformance case: its `[case]` table and its scene.
pub fn load_case(path: &Path) -> Result<(CaseDesc, ModelScene)> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let scene = parse(&text, path)?;
    let desc: SceneDesc = toml::from_str(&text).map_err(|e| Error::SceneFile {
        path: path.to_path_buf(),
        line: e.span().map(|s| line_of(&text, s.start)),
        reason: e.message().to_string(),
    })?;
    let case = desc.case.ok_or_else(|| Error::SceneFile {
        path: path.to_path_buf(),
        line: None,
        reason: "a conformance case needs a [case] table (topic, description)".into(),
    })?;
    Ok((case, scene))
}

/// Reads and checks a scene file; OBJ paths are relative to its folder.
pub fn load(path: &Path) -> Result<ModelScene> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Parses scene text; `path` names the file in errors and anchors OBJ paths.
pub fn parse(text: &str, path: &Path) -> Result<ModelScene> {
    let error = |line: Option<usize>, reason: String| Error::SceneFile {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let desc: SceneDesc = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        error(line, e.message().to_string())
    })?;
    let at = |span: std::ops::Range<usize>| Some(line_of(text, span.start));
    let wrap = |line: Option<usize>| move |e: Error| error(line, e.to_string());

    let msaa = desc
        .output
        .as_ref()
        .and_then(|o| o.get_ref().msaa)
        .unwrap_or(1);
    if msaa != 1 && msaa != 4 {
        let line = desc.output.as_ref().map(|o| line_of(text, o.span().start));
        return Err(error(
            line,
            format!("msaa = {msaa}: only 1 and 4 are supported (lavapipe offers those)"),
        ));
    }
    let (width, height, background, transfer) = match &desc.output {
        None => (1024, 1024, DVec3::ZERO, Transfer::Gamma(2.2)),
        Some(o) => {
            let line = at(o.span());
            let o = o.get_ref();
            let (width, height) = (o.width.unwrap_or(1024), o.height.unwrap_or(1024));
            if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
                return Err(error(
                    line,
                    format!("output size {width}x{height}: each side must be 1..={MAX_SIDE}"),
                ));
            }
            let gamma = o.gamma.unwrap_or(2.2);
            if o.gamma.is_some() && o.transfer.is_some_and(|t| t != TransferDesc::Gamma) {
                return Err(error(
                    line,
                    "gamma is given but transfer is not \"gamma\"".into(),
                ));
            }
            let transfer = match o.transfer.unwrap_or(TransferDesc::Gamma) {
                TransferDesc::Gamma => Transfer::Gamma(gamma),
                TransferDesc::Srgb => Transfer::Srgb,
                TransferDesc::SrgbTarget => Transfer::SrgbTarget,
                TransferDesc::Linear => Transfer::Linear,
            };
            (
                width,
                height,
                DVec3::from(o.background.unwrap_or([0.0; 3])),
                transfer,
            )
        }
    };

    let mut camera = Camera::default();
    let mut camera_line = None;
    if let Some(c) = &desc.camera {
        camera_line = at(c.span());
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
            return Err(error(
                camera_line,
                "fov_y and ortho_height are both given; choose one".into(),
            ));
        }
    }
    camera.validate().map_err(wrap(camera_line))?;

    let mut lights = Vec::with_capacity(desc.light.len());
    for (i, l) in desc.light.iter().enumerate() {
        let line = at(l.span());
        let light = light(l.get_ref())
            .map_err(|reason| error(line, format!("light {}: {reason}", i + 1)))?;
        light
            .validate(&format!("light {}", i + 1))
            .map_err(wrap(line))?;
        lights.push(light);
    }
    if lights.len() > crate::model::params::MAX_LIGHTS {
        let line = desc
            .light
            .get(crate::model::params::MAX_LIGHTS)
            .map(|l| line_of(text, l.span().start));
        return Err(error(
            line,
            format!(
                "{} lights; at most {} are supported",
                lights.len(),
                crate::model::params::MAX_LIGHTS
            ),
        ));
    }

    let folder = path.parent().unwrap_or(Path::new("."));
    let mut textures: Vec<Texture> = Vec::new();
    let mut texture_keys: Vec<String> = Vec::new();
    let mut materials = BTreeMap::new();
    for (name, m) in &desc.material {
        let line = at(m.span());
        let d = m.get_ref();
        let lecture = Material::lecture();
        let material = Material {
            ambient: d.ambient.map_or(lecture.ambient, DVec3::from),
            diffuse: d.diffuse.map_or(lecture.diffuse, DVec3::from),
            specular: d.specular.map_or(lecture.specular, DVec3::from),
            emission: d.emission.map_or(lecture.emission, DVec3::from),
            shininess: d.shininess.unwrap_or(lecture.shininess),
            texture: None,
        };
        let mut material = material;
        if (d.filter.is_some() || d.wrap.is_some()) && d.texture.is_none() {
            return Err(error(
                line,
                format!("material {name:?}: filter and wrap need a texture"),
            ));
        }
        if let Some(file) = &d.texture {
            let filter = match d.filter.unwrap_or(FilterDesc::Linear) {
                FilterDesc::Nearest => Filter::Nearest,
                FilterDesc::Linear => Filter::Linear,
                FilterDesc::Trilinear => Filter::Trilinear,
            };
            let wrap = match d.wrap.unwrap_or(WrapDesc::Repeat) {
                WrapDesc::Repeat => Wrap::Repeat,
                WrapDesc::Clamp => Wrap::Clamp,
                WrapDesc::Mirror => Wrap::Mirror,
            };
            let key = format!("{file}|{filter:?}|{wrap:?}");
            let index = match texture_keys.iter().position(|k| *k == key) {
                Some(i) => i,
                None => {
                    let texture = if file == "checker" {
                        Texture::checker(8, 8, [0.9, 0.9, 0.9], [0.05, 0.05, 0.05], filter, wrap)
                    } else {
                        Texture::load(&folder.join(file), filter, wrap)
                            .map_err(|e| error(line, format!("material {name:?}: {e}")))?
                    };
                    textures.push(texture);
                    texture_keys.push(key);
                    textures.len() - 1
                }
            };
            material.texture = Some(index);
        }
        material
            .validate(&format!("material {name:?}"))
            .map_err(wrap(line))?;
        materials.insert(name.clone(), material);
    }

    let mut meshes: Vec<Mesh> = Vec::new();
    let mut mesh_keys: Vec<String> = Vec::new();
    let mut objects = Vec::with_capacity(desc.object.len());
    for (i, o) in desc.object.iter().enumerate() {
        let line = at(o.span());
        let d = o.get_ref();
        let name = d
            .name
            .clone()
            .unwrap_or_else(|| format!("object {}", i + 1));
        let fail = |reason: String| error(line, format!("object {name:?}: {reason}"));
        let normals = d.normals.unwrap_or(NormalsDesc::Mesh);
        if d.crease_angle.is_some() && normals != NormalsDesc::Crease {
            return Err(fail(
                "crease_angle is given but normals is not \"crease\"".into(),
            ));
        }
        let crease = d.crease_angle.unwrap_or(30.0);
        if !(crease.is_finite() && (0.0..=180.0).contains(&crease)) {
            return Err(fail(format!(
                "crease_angle {crease} must be within 0..=180 degrees"
            )));
        }
        if (d.stacks.is_some() || d.slices.is_some()) && d.mesh != "sphere" {
            return Err(fail(
                "stacks and slices apply only to mesh = \"sphere\"".into(),
            ));
        }
        let normals_of = |base: Mesh| match normals {
            NormalsDesc::Mesh => base,
            NormalsDesc::Flat => base.with_flat_normals(),
            NormalsDesc::Smooth => base.with_crease_normals(180.0),
            NormalsDesc::Crease => base.with_crease_normals(crease),
        };
        let named = match &d.material {
            None => None,
            Some(m) => Some(*materials.get(m).ok_or_else(|| {
                let known: Vec<&str> = materials.keys().map(String::as_str).collect();
                fail(format!(
                    "material {m:?} is not defined (defined: {known:?})"
                ))
            })?),
        };
        // (mesh index, material, name) of each part the object is drawn as.
        let mut parts: Vec<(usize, Material, String)> = Vec::new();
        let is_obj = d.mesh != "sphere" && d.mesh != "cube";
        if is_obj && named.is_none() {
            // An OBJ without a named material is drawn with its MTL
            // materials, one part per material.
            let obj: PathBuf = folder.join(&d.mesh);
            let obj_parts = crate::mesh::load_obj_parts(&obj).map_err(|e| fail(e.to_string()))?;
            for (k, part) in obj_parts.into_iter().enumerate() {
                let material = match &part.material {
                    None => Material::lecture(),
                    Some(mtl) => mtl_material(mtl, &mut textures).map_err(&fail)?,
                };
                let label = part
                    .material
                    .as_ref()
                    .map_or(format!("{name} part {k}"), |m| format!("{name}/{}", m.name));
                meshes.push(normals_of(part.mesh));
                mesh_keys.push(format!(
                    "{}|part {k}|{:?}|{crease}|{}",
                    d.mesh,
                    normals as u8,
                    meshes.len()
                ));
                parts.push((meshes.len() - 1, material, label));
            }
        } else {
            let key = format!(
                "{}|{:?}|{:?}|{:?}|{crease}",
                d.mesh, d.stacks, d.slices, normals as u8
            );
            let mesh = match mesh_keys.iter().position(|k| *k == key) {
                Some(index) => index,
                None => {
                    let base = match d.mesh.as_str() {
                        "sphere" => {
                            Mesh::uv_sphere(d.stacks.unwrap_or(64), d.slices.unwrap_or(128))
                                .map_err(|e| fail(e.to_string()))?
                        }
                        "cube" => Mesh::cube(),
                        file => {
                            Mesh::load_obj(&folder.join(file)).map_err(|e| fail(e.to_string()))?
                        }
                    };
                    meshes.push(normals_of(base));
                    mesh_keys.push(key);
                    meshes.len() - 1
                }
            };
            parts.push((mesh, named.unwrap_or_else(Material::lecture), name.clone()));
        }
        let transform = ModelTransform {
            scale: d.scale.map_or(DVec3::ONE, DVec3::from),
            rotate_degrees: d.rotate.map_or(DVec3::ZERO, DVec3::from),
            translate: d.translate.map_or(DVec3::ZERO, DVec3::from),
        };
        transform.validate().map_err(wrap(line))?;
        let shading = match d.shading.unwrap_or(ShadingDesc::Phong) {
            ShadingDesc::Flat => Shading::Flat,
            ShadingDesc::Gouraud => Shading::Gouraud,
            ShadingDesc::Phong => Shading::Phong,
        };
        let mode = match d.mode.unwrap_or(ModeDesc::BlinnPhong) {
            ModeDesc::BlinnPhong => Mode::BlinnPhong,
            ModeDesc::Phong => Mode::Phong,
        };
        for (mesh, material, name) in parts {
            objects.push(ModelObject {
                name,
                mesh,
                transform,
                material,
                shading,
                mode,
                two_sided: d.two_sided.unwrap_or(false),
                cull_back_faces: d.cull == Some(CullDesc::Back),
            });
        }
    }
    if objects.is_empty() {
        return Err(error(None, "the scene has no [[object]]".into()));
    }
    let scene = ModelScene {
        width,
        height,
        background,
        camera,
        lights,
        meshes,
        objects,
        transfer,
        textures,
        msaa,
    };
    scene
        .validate()
        .map_err(wrap(desc.output.as_ref().and_then(|o| at(o.span()))))?;
    Ok(scene)
}

/// A material from an MTL file; what the file leaves out is the lecture's.
/// `map_Kd` is loaded as a linear-filtered, repeating texture.
fn mtl_material(
    mtl: &crate::mesh::MtlMaterial,
    textures: &mut Vec<Texture>,
) -> std::result::Result<Material, String> {
    let lecture = Material::lecture();
    let color =
        |c: Option<[f32; 3]>, default: DVec3| c.map_or(default, |c| DVec3::from(c.map(f64::from)));
    let shininess = mtl.shininess.map_or(lecture.shininess, f64::from);
    let where_ = format!("{} (material {:?})", mtl.file.display(), mtl.name);
    if !(shininess.is_finite() && shininess > 0.0) {
        return Err(format!(
            "{where_}: Ns {shininess} must be > 0 (pow(0, 0) is undefined)"
        ));
    }
    let texture = match &mtl.diffuse_texture {
        None => None,
        Some(file) => {
            let texture = Texture::load(file, Filter::Linear, Wrap::Repeat)
                .map_err(|e| format!("{where_}: map_Kd: {e}"))?;
            textures.push(texture);
            Some(textures.len() - 1)
        }
    };
    let material = Material {
        ambient: color(mtl.ambient, lecture.ambient),
        diffuse: color(mtl.diffuse, lecture.diffuse),
        specular: color(mtl.specular, lecture.specular),
        emission: color(mtl.emission, lecture.emission),
        shininess,
        texture,
    };
    material.validate(&where_).map_err(|e| e.to_string())?;
    Ok(material)
}

fn light(d: &LightDesc) -> std::result::Result<Light, String> {
    let lecture = Light::lecture();
    let position = match d.position.as_deref() {
        None => lecture.position,
        Some(&[x, y, z]) => DVec4::new(x, y, z, 1.0),
        Some(&[x, y, z, w]) => DVec4::new(x, y, z, w),
        Some(other) => {
            return Err(format!(
                "position needs 3 or 4 numbers, got {}",
                other.len()
            ))
        }
    };
    let color = d.color.map(DVec3::from);
    let pick =
        |own: Option<[f64; 3]>, default: DVec3| own.map(DVec3::from).or(color).unwrap_or(default);
    Ok(Light {
        position,
        space: match d.space.unwrap_or(SpaceDesc::View) {
            SpaceDesc::View => LightSpace::View,
            SpaceDesc::World => LightSpace::World,
        },
        ambient: pick(d.ambient, lecture.ambient),
        diffuse: pick(d.diffuse, lecture.diffuse),
        specular: pick(d.specular, lecture.specular),
        power: d.power.unwrap_or(lecture.power),
        attenuation: d.attenuation.map_or(lecture.attenuation, DVec3::from),
        spot_direction: d.spot_direction.map_or(lecture.spot_direction, DVec3::from),
        spot_cutoff_degrees: d.spot_cutoff.unwrap_or(lecture.spot_cutoff_degrees),
        spot_exponent: d.spot_exponent.unwrap_or(lecture.spot_exponent),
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
