//! The default job's captions cover no sphere: every pixel a caption changes
//! is one the cross-check found uncovered (background), so the captions hide
//! nothing the cross-check proves.
//!
//! The lecture scene is rendered once, at the default job's size, with the
//! taps the cross-check uses (as in `tests/cross_check.rs`) and checked as it
//! left the GPU; the captions are then drawn into a copy of its codes, as the
//! default job draws them before writing `lecture.png`.

mod common;

use std::sync::OnceLock;

use embedded_graphics::prelude::Point;

use phongvk::lecture::caption;
use phongvk::lecture::cross_check;
use phongvk::lecture::render::Renderer;
use phongvk::lecture::scene::Scene;
use phongvk::vulkan::offscreen::{Frame, Pixels, Rect};
use phongvk::vulkan::pipeline::{Outputs, COLOR_FORMAT, LECTURE_TAPS};

/// The default job's image size (`lecture.png`).
const SIZE: u32 = 1024;

/// The lecture scene, its frame with the taps, and the cross-check's
/// coverage of that frame.
struct Lecture {
    scene: Scene,
    frame: Frame,
    /// Per pixel: whether no triangle covered it, so that the cross-check
    /// checked it to be the background.
    uncovered: Vec<bool>,
}

/// Renders and cross-checks the lecture scene, once for all the tests here.
fn lecture() -> &'static Lecture {
    static LECTURE: OnceLock<Lecture> = OnceLock::new();
    LECTURE.get_or_init(|| {
        let scene = Scene::lecture(SIZE, SIZE).expect("lecture scene");
        let (device, messages) = common::validated_device();
        let mut renderer =
            Renderer::new(&device, &scene, Outputs::Taps(COLOR_FORMAT, LECTURE_TAPS))
                .expect("create the renderer");
        let frame = renderer.render(&scene).expect("render");
        drop(renderer);
        drop(device);
        common::assert_validation_clean(&messages);

        // (a) The frame without captions passes the cross-check as before.
        let report = cross_check::check(&scene, &frame);
        assert!(
            report.passed(),
            "the uncaptioned lecture frame fails the cross-check\n{report}"
        );
        let uncovered = uncovered(&frame);
        assert_eq!(
            uncovered.iter().filter(|&&u| u).count(),
            report.background,
            "the coverage read here is not the one the cross-check used"
        );
        Lecture {
            scene,
            frame,
            uncovered,
        }
    })
}

/// The cross-check's coverage: a pixel is uncovered where the `vertPos` tap
/// kept its clear value, w = 0 ([`cross_check::check`]).
fn uncovered(frame: &Frame) -> Vec<bool> {
    let Some(Pixels::Float(pos)) = frame.attachments.get(2) else {
        panic!("the frame has no vertPos tap")
    };
    pos.chunks_exact(4).map(|p| p[3] == 0.0).collect()
}

/// The 8-bit codes of a frame.
fn codes(frame: &Frame) -> &[u8] {
    let Some(Pixels::Unorm8(codes)) = frame.attachments.first() else {
        panic!("the frame has no 8-bit colour")
    };
    codes
}

/// The pixels (x, y) whose codes differ between two frames of the same size.
fn changed(before: &Frame, after: &Frame) -> Vec<(u32, u32)> {
    let (a, b) = (codes(before), codes(after));
    (0..before.width * before.height)
        .filter(|&i| {
            let i = 4 * i as usize;
            a[i..i + 4] != b[i..i + 4]
        })
        .map(|i| (i % before.width, i / before.width))
        .collect()
}

/// Of `pixels`, the ones a triangle covered: sphere pixels.
fn covered<'a>(lecture: &Lecture, pixels: &'a [(u32, u32)]) -> Vec<&'a (u32, u32)> {
    pixels
        .iter()
        .filter(|&&(x, y)| !lecture.uncovered[(y * lecture.frame.width + x) as usize])
        .collect()
}

fn inside(rect: Rect, (x, y): (u32, u32)) -> bool {
    x >= rect.x && x < rect.x + rect.width && y >= rect.y && y < rect.y + rect.height
}

#[test]
fn the_panels_are_labelled_as_the_lecture_names_them() {
    let scene = Scene::lecture(SIZE, SIZE).expect("lecture scene");
    let labels: Vec<&str> = scene.panels.iter().map(|p| p.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "Blinn-Phong, s = 16",
            "Phong, s/4",
            "Blinn-Phong, s = 64",
            "flat | smooth normals"
        ]
    );
}

#[test]
fn captions_change_only_background_pixels() {
    let lecture = lecture();
    let mut captioned = lecture.frame.clone();
    caption::draw_labels(&lecture.scene, &mut captioned).expect("draw the captions");
    let changed = changed(&lecture.frame, &captioned);
    // (b) Not one sphere pixel is touched.
    let on_spheres = covered(lecture, &changed);
    assert!(
        on_spheres.is_empty(),
        "{} caption pixel(s) on a sphere, the first {:?}",
        on_spheres.len(),
        &on_spheres[..on_spheres.len().min(10)]
    );
    println!("the captions change {} background pixels", changed.len());
}

#[test]
fn each_caption_draws_in_its_own_panel() {
    let lecture = lecture();
    for (k, panel) in lecture.scene.panels.iter().enumerate() {
        // The scene with only panel k's label: what that caption draws alone.
        let mut alone = lecture.scene.clone();
        for (j, other) in alone.panels.iter_mut().enumerate() {
            if j != k {
                other.label.clear();
            }
        }
        let mut captioned = lecture.frame.clone();
        caption::draw_labels(&alone, &mut captioned).expect("draw the caption");
        let changed = changed(&lecture.frame, &captioned);
        // (c) Something is drawn, and all of it inside the caption's panel.
        assert!(!changed.is_empty(), "{:?} drew nothing", panel.label);
        let outside: Vec<_> = changed
            .iter()
            .filter(|&&p| !inside(panel.viewport, p))
            .collect();
        assert!(
            outside.is_empty(),
            "{:?} drew {} pixel(s) outside its panel {:?}, the first {:?}",
            panel.label,
            outside.len(),
            panel.viewport,
            outside.first()
        );
    }
}

#[test]
fn a_caption_moved_onto_a_sphere_is_caught() {
    // A check that cannot fail proves nothing: the first caption drawn at
    // its panel's centre, on the sphere, must touch covered pixels.
    let lecture = lecture();
    let panel = &lecture.scene.panels[0];
    let mut captioned = lecture.frame.clone();
    let Some(Pixels::Unorm8(codes)) = captioned.attachments.first_mut() else {
        panic!("the frame has no 8-bit colour")
    };
    let Rect {
        x,
        y,
        width,
        height,
    } = panel.viewport;
    let centre = Point::new((x + width / 2) as i32, (y + height / 2) as i32);
    caption::draw(codes, SIZE, panel.viewport, &panel.label, centre);
    let changed = changed(&lecture.frame, &captioned);
    assert!(!changed.is_empty());
    assert_eq!(
        covered(lecture, &changed).len(),
        changed.len(),
        "a caption at the panel's centre lies wholly on the sphere"
    );
}
