//! Bad input never crashes: the parsers the renderer feeds on (OBJ through
//! tobj, MTL, the scene TOML, textures through `image`) get generated
//! garbage — random bytes, valid files cut short, lines mutated into
//! nonsense, huge counts — and must return a result (an error naming the
//! file, or a mesh / scene / image), never panic. proptest shrinks any
//! failure to a minimal input; the seed is fixed, so a run is repeatable.
//! `PHONGVK_FUZZ_CASES=20000 cargo test --release --test fuzz_parsers` runs longer.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn scratch(name: &str) -> PathBuf {
    let dir =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// `cases` per parser in `cargo test`; `PHONGVK_FUZZ_CASES=N` for a longer run.
fn runner(cases: u32) -> TestRunner {
    let cases = std::env::var("PHONGVK_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(cases);
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    )
}

/// Lines an OBJ, MTL or scene file is made of, some broken on purpose.
fn obj_lines() -> impl Strategy<Value = String> {
    prop_oneof![
        "v -?[0-9]{1,3}\\.[0-9]{1,3} -?[0-9]{1,3} -?[0-9e+.]{1,6}",
        "vn [-0-9. ]{0,20}",
        "vt [0-9. ]{0,12}",
        "f [0-9/ -]{0,24}",
        "f 1 2 [0-9]{1,10}",
        "f -[0-9]{1,3} -1 -2",
        "usemtl [a-z]{0,4}",
        "mtllib [a-z./]{0,12}",
        "o [a-z]{0,5}",
        "[lp] [0-9 /]{0,12}",
        "g [a-z#]{0,5}",
        "v 1 2 3 #[ -~]{0,8}",
        "f 1 2 3 \\\\",
        "(vp|curv|bevel|lod|cstype) [ -~]{0,10}",
        "[ -~]{0,30}",
        Just("v nan inf -inf".to_string()),
        Just("f 1 1 1".to_string()),
    ]
}

fn mtl_lines() -> impl Strategy<Value = String> {
    prop_oneof![
        "newmtl [a-z]{0,4}",
        "K[ads] [-0-9. e]{0,20}",
        "Ns [-0-9.e]{0,8}",
        "map_Kd [a-z./]{0,12}",
        "map_Kd (-clamp on |-s [0-9 .]{0,8}|-o |-mm 1 |-bm )?[a-zA-Z.\\\\/]{0,12}",
        "(illum|d|Tr|Ni) [-0-9.]{0,4}",
        "K[ade] (spectral|xyz)? ?[0-9. ]{0,6}",
        "[ -~]{0,30}",
    ]
}

/// A text written in one of the encodings the reader takes, or damaged:
/// UTF-8 with a mark, UTF-16 either way with its mark, Windows-1252 bytes
/// in it, classic Mac line ends, or random bytes spliced in.
fn encoded(text: &str, how: u8, noise: &[u8]) -> Vec<u8> {
    match how % 6 {
        0 => [b"\xEF\xBB\xBF".as_slice(), text.as_bytes()].concat(),
        1 => [0xFE, 0xFF]
            .into_iter()
            .chain(text.encode_utf16().flat_map(u16::to_be_bytes))
            .collect(),
        2 => [0xFF, 0xFE]
            .into_iter()
            .chain(text.encode_utf16().flat_map(u16::to_le_bytes))
            .collect(),
        3 => text.replace('\n', "\r").into_bytes(),
        4 => {
            let mut bytes = text.as_bytes().to_vec();
            let at = noise
                .first()
                .map_or(0, |&n| usize::from(n) % (bytes.len() + 1));
            bytes.splice(at..at, noise.iter().copied());
            bytes
        }
        _ => text.bytes().chain(noise.iter().copied()).collect(),
    }
}

