//! Interval arithmetic over the Vulkan precision table: what every
//! conforming implementation may compute for an expression, not one answer.
//!
//! Each [`Iv`] bounds the real values an f32 computation may produce. An
//! operation takes the exact result over its input intervals, then widens
//! it by the bound the Vulkan spec gives that operation
//! (`appendices/spirvenv.adoc`, "Precision of core SPIR-V Instructions" and
//! "Precision of GLSL.std.450 Instructions", the single-precision column):
//!
//! | op | bound |
//! |---|---|
//! | add, sub, mul | correctly rounded: 1 ULP (the rounding mode is not fixed) |
//! | div | 2.5 ULP |
//! | inversesqrt | 2 ULP |
//! | sqrt | inherited from 1/inversesqrt |
//! | exp2 | 3 + 2·\|x\| ULP |
//! | log2 | 3 ULP outside [0.5, 2]; 2⁻²¹ absolute inside |
//! | pow, dot, length, normalize, reflect | inherited from their definitions |
//! | max, min, clamp | exact |
//!
//! Denormal results may be flushed to zero (the default without
//! `shaderDenormPreserveFloat32`), so an interval reaching into the
//! denormal range also holds 0.
//!
//! Reassociation and contraction (which the spec allows without
//! `NoContraction`) only remove roundings or reorder exact sums, which the
//! widening of every partial result by the ULP of the largest magnitude it
//! can reach covers.
//!
//! ## RelaxedPrecision: the half-precision column
//!
//! An operation the compiled SPIR-V decorates `RelaxedPrecision` (GLSL
//! `mediump`) gets the table's second column ([`with_relaxed`]; the kinds of
//! operation relaxed are read from the module by
//! [`crate::suite::relaxed_precision`]): ULPs of binary16 (2⁻¹⁰ relative),
//! each operand possibly rounded to binary16 first (one ULP), exp2 within
//! 1 + 2|x| ULP, log2 within 2⁻⁷ absolute inside [0.5, 2], division only for
//! |y| ∈ [2⁻¹⁴, 2¹⁴], and no bound at all for a value whose magnitude
//! reaches 2¹⁴ (SPIR-V §2.14: the minimum range is (−2¹⁴, 2¹⁴)). A composite
//! (dot, normalize, length, reflect, pow, sqrt) that is relaxed relaxes every
//! operation of the definition it inherits its precision from.
//!
//! ## The files
//!
//! - `precision.rs`: the kinds of operation ([`Op`]), which of them take the
//!   half-precision column ([`Relaxed`], [`with_relaxed`]), one ULP in each
//!   column;
//! - `iv.rs`: the interval type [`Iv`], its rounding and its scalar
//!   arithmetic, and the 8-bit codes an interval allows ([`allowed_codes`]);
//! - `vector.rs`: [`Iv3`] and the vector functions (`dot`, `normalize`,
//!   `safeNormalize`, `length`, `reflect`), the vertex stage's [`mat_vec`];
//! - `lecture.rs`: the twin of `glsl/lecture.frag` ([`lecture_frag`]);
//! - `model.rs`: the twin of the full model (`shade()` as [`model_shade`],
//!   `encode()` as [`model_encode`], `model.vert` as [`model_vert`]).
//!
//! Every item is used as `interval::…`: the files are this module's parts,
//! not APIs of their own.

pub mod conditioning;
mod iv;
mod lecture;
mod model;
mod precision;
mod vector;

pub use iv::{allowed_codes, input, Iv};
pub use lecture::lecture_frag;
pub use model::{
    model_color, model_encode, model_shade, model_shade_diagnosed, model_vert, LightZero,
};
pub use precision::{ulp, ulp_half, unit, with_relaxed, Op, Relaxed};
pub use vector::{
    add3, dot, length, mat_vec, neg3, normalize, point3, reflect, safe_normalize, sub3, sum_of, Iv3,
};

#[cfg(test)]
mod tests;
