//! The Vulkan flow, one module per step (see the crate docs for the order).

pub mod barriers;
pub mod buffer;
pub mod commands;
pub mod descriptors;
pub mod device;
pub mod draw;
pub mod driver_filter;
pub mod image;
pub mod instance;
pub mod memory;
pub mod mesh_buffers;
pub mod offscreen;
pub mod physical_device;
pub mod pipeline;
pub mod shaders;
pub mod texture_image;
pub mod validation;
