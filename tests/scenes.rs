//! Every scene under `tests/scenes/` renders and matches the reference under
//! validation; bad scene files fail with the file, the line and the value.

mod common;

use std::path::{Path, PathBuf};

use phongvk::model::render::{ModelRenderer, Target};
use phongvk::model::scene_file;
use phongvk::suite::tap_verdict::check_model;

fn scenes() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/scenes")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_shipped_scene_matches_the_reference() {
    let files = scenes();
    let names: Vec<String> = files
        .iter()
        .map(|p| {
            p.file_stem()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    for wanted in [
        "lecture",
        "shading-comparison",
        "crease-cube",
        "multi-light",
        "scaled-mirrored",
        "two-sided",
    ] {
        assert!(
            names.iter().any(|n| n == wanted),
            "tests/scenes/{wanted}.toml is missing"
        );
    }
    for (path, name) in files.iter().zip(&names) {
        let scene = scene_file::load(path).unwrap_or_else(|e| panic!("{e}"));
        let (device, messages) = common::validated_device();
        let mut renderer = ModelRenderer::new(&device, &scene, Target::Taps).expect("renderer");
        let frame = renderer.render().expect("render");
        let report = check_model(
            &scene,
            renderer.prepared(),
            &renderer
                .draw_textures()
                .expect("read back the texture levels"),
            renderer.precision(),
            &frame,
        );
        drop(renderer);
        drop(device);
        common::write_images(
            &format!("scene-{name}"),
            (frame.width, frame.height),
            [&report.actual, &report.expected, &report.difference],
        );
        println!("{name}: {report}");
        assert!(report.passed(), "{name}: {report}");
        common::assert_validation_clean(&messages);
    }
}

fn parse_error(text: &str) -> String {
    match scene_file::parse(text, Path::new("bad.toml")) {
        Ok(_) => panic!("this scene should be refused:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_scene_files_name_the_file_line_and_value() {
    let object = "[[object]]\nmesh = \"sphere\"\n";
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            format!("{object}colour = 1\n"),
            vec!["bad.toml:3", "colour"],
        ),
        (
            format!("[output]\nwidth = 0\n{object}"),
            vec!["bad.toml:1", "0x1024"],
        ),
        (
            format!("{object}shading = \"toon\"\n"),
            vec!["bad.toml:3", "toon"],
        ),
        (
            format!("{object}material = \"gold\"\n"),
            vec!["bad.toml:1", "\"gold\" is not defined"],
        ),
        (
            format!("[material.m]\nshininess = -2\n{object}"),
            vec!["bad.toml:1", "shininess -2"],
        ),
        (
            format!("[[light]]\npower = nan\n{object}"),
            vec!["bad.toml:1", "power NaN"],
        ),
        (
            format!("[[light]]\nposition = [1, 2]\n{object}"),
            vec!["bad.toml:1", "3 or 4 numbers"],
        ),
        (
            format!("[[light]]\nspot_cutoff = 120\n{object}"),
            vec!["bad.toml:1", "spot cutoff 120"],
        ),
        (
            format!("[camera]\neye = [0, 0, 0]\ntarget = [0, 0, 0]\n{object}"),
            vec!["bad.toml:1", "same point"],
        ),
        (
            "[[object]]\nmesh = \"missing.obj\"\n".to_string(),
            vec!["bad.toml:1", "missing.obj"],
        ),
        (
            format!("{object}scale = [1, 0, 1]\n"),
            vec!["bad.toml:1", "zero factor"],
        ),
        (
            format!("{object}rotate = [0, inf, 0]\n"),
            vec!["bad.toml:1", "NaN or infinite"],
        ),
        (
            "[output]\nwidth = 64\n".to_string(),
            vec!["bad.toml", "no [[object]]"],
        ),
        ("[[object]\nmesh = 1".to_string(), vec!["bad.toml:1"]),
        (
            format!("{}{object}", "[[light]]\n".repeat(33)),
            vec!["bad.toml:33", "33 lights"],
        ),
    ];
    for (text, expected) in cases {
        let message = parse_error(&text);
        for word in expected {
            assert!(
                message.contains(word),
                "the error for\n{text}\nshould mention {word:?}, got: {message}"
            );
        }
    }
}

#[test]
fn a_bad_scene_writes_nothing() {
    let dir = common::output_dir().join(format!("bad-scene-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(
        dir.join("bad.toml"),
        "[[object]]\nmesh = \"sphere\"\nshininess = 3\n",
    )
    .expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .args(["render", "bad.toml"])
        .current_dir(&dir)
        .output()
        .expect("run");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("bad.toml:3") && stderr.contains("shininess"),
        "{stderr}"
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .expect("list")
        .filter_map(Result::ok)
        .map(|e| e.file_name())
        .collect();
    assert_eq!(
        left.len(),
        1,
        "only the scene file should be there: {left:?}"
    );
}

#[test]
fn render_writes_the_scene_png() {
    let dir = common::output_dir().join(format!("scene-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/shading-comparison.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .arg("render")
        .arg(&scene)
        .current_dir(&dir)
        .env("PHONGVK_VALIDATION", "1")
        .output()
        .expect("run");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = image::open(dir.join("shading-comparison.png"))
        .expect("the scene's PNG")
        .to_rgba8();
    assert_eq!(png.dimensions(), (768, 256));
}

#[test]
fn texture_check_fails_with_the_wrong_wrap_or_filter() {
    // The texture verdict must notice a sampler the reference did not expect.
    let scene =
        scene_file::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/textured.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
    let (device, messages) = common::validated_device();
    let mut renderer = ModelRenderer::new(&device, &scene, Target::Taps).expect("renderer");
    let frame = renderer.render().expect("render");
    let honest = renderer
        .draw_textures()
        .expect("read back the texture levels");
    let precision = renderer.precision();
    assert!(check_model(&scene, renderer.prepared(), &honest, precision, &frame).passed());
    for (object, change) in [
        ("repeat quad", "wrap clamp"),
        ("clamp quad", "wrap mirror"),
        ("nearest sphere", "filter linear"),
    ] {
        let index = scene
            .objects
            .iter()
            .position(|o| o.name == object)
            .expect("object");
        let mut wrong = honest.clone();
        match change {
            "wrap clamp" => wrong[index].wrap = phongvk::shader_interface::texture::Wrap::Clamp,
            "wrap mirror" => wrong[index].wrap = phongvk::shader_interface::texture::Wrap::Mirror,
            _ => wrong[index].filter = phongvk::shader_interface::texture::Filter::Linear,
        }
        let report = check_model(&scene, renderer.prepared(), &wrong, precision, &frame);
        assert!(
            report.failures.len() > 100,
            "{object} with {change} must fail: {report}"
        );
    }
    drop(renderer);
    drop(device);
    common::assert_validation_clean(&messages);
}

/// The GPU's mip chain of an 8-bit sRGB texture, read back: level 0 is the
/// file's codes, code for code; each level below is the 2×2 mean of the one
/// above, taken in linear light and stored as sRGB codes again.
///
/// The bound, per channel: `vkCmdBlitImage` decodes the sRGB source before
/// it filters and encodes for the sRGB destination (`chapters/copies.adoc`).
/// Each of the four source codes decodes to within its half-code interval
/// ([`srgb8_texel`]); the destination texel's centre falls on the corner the
/// four share, so the linear filter weighs each by exactly 1/4 (even sides);
/// the encode may be 0.6 codes off before rounding (D3D10's linear→sRGB
/// rule, the one `lp_bld_format_srgb.c` writes against; the Vulkan spec
/// states none), and rounding adds 0.5. Alpha is UNORM: the mean of the four
/// codes, with the same 0.6 + 0.5.
#[test]
fn gpu_mipmaps_are_the_srgb_box_filter_of_the_level_above() {
    use phongvk::reference::model::srgb_encode;
    use phongvk::reference::texture::{srgb8_texel, LevelTexels};
    use phongvk::shader_interface::texture::{Filter, TexelFormat, Texture, Wrap};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/textures/test-card.png");
    let texture = Texture::load(&path, Filter::Trilinear, Wrap::Repeat).expect("texture");
    assert_eq!(
        texture.format,
        TexelFormat::Srgb8,
        "an 8-bit PNG goes as sRGB codes"
    );
    let file = image::open(&path).expect("decode").to_rgba8();
    let (device, messages) = common::validated_device();
    let image =
        phongvk::vulkan::texture_image::TextureImage::new(&device, &texture).expect("upload");
    let levels = image.read_levels().expect("read back");
    assert_eq!(levels.len(), 7, "64x64 has 7 levels");
    let codes = |l: usize| match &levels[l].texels {
        LevelTexels::Srgb8(codes) => codes.clone(),
        LevelTexels::Float(_) => panic!("level {l} is not sRGB codes"),
    };
    let base: Vec<[u8; 4]> = file.pixels().map(|p| p.0).collect();
    assert_eq!(codes(0), base, "level 0 is the file's codes, bit for bit");
    let mut worst: f64 = 0.0;
    for l in 1..levels.len() {
        let (above, below) = (codes(l - 1), codes(l));
        let (w, h) = (levels[l].width as usize, levels[l].height as usize);
        let wa = levels[l - 1].width as usize;
        for y in 0..h {
            for x in 0..w {
                let four = [(0, 0), (1, 0), (0, 1), (1, 1)]
                    .map(|(dx, dy)| above[(2 * y + dy) * wa + 2 * x + dx]);
                let got = below[y * w + x];
                for k in 0..4 {
                    let (lo, hi) = if k < 3 {
                        let mean = |side: f64| {
                            four.iter()
                                .map(|t| {
                                    let (v, s) = srgb8_texel(t[k]);
                                    v + side * s
                                })
                                .sum::<f64>()
                                / 4.0
                        };
                        let code = |v: f64| srgb_encode(v.clamp(0.0, 1.0)) * 255.0;
                        (code(mean(-1.0)), code(mean(1.0)))
                    } else {
                        let mean = four.iter().map(|t| f64::from(t[3])).sum::<f64>() / 4.0;
                        (mean, mean)
                    };
                    let c = f64::from(got[k]);
                    worst = worst.max((c - (lo + hi) / 2.0).abs());
                    assert!(
                        lo - 1.1 <= c && c <= hi + 1.1,
                        "level {l} texel ({x}, {y}) channel {k}: code {c}, \
                         from {four:?} the blit may give [{lo:.2}, {hi:.2}] ± 1.1"
                    );
                }
            }
        }
    }
    println!("the blit's codes are at most {worst:.2} from the exact mean's");
    drop(image);
    drop(device);
    common::assert_validation_clean(&messages);
}

#[test]
fn mtl_files_are_read_as_users_have_them_and_say_what_was_repaired() {
    let dir = common::output_dir().join(format!("bad-mtl-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
    std::fs::write(dir.join("t.obj"), obj).expect("write");
    let scene = "[[light]]\n\n[[object]]\nmesh = \"t.obj\"\n";
    let lenient = |what: &str| {
        scene_file::parse_with_warnings(scene, &dir.join("s.toml"))
            .unwrap_or_else(|e| panic!("{what}: {e}"))
    };
    // No m.mtl at all: a warning, and the default (lecture's) material.
    let (s, w) = lenient("missing MTL");
    assert_eq!(
        s.objects[0].material,
        phongvk::model::params::Material::lecture()
    );
    let text: Vec<String> = w.as_slice().iter().map(ToString::to_string).collect();
    assert!(
        text[0].contains("t.obj:1: mtllib \"m.mtl\": no such file"),
        "{text:?}"
    );
    // The strict reader (scene_file::parse) refuses the same file.
    let e = scene_file::parse(scene, &dir.join("s.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("m.mtl") && e.contains("strict"), "{e}");
    // Ns 0 is the guarded x^0 = 1; Ns beyond the shader's limit is clamped.
    std::fs::write(dir.join("m.mtl"), "newmtl a\nKd 1 0 0\nNs 0\n").expect("write");
    let (s, w) = lenient("Ns 0");
    assert_eq!(s.objects[0].material.shininess, 0.0);
    assert!(w.is_empty(), "{w:?}");
    std::fs::write(
        dir.join("m.mtl"),
        "newmtl a\nKd 1 0 0\nNs 2e6\nKs -1 0.5 2\n",
    )
    .expect("write");
    let (s, w) = lenient("Ns 2e6");
    let m = s.objects[0].material;
    assert_eq!((m.shininess, m.specular.to_array()), (1e6, [0.0, 0.5, 2.0]));
    let text: Vec<String> = w.as_slice().iter().map(ToString::to_string).collect();
    assert_eq!(text.len(), 2, "{text:?}");
    assert!(
        text.iter()
            .any(|t| t.contains("m.mtl:3: material \"a\": Ns 2000000 is outside")),
        "{text:?}"
    );
    assert!(
        text.iter()
            .any(|t| t.contains("m.mtl:4:") && t.contains("Ks -1")),
        "{text:?}"
    );
    // A texture that is not there: a warning, drawn untextured.
    std::fs::write(
        dir.join("m.mtl"),
        "newmtl a\nKd 1 0 0\nNs 8\nmap_Kd nothing.png\n",
    )
    .expect("write");
    let (s, w) = lenient("missing map_Kd");
    assert_eq!(s.objects[0].material.texture, None);
    assert!(
        w.as_slice()[0]
            .to_string()
            .contains("m.mtl:4: map_Kd \"nothing.png\""),
        "{w:?}"
    );
    // A malformed statement is still an error, naming the MTL file and line.
    std::fs::write(dir.join("m.mtl"), "newmtl a\nKd 1 0\n").expect("write");
    let e = scene_file::parse_with_warnings(scene, &dir.join("s.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("m.mtl:2:") && e.contains("`Kd` needs three"),
        "{e}"
    );
    // A good one: the material's Kd arrives, a one-number colour is grey.
    std::fs::write(
        dir.join("m.mtl"),
        "newmtl a\nKd 0.25 0.5 0.75\nKs 0.5\nNs 8\n",
    )
    .expect("write");
    let ok = scene_file::parse(scene, &dir.join("s.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ok.objects[0].material.diffuse.to_array(), [0.25, 0.5, 0.75]);
    assert_eq!(ok.objects[0].material.specular.to_array(), [0.5; 3]);
}
