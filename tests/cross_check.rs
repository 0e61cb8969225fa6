//! The GPU against the Rust reference, pixel by pixel, under validation.
//!
//! Every test renders with the TAPS pipeline, so the reference runs on the
//! GPU's own fragment inputs (see `phongvk::lecture::cross_check` for the tolerance and
//! its derivation), and ends by asserting the validation layer stayed silent.

mod common;

use glam::DVec3;

use phongvk::lecture::cross_check;
use phongvk::lecture::lighting::{Lighting, Mode};
use phongvk::lecture::render::Renderer;
use phongvk::lecture::scene::Scene;
use phongvk::mesh::Mesh;
use phongvk::transform::{Camera, ModelTransform};
use phongvk::vulkan::offscreen::{Frame, Pixels};
use phongvk::vulkan::pipeline::{Outputs, COLOR_FORMAT, LECTURE_TAPS};

const SIZE: u32 = 256;

fn render_taps(scene: &Scene) -> (Frame, std::sync::Arc<phongvk::vulkan::validation::Messages>) {
    let (device, messages) = common::validated_device();
    let mut renderer = Renderer::new(&device, scene, Outputs::Taps(COLOR_FORMAT, LECTURE_TAPS))
        .expect("create the renderer");
    let frame = renderer.render(scene).expect("render");
    drop(renderer);
    drop(device);
    (frame, messages)
}

/// Renders, cross-checks, writes the images, and asserts a clean pass.
fn assert_matches_reference(name: &str, scene: &Scene) -> cross_check::Report {
    let (frame, messages) = render_taps(scene);
    let report = cross_check::check(scene, &frame);
    let images = common::write_images(
        name,
        (frame.width, frame.height),
        [&report.actual, &report.expected, &report.difference],
    );
    println!("{name}: {report}images: {}", images.display());
    assert!(
        report.passed(),
        "{name}: the GPU and the reference disagree\n{report}images: {}",
        images.display()
    );
    common::assert_validation_clean(&messages);
    report
}

fn sphere_scene(camera: Camera, mode: Mode, shininess: f64) -> Scene {
    Scene::single(
        SIZE,
        SIZE,
        Mesh::uv_sphere(48, 96).expect("sphere"),
        ModelTransform::default(),
        camera,
        Lighting {
            mode,
            shininess,
            ..Lighting::default()
        },
        DVec3::ZERO,
    )
}

