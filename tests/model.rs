//! The full model against its Rust twin, pixel by pixel, under validation:
//! each shading, many lights, every light kind, materials, two-sided
//! lighting, culling, mirroring, and every output transfer.

mod common;

use glam::{DVec3, DVec4};

use phongvk::lecture::lighting::Mode;
use phongvk::mesh::Mesh;
use phongvk::model::params::{Light, LightSpace, Material, Shading, Transfer};
use phongvk::model::render::{ModelRenderer, Target};
use phongvk::model::scene::{lecture_sphere, ModelObject, ModelScene};
use phongvk::suite::tap_verdict::{check_model, ModelReport};
use phongvk::transform::{Camera, ModelTransform};
use phongvk::vulkan::offscreen::Frame;

/// A frame rendered with the taps, and everything its check needs.
struct Rendered {
    frame: Frame,
    prepared: phongvk::model::scene::Prepared,
    textures: Vec<phongvk::reference::texture::SampledTexture>,
    precision: phongvk::reference::texture::Precision,
    messages: std::sync::Arc<phongvk::vulkan::validation::Messages>,
}

impl Rendered {
    fn check(&self, scene: &ModelScene) -> ModelReport {
        check_model(
            scene,
            &self.prepared,
            &self.textures,
            self.precision,
            &self.frame,
        )
    }
}

fn render(scene: &ModelScene) -> Rendered {
    let (device, messages) = common::validated_device();
    let mut renderer =
        ModelRenderer::new(&device, scene, Target::Taps).expect("create the renderer");
    let frame = renderer.render().expect("render");
    let rendered = Rendered {
        frame,
        prepared: renderer.prepared().clone(),
        textures: renderer
            .draw_textures()
            .expect("read back the texture levels"),
        precision: renderer.precision(),
        messages,
    };
    drop(renderer);
    drop(device);
    rendered
}

fn assert_model_matches(name: &str, scene: &ModelScene) -> ModelReport {
    let rendered = render(scene);
    let (frame, messages) = (&rendered.frame, &rendered.messages);
    let report = rendered.check(scene);
    let images = common::write_images(
        name,
        (frame.width, frame.height),
        [&report.actual, &report.expected, &report.difference],
    );
    println!("{name}: {report}");
    assert!(
        report.passed(),
        "{name}: the GPU and the reference disagree\n{report}images: {}",
        images.display()
    );
    common::assert_validation_clean(messages);
    report
}

#[test]
fn each_shading_matches_its_reference() {
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let mut scene = lecture_sphere(256, 256, shading).expect("scene");
        scene.meshes = vec![Mesh::uv_sphere(12, 24).expect("sphere")];
        let report = assert_model_matches(&format!("model-{shading:?}").to_lowercase(), &scene);
        assert!(report.covered[shading.constant() as usize] > 10_000);
    }
}

fn object(name: &str, mesh: usize, transform: ModelTransform, shading: Shading) -> ModelObject {
    ModelObject {
        name: name.into(),
        mesh,
        transform,
        material: Material::lecture(),
        shading,
        mode: Mode::BlinnPhong,
        two_sided: false,
        cull_back_faces: false,
    }
}

fn at(x: f64, y: f64, z: f64) -> ModelTransform {
    ModelTransform {
        translate: DVec3::new(x, y, z),
        ..Default::default()
    }
}