fn toml_lines() -> impl Strategy<Value = String> {
    prop_oneof![
        "\\[(output|camera|transfer)\\]",
        "\\[\\[(light|object)\\]\\]",
        "\\[material\\.[a-z]{1,3}\\]",
        "(width|height|msaa|stacks|slices) = -?[0-9]{1,12}",
        "(eye|target|up|position|color|diffuse|ambient|specular) = \\[[-0-9., e]{0,24}\\]",
        "(mesh|material|shading|mode|space|kind|filter|wrap) = \"[a-z./]{0,12}\"",
        "(power|shininess|fov_y|near|far|gamma|crease_degrees) = -?[0-9.e+]{1,8}",
        // Extreme magnitudes, for the limits and the guards behind them.
        "(scale|translate|rotate|attenuation|emission) = \\[-?[0-9]{1,3}e-?[0-9]{1,3}, -?[0-9.e]{1,6}, [-0-9.e]{1,6}\\]",
        "(power|shininess|spot_exponent|spot_cutoff) = -?[0-9]{1,3}e-?[0-9]{1,3}",
        "(two_sided|cull_back_faces|infinite_viewer|fit) = (true|false|1)",
        "frame = \"(auto|as-given|x)\"",
        "[ -~]{0,30}",
    ]
}

fn lines(strategy: impl Strategy<Value = String>) -> impl Strategy<Value = String> {
    prop::collection::vec(strategy, 0..40).prop_map(|l| l.join("\n"))
}

fn no_panic<T, E>(
    what: &str,
    input: &str,
    f: impl FnOnce() -> Result<T, E> + std::panic::UnwindSafe,
) -> Result<(), TestCaseError> {
    match std::panic::catch_unwind(f) {
        Ok(_) => Ok(()),
        Err(_) => Err(TestCaseError::fail(format!("{what} panicked on:\n{input}"))),
    }
}

#[test]
fn obj_and_mtl_garbage_gives_a_mesh_or_an_error() {
    let dir = scratch("obj");
    let strategy = (lines(obj_lines()), lines(mtl_lines()), 0usize..400);
    runner(400)
        .run(&strategy, |(obj, mtl, cut)| {
            let path = dir.join("m.obj");
            // A valid-looking file cut at an arbitrary byte, too.
            let obj = format!("mtllib m.mtl\n{obj}");
            let obj = &obj[..obj
                .char_indices()
                .map(|(i, _)| i)
                .nth(cut)
                .unwrap_or(obj.len())];
            std::fs::write(&path, obj).expect("write");
            std::fs::write(dir.join("m.mtl"), &mtl).expect("write");
            no_panic("Mesh::load_obj", obj, || {
                phongvk::mesh::Mesh::load_obj(&path)
            })?;
            no_panic("read_obj", obj, || {
                phongvk::mesh::read_obj(&path, phongvk::mesh::Materials::Read)
            })
        })
        .expect("OBJ/MTL fuzzing");
}

#[test]
fn obj_and_mtl_in_any_encoding_give_a_mesh_or_an_error() {
    let dir = scratch("encodings");
    let strategy = (
        lines(obj_lines()),
        lines(mtl_lines()),
        (any::<u8>(), any::<u8>()),
        prop::collection::vec(any::<u8>(), 0..24),
    );
    runner(300)
        .run(&strategy, |(obj, mtl, (how_obj, how_mtl), noise)| {
            let obj = format!("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n{obj}");
            let mtl = format!("newmtl a\n{mtl}");
            let path = dir.join("m.obj");
            std::fs::write(&path, encoded(&obj, how_obj, &noise)).expect("write");
            std::fs::write(dir.join("m.mtl"), encoded(&mtl, how_mtl, &noise)).expect("write");
            no_panic("read_obj (encodings)", &obj, || {
                phongvk::mesh::read_obj(&path, phongvk::mesh::Materials::Read)
            })?;
            // And through a scene, fitted and framed (materials, textures,
            // clamps, the camera).
            let scene = dir.join("s.toml");
            std::fs::write(
                &scene,
                "[camera]\nframe = \"auto\"\n[[object]]\nmesh = \"m.obj\"\nfit = true\n",
            )
            .expect("write");
            no_panic("scene with an encoded OBJ", &obj, || {
                phongvk::model::scene_file::load_with_warnings(&scene)
                    .and_then(|(s, _)| s.prepare())
            })
        })
        .expect("encoding fuzzing");
}

