//! The full model: the lecture's complete reflection model (many lights,
//! materials, flat / Gouraud / Phong shading, transfers, textures), with
//! `glsl/model_lighting.glsl` as its one GLSL implementation.
//!
//! - [`params`]: lights, materials, shadings, transfers and their limits;
//!   [`blocks`]: the std140 blocks the shaders read, made from them;
//! - [`scene`]: lights, materials and objects, prepared into per-draw blocks;
//!   [`scene_file`] reads a scene from TOML, and its textures
//!   ([`crate::shader_interface::texture`]);
//!   [`mtl_material`] an OBJ's MTL materials as the model's;
//! - [`alpha`]: coverage alpha, a transparent background, and the PNG's
//!   straight colour recovered from the resolve;
//! - [`render`]: one pipeline per variant the draws use, the draws, the frame;
//!   [`variant`]: what each pipeline is specialized on; `uniforms.rs`: the
//!   blocks of each frame in flight;
//! - [`batch`]: `render --frames N`, two frames in flight;
//! - [`implementation`]: the named model of a device's arithmetic the
//!   verdicts judge it by (from its `driverID`), or the spec's fallback;
//! - [`framing`]: bounding spheres and a camera fitted to them (`auto_frame`);
//!   [`blank_image`]: why an image came out empty, triangle by triangle, on the CPU.

pub mod alpha;
pub mod batch;
pub mod blank_image;
pub mod blocks;
pub mod framing;
pub mod implementation;
pub mod mtl_material;
pub mod params;
pub mod render;
pub mod scene;
pub mod scene_file;
mod uniforms;
mod uploads;
pub mod variant;
