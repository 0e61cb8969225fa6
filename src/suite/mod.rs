//! The conformance suite: verdicts on a frame, the catalog that runs them,
//! and the stress suite.
//!
//! - [`raster_verdict`]: every pixel against the reference rasterizer's
//!   coverage and the interval twin on its own interpolants (no taps);
//! - [`tap_verdict`]: the GPU's own fragment inputs (taps) against the twin;
//! - [`conformance`]: the catalog of cases under both verdicts, its reports;
//! - [`relaxed_precision`]: which operations a shader's SPIR-V relaxes;
//! - [`user_shaders`]: a user's own port, compiled at run time;
//! - [`interface`]: a port's interface against phongvk's, before anything runs;
//! - [`spirv_words`]: a SPIR-V module read into words and instructions, for both;
//! - [`stress`]: randomized scenes at the hazards of the formulas;
//! - [`planted`]: the shader variants with a bug planted that the self-tests run.

pub mod conformance;
pub mod interface;
pub mod mutation;
pub mod planted;
pub mod raster_verdict;
pub mod relaxed_precision;
pub mod spirv_words;
pub mod stress;
pub mod tap_verdict;
pub mod user_shaders;