#[test]
fn random_bytes_as_obj_and_mtl_give_a_mesh_or_an_error() {
    let dir = scratch("bytes");
    let strategy = (
        prop::collection::vec(any::<u8>(), 0..600),
        prop::collection::vec(any::<u8>(), 0..300),
    );
    runner(300)
        .run(&strategy, |(obj, mtl)| {
            let path = dir.join("m.obj");
            let obj = [b"mtllib m.mtl\n".as_slice(), &obj].concat();
            std::fs::write(&path, &obj).expect("write");
            std::fs::write(dir.join("m.mtl"), &mtl).expect("write");
            let shown = String::from_utf8_lossy(&obj).into_owned();
            no_panic("read_obj (bytes)", &shown, || {
                phongvk::mesh::read_obj(&path, phongvk::mesh::Materials::Read)
            })
        })
        .expect("byte fuzzing");
}

#[test]
fn scene_garbage_gives_a_scene_or_an_error() {
    let dir = scratch("toml");
    runner(600)
        .run(&lines(toml_lines()), |text| {
            let path = dir.join("s.toml");
            std::fs::write(&path, &text).expect("write");
            // Parsed, then validated and prepared (the CPU side of a
            // render: matrices, normal matrices, light lists, limits).
            no_panic("scene_file::load + prepare", &text, || {
                phongvk::model::scene_file::load(&path).and_then(|scene| scene.prepare())
            })
        })
        .expect("scene fuzzing");
}

#[test]
fn texture_garbage_gives_an_image_or_an_error() {
    use phongvk::shader_interface::texel_rows::TexelRows;
    use phongvk::shader_interface::texture::{Filter, Texture, Wrap};
    let dir = scratch("png");
    // A valid PNG, then cut and flipped bytes of it, and random bytes.
    let good = dir.join("good.png");
    phongvk::output::write_png(&good, 4, 3, &[200u8; 48]).expect("png");
    let png = std::fs::read(&good).expect("read");
    let strategy = (
        0..png.len(),
        prop::collection::vec((0..png.len(), any::<u8>()), 0..6),
        prop::collection::vec(any::<u8>(), 0..64),
        any::<bool>(),
    );
    runner(400)
        .run(&strategy, |(cut, flips, noise, random)| {
            let bytes = if random {
                noise
            } else {
                let mut b = png.clone();
                for (i, v) in flips {
                    b[i] = v;
                }
                b.truncate(cut.max(1));
                b
            };
            let path = dir.join("t.png");
            std::fs::write(&path, &bytes).expect("write");
            // The header at load, the texels at upload: both are read.
            no_panic(
                "Texture::load + TexelRows",
                &format!("{} bytes", bytes.len()),
                || {
                    Texture::load(&path, Filter::Trilinear, Wrap::Repeat).and_then(|texture| {
                        let mut rows = TexelRows::open(&texture)?;
                        let mut out = vec![0u8; rows.row_bytes()];
                        for _ in 0..texture.height {
                            rows.read(&mut out)?;
                        }
                        Ok(texture)
                    })
                },
            )
        })
        .expect("texture fuzzing");
}

