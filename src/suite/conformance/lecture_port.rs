//! A port of the lecture's two shaders (`--shaders DIR` with `lecture.vert`
//! and `lecture.frag`, the `Lecture` block interface) judged on the catalog.
//!
//! The lecture's fragment shader is the model's with one light and fewer
//! terms, so a catalog case that uses only what the lecture has is a scene
//! the lecture program can draw, and the model's raster verdict judges it
//! unchanged. Which cases those are is decided here ([`lecture_can_draw`]),
//! term by term against `glsl/lecture.frag`:
//!
//! | the model | the lecture | so a case needs |
//! |---|---|---|
//! | `Σ_j k_a·I_a,j` | `ambientColor` | one light (its `k_a·I_a` is `ambientColor`) |
//! | `att = power / (c + l·d + q·d²)` | `lightPower / distance²` | a point light, `(c, l, q) = (0, 0, 1)`, no cone |
//! | `I_d`, `I_s` | `lightColor` for both | `I_d = I_s` |
//! | emission, texture | none | `k_e = 0`, no texture |
//! | flat, Gouraud, two-sided | per-fragment normals, one side | Phong shading, one-sided |
//! | orthographic or infinite viewer: `V = +Z` | `V = normalize(−vertPos)` | a perspective camera, local viewer |
//! | gamma, sRGB, linear | `pow(c, 1/screenGamma)` | the gamma transfer |
//! | culling asked for (`cull_back_faces`) | only what the program culls | no culling asked for |
//! | `safePow(x, 0) = 1` | `pow(x, 0)`, undefined at x = 0 | shininess > 0 |
//! | 1× and 4× | 1× | a `shading` case (not `msaa`) |
//!
//! The port then draws the case from the model's own blocks, as f32: its
//! `Lecture` block holds exactly the numbers the model's `Object` and
//! `Frame` blocks hold ([`lecture_blocks`]), and the verdict reads those.

use ash::vk;

use crate::error::Result;
use crate::lecture::lighting::LectureBlock;
use crate::lecture::render::Renderer;
use crate::model::params::{LightKind, Shading, Transfer};
use crate::model::scene::{ModelScene, Prepared};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::{Frame, Rect};
use crate::vulkan::pipeline::Outputs;

use super::expectation::Expectation;

/// Whether the lecture program can draw `scene` as the model does: `Ok`, or
/// the first term it lacks, in words (the table above, in its order).
pub fn lecture_can_draw(
    scene: &ModelScene,
    expectation: Expectation,
) -> std::result::Result<(), String> {
    let [light] = scene.lights.as_slice() else {
        return Err(format!(
            "{} lights; the lecture has one",
            scene.lights.len()
        ));
    };
    match light.kind() {
        LightKind::Point { .. } => {}
        kind => {
            return Err(format!(
                "a {} light; the lecture's is a point light",
                kind.name()
            ))
        }
    }
    if light.attenuation.to_array() != [0.0, 0.0, 1.0] {
        return Err(format!(
            "attenuation (c, l, q) = {:?}; the lecture's is power / d²",
            light.attenuation.to_array()
        ));
    }
    if light.diffuse != light.specular {
        return Err(
            "the light's diffuse and specular colours differ; the lecture has one lightColor"
                .into(),
        );
    }
    for object in &scene.objects {
        let what = &object.name;
        let m = &object.material;
        if m.emission != glam::DVec3::ZERO {
            return Err(format!("{what}: an emission; the lecture has none"));
        }
        if m.texture.is_some() {
            return Err(format!("{what}: a texture; the lecture has none"));
        }
        if object.shading != Shading::Phong {
            return Err(format!(
                "{what}: {:?} shading; the lecture shades per fragment",
                object.shading
            ));
        }
        if object.two_sided {
            return Err(format!(
                "{what}: two-sided lighting; the lecture lights one side"
            ));
        }
        if object.cull_back_faces {
            return Err(format!("{what}: back faces culled by request"));
        }
        if m.shininess <= 0.0 {
            return Err(format!(
                "{what}: shininess {}; the lecture's pow(x, 0) is undefined at x = 0",
                m.shininess
            ));
        }
    }
    if scene.camera.ortho_height.is_some() {
        return Err("an orthographic camera; the lecture's viewer is at the eye".into());
    }
    if scene.camera.infinite_viewer {
        return Err("an infinite viewer; the lecture's viewer is at the eye".into());
    }
    if !matches!(scene.transfer, Transfer::Gamma(_)) {
        return Err(format!(
            "the {:?} transfer; the lecture's is a gamma",
            scene.transfer
        ));
    }
    if !scene.textures.is_empty() {
        return Err("textures; the lecture has none".into());
    }
    if expectation != Expectation::Shading {
        return Err("a multisampled case; the lecture program renders 1×".into());
    }
    Ok(())
}

