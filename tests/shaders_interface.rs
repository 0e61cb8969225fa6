//! `phongvk conformance --shaders DIR` with a port whose interface is not
//! phongvk's: each mistake stops the run with exit code 1 (not a signal)
//! and one line in the user's words, before any shader module or pipeline
//! exists. Each port is a copy of phongvk's own shaders with one edit, so
//! a test fails if its edit no longer applies.

use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const EXTENSION: &str = "#extension GL_GOOGLE_include_directive : require\n";

/// An empty folder for one test, under the target's scratch space.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("test-output")
        .join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create a scratch folder");
    dir
}

/// A copy of phongvk's `files` in `dir/port`, with each `(file, from, to)`
/// edit applied once; an edit that does not apply fails the test.
fn port(dir: &Path, files: &[&str], edits: &[(&str, &str, &str)]) -> PathBuf {
    let port = dir.join("port");
    std::fs::create_dir_all(&port).expect("port folder");
    let glsl = Path::new(env!("CARGO_MANIFEST_DIR")).join("glsl");
    for name in files {
        let mut text = std::fs::read_to_string(glsl.join(name)).expect("read glsl");
        for &(file, from, to) in edits {
            if file == *name {
                assert!(text.contains(from), "{name} has no {from:?}");
                text = text.replacen(from, to, 1);
            }
        }
        std::fs::write(port.join(name), text).expect("write");
    }
    port
}

fn model_port(dir: &Path, edits: &[(&str, &str, &str)]) -> PathBuf {
    port(
        dir,
        &["model.vert", "model.frag", "model_lighting.glsl"],
        edits,
    )
}

/// Runs the real binary on one case, validated, with `--trace` so a
/// created shader module or pipeline would show.
fn conformance(dir: &Path, port: &Path) -> Output {
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .args([
            "--trace",
            "conformance",
            "--catalog",
            catalog.to_str().expect("path"),
            "--filter",
            "exponent-8-phong",
            "--shaders",
            port.to_str().expect("path"),
            "--out",
            "report",
        ])
        .current_dir(dir)
        .env("PHONGVK_VALIDATION", "1")
        .output()
        .expect("run phongvk")
}

/// The run stopped with exit code 1, said every line of `expected` on
/// stderr, and ran nothing: no shader module, no pipeline, no case.
fn assert_refused(dir: &Path, out: &Output, expected: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    let all = format!("{}{stderr}", String::from_utf8_lossy(&out.stdout));
    assert_eq!(out.status.signal(), None, "killed by a signal:\n{all}");
    assert_eq!(out.status.code(), Some(1), "{all}");
    for line in expected {
        assert!(
            stderr.lines().any(|l| l.trim_start() == *line),
            "no line {line:?} in:\n{all}"
        );
    }
    for ran in [
        "vkCreateShaderModule",
        "vkCreateGraphicsPipelines",
        "VUID-",
        "panicked",
        "PASSED",
        "FAILED",
    ] {
        assert!(!all.contains(ran), "{ran} in:\n{all}");
    }
    assert!(!dir.join("report/cases").exists(), "a case ran:\n{all}");
}

#[test]
fn a_binding_phongvk_does_not_provide_is_named() {
    let dir = scratch("iface-binding");
    let port = model_port(
        &dir,
        &[(
            "model.frag",
            EXTENSION,
            "#extension GL_GOOGLE_include_directive : require\n\
             layout(set = 1, binding = 1) uniform sampler2D extraTexture;\n",
        )],
    );
    assert_refused(
        &dir,
        &conformance(&dir, &port),
        &["model.frag: binding (1, 1) (sampler2D extraTexture) is declared but phongvk provides only (0, 0) Object, (0, 1) Frame, (1, 0) diffuseTexture"],
    );
}

#[test]
fn the_frame_block_at_another_binding_is_named_in_both_files() {
    let dir = scratch("iface-frame");
    let port = model_port(
        &dir,
        &[(
            "model_lighting.glsl",
            "layout(std140, set = 0, binding = 1) uniform Frame",
            "layout(std140, set = 0, binding = 2) uniform Frame",
        )],
    );
    let line = |file: &str| {
        format!("{file}: binding (0, 2) (uniform block Frame) is declared but phongvk provides only (0, 0) Object, (0, 1) Frame, (1, 0) diffuseTexture; phongvk binds Frame at (0, 1)")
    };
    assert_refused(
        &dir,
        &conformance(&dir, &port),
        &[&line("model.vert"), &line("model.frag")],
    );
}

#[test]
fn an_input_at_a_location_the_vertex_shader_does_not_write_is_named() {
    let dir = scratch("iface-location");
    let port = model_port(
        &dir,
        &[(
            "model.frag",
            "layout(location = 2) in vec2 texCoord;",
            "layout(location = 11) in vec2 texCoord;",
        )],
    );
    assert_refused(
        &dir,
        &conformance(&dir, &port),
        &["model.frag: input location 11 (vec2 texCoord) is not written by model.vert: it writes \
           0 vec3 normalInterp, 1 vec3 vertPos, 2 vec2 texCoord, 3 vec3 gouraudOtherFront, \
           4 vec3 gouraudDiffuseFront, 5 vec3 gouraudOtherBack, 6 vec3 gouraudDiffuseBack, \
           7 vec3 flatOtherFront, 8 vec3 flatDiffuseFront, 9 vec3 flatOtherBack, 10 vec3 flatDiffuseBack"],
    );
}