/// Sixteen lights of every kind on three objects, one per shading.
fn many_lights_scene() -> ModelScene {
    let mut lights = Vec::new();
    for i in 0..16 {
        let t = f64::from(i) / 16.0 * std::f64::consts::TAU;
        let color = DVec3::new(
            0.5 + 0.5 * t.cos(),
            0.5 + 0.5 * (t + 2.0).cos(),
            0.5 + 0.5 * (t + 4.0).cos(),
        );
        let base = Light {
            ambient: color * 0.02,
            diffuse: color * 0.6,
            specular: color * 0.4,
            power: 1.0,
            attenuation: DVec3::new(1.0, 0.1, 0.02),
            ..Light::lecture()
        };
        lights.push(match i % 4 {
            // A point light fixed in the world.
            0 => Light {
                position: DVec4::new(3.0 * t.cos(), 2.0, 3.0 * t.sin(), 1.0),
                space: LightSpace::World,
                ..base
            },
            // A directional light (w = 0): no attenuation but `power`.
            1 => Light {
                position: DVec4::new(t.cos(), 1.0, t.sin(), 0.0),
                power: 0.5,
                ..base
            },
            // A spot light in world space, aimed at the origin.
            2 => {
                let p = DVec3::new(2.5 * t.cos(), 3.0, 2.5 * t.sin());
                Light {
                    position: p.extend(1.0),
                    space: LightSpace::World,
                    spot_direction: -p,
                    spot_cutoff_degrees: 25.0,
                    spot_exponent: 8.0,
                    ..base
                }
            }
            // A view-space point light with the lecture's fall-off.
            _ => Light {
                position: DVec4::new(t.cos(), t.sin(), 1.0, 1.0),
                power: 2.0,
                attenuation: DVec3::new(0.0, 0.0, 1.0),
                ..base
            },
        });
    }
    let mut scene = ModelScene {
        width: 320,
        height: 240,
        background: DVec3::new(0.2, 0.2, 0.2),
        camera: Camera {
            eye: DVec3::new(0.0, 2.0, 6.0),
            ..Camera::default()
        },
        lights,
        meshes: vec![Mesh::uv_sphere(24, 48).expect("sphere"), Mesh::cube()],
        objects: vec![
            object("phong sphere", 0, at(-2.2, 0.0, 0.0), Shading::Phong),
            object(
                "gouraud cube",
                1,
                ModelTransform {
                    rotate_degrees: DVec3::new(20.0, 30.0, 0.0),
                    ..Default::default()
                },
                Shading::Gouraud,
            ),
            object("flat sphere", 0, at(2.2, 0.0, 0.0), Shading::Flat),
        ],
        transfer: Transfer::Gamma(2.2),
        textures: Vec::new(),
        msaa: 1,
        alpha: phongvk::model::alpha::Alpha::Opaque,
    };
    scene.objects[0].mode = Mode::Phong;
    scene.objects[1].material = Material {
        ambient: DVec3::new(0.2, 0.2, 0.8),
        diffuse: DVec3::new(0.3, 0.3, 0.9),
        specular: DVec3::splat(0.5),
        emission: DVec3::new(0.0, 0.02, 0.0),
        shininess: 32.0,
        texture: None,
    };
    scene
}

#[test]
fn sixteen_lights_of_every_kind_match_the_reference() {
    let report = assert_model_matches("model-16-lights", &many_lights_scene());
    assert!(
        report.covered.iter().all(|&n| n > 2_000),
        "every shading should cover pixels: {:?}",
        report.covered
    );
}

#[test]
fn every_output_transfer_matches_the_reference() {
    for (name, transfer) in [
        ("gamma-1.8", Transfer::Gamma(1.8)),
        ("srgb-curve", Transfer::Srgb),
        ("srgb-target", Transfer::SrgbTarget),
        ("linear", Transfer::Linear),
    ] {
        let mut scene = many_lights_scene();
        scene.transfer = transfer;
        assert_model_matches(&format!("model-transfer-{name}"), &scene);
    }
}

#[test]
fn orthographic_camera_matches_the_reference() {
    let mut scene = many_lights_scene();
    scene.camera.ortho_height = Some(4.0);
    assert_model_matches("model-orthographic", &scene);
}

#[test]
fn mirrored_and_scaled_models_match_and_the_modelview_would_not() {
    let mut scene = lecture_sphere(256, 256, Shading::Phong).expect("scene");
    scene.camera.eye = DVec3::new(1.0, 1.0, 7.0);
    scene.meshes.push(Mesh::cube());
    scene.objects = vec![
        object(
            "scaled sphere",
            0,
            ModelTransform {
                scale: DVec3::new(1.0, 3.0, 0.5),
                rotate_degrees: DVec3::new(0.0, 30.0, 20.0),
                translate: DVec3::new(-1.2, 0.0, 0.0),
            },
            Shading::Phong,
        ),
        object(
            "mirrored cube",
            1,
            ModelTransform {
                scale: DVec3::new(-0.8, 0.8, 0.8),
                rotate_degrees: DVec3::new(25.0, 40.0, 0.0),
                translate: DVec3::new(1.5, 0.0, 0.0),
            },
            Shading::Phong,
        ),
    ];
    // Culling tells the mirrored cube's winding right from wrong.
    scene.objects[1].cull_back_faces = true;
    assert_model_matches("model-mirrored-scaled", &scene);

    // The same frame, checked as if the shader had used the modelview for
    // normals: the reference then disagrees, and the report says how much.
    let mut rendered = render(&scene);
    for draw in &mut rendered.prepared.draws {
        draw.block.normal_mat = draw.block.modelview;
        draw.block.normal_mat[12..15].fill(0.0);
    }
    let wrong = rendered.check(&scene);
    println!("with the plain modelview for normals: {wrong}");
    assert!(
        wrong.failures.len() > 1_000,
        "the modelview should be wrong on many pixels: {wrong}"
    );
    common::assert_validation_clean(&rendered.messages);
}