fn views() -> [(&'static str, Camera); 3] {
    [
        ("front", Camera::default()),
        (
            "above-right",
            Camera {
                eye: DVec3::new(2.0, 1.5, 2.0),
                ..Camera::default()
            },
        ),
        (
            "below-left-close",
            Camera {
                eye: DVec3::new(-1.2, -1.6, 1.4),
                fov_y_degrees: 60.0,
                ..Camera::default()
            },
        ),
    ]
}

#[test]
fn blinn_phong_matches_reference_from_three_views() {
    for (view, camera) in views() {
        let report = assert_matches_reference(
            &format!("blinn-phong-{view}"),
            &sphere_scene(camera, Mode::BlinnPhong, 16.0),
        );
        assert!(
            report.covered > 10_000,
            "{view}: the sphere should cover much of the image"
        );
        assert!(
            report.background > 1_000,
            "{view}: the background should show"
        );
    }
}

#[test]
fn phong_matches_reference_from_three_views() {
    for (view, camera) in views() {
        assert_matches_reference(
            &format!("phong-{view}"),
            &sphere_scene(camera, Mode::Phong, 16.0),
        );
    }
}

#[test]
fn high_exponents_match_reference() {
    for (mode, shininess) in [
        (Mode::BlinnPhong, 128.0),
        (Mode::BlinnPhong, 512.0),
        (Mode::Phong, 256.0),
    ] {
        assert_matches_reference(
            &format!("{mode:?}-{shininess}").to_lowercase(),
            &sphere_scene(Camera::default(), mode, shininess),
        );
    }
}

#[test]
fn non_uniformly_scaled_sphere_matches_reference() {
    let scene = Scene::single(
        SIZE,
        SIZE,
        Mesh::uv_sphere(48, 96).expect("sphere"),
        ModelTransform {
            scale: DVec3::new(1.0, 3.0, 0.5),
            rotate_degrees: DVec3::new(0.0, 30.0, 0.0),
            ..Default::default()
        },
        Camera {
            eye: DVec3::new(2.0, 1.0, 6.0),
            ..Camera::default()
        },
        Lighting::default(),
        DVec3::ZERO,
    );
    assert_matches_reference("scaled-1-3-0.5", &scene);
}

#[test]
fn lecture_scene_matches_reference_with_a_non_black_background() {
    let mut scene = Scene::lecture(384, 384).expect("lecture scene");
    // k/255 values, so the clear colour's code is not a rounding tie.
    scene.background = DVec3::new(51.0, 102.0, 153.0) / 255.0;
    let report = assert_matches_reference("lecture-panels", &scene);
    assert!(report.background > 10_000);
}

#[test]
fn the_check_fails_on_a_wrong_shader_parameter_and_a_wrong_pixel() {
    // A check that cannot fail proves nothing: render with shininess 16,
    // check against 17, and against a frame with one pixel nudged.
    let scene = sphere_scene(Camera::default(), Mode::BlinnPhong, 16.0);
    let (frame, messages) = render_taps(&scene);
    let honest = cross_check::check(&scene, &frame);
    assert!(honest.passed(), "{honest}");

    let mut wrong = scene.clone();
    wrong.panels[0].lighting.shininess = 17.0;
    let report = cross_check::check(&wrong, &frame);
    assert!(
        !report.passed() && report.failures.len() > 100,
        "shininess 17 vs 16 must fail widely: {report}"
    );

    let worst = honest.worst.clone().expect("a covered pixel");
    let mut nudged = frame.clone();
    let Some(Pixels::Float(color)) = nudged.attachments.get_mut(1) else {
        panic!("float colour attachment")
    };
    let i = 4 * (worst.y * frame.width + worst.x) as usize;
    color[i] *= 1.0 + 2e-3;
    let report = cross_check::check(&scene, &nudged);
    // Both verdicts (the relative bound and the interval) name it, and no other pixel.
    let pixels: std::collections::BTreeSet<(u32, u32)> =
        report.failures.iter().map(|f| (f.x, f.y)).collect();
    assert_eq!(
        pixels.len(),
        1,
        "exactly the nudged pixel must fail: {report}"
    );
    assert!(
        report
            .failures
            .iter()
            .any(|f| f.reason.contains("interval verdict")),
        "{report}"
    );
    assert_eq!(
        (report.failures[0].x, report.failures[0].y),
        (worst.x, worst.y)
    );
    common::assert_validation_clean(&messages);
}

/// A regular tetrahedron written as an OBJ without normals.
fn tetrahedron() -> Mesh {
    let path = common::output_dir().join(format!("tetrahedron-{}.obj", std::process::id()));
    std::fs::write(
        &path,
        "v 1 1 1\nv -1 -1 1\nv -1 1 -1\nv 1 -1 -1\nf 1 2 4\nf 1 4 3\nf 1 3 2\nf 2 3 4\n",
    )
    .expect("write the OBJ");
    Mesh::load_obj(&path).expect("load the OBJ")
}

#[test]
fn normal_matrix_keeps_normals_perpendicular_under_non_uniform_scale() {
    // A flat-shaded tetrahedron: every pixel of a face interpolates three
    // equal normals, so its normalInterp must be the face's true view-space
    // normal (the cross product of two transformed edges). Its face normals
    // lie off the scale axes, so the plain modelview tilts them (a cube's
    // axis-aligned normals would survive a diagonal scale by luck).
    let transform = ModelTransform {
        scale: DVec3::new(1.0, 3.0, 0.5),
        rotate_degrees: DVec3::new(0.0, 35.0, 0.0),
        ..Default::default()
    };
    let camera = Camera {
        eye: DVec3::new(2.0, 3.0, 7.0),
        ..Camera::default()
    };
    let mesh = tetrahedron().with_flat_normals();
    let scene = Scene::single(
        SIZE,
        SIZE,
        mesh.clone(),
        transform,
        camera,
        Lighting::default(),
        DVec3::ZERO,
    );
    assert_matches_reference("tetrahedron-flat-scaled-1-3-0.5", &scene);
    let (frame, messages) = render_taps(&scene);

    let u = scene.uniforms(&scene.panels[0], &scene.panels[0].objects[0]);
    // Per face (3 unshared vertices each): the true normal from transformed
    // edges, and what the plain modelview would make of the face normal.
    let faces: Vec<(DVec3, DVec3)> = mesh
        .vertices
        .chunks(3)
        .map(|f| {
            let p = |i: usize| {
                u.modelview
                    .transform_point3(DVec3::from(f[i].position.map(f64::from)))
            };
            let truth = (p(1) - p(0)).cross(p(2) - p(0)).normalize();
            let naive = u
                .modelview
                .transform_vector3(DVec3::from(f[0].normal.map(f64::from)))
                .normalize();
            (truth, naive)
        })
        .collect();

    let (Some(Pixels::Float(pos)), Some(Pixels::Float(normal))) =
        (frame.attachments.get(2), frame.attachments.get(3))
    else {
        panic!("taps attachments")
    };
    let (mut covered, mut worst_right, mut modelview_wrong) = (0usize, 0.0f64, 0usize);
    for i in 0..(frame.width * frame.height) as usize {
        if pos[4 * i + 3] == 0.0 {
            continue;
        }
        covered += 1;
        let n = DVec3::new(
            normal[4 * i].into(),
            normal[4 * i + 1].into(),
            normal[4 * i + 2].into(),
        )
        .normalize();
        let (truth, naive) = faces
            .iter()
            .max_by(|a, b| a.0.dot(n).total_cmp(&b.0.dot(n)))
            .expect("four faces");
        // The f32 normal matrix and the interpolation of three equal values
        // leave the direction a few ULP off: far below 1e-5 rad.
        let angle = truth.dot(n).clamp(-1.0, 1.0).acos();
        worst_right = worst_right.max(angle);
        if truth.dot(*naive).clamp(-1.0, 1.0).acos() > 5f64.to_radians() {
            modelview_wrong += 1;
        }
    }
    println!(
        "tetrahedron: {covered} pixels, worst normal-matrix angle {worst_right:.2e} rad, \
         {modelview_wrong} pixels where the modelview normal is > 5 degrees off"
    );
    assert!(covered > 5_000);
    assert!(
        worst_right < 1e-5,
        "normal matrix: a pixel's normal is {worst_right} rad off its face's true normal"
    );
    assert!(
        modelview_wrong == covered,
        "the plain modelview should tilt every face by more than 5 degrees"
    );
    common::assert_validation_clean(&messages);
}

#[test]
fn obj_without_normals_matches_reference() {
    // No normals in the file: the loader computes area-weighted ones.
    let mesh = tetrahedron();
    let scene = Scene::single(
        SIZE,
        SIZE,
        mesh,
        ModelTransform {
            rotate_degrees: DVec3::new(0.0, 20.0, 0.0),
            ..Default::default()
        },
        Camera {
            eye: DVec3::new(0.5, 0.8, 3.5),
            ..Camera::default()
        },
        Lighting::default(),
        DVec3::ZERO,
    );
    assert_matches_reference("tetrahedron-obj", &scene);
}