/// A valid scene with extreme numbers written into it (huge, tiny, zero,
/// negative zero, NaN, ±∞, in TOML's own spelling): loading and preparing it
/// (the CPU side of a render: matrices, normal matrices, light lists, the
/// limits) gives an error or blocks whose every float is finite — nothing
/// non-finite reaches the GPU.
#[test]
fn extreme_values_in_a_valid_scene_give_finite_blocks_or_an_error() {
    let dir = scratch("extreme");
    let base = include_str!("conformance/normals-nonuniform.toml");
    let value = || {
        prop_oneof![
            2 => "-?[1-9]e-?[0-9]{1,3}",
            6 => "-?[0-9]{1,2}\\.[0-9]{1,3}",
            1 => Just("nan".to_string()),
            1 => Just("inf".to_string()),
            1 => Just("-inf".to_string()),
            1 => Just("0".to_string()),
            1 => Just("-0.0".to_string()),
        ]
    };
    let strategy = prop::collection::vec((0usize..8, value(), value(), value()), 1..5);
    let (prepared_count, refused) = (
        std::sync::atomic::AtomicUsize::new(0),
        std::sync::atomic::AtomicUsize::new(0),
    );
    runner(1500)
        .run(&strategy, |edits| {
            let mut text = base.to_string();
            let mut appended = String::new();
            for (key, a, b, c) in edits {
                let (old, new) = match key {
                    0 => ("scale = [1, 3, 0.5]", format!("scale = [{a}, {b}, {c}]")),
                    1 => ("rotate = [0, 30, 20]", format!("rotate = [{a}, {b}, {c}]")),
                    2 => (
                        "position = [1, 1, 1, 1]",
                        format!("position = [{a}, {b}, {c}, 1]"),
                    ),
                    3 => ("power = 40", format!("power = {a}")),
                    4 => ("shininess = 16", format!("shininess = {a}")),
                    5 => ("eye = [0, 0, 7]", format!("eye = [{a}, {b}, {c}]")),
                    6 => (
                        "diffuse = [0.5, 0, 0]",
                        format!("diffuse = [{a}, {b}, {c}]"),
                    ),
                    _ => {
                        appended = format!("translate = [{a}, {b}, {c}]\n");
                        ("", String::new())
                    }
                };
                if !old.is_empty() {
                    text = text.replacen(old, &new, 1);
                }
            }
            text.push_str(&appended);
            let path = dir.join("extreme.toml");
            std::fs::write(&path, &text).expect("write");
            let outcome = std::panic::catch_unwind(|| {
                phongvk::model::scene_file::load(&path).and_then(|scene| scene.prepare())
            })
            .map_err(|_| TestCaseError::fail(format!("load + prepare panicked on:\n{text}")))?;
            let counter = if outcome.is_ok() {
                &prepared_count
            } else {
                &refused
            };
            counter.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            if let Ok(prepared) = outcome {
                let frame = &prepared.frame;
                let lights = frame.lights[..frame.counts[0] as usize]
                    .iter()
                    .flat_map(|l| {
                        [
                            l.position,
                            l.ambient,
                            l.diffuse,
                            l.specular,
                            l.attenuation,
                            l.spot_direction,
                        ]
                        .into_iter()
                        .flatten()
                    });
                let objects = prepared.draws.iter().flat_map(|d| {
                    let b = &d.block;
                    b.projection
                        .into_iter()
                        .chain(b.modelview)
                        .chain(b.normal_mat)
                        .chain(b.diffuse_color)
                        .chain(b.spec_color)
                });
                let bad: Vec<f32> = lights.chain(objects).filter(|x| !x.is_finite()).collect();
                prop_assert!(bad.is_empty(), "non-finite {bad:?} uploaded for:\n{text}");
            }
            Ok(())
        })
        .expect("extreme-value fuzzing");
    let (ok, refused) = (prepared_count.into_inner(), refused.into_inner());
    println!("{ok} scenes prepared, {refused} refused with an error");
    // Both outcomes occur: the generator reaches past the limits and inside them.
    assert!(ok > 50 && refused > 50, "{ok} prepared, {refused} refused");
}

/// Found by the long fuzzing run: tobj 4.0.5 panics (an `unwrap` in its
/// `parse_float3`) on an MTL colour with fewer than three numbers. The MTL
/// reader is now the project's own: one number is grey (as the format
/// says), none or two are an error naming the MTL file and line.
#[test]
fn a_short_mtl_colour_is_grey_or_an_error_naming_the_line_not_a_panic() {
    let dir = scratch("short-colour");
    std::fs::write(
        dir.join("m.obj"),
        "mtllib m.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .expect("write");
    let read = |colour: &str| {
        std::fs::write(dir.join("m.mtl"), format!("newmtl red\nNs 10\n{colour}\n")).expect("write");
        std::panic::catch_unwind(|| {
            phongvk::mesh::read_obj(&dir.join("m.obj"), phongvk::mesh::Materials::Read)
        })
        .unwrap_or_else(|_| panic!("{colour:?} panicked"))
    };
    let grey = read("Kd 0.5").expect("one number is grey");
    let kd = grey.parts[0]
        .material
        .as_ref()
        .and_then(|m| m.diffuse)
        .expect("Kd");
    assert_eq!((kd.value, kd.line), ([0.5; 3], 3));
    for colour in ["Ka", "Ks 0.5 0.5", "Ke 1 2", "Kd 1 nan 0"] {
        let error = read(colour).expect_err(colour).to_string();
        assert!(error.contains("m.mtl:3:"), "{colour:?}: {error}");
    }
}
