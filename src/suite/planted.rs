//! Shader variants with a bug planted on purpose, which only the suites'
//! self-tests run: the mutants a conformance case must catch, and the guards
//! of `glsl/model_lighting.glsl` taken out again, which the stress suite must
//! catch. `build.rs` compiles them beside the real shaders; the renderer
//! never loads them ([`crate::vulkan::shaders`] holds what it does).

/// A deliberately wrong variant of the model shaders, for the conformance
/// self-test: its name, what it breaks, its vertex and TAPS fragment SPIR-V.
pub struct Mutant {
    /// The macro, e.g. `MUTANT_EXPONENT`.
    pub name: &'static str,
    /// The bug it plants.
    pub bug: &'static str,
    /// Words the self-test's diagnosis must name for it (the operation).
    pub operation: &'static str,
    /// `model.vert` with `TAPS` and the macro.
    pub vertex: &'static [u8],
    /// `model.frag` with `TAPS` and the macro.
    pub fragment_taps: &'static [u8],
    /// `model.frag` with `DIAG` and the macro.
    pub fragment_diag: &'static [u8],
}

/// The SPIR-V build.rs wrote as `OUT_DIR/NAME` (NAME given in parts).
macro_rules! spv {
    ($($part:literal),+) => {
        include_bytes!(concat!(env!("OUT_DIR"), "/", $($part),+))
    };
}

macro_rules! mutant {
    ($name:literal, $file:literal, $bug:literal, $operation:literal) => {
        Mutant {
            name: $name,
            bug: $bug,
            operation: $operation,
            vertex: spv!("model.taps-", $file, ".vert.spv"),
            fragment_taps: spv!("model.taps-", $file, ".frag.spv"),
            fragment_diag: spv!("model.diag-", $file, ".frag.spv"),
        }
    };
}

/// A guard of `glsl/model_lighting.glsl` taken out again: the stress
/// suite's self-test must fail on the hazard it guards.
pub struct Unguarded {
    /// The macro, e.g. `UNGUARDED_POW`.
    pub name: &'static str,
    /// The guard it removes.
    pub guard: &'static str,
    /// `model.vert` with `TAPS` and the macro.
    pub vertex: &'static [u8],
    /// `model.frag` with `TAPS` and the macro.
    pub fragment_taps: &'static [u8],
}

macro_rules! unguarded {
    ($name:literal, $file:literal, $guard:literal) => {
        Unguarded {
            name: $name,
            guard: $guard,
            vertex: spv!("model.taps-", $file, ".vert.spv"),
            fragment_taps: spv!("model.taps-", $file, ".frag.spv"),
        }
    };
}

/// Every guard that has an `UNGUARDED_*` variant.
pub const UNGUARDED: &[Unguarded] = &[
    unguarded!(
        "UNGUARDED_POW",
        "unguarded_pow",
        "safePow: pow(0, 0) left to the driver"
    ),
    unguarded!(
        "UNGUARDED_ATTENUATION",
        "unguarded_attenuation",
        "the attenuation divisor not kept ≥ 1e-4"
    ),
    unguarded!(
        "UNGUARDED_NEGATIVE",
        "unguarded_negative",
        "the linear colour not clamped at 0 before the transfer"
    ),
];

/// Every mutant `glsl/model*.{vert,frag,glsl}` defines.
pub const MUTANTS: &[Mutant] = &[
    mutant!(
        "MUTANT_EXPONENT",
        "mutant_exponent",
        "Phong mode uses shininess instead of shininess/4",
        "pow(specAngle"
    ),
    mutant!(
        "MUTANT_NO_NORMALIZE",
        "mutant_no_normalize",
        "the interpolated normal is not renormalised",
        "normalize(normalInterp)"
    ),
    mutant!(
        "MUTANT_REFLECT_SIGN",
        "mutant_reflect_sign",
        "reflect(lightDir, N) instead of reflect(-lightDir, N)",
        "specAngle"
    ),
    mutant!(
        "MUTANT_MODELVIEW_NORMALS",
        "mutant_modelview_normals",
        "normals transformed by the modelview, not the normal matrix",
        "vertex shader outputs"
    ),
    mutant!(
        "MUTANT_NO_CLAMP",
        "mutant_no_clamp",
        "lambertian without max(…, 0)",
        "lambertian"
    ),
    mutant!(
        "MUTANT_GAMMA_TWICE",
        "mutant_gamma_twice",
        "gamma applied twice",
        "output encoding"
    ),
    mutant!(
        "MUTANT_ATTENUATION_DISTANCE",
        "mutant_attenuation_distance",
        "quadratic attenuation by distance, not distance²",
        "`attenuation`"
    ),
];
