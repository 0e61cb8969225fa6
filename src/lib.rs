//! # phongvk: the lecture's lighting on raw Vulkan, proven against Rust
//!
//! phongvk renders the lecture's Phong / Blinn–Phong shaders (`glsl/`)
//! offscreen on lavapipe, Mesa's CPU Vulkan driver, and checks every pixel
//! against a Rust twin of the same shaders ([`reference`](mod@reference)). The code is meant
//! to be read: each module below is one step of the Vulkan flow, in the order
//! the renderer runs them, and `phongvk --trace` prints the same steps as they
//! happen, with their times.
//!
//! ## The flow
//!
//! 0. **Shaders at build time.** `build.rs` compiles `glsl/lecture.vert` and
//!    `glsl/lecture.frag` (and its `TAPS` variant) to SPIR-V with shaderc;
//!    [`vulkan::shaders`] embeds the words in the binary.
//! 1. **Instance.** [`vulkan::instance`]: load `libvulkan.so.1`, create a
//!    Vulkan 1.3 instance with no surface extensions, with the Khronos
//!    validation layer, synchronization validation and a debug messenger
//!    ([`vulkan::validation`]) when asked for.
//! 2. **Physical device.** [`vulkan::physical_device`]: list the devices and
//!    choose one explicitly (lavapipe by default).
//! 3. **Logical device and queue.** [`vulkan::device`]: one graphics queue;
//!    `dynamicRendering` and `synchronization2` checked, then enabled.
//! 4. **Attachments.** [`vulkan::image`]: colour (R8G8B8A8_UNORM, or
//!    R32G32B32A32_SFLOAT for float output and the taps) and depth
//!    (D32_SFLOAT) images in device-local memory, found by
//!    [`vulkan::memory`] with "contains the flags".
//! 5. **Vertex and index buffers.** [`vulkan::mesh_buffers`] over
//!    [`vulkan::buffer`]: the [`mesh`] copied into mapped host-visible memory.
//! 6. **Pipeline.** [`vulkan::pipeline`]: shader modules, the descriptor set
//!    layout of the `Lecture` uniform block, the pipeline layout and the
//!    graphics pipeline. [`vulkan::descriptors`] holds one uniform block per
//!    draw behind a dynamic offset.
//! 7. **Record.** [`vulkan::draw`] records the draws of a program (bind
//!    pipeline, viewport, descriptor set with the draw's offset, buffers,
//!    `vkCmdDrawIndexed`) inside the rendering scope that
//!    [`vulkan::offscreen`] records into the command buffer of
//!    [`vulkan::commands`]: barrier to attachment layouts, begin rendering
//!    (clear), one draw per object, end rendering, barrier to
//!    TRANSFER_SRC, copy every attachment to its readback buffer, buffer
//!    barrier TRANSFER_WRITE → HOST_READ. Every barrier is a named function in
//!    [`vulkan::barriers`] that says why it is needed.
//! 8. **Submit and wait** on a fence.
//! 9. **Read back.** Map, invalidate if the memory is not coherent, and copy
//!    the packed rows out; row 0 is the top of the picture. [`output`] writes
//!    the PNG or EXR atomically.
//! 10. **Tear down.** Every Vulkan object is owned by the Rust type that created
//!     it and destroyed by its `Drop`, in reverse creation order; children hold
//!     an `Arc` of the device, which holds the instance, so nothing outlives
//!     its parent.
//!
//! **Dynamic rendering, not a render pass.** A one-pass offscreen render
//! gains nothing from `VkRenderPass`/`VkFramebuffer` objects; without them
//! the attachment formats are named once in the pipeline and the attachments
//! once at `vkCmdBeginRendering`, and every layout change is an explicit
//! barrier a student can read, instead of a subpass dependency.
//!
//! ## Around the flow
//!
//! - [`transform`]: the conventions (right-handed, camera looks down −Z,
//!   Vulkan Y-down clip space, pixel centres at +0.5) and the camera, model and
//!   normal matrices, all in f64.
//! - [`lighting`]: the lecture's constants as parameters, and the std140
//!   `Lecture` block.
//! - [`mesh`]: the UV sphere, the cube, OBJ files.
//! - [`scene`]: what to draw, including the lecture's comparison panels;
//!   [`render`] turns a scene into a frame.
//! - [`reference`](mod@reference): the shaders' Rust twin; [`cross_check`]: the GPU against it.
//!
//! ## The whole lecture: the full model
//!
//! The same flow runs a second program, the lecture's complete reflection
//! model (many lights, materials, flat / Gouraud / Phong shading, transfers):
//!
//! - [`model`]: the model written out, its parameters and its std140 blocks;
//!   `glsl/model_lighting.glsl` is its one GLSL implementation, included by
//!   `glsl/model.vert` (flat, Gouraud) and `glsl/model.frag` (Phong).
//! - [`model_scene`]: lights, materials and objects; [`scene_file`] reads
//!   them from TOML; [`model_render`] builds one pipeline per shading used
//!   (a specialization constant) and draws with per-draw culling state.
//! - [`texture`] loads and decodes diffuse textures; [`vulkan::texture_image`]
//!   uploads them through a staging buffer and builds their mipmaps with
//!   `vkCmdBlitImage` (every barrier of the upload is in [`vulkan::barriers`]).
//! - [`reference::model`] and [`reference::texture`] are the twins of the
//!   shaders and the sampler; [`model_check`] is the cross-check on the GPU's
//!   own fragment inputs (taps).
//! - [`reference::raster`] is a reference rasterizer (coverage within the
//!   rounding of the snapped vertices, the top-left rule, 4× sample
//!   positions, depth, interpolants with their bounds); [`raster_check`] is
//!   the verdict that needs no taps: every pixel against the coverage and the
//!   interval twin on the reference's own interpolants.
//! - [`conformance`] runs the catalog of cases under both verdicts;
//!   [`relaxed_precision`] reads which operations a shader's SPIR-V relaxes
//!   (the interval twin then takes the half-precision column for them);
//!   [`user_shaders`] compiles a user's own port at run time (`--shaders`).
//! - [`stress`] draws randomized scenes at the hazards of the formulas (the
//!   guards of `glsl/model_lighting.glsl`) and judges each finite, within its
//!   derived bound, and stable under a tiny perturbation.
//!
//! Both programs share [`vulkan::offscreen`] (attachments, barriers, copies,
//! readback), [`vulkan::pipeline`], [`vulkan::descriptors`] and
//! [`vulkan::draw`]; [`render`] is the lecture program.
//! - [`batch`]: `render --frames N`, two frames in flight and PNG encoders
//!   on worker threads ([`output::PngCompression`]).
//! - [`bench`](mod@bench): run time against error, with an f64 ray-cast ground truth,
//!   the constant-colour floor and the Pareto frontier; [`plot`] draws it.
//! - [`trace`]: `--trace`. [`error`]: one error type that names what failed.

pub mod bench;
pub mod error;
pub mod glsl_compiler;
pub mod lecture;
pub mod mesh;
pub mod model;
pub mod output;
pub mod reference;
pub mod suite;
pub mod trace;
pub mod transform;
pub mod vulkan;

pub use error::{Error, Result};
