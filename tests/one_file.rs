//! The one-file renderer (`src/bin/lecture_in_one_file.rs`, every Vulkan
//! call in one file) against the main renderer: its PNG must hold, byte for
//! byte, the RGBA8 codes of the top-left panel of the lecture image, and it
//! must run validated with no message.
//!
//! At the default size the reference is the `phongvk` binary's default job
//! (`lecture.png`, 1024 × 1024), run as a user runs it. The default job has
//! no size flags, so at other sizes the reference is what the default job
//! calls: `lecture::render::Renderer` on `Scene::lecture(w, h)`, with the
//! captions drawn after read-back. 257 × 193 splits unevenly: panel 0 is
//! `w / 2` × `h / 2` = 128 × 96 of it, the other panels take the odd pixel.

mod common;

use std::path::Path;
use std::process::Output;

use image::RgbaImage;

use phongvk::lecture::caption;
use phongvk::lecture::render::Renderer;
use phongvk::lecture::scene::Scene;
use phongvk::vulkan::offscreen::Pixels;
use phongvk::vulkan::pipeline::{Outputs, COLOR_FORMAT};

/// The one-file renderer's source, and the most lines it may grow to: the
/// point of the file is that one can read it through.
const SOURCE: &str = include_str!("../src/bin/lecture_in_one_file.rs");
const LINE_BUDGET: usize = 900;

/// Runs `lecture_in_one_file` with `args` in `dir`, validated.
fn one_file(dir: &Path, args: &[&str]) -> Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_lecture_in_one_file"))
        .args(args)
        .current_dir(dir)
        .env("PHONGVK_VALIDATION", "1")
        .output()
        .expect("run lecture_in_one_file")
}

/// The one-file run succeeded, with no validation message, and wrote `png`.
fn one_file_image(dir: &Path, args: &[&str], png: &str) -> RgbaImage {
    let out = one_file(dir, args);
    let all = common::text(&out);
    assert!(
        out.status.success(),
        "lecture_in_one_file {args:?} failed (a validation message fails it):\n{all}"
    );
    assert!(!all.contains("[validation]"), "{all}");
    image::open(dir.join(png))
        .unwrap_or_else(|e| panic!("{png}: {e}"))
        .to_rgba8()
}

/// The top-left `width` × `height` codes of an RGBA8 image `full_width` wide.
fn top_left(codes: &[u8], full_width: u32, (width, height): (u32, u32)) -> Vec<u8> {
    let (row, full_row) = (width as usize * 4, full_width as usize * 4);
    (0..height as usize)
        .flat_map(|y| &codes[y * full_row..y * full_row + row])
        .copied()
        .collect()
}

/// Requires `actual` (the one-file PNG) to be `expected` byte for byte,
/// naming the first pixel that differs and how many do.
fn assert_identical(what: &str, actual: &RgbaImage, expected: &[u8]) {
    let (width, actual) = (actual.width(), actual.as_raw());
    assert_eq!(actual.len(), expected.len(), "{what}: sizes differ");
    let differing: Vec<usize> = (0..actual.len() / 4)
        .filter(|&p| actual[4 * p..4 * p + 4] != expected[4 * p..4 * p + 4])
        .collect();
    if let Some(&p) = differing.first() {
        let (x, y) = (p as u32 % width, p as u32 / width);
        panic!(
            "{what}: {} of {} pixels differ; the first at ({x}, {y}): one file {:?}, main {:?}",
            differing.len(),
            actual.len() / 4,
            &actual[4 * p..4 * p + 4],
            &expected[4 * p..4 * p + 4]
        );
    }
}

#[test]
fn the_default_panel_is_the_default_jobs_top_left_panel() {
    let dir = common::scratch("one-file-default");
    let out = common::phongvk(&dir, &[]);
    assert!(
        out.status.success(),
        "the default job: {}",
        common::text(&out)
    );
    let lecture = image::open(dir.join("lecture.png"))
        .expect("lecture.png")
        .to_rgba8();
    let panel = one_file_image(&dir, &[], "lecture-panel.png");
    let size = (lecture.width() / 2, lecture.height() / 2);
    assert_eq!(
        panel.dimensions(),
        size,
        "the default is the default job's panel"
    );
    let expected = top_left(lecture.as_raw(), lecture.width(), size);
    assert_identical("default size", &panel, &expected);
}

#[test]
fn the_panel_matches_the_lecture_renderer_at_an_even_and_an_uneven_size() {
    for (width, height) in [(256, 192), (257, 193)] {
        let scene = Scene::lecture(width, height).expect("lecture scene");
        let panel = scene.panels[0].viewport;
        assert_eq!((panel.x, panel.y), (0, 0));
        assert_eq!((panel.width, panel.height), (width / 2, height / 2));

        // The main renderer, as the default job calls it.
        let (device, messages) = common::validated_device();
        let mut renderer =
            Renderer::new(&device, &scene, Outputs::Color(COLOR_FORMAT)).expect("renderer");
        let mut frame = renderer.render(&scene).expect("render");
        caption::draw_labels(&scene, &mut frame).expect("captions");
        drop(renderer);
        drop(device);
        common::assert_validation_clean(&messages);
        let Some(Pixels::Unorm8(codes)) = frame.attachments.first() else {
            panic!("the lecture frame has no 8-bit colour");
        };
        let expected = top_left(codes, width, (panel.width, panel.height));

        let dir = common::scratch(&format!("one-file-{width}x{height}"));
        let (w, h) = (panel.width.to_string(), panel.height.to_string());
        let args = ["--width", &w, "--height", &h, "--output", "panel.png"];
        let actual = one_file_image(&dir, &args, "panel.png");
        assert_eq!(actual.dimensions(), (panel.width, panel.height));
        assert_identical(&format!("{width}x{height}"), &actual, &expected);
    }
}

#[test]
fn the_one_file_stays_within_its_line_budget() {
    let lines = SOURCE.lines().count();
    let comments = SOURCE
        .lines()
        .filter(|l| l.trim_start().starts_with("//"))
        .count();
    println!(
        "src/bin/lecture_in_one_file.rs: {lines} lines ({comments} of comments), budget {LINE_BUDGET}"
    );
    assert!(
        lines <= LINE_BUDGET,
        "src/bin/lecture_in_one_file.rs has {lines} lines, over its budget of {LINE_BUDGET}: \
         it is meant to be read through in one sitting"
    );
}

#[test]
fn bad_arguments_fail_with_the_usage() {
    let dir = common::scratch("one-file-args");
    for args in [&["--width"][..], &["--width", "0"], &["--size", "3"]] {
        let out = one_file(&dir, args);
        let all = common::text(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {all}");
        assert!(
            all.contains("usage: lecture_in_one_file"),
            "{args:?}: {all}"
        );
    }
    assert!(!dir.join("lecture-panel.png").exists());
}
