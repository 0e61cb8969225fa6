//! The scene of a render without a scene file: the lecture's light and
//! material on one mesh (a sphere, a cube, an OBJ with its MTL), and the
//! warning of a camera that starts inside what it should see.

use std::path::Path;

use glam::DVec3;

use super::args::{MaterialArg, ModeArg, RenderArgs};
use phongvk::error::{Error, Result};
use phongvk::lecture::lighting::{Lighting, Mode};
use phongvk::lecture::scene::Scene;
use phongvk::mesh::{read_obj, Materials, Mesh, ObjFile};
use phongvk::model::alpha::Alpha;
use phongvk::model::framing;
use phongvk::model::mtl_material::from_mtl;
use phongvk::model::params::{Light, Material, Shading, Transfer};
use phongvk::model::scene::{ModelObject, ModelScene};
use phongvk::transform::{Camera, ModelTransform};
use phongvk::warning::Warnings;

/// A camera inside an object's bounding sphere: the usual sign of a model in
/// file units far larger than the view (`about` names the scene or OBJ).
pub(super) fn camera_warnings(scene: &ModelScene, about: &Path) -> Warnings {
    let mut warnings = Warnings::new();
    let spheres: Vec<(String, framing::Sphere)> = scene
        .objects
        .iter()
        .zip(framing::scene_spheres(scene))
        .map(|(o, s)| (o.name.clone(), s))
        .collect();
    let inside = framing::camera_inside(&scene.camera, &spheres);
    // One warning for them all (a model's parts are objects of their own),
    // naming the largest sphere.
    let largest = spheres
        .iter()
        .filter(|(n, _)| inside.contains(n))
        .max_by(|a, b| a.1.radius.total_cmp(&b.1.radius));
    if let Some((name, s)) = largest {
        let others = match inside.len() {
            1 => String::new(),
            n => format!(" and {} other object(s)", n - 1),
        };
        warnings.push(
            about,
            None,
            format!(
                "the camera (eye {}) is inside the bounding sphere of {name:?}{others} \
                 (centre {}, radius {:.4}): the model is probably in units far larger \
                 than the view; try fit = true on the object or [camera] frame = \"auto\"",
                vec3(scene.camera.eye),
                vec3(s.centre),
                s.radius
            ),
        );
    }
    warnings
}

pub(super) fn vec3(v: DVec3) -> String {
    format!("{:.4},{:.4},{:.4}", v.x, v.y, v.z)
}

/// What the flags describe: the one-object lecture scene (the mesh from
/// `--obj`, `--cube` or `--sphere`, the camera, the model transform, the
/// lecture's light and material) and, for an OBJ drawn with its own MTL
/// materials, the full-model scene of its parts.
pub(super) fn flag_scene(
    args: &RenderArgs,
    warnings: &mut Warnings,
) -> Result<(Scene, Option<ModelScene>)> {
    let transform = ModelTransform {
        scale: args.scale,
        rotate_degrees: DVec3::new(0.0, args.rotate_y, 0.0),
        translate: args.translate,
    };
    let mut obj = None;
    let mesh = if let Some(path) = &args.obj {
        let materials = match args.material {
            MaterialArg::File => Materials::Read,
            MaterialArg::Lecture => Materials::Ignore,
        };
        let file = read_obj(path, materials)?;
        warnings.extend(file.warnings.clone());
        let with_materials = file.parts.iter().any(|p| p.material.is_some());
        // Without materials the file's one mesh is all that is kept: moved
        // out of it and fitted in place, no copy made.
        let mut mesh = if with_materials {
            let merged = file.merged();
            obj = Some(file);
            merged
        } else {
            file.into_merged()
        };
        if !args.no_fit {
            mesh.fit_to_unit_sphere();
        }
        mesh
    } else if args.cube {
        Mesh::cube()
    } else {
        let (stacks, slices) = args.sphere.unwrap_or((64, 128));
        Mesh::uv_sphere(stacks, slices)?
    };
    let mut camera = Camera {
        eye: args.eye.unwrap_or(DVec3::new(0.0, 0.0, 3.0)),
        target: args.target,
        up: args.up,
        fov_y_degrees: args.fov_y,
        ortho_height: None,
        near: args.near,
        far: args.far,
        infinite_viewer: false,
    };
    // A fitted OBJ without an eye of the user's fills the frame: the camera
    // keeps its direction and moves to where the model's bounding sphere
    // fills the view (`framing::auto_frame`).
    if args.obj.is_some() && !args.no_fit && args.eye.is_none() {
        let aspect = f64::from(args.width) / f64::from(args.height.max(1));
        if let Some(framed) =
            framing::auto_frame(&camera, &[framing::world_sphere(&mesh, &transform)], aspect)
        {
            camera = framed;
        }
    }
    let lighting = Lighting {
        light_pos: args.light_pos,
        light_power: args.light_power,
        shininess: args.shininess,
        screen_gamma: args.gamma,
        mode: match args.mode {
            ModeArg::BlinnPhong => Mode::BlinnPhong,
            ModeArg::Phong => Mode::Phong,
        },
        ..Lighting::default()
    };
    let scene = Scene::single(
        args.width,
        args.height,
        mesh,
        transform,
        camera,
        lighting,
        args.background,
    );
    let model = match obj {
        None => None,
        Some(file) => Some(obj_model_scene(&scene, &file, args.no_fit, warnings)?),
    };
    Ok((scene, model))
}

