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
        "[ -~]{0,30}",
    ]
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
        "(two_sided|cull_back_faces|infinite_viewer) = (true|false|1)",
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
            no_panic("load_obj_parts", obj, || {
                phongvk::mesh::load_obj_parts(&path)
            })
        })
        .expect("OBJ/MTL fuzzing");
}

#[test]
fn scene_garbage_gives_a_scene_or_an_error() {
    let dir = scratch("toml");
    runner(600)
        .run(&lines(toml_lines()), |text| {
            let path = dir.join("s.toml");
            std::fs::write(&path, &text).expect("write");
            no_panic("scene_file::load", &text, || {
                phongvk::scene_file::load(&path)
            })
        })
        .expect("scene fuzzing");
}

#[test]
fn texture_garbage_gives_an_image_or_an_error() {
    use phongvk::texture::{Filter, Texture, Wrap};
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
            no_panic("Texture::load", &format!("{} bytes", bytes.len()), || {
                Texture::load(&path, Filter::Trilinear, Wrap::Repeat)
            })
        })
        .expect("texture fuzzing");
}