/// Each drawn object's `Lecture` block, made of the very f32 values of its
/// `Object` block and the `Frame` block (light 0), with its mesh and the
/// whole image as viewport; the draws the model skips (outside the view
/// frustum) are skipped too. For a scene [`lecture_can_draw`] accepts.
#[must_use]
pub fn lecture_blocks(
    prepared: &Prepared,
    width: u32,
    height: u32,
) -> Vec<(usize, LectureBlock, Rect)> {
    let light = &prepared.frame.lights[0];
    let rgb = |v: [f32; 4]| [v[0], v[1], v[2]];
    prepared
        .draws
        .iter()
        .filter(|d| d.visible)
        .map(|d| {
            let o = &d.block;
            // k_a·I_a as the model's shader forms it: one f32 product per
            // channel, correctly rounded on both sides.
            let ambient = [0, 1, 2].map(|k| o.ambient_color[k] * light.ambient[k]);
            let block = LectureBlock {
                projection: o.projection,
                modelview: o.modelview,
                normal_mat: o.normal_mat,
                light_pos: rgb(light.position),
                // attenuation.w is the power: att = power / (0 + 0·d + 1·d²).
                light_power: light.attenuation[3],
                light_color: rgb(light.diffuse),
                shininess: o.spec_color[3],
                ambient_color: ambient,
                screen_gamma: prepared.frame.screen[0],
                diffuse_color: rgb(o.diffuse_color),
                mode: o.flags[0],
                spec_color: [o.spec_color[0], o.spec_color[1], o.spec_color[2], 0.0],
            };
            let viewport = Rect {
                x: 0,
                y: 0,
                width,
                height,
            };
            (d.mesh, block, viewport)
        })
        .collect()
}

/// Renders the case with the port's SPIR-V, twice, on the model's meshes
/// and culling: the two frames.
pub fn render_twice(
    device: &std::sync::Arc<Device>,
    scene: &ModelScene,
    prepared: &Prepared,
    shaders: (&[u8], &[u8]),
) -> Result<(Frame, Frame)> {
    let mut frames = render(device, scene, prepared, shaders, 2)?.into_iter();
    match (frames.next(), frames.next()) {
        (Some(first), Some(second)) => Ok((first, second)),
        _ => Err(crate::error::Error::InvalidParameter(
            "the lecture port rendered fewer than two frames".into(),
        )),
    }
}

/// Renders the scene with the port's SPIR-V `count` times, on the model's
/// meshes and culling, from the model's blocks: the frames.
pub fn render(
    device: &std::sync::Arc<Device>,
    scene: &ModelScene,
    prepared: &Prepared,
    shaders: (&[u8], &[u8]),
    count: usize,
) -> Result<Vec<Frame>> {
    let draws = lecture_blocks(prepared, scene.width, scene.height);
    let culling: Vec<(vk::CullModeFlags, vk::FrontFace)> = prepared
        .draws
        .iter()
        .filter(|d| d.visible)
        .map(|d| d.culling)
        .collect();
    let mut renderer = Renderer::program_with(
        device,
        scene.width,
        scene.height,
        Outputs::Color(vk::Format::R8G8B8A8_UNORM),
        draws.len(),
        shaders,
    )?;
    renderer.upload_meshes(&prepared.meshes)?;
    (0..count)
        .map(|_| renderer.render_draws(&draws, &culling, prepared.clear))
        .collect()
}

/// A catalog case the lecture program cannot draw, and why: a lecture
/// port's run names each (`report.json`, the summary), never skips one
/// silently.
#[derive(Clone, Debug, serde::Serialize)]
pub struct NotDrawn {
    /// The case's name.
    pub name: String,
    /// The first term the lecture lacks ([`lecture_can_draw`]).
    pub reason: String,
}

/// `files` split into the cases the lecture program can draw and those it
/// cannot. A case whose file does not load stays in: it is run, and its
/// error is its outcome, as for any port.
pub fn partition(files: Vec<std::path::PathBuf>) -> (Vec<std::path::PathBuf>, Vec<NotDrawn>) {
    let mut drawn = Vec::new();
    let mut not_drawn = Vec::new();
    for file in files {
        let verdict = crate::model::scene_file::load_case(&file)
            .ok()
            .map(|(case, scene)| {
                Expectation::from_name(case.expect.as_deref())
                    .and_then(|expectation| lecture_can_draw(&scene, expectation))
            });
        match verdict {
            Some(Err(reason)) => not_drawn.push(NotDrawn {
                name: super::case_name(&file),
                reason,
            }),
            Some(Ok(())) | None => drawn.push(file),
        }
    }
    (drawn, not_drawn)
}
