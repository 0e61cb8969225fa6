//! The scene analysis' specialized pipelines (light count, kinds, transfer,
//! mode, specular and texture fixed as constants) render exactly what the
//! generic pipelines render, which read all of it from the uniform blocks:
//! every attachment of the taps (8-bit codes, the linear colour in f32, the
//! fragment inputs) bit for bit, on every case of the conformance catalog.

mod common;

use std::path::Path;

use phongvk::model_render::{ModelRenderer, Target};
use phongvk::scene_file::load_case;

#[test]
fn specialized_pipelines_render_the_generic_bits() {
    let (device, messages) = common::validated_device();
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    let mut cases: Vec<_> = std::fs::read_dir(&catalog)
        .expect("catalog")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 60);
    let mut differ = Vec::new();
    for path in &cases {
        let (_, mut scene) = load_case(path).unwrap_or_else(|e| panic!("{e}"));
        scene.msaa = 1;
        let specialized = ModelRenderer::new(&device, &scene, Target::Taps)
            .and_then(|mut r| r.render())
            .expect("specialized render");
        let generic = ModelRenderer::unspecialized(&device, &scene, Target::Taps)
            .and_then(|mut r| r.render())
            .expect("generic render");
        if specialized != generic {
            differ.push(
                path.file_stem()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned(),
            );
        }
    }
    drop(device);
    common::assert_validation_clean(&messages);
    assert!(
        differ.is_empty(),
        "specialized differs from generic in {differ:?}"
    );
}

#[test]
fn lights_that_cannot_move_a_code_are_dropped_and_move_none_by_more_than_one() {
    use phongvk::bench::{lights, scene, Config, Program, Shape};
    use phongvk::lighting::Mode;
    use phongvk::model::{Shading, Transfer};
    let (device, messages) = common::validated_device();
    let config = Config {
        shape: Shape::Sphere,
        program: Program::Model,
        shading: Shading::Phong,
        tessellation: (32, 64),
        msaa: 1,
        mode: Mode::BlinnPhong,
        transfer: Transfer::Gamma(2.2),
        cull: false,
        size: 128,
        generic: false,
        lights: 16,
    };
    assert_eq!(lights(16).len(), 16);
    let scene = scene(&config).expect("scene");
    let codes = |frame: &phongvk::vulkan::offscreen::Frame| match &frame.attachments[0] {
        phongvk::vulkan::offscreen::Pixels::Unorm8(c) => c.clone(),
        _ => panic!("8-bit"),
    };
    let (culled, kept, block) = {
        let mut culled = ModelRenderer::new(&device, &scene, Target::Codes).expect("renderer");
        let block = culled.prepared().draws[0].block;
        let a = codes(&culled.render().expect("render"));
        let mut all =
            ModelRenderer::unspecialized(&device, &scene, Target::Codes).expect("renderer");
        assert_eq!(
            all.prepared().draws[0].block.flags[3],
            -1,
            "the generic build keeps every light"
        );
        let b = codes(&all.render().expect("render"));
        (a, b, block)
    };
    drop(device);
    common::assert_validation_clean(&messages);
    // Exactly the two lights that matter remain.
    assert_eq!(block.flags[3], 2);
    assert_eq!(block.light_list[0][..2], [0, 1]);
    let worst = culled
        .iter()
        .zip(&kept)
        .map(|(a, b)| a.abs_diff(*b))
        .max()
        .unwrap_or(0);
    let moved = culled
        .chunks_exact(4)
        .zip(kept.chunks_exact(4))
        .filter(|(a, b)| a != b)
        .count();
    println!(
        "dropping 14 lights moved {moved} of {} pixels, by at most {worst} code",
        culled.len() / 4
    );
    assert!(worst <= 1, "a dropped light moved a code by {worst}");
    // Brought 100 times closer (40/d² = 4·10⁻⁵ each, which can move a code
    // through gamma 2.2), none of the fourteen may be dropped.
    let mut near = scene.clone();
    for light in &mut near.lights[2..] {
        light.position = (light.position.truncate() / 100.0).extend(1.0);
    }
    let prepared = near.prepare().expect("prepare");
    assert_eq!(prepared.draws[0].block.flags[3], -1);
}

#[test]
fn an_object_outside_the_frustum_is_skipped_and_changes_no_bit() {
    use glam::DVec3;
    let (device, messages) = common::validated_device();
    let scene = phongvk::model_scene::lecture_sphere(64, 64, phongvk::model::Shading::Phong)
        .expect("scene");
    let mut with_hidden = scene.clone();
    let mut behind = with_hidden.objects[0].clone();
    behind.transform.translate = DVec3::new(0.0, 0.0, 10.0);
    with_hidden.objects.push(behind);
    let render = |s: &phongvk::model_scene::ModelScene| {
        let mut r = ModelRenderer::new(&device, s, Target::Codes).expect("renderer");
        let visible: Vec<bool> = r.prepared().draws.iter().map(|d| d.visible).collect();
        (r.render().expect("render").attachments, visible)
    };
    let (alone, _) = render(&scene);
    let (hidden, visible) = render(&with_hidden);
    drop(device);
    common::assert_validation_clean(&messages);
    assert_eq!(visible, [true, false]);
    assert!(alone == hidden);
}
