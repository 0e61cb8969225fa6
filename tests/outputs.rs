//! What `phongvk render` writes says what it is: OBJ lines and points are
//! skipped with a warning (never filled), scenes that render less than they
//! say warn, a batch into a missing folder fails before it renders, and a
//! PNG's colour chunks match its transfer.

mod common;

use std::path::Path;

use common::{phongvk, scratch, text};
use phongvk::output::{write_png_tagged, PngColour, PngCompression};

/// The colour chunks of a PNG: (sRGB present, gAMA's scaled value).
fn chunks(path: &Path) -> (bool, Option<u32>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let info = reader.info();
    (
        info.srgb.is_some(),
        info.gama_chunk.map(|g| g.into_scaled()),
    )
}

fn rgba(path: &Path) -> image::RgbaImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8()
}

/// A triangle on the left drawn by `f`; one on the right named only by `l`
/// and `p`, which must stay background.
const LINES_AND_A_FACE: &str = "\
v -1 -0.5 0
v -0.2 -0.5 0
v -0.6 0.5 0
v 0.2 -0.5 0
v 1 -0.5 0
v 0.6 0.5 0
l 4 5 6 4
p 4 5 6
f 1 2 3
";

#[test]
fn lines_and_points_are_skipped_with_a_warning_and_never_filled() {
    let dir = scratch("outputs-lines");
    std::fs::write(dir.join("mixed.obj"), LINES_AND_A_FACE).expect("write");
    let args = [
        "render",
        "--obj",
        "mixed.obj",
        "--no-fit",
        "--eye",
        "0,0,3",
        "--width",
        "64",
        "--height",
        "64",
        "--output",
        "mixed.png",
    ];
    let out = phongvk(&dir, &args);
    let said = text(&out);
    assert!(out.status.success(), "{said}");
    assert!(
        said.contains("mixed.obj:7: `l` (a polyline) is not drawn; ignored"),
        "{said}"
    );
    assert!(
        said.contains("mixed.obj:8: `p` (points) is not drawn; ignored"),
        "{said}"
    );
    let image = rgba(&dir.join("mixed.png"));
    let background = *image.get_pixel(0, 0);
    let lit = |x0: u32, x1: u32| {
        (x0..x1)
            .flat_map(|x| (0..image.height()).map(move |y| (x, y)))
            .filter(|&(x, y)| *image.get_pixel(x, y) != background)
            .count()
    };
    assert!(lit(0, 32) > 20, "the face is drawn: {} pixels", lit(0, 32));
    assert_eq!(lit(32, 64), 0, "the lines' and points' triangle is filled");
    // --strict refuses the file, and writes nothing.
    let mut strict = args.to_vec();
    let last = strict.len() - 1;
    strict[last] = "strict.png";
    strict.push("--strict");
    let out = phongvk(&dir, &strict);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("polyline"), "{}", text(&out));
    assert!(!dir.join("strict.png").exists());
}

/// assimp's `OBJ/testline.obj` (Debian's assimp-testmodels), reproduced
/// here as it is, so the test needs no package (and runs in the Mesa 25
/// root, which has none): a cube's eight corners and six `l` polylines.
const TESTLINE_OBJ: &str = "# Vertex list

v -0.5 -0.5 0.5
v -0.5 -0.5 -0.5
v -0.5 0.5 -0.5
v -0.5 0.5 0.5
v 0.5 -0.5 0.5
v 0.5 -0.5 -0.5
v 0.5 0.5 -0.5
v 0.5 0.5 0.5

# Point/Line/Face list

usemtl Default
l 4 3 2 1
l 2 6 5 1
l 3 7 6 2
l 8 7 3 4
l 5 8 4 1
l 6 7 8 5

# End of file
";

#[test]
fn assimps_testline_is_not_a_filled_box_but_a_clear_error() {
    let dir = scratch("outputs-testline");
    let file = dir.join("testline.obj");
    std::fs::write(&file, TESTLINE_OBJ).expect("write testline.obj");
    let out = phongvk(
        &dir,
        &[
            "render",
            "--obj",
            file.to_str().expect("utf-8"),
            "--width",
            "32",
            "--height",
            "32",
            "--output",
            "line.png",
        ],
    );
    let said = text(&out);
    assert_eq!(out.status.code(), Some(1), "{said}");
    assert!(
        said.contains("testline.obj: no triangles") && said.contains("6 `l` polylines"),
        "{said}"
    );
    assert!(!dir.join("line.png").exists(), "an image was written");
}

/// Renders `scene.toml` (written with `scene`) in a fresh folder, checks it
/// warns with every one of `expected`, and that `--strict` refuses it.
fn warns(name: &str, scene: &str, files: &[(&str, &str)], expected: &[&str]) {
    let dir = scratch(name);
    std::fs::write(dir.join("scene.toml"), scene).expect("write");
    for (file, contents) in files {
        std::fs::write(dir.join(file), contents).expect("write");
    }
    let out = phongvk(&dir, &["render", "scene.toml", "--output", "o.png"]);
    let said = text(&out);
    assert!(out.status.success(), "{said}");
    for e in expected {
        assert!(said.contains(e), "{e:?} not in: {said}");
    }
    let out = phongvk(
        &dir,
        &["render", "scene.toml", "--strict", "--output", "s.png"],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains(expected[0]), "{}", text(&out));
    assert!(!dir.join("s.png").exists());
}

const SMALL: &str = "[output]\nwidth = 32\nheight = 32\n";

