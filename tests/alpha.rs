//! `render --alpha coverage` (`[output] alpha = "coverage"`): alpha is the
//! coverage, checked against coverage known without the renderer (a
//! pixel-aligned quad's rectangle; the reference rasterizer's samples of a
//! tilted triangle); a PNG's straight colour composites over the scene's
//! background into the opaque render of the same scene, within the
//! rounding derived below; an EXR holds the colour premultiplied by that
//! coverage; a batch does the same; the default stays opaque; and the
//! combinations that would drop a value are refused or said.
//!
//! src/model/alpha.rs derives what the resolve makes of a transparent
//! background, and in which space the colour is divided by alpha.

mod common;

use std::path::Path;

use common::{assert_validation_clean, phongvk, scratch, text, validated_device};
use glam::DVec2;
use phongvk::reference::raster::{clip_position, Cover, ScreenTriangle, Setup};

/// A scene file: a white light at the eye (`power / d²`, 1 at the origin)
/// and a red-orange plastic on `mesh`, seen by an orthographic camera 4.8
/// units high from +Z (10 pixels a unit at 64×48), with `output` the lines
/// of the `[output]` table past the size.
fn scene_text(output: &str, mesh: &str) -> String {
    format!(
        r#"[output]
width = 64
height = 48
{output}

[camera]
eye = [0, 0, 3]
ortho_height = 4.8

[[light]]
position = [0, 0, 0, 1]
space = "view"
power = 9
attenuation = [0, 0, 1]

[material.lecture]
ambient = [0.1, 0, 0]
diffuse = [0.5, 0.2, 0]
specular = [1, 1, 1]
shininess = 16

[[object]]
name = "thing"
mesh = "{mesh}"
material = "lecture"
"#
    )
}

/// A quad in the plane z = 0, facing +Z, from x = −1 to 2 and y = −1 to 0.5:
/// under [`scene_text`]'s camera (x_pixel = 10x + 32, y_pixel = 24 − 10y),
/// exactly the pixel rectangle columns 22..52, rows 19..34.
const QUAD_OBJ: &str = "v -1 -1 0\nv 2 -1 0\nv 2 0.5 0\nv -1 0.5 0\nf 1 2 3 4\n";
const QUAD_PIXELS: (std::ops::Range<u32>, std::ops::Range<u32>) = (22..52, 19..34);

/// One triangle with edges of no simple slope, facing +Z, filling most of
/// the frame: its edge pixels are covered by every fraction of four samples.
const TRIANGLE_OBJ: &str = "v -2.3 -1.7 0\nv 2.6 -0.9 0\nv -0.4 2.1 0\nf 1 2 3\n";

/// The background of the opaque renders: 51, 153 and 204 in codes exactly
/// (0.2·255, 0.6·255, 0.8·255), so no rounding picks its code.
const BACKGROUND: &str = "background = [0.2, 0.6, 0.8]";
const BACKGROUND_CODES: [u8; 3] = [51, 153, 204];

/// Writes `text` to `dir/name` and renders it to `dir/output`, validated.
fn render(dir: &Path, name: &str, text_of_scene: &str, output: &str, extra: &[&str]) {
    std::fs::write(dir.join(name), text_of_scene).expect("write the scene");
    let mut args = vec!["render", name, "--output", output];
    args.extend_from_slice(extra);
    let out = phongvk(dir, &args);
    assert!(out.status.success(), "{name} → {output}: {}", text(&out));
}

/// An RGBA8 PNG's pixels, after checking it is one (8-bit RGBA, as the
/// encoder writes every PNG), and its gAMA chunk's scaled value.
fn png_rgba(path: &Path) -> (image::RgbaImage, Option<u32>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let info = reader.info();
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Rgba, png::BitDepth::Eight),
        "{}",
        path.display()
    );
    let gama = info.gama_chunk.map(|g| g.into_scaled());
    let image = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8();
    (image, gama)
}

fn exr_rgba(path: &Path) -> image::Rgba32FImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba32f()
}