#[test]
fn culling_keeps_exactly_the_front_faces_of_a_closed_mesh() {
    // With back faces culled every drawn pixel must be front-facing; a wrong
    // front-face convention would keep only the far side of each cube.
    for (name, scale) in [
        ("cube", DVec3::ONE),
        ("mirrored-cube", DVec3::new(1.0, -1.0, 1.0)),
    ] {
        let mut scene = lecture_sphere(128, 128, Shading::Phong).expect("scene");
        scene.meshes = vec![Mesh::cube()];
        scene.objects[0].transform = ModelTransform {
            scale,
            rotate_degrees: DVec3::new(30.0, 45.0, 0.0),
            ..Default::default()
        };
        scene.objects[0].cull_back_faces = true;
        scene.camera.eye = DVec3::new(0.0, 0.0, 5.0);
        let rendered = render(&scene);
        let (frame, messages) = (&rendered.frame, &rendered.messages);
        let report = rendered.check(&scene);
        assert!(report.passed(), "{name}: {report}");
        let phongvk::vulkan::offscreen::Pixels::Float(normals) = &frame.attachments[3] else {
            panic!("taps")
        };
        let phongvk::vulkan::offscreen::Pixels::Float(pos) = &frame.attachments[2] else {
            panic!("taps")
        };
        let covered = (0..normals.len() / 4)
            .filter(|&i| pos[4 * i + 3] != 0.0)
            .collect::<Vec<_>>();
        assert!(covered.len() > 3_000, "{name}: the cube should be drawn");
        assert!(
            covered.iter().all(|&i| normals[4 * i + 3] == 1.0),
            "{name}: a back face survived culling"
        );
        common::assert_validation_clean(messages);
    }
}

#[test]
fn two_sided_lighting_lights_the_back_of_an_open_surface() {
    // A quad facing away from the camera: one-sided it shows only ambient,
    // two-sided it is lit as if its normal faced the viewer.
    let quad_path = common::output_dir().join(format!("back-quad-{}.obj", std::process::id()));
    std::fs::write(
        &quad_path,
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 -1\nf 1//1 4//1 3//1 2//1\n",
    )
    .expect("write");
    let mut scene = lecture_sphere(128, 128, Shading::Phong).expect("scene");
    scene.meshes = vec![Mesh::load_obj(&quad_path).expect("quad")];
    let mut lit = Vec::new();
    for two_sided in [false, true] {
        scene.objects[0].two_sided = two_sided;
        let report = assert_model_matches(&format!("model-two-sided-{two_sided}"), &scene);
        let centre = 4 * (64 * 128 + 64);
        lit.push(report.actual[centre]);
    }
    assert!(
        lit[1] > lit[0] + 50,
        "two-sided lighting should light the back: one-sided {} vs two-sided {}",
        lit[0],
        lit[1]
    );
}

#[test]
fn the_model_check_fails_on_a_wrong_parameter() {
    let scene = many_lights_scene();
    let mut rendered = render(&scene);
    assert!(rendered.check(&scene).passed());
    rendered.prepared.frame.lights[5].diffuse[1] *= 1.01;
    let report = rendered.check(&scene);
    let messages = &rendered.messages;
    assert!(
        report.failures.len() > 100,
        "one light's green 1% off must fail: {report}"
    );
    common::assert_validation_clean(messages);
}

#[test]
fn msaa_4_changes_only_the_edges() {
    // Without sample shading the fragment shader runs once per pixel, so a
    // pixel whose 3×3 neighbourhood is one triangle in the 1× taps (its four
    // samples then lie inside that triangle: the triangle is convex) must come
    // out of the 4× resolve bit for bit as in the 1× image
    // (`phongvk::suite::conformance::msaa::interior`); anti-aliasing must change some
    // of the others.
    let mut scene = many_lights_scene();
    let taps = render(&scene);
    assert!(taps.check(&scene).passed());
    scene.msaa = 4;
    let (device, messages) = common::validated_device();
    let mut renderer = ModelRenderer::new(&device, &scene, Target::Codes).expect("4x renderer");
    let resolved = renderer.render().expect("render 4x");
    drop(renderer);
    drop(device);
    let (interior, mismatches) =
        phongvk::suite::conformance::msaa::interior(&taps.frame, &resolved);
    let phongvk::vulkan::offscreen::Pixels::Unorm8(one) = &taps.frame.attachments[0] else {
        panic!("codes")
    };
    let phongvk::vulkan::offscreen::Pixels::Unorm8(four) = &resolved.attachments[0] else {
        panic!("codes")
    };
    let changed = one
        .chunks_exact(4)
        .zip(four.chunks_exact(4))
        .filter(|(a, b)| a != b)
        .count();
    println!(
        "msaa 4x: {interior} interior pixels compared, {} differ; {changed} pixels changed in all",
        mismatches.len()
    );
    assert!(
        interior > 40_000,
        "most of the image is interior: {interior}"
    );
    assert!(
        mismatches.is_empty(),
        "interior pixels changed under MSAA: {:?}",
        &mismatches[..mismatches.len().min(10)]
    );
    assert!(changed > 0, "anti-aliasing should change the edges");
    common::assert_validation_clean(&messages);
}
