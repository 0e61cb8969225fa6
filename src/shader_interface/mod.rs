//! The shader interface: what the GLSL, the Rust reference, the Vulkan flow
//! and the programs share, in a room below all of them.
//!
//! These are data, each laid out as a shader or an image holds it: the
//! uniform blocks ([`lecture_block`], [`model_blocks`]), the kinds of light
//! the shaders tell apart ([`light_kind`]) and the `SHADING` constant
//! ([`shading`]), a texture's description ([`texture`]), its rows as the
//! upload reads them ([`texel_rows`]) and its mip levels as the GPU built
//! them ([`mip_levels`]), and the sRGB curves both sides apply ([`srgb`]).
//! What each side does with them lives with that side: the lecture and the
//! model make their blocks from their parameters ([`crate::lecture::lighting`],
//! [`crate::model::blocks`]), the reference reads them
//! ([`crate::reference`]), and [`crate::vulkan`] uploads them without
//! knowing which program they came from. Nothing here imports a part above
//! it (`tests/architecture.rs`).

pub mod lecture_block;
pub mod light_kind;
pub mod mip_levels;
pub mod model_blocks;
pub mod shading;
pub mod srgb;
pub mod texel_rows;
pub mod texture;