#[test]
fn one_sample_coverage_is_exactly_a_pixel_aligned_quads_rectangle() {
    let dir = scratch("alpha-quad");
    std::fs::write(dir.join("quad.obj"), QUAD_OBJ).expect("write the OBJ");
    render(
        &dir,
        "cover.toml",
        &scene_text("alpha = \"coverage\"", "quad.obj"),
        "cover.png",
        &[],
    );
    let (image, gama) = png_rgba(&dir.join("cover.png"));
    // The colour chunk says what the codes hold, as for an opaque render:
    // the default transfer is the lecture's gamma 2.2.
    assert_eq!(gama, Some(45_455));
    // Every pixel centre is half a pixel from the quad's edges, far beyond
    // the snapping (1/256 pixel) and the f32 error, and the quad's two
    // triangles share their diagonal without a gap (Vulkan's rasterization
    // rules): alpha is 255 inside and 0 outside, exactly; outside, the
    // colour is 0 too (nothing covers it, src/model/alpha.rs).
    let (columns, rows) = QUAD_PIXELS;
    for (x, y, p) in image.enumerate_pixels() {
        if columns.contains(&x) && rows.contains(&y) {
            assert_eq!(p[3], 255, "({x}, {y}) is inside the quad");
            assert!(p[0] > 0, "({x}, {y}) is lit: {p:?}");
        } else {
            assert_eq!(p.0, [0; 4], "({x}, {y}) is outside the quad");
        }
    }
}

/// A scene's one triangle as the reference rasterizer sets it up
/// (from the scene file as the library reads it, with the device's
/// sub-pixel precision), and each pixel's range of covered samples: how
/// many are covered whatever the rounding, and how many may be.
fn reference_coverage(path: &Path, samples: u32) -> Vec<(u32, u32)> {
    let scene = phongvk::model::scene_file::load(path).expect("load the scene");
    let (device, messages) = validated_device();
    let setup = Setup {
        width: scene.width,
        height: scene.height,
        samples,
        sub_pixel_bits: device.physical.limits.sub_pixel_precision_bits,
        snapping: phongvk::model::implementation::Arithmetic::of(&device.physical).snapping,
    };
    drop(device);
    assert_validation_clean(&messages);
    // The scene exactly as written: nothing culled.
    let prepared = scene.prepare_with(false, false).expect("prepare");
    let objects = prepared.object_uniforms();
    let mut triangles = Vec::new();
    for (draw, d) in prepared.draws.iter().enumerate() {
        let o = &objects[draw];
        let mesh = &prepared.meshes[d.mesh];
        for (primitive, idx) in mesh.indices.chunks_exact(3).enumerate() {
            let p = [0, 1, 2]
                .map(|k| glam::DVec3::from(mesh.vertices[idx[k] as usize].position.map(f64::from)));
            let clip = p.map(|p| o.projection * o.modelview * p.extend(1.0));
            let clip_iv = p.map(|p| clip_position(&o.projection, &o.modelview, p));
            let t = ScreenTriangle::new(draw, primitive, clip, clip_iv, &setup, true);
            assert!(!t.needs_clipping, "the test scenes need no clipping");
            triangles.push(t);
        }
    }
    assert_eq!(
        triangles.len(),
        1,
        "one triangle: its coverage is the union's"
    );
    let offsets = setup.sample_offsets();
    let mut ranges = Vec::new();
    for y in 0..setup.height {
        for x in 0..setup.width {
            let corner = DVec2::new(f64::from(x), f64::from(y));
            let (mut inside, mut outside) = (0, 0);
            for offset in &offsets {
                match triangles[0].cover(corner + *offset) {
                    Cover::Inside => inside += 1,
                    Cover::Outside => outside += 1,
                    Cover::Maybe => {}
                }
            }
            ranges.push((inside, samples - outside));
        }
    }
    ranges
}

