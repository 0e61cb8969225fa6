//! # phongvk: the lecture's lighting on raw Vulkan, proven against Rust
//!
//! phongvk renders the lecture's Phong / Blinn–Phong shaders (`glsl/`)
//! offscreen on lavapipe, Mesa's CPU Vulkan driver, and checks every pixel
//! against a Rust twin of the same shaders ([`reference`](mod@reference)). The code is meant
//! to be read: each module below is one step of the Vulkan flow, in the order
//! the default job runs them, and `phongvk --trace` prints every Vulkan call
//! of those steps in the same order as they happen, each with its time, its
//! parameters' essentials and the source line that made it.
//!
//! ## The flow
//!
//! 0. **Shaders at build time.** `build.rs` compiles `glsl/lecture.vert` and
//!    `glsl/lecture.frag` (and its `TAPS` variant) to SPIR-V with shaderc;
//!    [`vulkan::shaders`] embeds the words in the binary.
//! 1. **Instance.** [`vulkan::instance`]: load `libvulkan.so.1`, create a
//!    Vulkan 1.3 instance with no surface extensions, with the Khronos
//!    validation layer, synchronization validation and a debug messenger
//!    ([`vulkan::validation`]) when asked for. For the default device the
//!    loader opens lavapipe's driver alone ([`vulkan::driver_filter`]).
//!    Trace: `load libvulkan.so.1`, `vkEnumerateInstanceVersion`,
//!    `vkEnumerateInstanceExtensionProperties`, `vkEnumerateInstanceLayerProperties`,
//!    `vkCreateInstance`, `vkCreateDebugUtilsMessengerEXT`.
//! 2. **Physical device.** [`vulkan::physical_device`]: list the devices,
//!    read each one's properties, features and queue families, and choose
//!    one explicitly (lavapipe by default). Trace: `vkEnumeratePhysicalDevices`,
//!    `vkGetPhysicalDeviceProperties2`, `vkGetPhysicalDeviceFeatures2`,
//!    `vkGetPhysicalDeviceQueueFamilyProperties`.
//! 3. **Logical device and queue.** [`vulkan::device`]: one graphics queue;
//!    `dynamicRendering` and `synchronization2` checked, then enabled
//!    (no optional feature: the taps name a fragment's triangle with a flat
//!    integer, not `gl_PrimitiveID`); the memory types.
//!    Trace: `vkCreateDevice`, `vkGetDeviceQueue`, `vkGetPhysicalDeviceMemoryProperties`.
//! 4. **The frame: attachments, command buffer, readback.**
//!    [`vulkan::offscreen`] creates the colour (R8G8B8A8_UNORM, or
//!    R32G32B32A32_SFLOAT for float output and the taps) and depth
//!    (D32_SFLOAT) images of [`vulkan::image`] in device-local memory, found
//!    by [`vulkan::memory`] with "contains the flags"; then the command pool,
//!    command buffer and fence of [`vulkan::commands`], and a host-visible
//!    readback buffer per colour attachment ([`vulkan::buffer`]), mapped once.
//!    A single render has one of each; only `render --frames N` adds a second
//!    command buffer and readback set. Trace: `colour attachment`,
//!    `depth attachment`, `vkCreateCommandPool`, `vkAllocateCommandBuffers`,
//!    `vkCreateFence`, `readback buffer`.
//! 5. **Pipeline.** [`vulkan::pipeline`]: the descriptor set layout of the
//!    `Lecture` uniform block, the pipeline layout, the formats checked, the
//!    shader modules ([`vulkan::shaders`]) and the graphics pipeline; the
//!    modules are destroyed as soon as the pipeline exists.
//!    Trace: `vkCreateDescriptorSetLayout`, `vkCreatePipelineLayout`,
//!    `vkGetPhysicalDeviceFormatProperties`, `vkCreateShaderModule`,
//!    `vkCreateGraphicsPipelines`, `vkDestroyShaderModule`.
//! 6. **Uniform blocks.** [`vulkan::descriptors`]: one `Lecture` block per
//!    draw in one buffer, behind a dynamic offset, and the descriptor pool
//!    and set that point at it. Trace: `Lecture block`, `vkCreateDescriptorPool`,
//!    `vkAllocateDescriptorSets`, `vkUpdateDescriptorSets`.
//! 7. **Vertex and index buffers.** [`vulkan::mesh_buffers`] over
//!    [`vulkan::buffer`]: the [`mesh`] copied into mapped host-visible memory.
//!    Trace: `vertex buffer`, `index buffer`.
//! 8. **Record.** [`vulkan::offscreen`] records the frame into the command
//!    buffer, and [`vulkan::draw`] the draws inside it: begin the command
//!    buffer, barrier to attachment layouts (the first frame waits on
//!    nothing, and says so), begin rendering (clear), per object bind the
//!    pipeline, set viewport, scissor and culling, bind the descriptor set
//!    at the draw's offset and the buffers, `vkCmdDrawIndexed`; end
//!    rendering, barrier to TRANSFER_SRC, copy every attachment to its
//!    readback buffer, buffer barrier TRANSFER_WRITE → HOST_READ. Every
//!    barrier is a named function in [`vulkan::barriers`] that says why it
//!    is needed. Trace: `vkBeginCommandBuffer`, `vkCmd`, `record frame`.
//! 9. **Submit and wait**: end the command buffer, submit it, wait on the
//!    fence and reset it. Trace: `vkEndCommandBuffer`, `vkQueueSubmit2`,
//!    `vkWaitForFences`, `vkResetFences`.
//! 10. **Read back.** The readback buffers stay mapped: invalidate if the
//!     memory is not coherent, and copy the packed rows out; row 0 is the top
//!     of the picture. [`output`] writes the PNG or EXR atomically.
//!     Trace: `read back`, `vkInvalidateMappedMemoryRanges`.
//! 11. **Tear down.** Every Vulkan object is owned by the Rust type that created
//!     it and destroyed by its `Drop`, in reverse creation order; children hold
//!     an `Arc` of the device, which holds the instance, so nothing outlives
//!     its parent. Trace: `vkUnmapMemory`, `vkFreeMemory`, `vkDestroyBuffer`,
//!     `vkDestroyDescriptorPool`, `vkDestroyPipeline`, `vkDestroyDescriptorSetLayout`,
//!     `vkDestroyImage`, `vkDestroyFence`, `vkDestroyCommandPool`,
//!     `vkDeviceWaitIdle`, `vkDestroyDevice`, `vkDestroyDebugUtilsMessengerEXT`,
//!     `vkDestroyInstance`, `teardown`.
//!
//! `phongvk --trace` prints every Vulkan call the run makes, one line each
//! with the source line that made it. `tests/trace_order.rs` runs the
//! default job with `--trace` and checks that every call in it carries a
//! mark of some step above, that the first line of each step's marks comes
//! in this order, and that everything created is destroyed. The same flow
//! with every call in one file, for reading first:
//! `src/bin/lecture_in_one_file.rs`.
//!
//! **Dynamic rendering, not a render pass.** A one-pass offscreen render
//! gains nothing from `VkRenderPass`/`VkFramebuffer` objects; without them
//! the attachment formats are named once in the pipeline and the attachments
//! once at `vkCmdBeginRendering`, and every layout change is an explicit
//! barrier a student can read, instead of a subpass dependency.
//!
//! ## The house
//!
//! phongvk has three uses — the offscreen render binary, the conformance
//! suite, the teaching reference — over one Vulkan flow and one Rust
//! reference. Each part is a folder, and the parts stand in layers: each
//! takes only from the layers below it, never from one beside or above it,
//! and inside each folder no two files or folders take from each other
//! (`tests/architecture.rs` holds the code to it). From the bottom up:
//!
//! 1. **What every part reports through.** [`trace`]: `--trace`;
//!    [`warning`]: what a reader or a render had to guess or drop (one line
//!    each on stderr, an error under `--strict`).
//! 2. **[`mesh`]**: the UV sphere, the cube and the grid, normals,
//!    closedness, and the OBJ/MTL reader with its error locator; then
//!    [`error`], one error type that names what failed.
//! 3. **Conventions, files and the shader interface.** [`transform`]: the
//!    conventions (right-handed, camera looks down −Z, Vulkan Y-down clip
//!    space, pixel centres at +0.5), the camera, model and normal matrices,
//!    all in f64, and the frustum and back-face skips they allow
//!    ([`transform::visibility`]). [`output`]: PNG and EXR, written
//!    atomically. [`glsl_compiler`]: shaderc, for `build.rs` and for
//!    `--shaders`. **[`shader_interface`]**: what the GLSL, the twins, the
//!    flow and the programs share — the uniform blocks
//!    ([`shader_interface::lecture_block`], [`shader_interface::model_blocks`]),
//!    the light kinds ([`shader_interface::light_kind`]), the `SHADING`
//!    constant, a texture's description, its rows and mip levels
//!    ([`shader_interface::texture`], [`shader_interface::texel_rows`],
//!    [`shader_interface::mip_levels`]) and the sRGB curves.
//! 4. **[`vulkan`]**: the flow above, one module per step — the teaching
//!    reference's spine, shared by both programs; it records what it is
//!    given and knows neither program. Beside it, **[`reference`](mod@reference):
//!    the Rust twins**, which know the GLSL and not the programs: the shaders
//!    line by line in f64 ([`reference::fragment`], [`reference::vertex`],
//!    [`reference::model`]), the sampler ([`reference::texture`]) and the
//!    level of detail the spec lets it use ([`reference::lod`]), the interval
//!    twin that bounds what a conformant driver may compute
//!    ([`reference::interval`]), and a reference rasterizer
//!    ([`reference::raster`]: coverage within the rounding of the snapped
//!    vertices, the top-left rule, 4× sample positions, depth, interpolants
//!    with their bounds).
//! 5. **[`pixels`]**: a frame's pixels as the checks read them
//!    ([`pixels::codes`], Vulkan's UNORM rule) and what a check reports of
//!    one that failed ([`pixels::failure`]).
//! 6. **[`lecture`]: the lecture program.** The lecture's own shaders, one
//!    light: [`lecture::lighting`] its constants (and the block made from
//!    them), [`lecture::scene`] what to draw (the comparison panels
//!    included), [`lecture::render`] the scene on the flow,
//!    [`lecture::cross_check`] every pixel against the twin,
//!    [`lecture::caption`] the panels' captions.
//! 7. **[`model`]: the full model.** The lecture's complete reflection model
//!    (many lights, materials, flat / Gouraud / Phong shading, transfers,
//!    textures); `glsl/model_lighting.glsl` is its one GLSL implementation,
//!    included by `glsl/model.vert` (flat, Gouraud) and `glsl/model.frag`
//!    (Phong). [`model::params`] its parameters, [`model::blocks`] the std140
//!    blocks made from them, [`model::scene`] lights, materials and objects,
//!    [`model::scene_file`] the TOML reader, [`model::render`] one pipeline
//!    per variant the draws use ([`model::variant`]), [`model::batch`]
//!    `render --frames N` with two frames in flight, [`model::blank_image`]
//!    why an image came out empty.
//! 8. **[`suite`]: the conformance suite.** Two verdicts on a frame —
//!    [`suite::raster_verdict`] (every pixel against the reference's coverage
//!    and the interval twin, no taps) and [`suite::tap_verdict`] (the GPU's own
//!    fragment inputs) — the catalog that runs them ([`suite::conformance`],
//!    built into the binary, held to a driver's baseline of expected failures:
//!    [`suite::conformance::baseline`]),
//!    RelaxedPrecision read from SPIR-V ([`suite::relaxed_precision`]), a
//!    user's own port ([`suite::user_shaders`]), mutants of either that measure
//!    the suite's teeth ([`suite::mutation`]), and randomized scenes at the
//!    hazards of the formulas ([`suite::stress`]). Where a pixel passes the raster
//!    verdict is one named rule: [`suite::raster_verdict::pass_rule`].
//!    Beside it, **[`bench`](mod@bench)**: run time against error, with an f64
//!    ray-cast ground truth, the constant-colour floor, the Pareto frontier
//!    and its plot.
//!
//! The command line (`src/main.rs` and `src/cli/`, one file per concern:
//! `src/cli/render/` holds `render`'s arguments, the flags beside a scene
//! file, the scene the flags build, and the render itself) is the binary's,
//! not the library's, and stands on all of it.

pub mod bench;
pub mod error;
pub mod glsl_compiler;
pub mod lecture;
/// The manual: a table of contents, then one documentation module a chapter.
pub mod manual;
pub mod mesh;
pub mod model;
pub mod output;
pub mod pixels;
pub mod reference;
pub mod shader_interface;
pub mod suite;
pub mod trace;
pub mod transform;
pub mod vulkan;
pub mod warning;

pub use error::{Error, Result};
