//! The scene analysis' specialized pipelines (light count, kinds, transfer,
//! mode, specular and texture fixed as constants) against the generic ones,
//! which read all of it from the uniform blocks: every attachment of the
//! taps (8-bit codes, the linear colour in f32, the fragment inputs) bit for
//! bit on every case of the conformance catalog, both drawing the scene as
//! written. Then the skips `render` adds on top (lights that cannot move a
//! code left out; back faces of closed meshes seen from outside culled)
//! change only what they may: a pixel where the generic render shows a back
//! face of a closed mesh (a silhouette pixel whose back-facing triangle won
//! the depth test by interpolation rounding, which culling hands to the
//! front face), and, for an object lit by fewer lights, its linear colour,
//! with its code moved by at most 1.

mod common;

use std::path::Path;

use phongvk::model::render::{ModelRenderer, Target};
use phongvk::model::scene_file::load_case;
use phongvk::pixels::codes::rgba;
use phongvk::vulkan::offscreen::{Frame, Pixels};

/// Whether pixel `i` of every attachment of `a` and `b` has the same bits.
fn same_bits(a: &Frame, b: &Frame, i: usize) -> bool {
    a.attachments
        .iter()
        .zip(&b.attachments)
        .all(|(a, b)| match (a, b) {
            (Pixels::Unorm8(a), Pixels::Unorm8(b)) => a[4 * i..4 * i + 4] == b[4 * i..4 * i + 4],
            (Pixels::Float(a), Pixels::Float(b)) => a[4 * i..4 * i + 4]
                .iter()
                .zip(&b[4 * i..4 * i + 4])
                .all(|(x, y)| x.to_bits() == y.to_bits()),
            _ => false,
        })
}

#[test]
fn specialized_pipelines_render_the_generic_bits_and_the_skips_only_what_they_may() {
    let (device, messages) = common::validated_device();
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    let mut cases: Vec<_> = std::fs::read_dir(&catalog)
        .expect("catalog")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 60);
    let (mut wrong, mut back_faces, mut fewer_lights, mut pixels) =
        (Vec::new(), 0usize, 0usize, 0usize);
    for path in &cases {
        let name = path
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let (_, mut scene) = load_case(path).unwrap_or_else(|e| panic!("{e}"));
        scene.msaa = 1;
        let render = |r: phongvk::error::Result<ModelRenderer>| {
            r.and_then(|mut r| r.render()).expect("render")
        };
        let optimized = render(ModelRenderer::new(&device, &scene, Target::Taps));
        let specialized = render(ModelRenderer::as_written(&device, &scene, Target::Taps));
        let generic = render(ModelRenderer::unspecialized(&device, &scene, Target::Taps));
        // Whether `render` lights some object by fewer lights than the scene has.
        let culls_lights = scene
            .prepare_with(true, true)
            .expect("prepare")
            .draws
            .iter()
            .any(|d| d.block.flags[3] >= 0);
        let (
            Some(Pixels::Float(normal)),
            Some(Pixels::Unorm8(codes)),
            Some(Pixels::Unorm8(theirs)),
        ) = (
            generic.attachments.get(3),
            generic.attachments.first(),
            optimized.attachments.first(),
        )
        else {
            panic!("taps");
        };
        let n = (generic.width * generic.height) as usize;
        pixels += n;
        for i in 0..n {
            if !same_bits(&specialized, &generic, i) {
                wrong.push(format!("{name} pixel {i}: specialized"));
            }
            if same_bits(&optimized, &generic, i) {
                continue;
            }
            let near = (0..3).all(|k| codes[4 * i + k].abs_diff(theirs[4 * i + k]) <= 1);
            // tapNormalInterp.w = gl_FrontFacing.
            if rgba(normal, i).w == 0.0 {
                back_faces += 1;
            } else if culls_lights && near {
                fewer_lights += 1;
            } else {
                wrong.push(format!("{name} pixel {i}: optimized"));
            }
        }
    }
    drop(device);
    common::assert_validation_clean(&messages);
    println!(
        "{back_faces} of {pixels} pixels changed by culled back faces, {fewer_lights} by dropped lights (each code within 1)"
    );
    assert!(
        wrong.is_empty(),
        "differs from generic at {:?}",
        &wrong[..wrong.len().min(20)]
    );
    // The catalog has a case whose light lists drop a light.
    assert!(fewer_lights > 0, "no case dropped a light");
}

#[test]
fn lights_that_cannot_move_a_code_are_dropped_and_move_none_by_more_than_one() {
    use phongvk::bench::config::{lights, scene, Config};
    let (device, messages) = common::validated_device();
    let config = Config {
        tessellation: (32, 64),
        size: 128,
        lights: 16,
        ..Config::BASE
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
    let scene =
        phongvk::model::scene::lecture_sphere(64, 64, phongvk::model::params::Shading::Phong)
            .expect("scene");
    let mut with_hidden = scene.clone();
    let mut behind = with_hidden.objects[0].clone();
    behind.transform.translate = DVec3::new(0.0, 0.0, 10.0);
    with_hidden.objects.push(behind);
    let render = |s: &phongvk::model::scene::ModelScene| {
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