#[test]
fn four_sample_coverage_is_the_reference_rasterizers_in_png_and_exr() {
    let dir = scratch("alpha-triangle");
    std::fs::write(dir.join("triangle.obj"), TRIANGLE_OBJ).expect("write the OBJ");
    let text_of_scene = scene_text("msaa = 4\nalpha = \"coverage\"", "triangle.obj");
    render(&dir, "tri.toml", &text_of_scene, "tri.png", &[]);
    render(&dir, "tri.toml", &text_of_scene, "tri.exr", &[]);
    let ranges = reference_coverage(&dir.join("tri.toml"), 4);
    let (png, _) = png_rgba(&dir.join("tri.png"));
    let exr = exr_rgba(&dir.join("tri.exr"));
    let (mut fractional, mut full, mut empty) = (0, 0, 0);
    for ((p, e), &(lo, hi)) in png.pixels().zip(exr.pixels()).zip(&ranges) {
        // The EXR's alpha is the resolve's f32 mean of 0s and 1s: k/4, a
        // dyadic fraction every step of which is exact in f32.
        let k = e[3] * 4.0;
        assert!(
            k == k.round() && (lo..=hi).contains(&(k as u32)),
            "EXR alpha {} is not k/4 for k in {lo}..={hi}",
            e[3]
        );
        // The PNG's alpha is that mean as a UNORM code: one of the two codes
        // nearest 255·k/4 (Vulkan's float-to-UNORM rule), for the same k,
        // so 255 where all four samples are covered and 0 where none is.
        let code = f64::from(p[3]);
        assert!(
            (code - 255.0 * f64::from(k) / 4.0).abs() < 1.0,
            "PNG alpha {code} is not k = {k} of 4 samples"
        );
        match (lo, hi) {
            (4, 4) => full += 1,
            (0, 0) => empty += 1,
            (1..=3, _) if lo == hi => fractional += 1,
            _ => {}
        }
    }
    // The test has something to judge: every kind of pixel, and edge
    // pixels whose fraction the reference decides alone. How many it
    // decides depends on the device's subPixelPrecisionBits (the snapping
    // the reference allows): lavapipe's 8 leave more than 20, SwiftShader's
    // 4 leave 18; more than 10 is still a judged edge on every side.
    assert!(
        full > 300 && empty > 300 && fractional > 10,
        "full {full}, empty {empty}, decided fractions {fractional}"
    );
}

/// The straight-alpha "over" operator in codes, per colour channel: what
/// the opaque render's resolve computes (src/model/alpha.rs).
fn over(straight: image::Rgba<u8>, background: [u8; 3]) -> [f64; 3] {
    let a = f64::from(straight[3]) / 255.0;
    std::array::from_fn(|k| a * f64::from(straight[k]) + (1.0 - a) * f64::from(background[k]))
}

