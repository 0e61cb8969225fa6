//! The raster verdict ([`phongvk::suite::raster_verdict`]): the reference rasterizer
//! agrees with lavapipe's own coverage, and the verdict fails the images a
//! wrong rasterizer or a wrong shader would make.

mod common;

use std::path::Path;

use phongvk::model::render::{ModelRenderer, Target};
use phongvk::model::scene_file::load_case;
use phongvk::pixels::codes::rgba;
use phongvk::suite::raster_verdict::{check_raster, RasterReport};
use phongvk::vulkan::offscreen::{Frame, Pixels};

fn case(name: &str) -> phongvk::model::scene::ModelScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/conformance")
        .join(format!("{name}.toml"));
    load_case(&path).unwrap_or_else(|e| panic!("{e}")).1
}

fn codes(frame: &Frame) -> Vec<u8> {
    match &frame.attachments[0] {
        Pixels::Unorm8(c) => c.clone(),
        Pixels::Float(_) => panic!("not an 8-bit frame"),
    }
}

/// The raster verdict of `image` rendered by `renderer`, judged with `samples`.
fn verdict(
    scene: &phongvk::model::scene::ModelScene,
    renderer: &ModelRenderer,
    image: &[u8],
    samples: u32,
) -> RasterReport {
    check_raster(
        scene,
        renderer.prepared(),
        &renderer
            .draw_textures()
            .expect("read back the texture levels"),
        renderer.raster_setup(samples),
        image,
        phongvk::suite::relaxed_precision::Stages::default(),
        renderer.precision(),
        phongvk::suite::raster_verdict::Widths::Explained,
    )
}

/// Renders `name` with the taps, returns the raster verdict of its colour,
/// the colour, and the frame.
fn judged(name: &str, edit: impl Fn(&mut Vec<u8>, u32)) -> (RasterReport, Vec<u8>, Frame) {
    let (device, messages) = common::validated_device();
    let mut scene = case(name);
    scene.msaa = 1;
    let (report, image, frame) = {
        let mut renderer = ModelRenderer::new(&device, &scene, Target::Taps).expect("renderer");
        let frame = renderer.render().expect("render");
        let mut image = codes(&frame);
        edit(&mut image, frame.width);
        let report = verdict(&scene, &renderer, &image, 1);
        (report, image, frame)
    };
    drop(device);
    common::assert_validation_clean(&messages);
    (report, image, frame)
}

#[test]
fn the_reference_rasterizer_agrees_with_the_gpus_coverage() {
    for name in [
        "terms-summed-blinn-phong",
        "normals-mirror-culled",
        "backfaces-two-sided",
    ] {
        let (report, _, frame) = judged(name, |_, _| {});
        assert!(report.passed(), "{name}: {report}");
        assert!(
            report.full > 1000 && report.empty > 1000 && report.partial > 0,
            "{name}: {report}"
        );
        let (Pixels::Float(color), Pixels::Float(pos)) =
            (&frame.attachments[1], &frame.attachments[2])
        else {
            panic!("taps");
        };
        let mut compared = 0;
        for i in 0..(frame.width * frame.height) as usize {
            let (tap_color, tap_pos) = (rgba(color, i), rgba(pos, i));
            let covered = tap_pos.w != 0.0;
            if report.empty_pixels[i] {
                assert!(
                    !covered,
                    "{name}: pixel {i} is covered, the reference says no triangle can touch it"
                );
            }
            if let Some((draw, primitive)) = report.owners[i] {
                assert!(
                    covered,
                    "{name}: pixel {i} is empty, the reference says it is surely covered"
                );
                assert_eq!(
                    (tap_color.w as usize, tap_pos.w as usize - 1),
                    (draw, primitive),
                    "{name}: pixel {i} is owned by another triangle than the reference's"
                );
                compared += 1;
            }
        }
        assert_eq!(compared, report.full);
    }
}

#[test]
fn an_image_shifted_by_one_pixel_fails() {
    let (report, _, _) = judged("terms-summed-blinn-phong", |image, width| {
        for row in image.chunks_exact_mut(4 * width as usize) {
            row.rotate_right(4);
        }
    });
    assert!(
        report.failures.len() > 50,
        "a one-pixel shift must fail along every silhouette: {report}"
    );
}

#[test]
fn a_dropped_pixel_and_a_stray_pixel_fail_where_they_are() {
    let (clean, image, frame) = judged("terms-summed-blinn-phong", |_, _| {});
    let w = frame.width as usize;
    // A surely-covered pixel painted with the background, and an empty one
    // painted white.
    let full = clean
        .owners
        .iter()
        .position(Option::is_some)
        .expect("a full pixel");
    let empty = clean
        .empty_pixels
        .iter()
        .position(|e| *e)
        .expect("an empty pixel");
    let background = image[4 * empty..4 * empty + 4].to_vec();
    let (report, _, _) = judged("terms-summed-blinn-phong", |image, _| {
        image[4 * full..4 * full + 4].copy_from_slice(&background);
        image[4 * empty..4 * empty + 4].copy_from_slice(&[255, 255, 255, 255]);
    });
    let at: Vec<(u32, u32)> = report.failures.iter().map(|f| (f.x, f.y)).collect();
    let xy = |i: usize| ((i % w) as u32, (i / w) as u32);
    assert_eq!(at.len(), 2, "{report}");
    assert!(
        at.contains(&xy(full)) && at.contains(&xy(empty)),
        "{report}"
    );
}

#[test]
fn the_4x_resolve_passes_with_the_standard_sample_positions() {
    let (device, messages) = common::validated_device();
    let scene = case("msaa-4-sphere");
    assert_eq!(scene.msaa, 4);
    {
        let mut renderer = ModelRenderer::new(&device, &scene, Target::Codes).expect("renderer");
        let frame = renderer.render().expect("render");
        let image = codes(&frame);
        let report = verdict(&scene, &renderer, &image, 4);
        assert!(report.passed() && report.partial > 0, "{report}");
        // Judged as if it had one sample at the centre, the resolve's edge
        // pixels (blends of the sphere and the background) must fail.
        let single = verdict(&scene, &renderer, &image, 1);
        assert!(!single.passed(), "{single}");
    }
    drop(device);
    common::assert_validation_clean(&messages);
}