#[test]
fn a_scene_without_a_light_warns() {
    warns(
        "outputs-no-light",
        &format!("{SMALL}\n[[object]]\nmesh = \"sphere\"\nstacks = 8\nslices = 16\n"),
        &[],
        &["scene.toml: no [[light]]: only emission is drawn"],
    );
}

#[test]
fn a_texture_on_an_obj_without_texture_coordinates_warns() {
    warns(
        "outputs-no-vt",
        &format!(
            "{SMALL}\n[[light]]\n\n[material.wood]\ntexture = \"checker\"\n\n\
             [[object]]\nname = \"quad\"\nmesh = \"quad.obj\"\nmaterial = \"wood\"\n"
        ),
        &[("quad.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n")],
        &["scene.toml:10: object \"quad\": material \"wood\" has a texture, but the OBJ \"quad.obj\" gives its faces no texture coordinates"],
    );
}

#[test]
fn spot_and_attenuation_keys_a_light_ignores_warn_at_their_lines() {
    warns(
        "outputs-directional",
        &format!(
            "{SMALL}\n[[light]]\nposition = [1, 1, 1, 0]\nattenuation = [1, 0, 1]\nspot_exponent = 4\n\n\
             [[object]]\nmesh = \"sphere\"\nstacks = 8\nslices = 16\n"
        ),
        &[],
        &[
            "scene.toml:7: light 1: `attenuation` is ignored: a directional light",
            "scene.toml:8: light 1: `spot_exponent` is ignored: the light has no cone",
        ],
    );
}

#[test]
fn a_batch_into_a_missing_folder_fails_before_rendering_as_an_io_error() {
    let dir = scratch("outputs-missing-dir");
    // A batch and a single image alike: refused before any Vulkan object
    // exists (the trace shows no instance), as an I/O error.
    for frames in [Some("6"), None] {
        let mut args = vec![
            "--trace",
            "render",
            "--sphere",
            "8,16",
            "--width",
            "32",
            "--height",
            "32",
            "--output",
            "missing-dir/spin.png",
        ];
        if let Some(n) = frames {
            args.extend(["--frames", n]);
        }
        let out = phongvk(&dir, &args);
        let said = text(&out);
        assert_eq!(out.status.code(), Some(1), "{said}");
        assert!(
            said.contains("missing-dir: No such file or directory"),
            "{said}"
        );
        assert!(!said.contains("invalid parameter"), "{said}");
        assert!(
            !said.contains("vkCreateInstance"),
            "it rendered first: {said}"
        );
        assert!(!dir.join("missing-dir").exists(), "the folder was created");
    }
}

#[test]
fn a_single_images_png_is_tagged_with_its_transfer() {
    let dir = scratch("outputs-tagged-one");
    // The lecture program: its shader's gamma 2.2.
    let out = phongvk(
        &dir,
        &[
            "render", "--sphere", "8,16", "--width", "32", "--height", "32", "--output", "l.png",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(chunks(&dir.join("l.png")), (false, Some(45_455)));
    // A scene with the sRGB curve.
    std::fs::write(
        dir.join("scene.toml"),
        format!("{SMALL}transfer = \"srgb\"\n\n[[light]]\n\n[[object]]\nmesh = \"sphere\"\nstacks = 8\nslices = 16\n"),
    )
    .expect("write");
    let out = phongvk(&dir, &["render", "scene.toml", "--output", "s.png"]);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(chunks(&dir.join("s.png")), (true, Some(45_455)));
}

#[test]
fn a_batchs_pngs_are_tagged_with_the_scenes_transfer() {
    for (transfer, expected) in [
        ("transfer = \"gamma\"\ngamma = 2.5", (false, Some(40_000))),
        ("transfer = \"srgb\"", (true, Some(45_455))),
        ("transfer = \"srgb-target\"", (true, Some(45_455))),
        ("transfer = \"linear\"", (false, None)),
    ] {
        let dir = scratch("outputs-tagged");
        std::fs::write(
            dir.join("scene.toml"),
            format!("{SMALL}{transfer}\n\n[[light]]\n\n[[object]]\nmesh = \"sphere\"\nstacks = 8\nslices = 16\n"),
        )
        .expect("write");
        let out = phongvk(
            &dir,
            &["render", "scene.toml", "--frames", "1", "--output", "t.png"],
        );
        assert!(out.status.success(), "{transfer}: {}", text(&out));
        assert_eq!(chunks(&dir.join("t-0000.png")), expected, "{transfer}");
    }
}

#[test]
fn png_chunks_match_the_colour_they_are_written_with() {
    let dir = scratch("outputs-chunks");
    let pixels = [90u8; 4 * 3 * 2];
    for (name, colour, expected) in [
        ("gamma.png", PngColour::Gamma(2.2), (false, Some(45_455))),
        ("srgb.png", PngColour::Srgb, (true, Some(45_455))),
        ("linear.png", PngColour::Linear, (false, None)),
    ] {
        let path = dir.join(name);
        write_png_tagged(&path, 3, 2, &pixels, PngCompression::Fast, colour).expect("write");
        assert_eq!(chunks(&path), expected, "{name}");
        // The pixels survive the direct encoder.
        assert_eq!(rgba(&path).into_raw(), pixels.to_vec(), "{name}");
    }
    // The untagged writer the CLI still uses claims nothing.
    let path = dir.join("plain.png");
    phongvk::output::write_png(&path, 3, 2, &pixels).expect("write");
    assert_eq!(chunks(&path), (false, None));
}