#[test]
fn a_coverage_png_composites_over_its_background_into_the_opaque_render() {
    let dir = scratch("alpha-composite");
    let mut edges = 0;
    let mut worst: f64 = 0.0;
    for transfer in ["gamma", "srgb"] {
        for msaa in [1, 4] {
            let output = |alpha: &str| format!("msaa = {msaa}\ntransfer = \"{transfer}\"\n{alpha}");
            let name = format!("{transfer}-{msaa}");
            render(
                &dir,
                &format!("{name}-cover.toml"),
                &scene_text(&output("alpha = \"coverage\""), "sphere"),
                &format!("{name}-cover.png"),
                &[],
            );
            render(
                &dir,
                &format!("{name}-opaque.toml"),
                &scene_text(&output(BACKGROUND), "sphere"),
                &format!("{name}-opaque.png"),
                &[],
            );
            let (cover, cover_gama) = png_rgba(&dir.join(format!("{name}-cover.png")));
            let (opaque, opaque_gama) = png_rgba(&dir.join(format!("{name}-opaque.png")));
            assert_eq!(cover_gama, opaque_gama, "{name}: the same colour chunks");
            assert_eq!(opaque.get_pixel(0, 0).0[..3], BACKGROUND_CODES);
            for ((x, y, c), o) in cover.enumerate_pixels().zip(opaque.pixels()) {
                let composite = over(*c, BACKGROUND_CODES);
                let a = c[3];
                assert_eq!(o[3], 255, "the opaque render is opaque");
                if a == 0 || a == 255 || msaa == 1 {
                    // All of a pixel's samples alike, covered by the same
                    // fragments in both renders or background in both: the
                    // straightened colour is the resolve's own (alpha 255) or
                    // unused (alpha 0), and the opaque resolve of identical
                    // samples is the sample (the msaa expectation holds
                    // lavapipe to that, src/suite/conformance/msaa.rs). With
                    // one sample alpha is 0 or 255 everywhere. Exact.
                    assert!(
                        a == 0 || a == 255,
                        "{name}: ({x}, {y}) alpha {a} with one sample"
                    );
                    for k in 0..3 {
                        assert_eq!(
                            composite[k],
                            f64::from(o[k]),
                            "{name}: ({x}, {y}) {c:?} over the background against {o:?}"
                        );
                    }
                    continue;
                }
                edges += 1;
                // An edge pixel, k of n = 4 samples covered, P the exact mean
                // of the covered samples' codes over n, q_b the background's
                // code (each code a channel's). The resolves, under the UNORM
                // rule (one of the two codes nearest the f32 mean, itself
                // within 10⁻³ of a code of the exact one; the raster
                // verdict's rule):
                //   coverage  R = P + e_R,                    |e_R| < 1 + 10⁻³
                //             A = 255·k/n + e_A,              |e_A| < 1
                //   opaque    O = P + (1 − k/n)·q_b + e_O,    |e_O| < 1 + 10⁻³
                // The file's straight code S = round(255·R/A), clamped to 255:
                //   A·S/255 = R + e_S, |e_S| ≤ (A/255)·½ = A/510 ≤ ½ from the
                //   rounding of S, or ≤ 1 where S = 255 (the clamp: R ≤ A + 1,
                //   src/model/alpha.rs).
                // The composite C = A·S/255 + (1 − A/255)·q_b, so
                //   C − O = e_R + e_S − (e_A/255)·q_b − e_O,
                //   |C − O| < 2 + 2·10⁻³ + |e_S| + q_b/255.
                for k in 0..3 {
                    let e_s = if c[k] == 255 {
                        1.0
                    } else {
                        f64::from(a) / 510.0
                    };
                    let bound = 2.0 + 2e-3 + e_s + f64::from(BACKGROUND_CODES[k]) / 255.0;
                    let error = (composite[k] - f64::from(o[k])).abs();
                    worst = worst.max(error);
                    assert!(
                        error < bound,
                        "{name}: ({x}, {y}) channel {k}: {c:?} over the background is {:.3}, the opaque render {o:?} (bound {bound:.3})",
                        composite[k]
                    );
                }
            }
        }
    }
    // Edge pixels were judged (both transfers' four-sample renders).
    // The silhouette is 2π·20 ≈ 126 pixels long; about a third of them
    // have some samples covered and some not.
    assert!(edges >= 2 * 30, "{edges} edge pixels");
    eprintln!("{edges} edge pixels, the largest |composite − opaque| {worst:.3} codes");
}

#[test]
fn an_exr_holds_the_colour_premultiplied_by_coverage() {
    let dir = scratch("alpha-exr");
    let output = |alpha: &str| format!("msaa = 4\n{alpha}");
    render(
        &dir,
        "cover.toml",
        &scene_text(&output("alpha = \"coverage\""), "sphere"),
        "cover.exr",
        &[],
    );
    render(
        &dir,
        "black.toml",
        &scene_text(&output(""), "sphere"),
        "black.exr",
        &[],
    );
    render(
        &dir,
        "opaque.toml",
        &scene_text(&output(BACKGROUND), "sphere"),
        "opaque.exr",
        &[],
    );
    let cover = exr_rgba(&dir.join("cover.exr"));
    let black = exr_rgba(&dir.join("black.exr"));
    let opaque = exr_rgba(&dir.join("opaque.exr"));
    // The clear value's colour, as the attachment holds it: f32.
    let background = [0.2f32, 0.6, 0.8].map(f64::from);
    let mut edges = 0;
    for (((c, b), o), x) in cover
        .pixels()
        .zip(black.pixels())
        .zip(opaque.pixels())
        .zip(0..)
    {
        let a = f64::from(c[3]);
        assert!(
            [0.0, 0.25, 0.5, 0.75, 1.0].contains(&a),
            "pixel {x}: alpha {a}"
        );
        assert_eq!(b[3], 1.0, "the opaque render is opaque");
        edges += usize::from(a > 0.0 && a < 1.0);
        for k in 0..3 {
            // Premultiplied: the same samples as the opaque render over
            // black (the clear's colour is 0 in both, alpha aside), so the
            // same resolve, bit for bit: the mean of the covered samples'
            // colour over all four, i.e. their mean times the coverage.
            assert_eq!(c[k].to_bits(), b[k].to_bits(), "pixel {x} channel {k}");
            // Over the background, C = RGB + (1 − A)·b, against the opaque
            // resolve. Each resolve is an f32 mean of four non-negative
            // samples, so every sample is at most 4 times the mean and every
            // partial sum at most 16 times V, the larger of the two means:
            // three additions, each rounded by at most 2⁻²⁴·16V, and a
            // division by 4 (exact) err by less than 2⁻²⁰·V each; the
            // composite itself, in f64 of f32 values, by far less.
            let composite = f64::from(c[k]) + (1.0 - a) * background[k];
            let opaque_value = f64::from(o[k]);
            let v = composite.max(opaque_value);
            let bound = 2.0 * v / f64::from(1u32 << 20);
            assert!(
                (composite - opaque_value).abs() <= bound,
                "pixel {x} channel {k}: {composite} over the background, the opaque render {opaque_value}"
            );
        }
    }
    // As above: about a third of the silhouette's 126 pixels.
    assert!(edges >= 30, "{edges} edge pixels");
    // Unclamped, as every EXR: the lecture-like light passes 1 at the highlight.
    assert!(
        cover.pixels().any(|p| p[0] > 1.0 && p[3] == 1.0),
        "the EXR is clamped"
    );
}

