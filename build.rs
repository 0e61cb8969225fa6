//! Compiles every `glsl/*.vert` and `glsl/*.frag` to SPIR-V in `OUT_DIR` with
//! shaderc (built from source, so the glslang version, and with it the SPIR-V,
//! is pinned by Cargo.lock).
//!
//! `lecture.frag` becomes `lecture.frag.spv`. A line `// phongvk-variant: A B`
//! in a shader also compiles it with `-DA -DB` to `lecture.a-b.frag.spv`, so a
//! test-only variant shares every other line with the shader it checks.
//!
//! `#include "name.glsl"` pulls in a file beside the shader; such files are
//! not compiled on their own, and a change to one rebuilds every shader.
//!
//! A GLSL error stops the build with the compiler's `file:line: message`.
//!
//! It also lists the conformance catalog for the binary to embed
//! (`OUT_DIR/catalog.rs`, read by `src/suite/conformance/embedded.rs`):
//! every file under `tests/conformance/` and the models and textures of
//! `tests/scenes/` the cases name, so `phongvk conformance` runs anywhere.

use std::path::{Path, PathBuf};

// The same options as `phongvk conformance --shaders` compiles with.
#[path = "src/glsl_compiler.rs"]
mod glsl_compiler;
use glsl_compiler::stage_of;

fn main() {
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    println!("cargo:rerun-if-changed=glsl");

    let mut shaders: Vec<PathBuf> = std::fs::read_dir("glsl")
        .unwrap_or_else(|e| fail(&format!("glsl/: cannot list the shader folder: {e}")))
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| stage_of(p).is_some())
        .collect();
    shaders.sort();
    if shaders.is_empty() {
        fail("glsl/: no .vert or .frag shader found");
    }

    embed_catalog(&out_dir);

    let compiler = shaderc::Compiler::new()
        .unwrap_or_else(|e| fail(&format!("shaderc: cannot create a compiler: {e}")));
    for path in &shaders {
        println!("cargo:rerun-if-changed={}", path.display());
        let source = std::fs::read_to_string(path)
            .unwrap_or_else(|e| fail(&format!("{}: cannot read: {e}", path.display())));
        let file_name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        compile(
            &compiler,
            path,
            &source,
            &[],
            &out_dir.join(format!("{file_name}.spv")),
        );
        for variant in variants(&source) {
            let (stem, ext) = file_name.rsplit_once('.').unwrap_or((file_name, ""));
            let name = variant
                .iter()
                .map(|m| m.to_lowercase())
                .collect::<Vec<_>>()
                .join("-");
            let out = out_dir.join(format!("{stem}.{name}.{ext}.spv"));
            compile(&compiler, path, &source, &variant, &out);
        }
    }
}

/// Writes `OUT_DIR/catalog.rs`: `CATALOG`, each embedded file as its path
/// under `tests/` and its bytes. The path is `CARGO_MANIFEST_DIR` + the
/// relative path, joined when the crate compiles, not now: cargo reuses a
/// build script's output when the same target folder builds a checkout at
/// another path, and an absolute path written here would point at the
/// first checkout (found when CI's clone and this one shared a target).
fn embed_catalog(out_dir: &Path) {
    let mut files = Vec::new();
    for dir in ["conformance", "scenes/models", "scenes/textures"] {
        let dir = Path::new("tests").join(dir);
        println!("cargo:rerun-if-changed={}", dir.display());
        walk(&dir, &mut files);
    }
    files.sort();
    let mut rust = String::from(
        "/// The embedded catalog: (path under `tests/`, bytes), sorted.\n\
         pub const CATALOG: &[(&str, &[u8])] = &[\n",
    );
    for file in &files {
        let under_tests = file.strip_prefix("tests").unwrap_or(file);
        rust.push_str(&format!(
            "    ({:?}, include_bytes!(concat!(env!(\"CARGO_MANIFEST_DIR\"), {:?}))),\n",
            under_tests.to_string_lossy(),
            format!("/{}", file.to_string_lossy())
        ));
    }
    rust.push_str("];\n");
    let out = out_dir.join("catalog.rs");
    std::fs::write(&out, rust)
        .unwrap_or_else(|e| fail(&format!("{}: cannot write: {e}", out.display())));
}

/// Every file under `dir`, recursively.
fn walk(dir: &Path, files: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir)
        .unwrap_or_else(|e| fail(&format!("{}: cannot list: {e}", dir.display())));
    for entry in entries.filter_map(|e| e.ok()) {
        let path = entry.path();
        if path.is_dir() {
            println!("cargo:rerun-if-changed={}", path.display());
            walk(&path, files);
        } else {
            files.push(path);
        }
    }
}

/// Each `// phongvk-variant: A B` line: the macros of one variant.
fn variants(source: &str) -> Vec<Vec<String>> {
    source
        .lines()
        .filter_map(|line| line.trim().strip_prefix("// phongvk-variant:"))
        .map(|names| names.split_whitespace().map(str::to_string).collect())
        .collect()
}

fn compile(
    compiler: &shaderc::Compiler,
    path: &Path,
    source: &str,
    defines: &[String],
    out: &Path,
) {
    match glsl_compiler::compile(compiler, path, source, defines) {
        Ok(spirv) => std::fs::write(out, spirv)
            .unwrap_or_else(|e| fail(&format!("{}: cannot write: {e}", out.display()))),
        Err(e) => fail(&if defines.is_empty() {
            e
        } else {
            format!("{e}\n(variant -D{})", defines.join(" -D"))
        }),
    }
}

fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    std::process::exit(1);
}