#[test]
fn an_input_of_another_type_than_the_vertex_shader_writes_is_named() {
    let dir = scratch("iface-type");
    let port = model_port(
        &dir,
        &[
            (
                "model.frag",
                "layout(location = 2) in vec2 texCoord;",
                "layout(location = 2) in vec3 texCoord;",
            ),
            (
                "model.frag",
                "texture(diffuseTexture, texCoord)",
                "texture(diffuseTexture, texCoord.xy)",
            ),
        ],
    );
    assert_refused(
        &dir,
        &conformance(&dir, &port),
        &["model.frag: input location 2 is vec3 texCoord, but model.vert writes vec2 there"],
    );
}

#[test]
fn a_vertex_input_the_vertex_buffer_lacks_is_named() {
    let dir = scratch("iface-vertex-input");
    let port = model_port(
        &dir,
        &[
            (
                "model.vert",
                "layout(location = 2) in vec3 inputNormal;",
                "layout(location = 2) in vec3 inputNormal;\nlayout(location = 3) in vec3 extra;",
            ),
            (
                "model.vert",
                "layout(location = 1) in vec2 inputTexCoord;",
                "layout(location = 1) in vec3 inputTexCoord;",
            ),
            (
                "model.vert",
                "texCoord = inputTexCoord;",
                "texCoord = inputTexCoord.xy;",
            ),
        ],
    );
    assert_refused(
        &dir,
        &conformance(&dir, &port),
        &[
            "model.vert: input location 1 is vec3 inputTexCoord, but the vertex buffer provides vec2 inputTexCoord there",
            "model.vert: input location 3 (vec3 extra) is not provided: the vertex buffer has 0 inputPosition vec3, 1 inputTexCoord vec2, 2 inputNormal vec3",
        ],
    );
}

#[test]
fn a_reordered_object_block_names_the_members_that_moved() {
    let dir = scratch("iface-reordered");
    let port = model_port(
        &dir,
        &[(
            "model_lighting.glsl",
            "    vec4 ambientColor;   // k_a\n    vec4 diffuseColor;   // k_d\n",
            "    vec4 diffuseColor;   // k_d\n    vec4 ambientColor;   // k_a\n",
        )],
    );
    assert_refused(
        &dir,
        &conformance(&dir, &port),
        &[
            "model.vert: Object.diffuseColor at offset 192, expected 208",
            "model.vert: Object.ambientColor at offset 208, expected 192",
            "model.frag: Object.diffuseColor at offset 192, expected 208",
            "model.frag: Object.ambientColor at offset 208, expected 192",
        ],
    );
    let out = conformance(&dir, &port);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains(
            "the shaders do not keep the model's interface (model.vert, model.frag): 4 mismatch(es), so no case was run"
        ),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_missing_shading_constant_is_named() {
    let dir = scratch("iface-no-shading");
    let port = model_port(
        &dir,
        &[(
            "model.frag",
            "layout(constant_id = 0) const int SHADING = 2;",
            "const int SHADING = 2;",
        )],
    );
    assert_refused(
        &dir,
        &conformance(&dir, &port),
        &["model.frag: declares no specialization constant 0 (SHADING), or never uses it: it is the only \
           thing that tells flat (0), Gouraud (1) and Phong (2) shading apart, so without it the flat \
           and Gouraud cases cannot pass"],
    );
}

#[test]
fn a_wrongly_typed_constant_is_named() {
    let dir = scratch("iface-float-shading");
    let port = model_port(
        &dir,
        &[(
            "model.frag",
            "layout(constant_id = 0) const int SHADING = 2;",
            "layout(constant_id = 0) const float SHADING = 2.0;",
        )],
    );
    assert_refused(
        &dir,
        &conformance(&dir, &port),
        &["model.frag: specialization constant 0 (SHADING) is float, phongvk writes an int (0 flat, 1 Gouraud, 2 Phong)"],
    );
}

#[test]
fn half_a_pair_or_no_shaders_names_the_files_found_and_expected() {
    let dir = scratch("iface-half");
    let port = port(&dir, &["model.vert", "model_lighting.glsl"], &[]);
    let expected = format!(
        "error: {}: holds model.vert but not a pair: expected model.vert and model.frag, or lecture.vert and lecture.frag",
        port.display()
    );
    assert_refused(&dir, &conformance(&dir, &port), &[&expected]);
    std::fs::remove_file(port.join("model.vert")).expect("remove");
    let expected = format!(
        "error: {}: holds none of the shaders --shaders takes: expected model.vert and model.frag, or lecture.vert and lecture.frag",
        port.display()
    );
    assert_refused(&dir, &conformance(&dir, &port), &[&expected]);
}

/// `lecture.vert` and `lecture.frag` select the lecture's contract: its
/// messages name the lecture's files and its vertex buffer.
#[test]
fn a_lecture_port_is_held_to_the_lectures_contract() {
    let dir = scratch("iface-lecture");
    let port = port(
        &dir,
        &["lecture.vert", "lecture.frag"],
        &[(
            "lecture.vert",
            "layout(location = 2) in vec3 inputNormal;",
            "layout(location = 2) in vec3 inputNormal;\nlayout(location = 3) in vec3 extra;",
        )],
    );
    assert_refused(
        &dir,
        &conformance(&dir, &port),
        &["lecture.vert: input location 3 (vec3 extra) is not provided: the vertex buffer has 0 inputPosition vec3, 1 inputTexCoord vec2, 2 inputNormal vec3"],
    );
    let out = conformance(&dir, &port);
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("the shaders do not keep the lecture's interface (lecture.vert, lecture.frag): 1 mismatch(es)"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