#[test]
fn the_default_is_opaque() {
    let dir = scratch("alpha-default");
    let plain = scene_text("msaa = 4", "sphere");
    render(&dir, "plain.toml", &plain, "plain.png", &[]);
    render(
        &dir,
        "plain.toml",
        &plain,
        "opaque.png",
        &["--alpha", "opaque"],
    );
    render(&dir, "plain.toml", &plain, "plain.exr", &[]);
    let (png, _) = png_rgba(&dir.join("plain.png"));
    assert!(
        png.pixels().all(|p| p[3] == 255),
        "a PNG's alpha is 255 by default"
    );
    // The sphere is drawn, over the black background.
    assert_eq!(png.get_pixel(0, 0).0, [0, 0, 0, 255]);
    assert!(png.get_pixel(32, 24)[0] > 0);
    let same = std::fs::read(dir.join("opaque.png")).expect("opaque.png");
    assert_eq!(
        same,
        std::fs::read(dir.join("plain.png")).expect("plain.png"),
        "--alpha opaque is the default"
    );
    let exr = exr_rgba(&dir.join("plain.exr"));
    assert!(
        exr.pixels().all(|p| p[3] == 1.0),
        "an EXR's alpha is 1 by default"
    );
}

#[test]
fn a_batch_writes_coverage_alpha_in_every_frame() {
    let dir = scratch("alpha-batch");
    let cover = scene_text("msaa = 4\nalpha = \"coverage\"", "sphere");
    render(&dir, "spin.toml", &cover, "one.png", &[]);
    render(&dir, "spin.toml", &cover, "spin.png", &["--frames", "3"]);
    render(&dir, "spin.toml", &cover, "spin.exr", &["--frames", "3"]);
    let (one, _) = png_rgba(&dir.join("one.png"));
    for frame in 0..3 {
        let (png, _) = png_rgba(&dir.join(format!("spin-{frame:04}.png")));
        let exr = exr_rgba(&dir.join(format!("spin-{frame:04}.exr")));
        // Frame 0 is the single render's camera: the same triangles cover
        // the same samples (the lights a batch keeps change colours only).
        if frame == 0 {
            let alpha = |i: &image::RgbaImage| i.pixels().map(|p| p[3]).collect::<Vec<_>>();
            assert_eq!(
                alpha(&png),
                alpha(&one),
                "frame 0's alpha is the single render's"
            );
        }
        assert_eq!(
            png.get_pixel(0, 0).0,
            [0; 4],
            "frame {frame}: a transparent corner"
        );
        assert_eq!(
            png.get_pixel(32, 24)[3],
            255,
            "frame {frame}: the sphere's centre"
        );
        assert!(
            png.pixels().any(|p| p[3] > 0 && p[3] < 255),
            "frame {frame}: edges"
        );
        assert_eq!(
            exr.get_pixel(0, 0).0,
            [0.0; 4],
            "frame {frame}: a transparent corner"
        );
        assert!(
            exr.pixels().any(|p| p[3] == 0.5),
            "frame {frame}: EXR edges"
        );
    }
}

