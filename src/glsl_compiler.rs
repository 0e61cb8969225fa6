//! How phongvk compiles GLSL with shaderc: one set of options for
//! `build.rs`, which includes this file to embed `glsl/`, and for
//! `phongvk conformance --shaders`, which compiles a user's port at run time.
//!
//! Vulkan 1.3 SPIR-V from GLSL, warnings as errors, `#include "x.glsl"`
//! resolved beside the including file, each define as `-DNAME=1`. The file's
//! path is the input name, so glslang's messages read `path:line: message`.

use std::path::Path;

/// The shader stage a file's extension names (`.vert`, `.frag`).
#[must_use]
pub fn stage_of(path: &Path) -> Option<shaderc::ShaderKind> {
    match path.extension()?.to_str()? {
        "vert" => Some(shaderc::ShaderKind::Vertex),
        "frag" => Some(shaderc::ShaderKind::Fragment),
        _ => None,
    }
}

/// Compiles `source`, read from `path`, to SPIR-V bytes; an error is
/// glslang's message (or why the compile could not start).
pub fn compile(
    compiler: &shaderc::Compiler,
    path: &Path,
    source: &str,
    defines: &[String],
) -> Result<Vec<u8>, String> {
    let kind =
        stage_of(path).ok_or_else(|| format!("{}: not a .vert or .frag shader", path.display()))?;
    let mut options = shaderc::CompileOptions::new()
        .map_err(|e| format!("shaderc: cannot create options: {e}"))?;
    options.set_target_env(
        shaderc::TargetEnv::Vulkan,
        shaderc::EnvVersion::Vulkan1_3 as u32,
    );
    options.set_source_language(shaderc::SourceLanguage::GLSL);
    options.set_warnings_as_errors();
    options.set_include_callback(|name, _kind, from, _depth| {
        let dir = Path::new(from).parent().unwrap_or(Path::new("."));
        let included = dir.join(name);
        std::fs::read_to_string(&included)
            .map(|content| shaderc::ResolvedInclude {
                resolved_name: included.display().to_string(),
                content,
            })
            .map_err(|e| format!("{}: {e}", included.display()))
    });
    for name in defines {
        options.add_macro_definition(name, Some("1"));
    }
    let name = path.display().to_string();
    compiler
        .compile_into_spirv(source, kind, &name, "main", Some(&options))
        .map(|artifact| artifact.as_binary_u8().to_vec())
        .map_err(|e| format!("GLSL compile error:\n{e}"))
}