/// An OBJ's parts as a full-model scene: the lecture scene's camera, light,
/// transform and transfer, each part with its MTL material (and texture), or
/// the lecture's material with `--shininess` where it has none; every part
/// fitted by the whole model's bounding sphere unless `no_fit`.
pub(super) fn obj_model_scene(
    scene: &Scene,
    file: &ObjFile,
    no_fit: bool,
    warnings: &mut Warnings,
) -> Result<ModelScene> {
    let mut model = lecture_as_model(scene, Shading::Phong);
    let template = model.objects[0].clone();
    let fit = (!no_fit).then(|| file.bounding_sphere());
    model.meshes.clear();
    model.objects.clear();
    for (k, part) in file.parts.iter().enumerate() {
        let material = match &part.material {
            None => template.material,
            Some(mtl) => {
                let (mut material, texture) =
                    from_mtl(mtl, warnings).map_err(Error::InvalidParameter)?;
                if let Some(texture) = texture {
                    model.textures.push(texture);
                    material.texture = Some(model.textures.len() - 1);
                }
                material
            }
        };
        model.meshes.push(match fit {
            Some((centre, radius)) => part.mesh.fitted_by(centre, radius),
            None => part.mesh.clone(),
        });
        model.objects.push(ModelObject {
            name: part
                .material
                .as_ref()
                .map_or(format!("part {k}"), |m| m.name.clone()),
            mesh: k,
            material,
            ..template.clone()
        });
    }
    Ok(model)
}

/// A one-object lecture scene as a full-model scene: the lecture's light
/// (at `light_pos`, `light_power / d²`) and red material with its shininess.
pub(super) fn lecture_as_model(scene: &Scene, shading: Shading) -> ModelScene {
    let panel = &scene.panels[0];
    let l = panel.lighting;
    ModelScene {
        width: scene.width,
        height: scene.height,
        background: scene.background,
        camera: panel.camera,
        lights: vec![Light {
            position: l.light_pos.extend(1.0),
            power: l.light_power,
            ..Light::lecture()
        }],
        meshes: scene.meshes.clone(),
        objects: vec![ModelObject {
            name: "mesh".into(),
            mesh: 0,
            transform: panel.objects[0].transform,
            material: Material {
                shininess: l.shininess,
                ..Material::lecture()
            },
            shading,
            mode: l.mode,
            two_sided: false,
            cull_back_faces: false,
        }],
        transfer: Transfer::Gamma(l.screen_gamma),
        textures: Vec::new(),
        msaa: 1,
        // The lecture program draws opaque; `run` sets `--alpha`.
        alpha: Alpha::Opaque,
    }
}