#[test]
fn what_coverage_alpha_would_drop_is_refused_or_said() {
    let dir = scratch("alpha-refused");
    // Two flags that contradict each other: a wrong command line, exit 2.
    let out = phongvk(
        &dir,
        &[
            "render",
            "--sphere",
            "8,16",
            "--width",
            "16",
            "--height",
            "16",
            "--alpha",
            "coverage",
            "--background",
            "1,0,0",
            "--output",
            "a.png",
        ],
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("--background cannot be used with --alpha coverage"),
        "{}",
        text(&out)
    );
    assert!(!dir.join("a.png").exists());
    // Without a scene file the flags' sphere renders with coverage alpha.
    let out = phongvk(
        &dir,
        &[
            "render", "--sphere", "8,16", "--width", "16", "--height", "16", "--alpha", "coverage",
            "--output", "f.png",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let (image, _) = png_rgba(&dir.join("f.png"));
    assert_eq!(image.get_pixel(0, 0).0, [0; 4]);
    assert_eq!(image.get_pixel(8, 8)[3], 255);
    // A file that gives both: refused with its [output] line, exit 1.
    let both = scene_text(&format!("alpha = \"coverage\"\n{BACKGROUND}"), "sphere");
    std::fs::write(dir.join("both.toml"), both).expect("write");
    let out = phongvk(&dir, &["render", "both.toml", "--output", "b.png"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(
        text(&out).contains("both.toml:1: background is given but alpha is \"coverage\""),
        "{}",
        text(&out)
    );
    // --background beside a file whose alpha is coverage: refused, exit 1.
    std::fs::write(
        dir.join("cover.toml"),
        scene_text("alpha = \"coverage\"", "sphere"),
    )
    .expect("write");
    let out = phongvk(
        &dir,
        &[
            "render",
            "cover.toml",
            "--background",
            "0,1,0",
            "--output",
            "c.png",
        ],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("would not be drawn"), "{}", text(&out));
    // ... unless --alpha opaque overrides the file's alpha too.
    let out = phongvk(
        &dir,
        &[
            "render",
            "cover.toml",
            "--background",
            "0,1,0",
            "--alpha",
            "opaque",
            "--output",
            "c.png",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(
        png_rgba(&dir.join("c.png")).0.get_pixel(0, 0).0,
        [0, 255, 0, 255]
    );
    // --alpha coverage beside a file with a background: rendered
    // transparent, with a warning that the background is not drawn; with
    // --strict, the warning is the error and nothing is written.
    std::fs::write(dir.join("bg.toml"), scene_text(BACKGROUND, "sphere")).expect("write");
    let out = phongvk(
        &dir,
        &[
            "render", "bg.toml", "--alpha", "coverage", "--output", "w.png",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        text(&out).contains("warning: ")
            && text(&out).contains("background [0.2, 0.6, 0.8] is not drawn"),
        "{}",
        text(&out)
    );
    assert_eq!(png_rgba(&dir.join("w.png")).0.get_pixel(0, 0).0, [0; 4]);
    let out = phongvk(
        &dir,
        &[
            "render", "bg.toml", "--alpha", "coverage", "--strict", "--output", "s.png",
        ],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(!dir.join("s.png").exists());
    // An _SRGB target's four-sample resolve averages in a space Vulkan
    // leaves open: refused, naming the way out.
    let srgb = scene_text(
        "transfer = \"srgb-target\"\nmsaa = 4\nalpha = \"coverage\"",
        "sphere",
    );
    std::fs::write(dir.join("srgb.toml"), srgb).expect("write");
    let out = phongvk(&dir, &["render", "srgb.toml", "--output", "t.png"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(
        text(&out).contains("use transfer \"srgb\""),
        "{}",
        text(&out)
    );
    assert!(!dir.join("t.png").exists());
}
