//! `lecture_in_one_file`: the lecture's first panel (Blinn–Phong, s = 16, the
//! smooth 96 × 192 sphere) rendered with every Vulkan call in one file, in
//! the order they run, in the spirit of Sascha Willems' `renderheadless`.
//!
//! The main renderer spreads these calls over `src/vulkan/`, one module per
//! step; here nothing is hidden (no helper types, frame slots, taps or MSAA).
//! The library supplies only what is not Vulkan: the scene, its `Lecture`
//! uniform block and mesh, the SPIR-V build.rs compiled, the caption and the
//! PNG writer. `tests/one_file.rs` proves the image byte-identical to the
//! top-left panel of the main renderer's `lecture.png`.
//!
//! The steps, in order:
//!
//! 1. Load the Vulkan loader (`libvulkan.so.1`).
//! 2. The instance, Vulkan 1.3; with `PHONGVK_VALIDATION=1` the Khronos
//!    layer, synchronization validation and a debug messenger.
//! 3. The physical device: lavapipe (or the one `PHONGVK_DEVICE` names),
//!    checked for what this file uses.
//! 4. The logical device with those two features, and its queue.
//! 5. The command pool, its command buffer, and the fence of the submit.
//! 6. Four buffers and their memory: vertex, index, uniform, readback.
//! 7. Two images, their memory and views: colour and depth.
//! 8. The descriptor set layout, pipeline layout, descriptor pool and set.
//! 9. The shader modules and the graphics pipeline (dynamic rendering).
//! 10. Recording: barrier, rendering (clear, one indexed draw), barrier,
//!     copy to the readback buffer, barrier for the host.
//! 11. Submit, wait on the fence, read the pixels back.
//! 12. Teardown in reverse creation order (`Objects::drop`, also on error).
//! 13. On the CPU: the caption, the PNG, the validation verdict.
//!
//! Usage: `lecture_in_one_file [--width W] [--height H] [--output FILE]`;
//! the default 512 × 512 is the panel of the default job's 1024 × 1024.

use std::ffi::{c_char, c_void, CStr};
use std::mem::{offset_of, size_of, size_of_val};
use std::process::ExitCode;
use std::slice::from_ref;
use std::sync::{Mutex, PoisonError};

use ash::vk;

use phongvk::error::{RUNTIME_PACKAGES, VALIDATION_PACKAGE};
use phongvk::lecture::caption;
use phongvk::lecture::scene::Scene;
use phongvk::mesh::Vertex;
use phongvk::output::{self, PngColour, PngCompression};
use phongvk::vulkan::shaders::{LECTURE_FRAG, LECTURE_VERT};

const USAGE: &str = "usage: lecture_in_one_file [--width W] [--height H] [--output FILE]
  Renders the lecture's first panel (Blinn-Phong, s = 16) with every Vulkan call in one file.
  --width W, --height H  the panel's size (default 512 x 512: the default job's panel)
  --output FILE          the PNG to write (default lecture-panel.png)
  PHONGVK_VALIDATION=1   enable the Khronos validation layer; any message fails the run";

/// The lecture program's attachment formats (`src/vulkan/pipeline.rs`):
/// UNORM colour, because the shader applies the gamma itself.
const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

struct Args {
    width: u32,
    height: u32,
    output: String,
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(Some(args)) => args,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(message) => {
            eprintln!("error: {message}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The command line, by hand; `None` for `--help`.
fn parse_args(mut words: impl Iterator<Item = String>) -> Result<Option<Args>, String> {
    let mut args = Args {
        width: 512,
        height: 512,
        output: "lecture-panel.png".into(),
    };
    while let Some(flag) = words.next() {
        let mut value = || words.next().ok_or(format!("{flag} needs a value"));
        let mut side = || match value()?.parse::<u32>() {
            Ok(n @ 1..=32768) => Ok(n),
            _ => Err(format!("{flag} takes a whole number of pixels, 1..=32768")),
        };
        match flag.as_str() {
            "--width" => args.width = side()?,
            "--height" => args.height = side()?,
            "--output" => args.output = value()?,
            "-h" | "--help" => return Ok(None),
            _ => return Err(format!("unknown argument {flag:?}")),
        }
    }
    Ok(Some(args))
}

/// Every validation message; a static, so the callback needs no user data.
static MESSAGES: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// The debug messenger's callback: prints and keeps each message.
unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    _user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data for the duration of the call.
    let data = unsafe { &*data };
    let text = |s: Option<&CStr>| s.map_or(String::new(), |s| s.to_string_lossy().into_owned());
    let (id, message) = unsafe { (data.message_id_name_as_c_str(), data.message_as_c_str()) };
    // A loader notice at WARNING (exporting VK_INSTANCE_LAYERS makes one) is
    // the user's own setting, not a mistake: the library's one rule says so.
    if !phongvk::vulkan::validation::fails_the_run(severity, kind, &text(id)) {
        return vk::FALSE;
    }
    let line = format!("{severity:?} {kind:?} [{}] {}", text(id), text(message));
    eprintln!("[validation] {line}");
    MESSAGES
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .push(line);
    // FALSE: the call that triggered the message goes on (the spec's rule).
    vk::FALSE
}

/// An error that names the Vulkan call: "vkCreateBuffer: ERROR_OUT_OF_DEVICE_MEMORY".
fn failed(call: &'static str) -> impl Fn(vk::Result) -> String {
    move |result| format!("{call}: {result:?}")
}

fn run(args: &Args) -> Result<(), String> {
    let validate = std::env::var("PHONGVK_VALIDATION").is_ok_and(|v| v == "1");

    // What to draw, from the library. Panel 0 is the lecture scene's top-left
    // quarter, `width / 2` × `height / 2`: a scene of twice the size has the
    // W × H panel asked for, whose uniforms depend on its size only.
    let scene = Scene::lecture(2 * args.width, 2 * args.height).map_err(|e| e.to_string())?;
    let (mesh_index, block, viewport) = scene.draws()[0];
    let (panel, mesh) = (&scene.panels[0], &scene.meshes[mesh_index]);
    let extent = vk::Extent2D {
        width: viewport.width,
        height: viewport.height,
    };
    let [r, g, b] = scene.background.as_vec3().to_array();
    // The lecture program draws opaque: alpha 1 over the background.
    let clear_color = [r, g, b, 1.0];

    // 1. The loader. Declared before `o`, so it is unloaded after it.
    // SAFETY: loading libvulkan.so.1 runs its initialisers; the loader is
    // designed to be loaded so.
    let entry = unsafe { ash::Entry::load() }.map_err(|e| {
        format!("no Vulkan loader ({e}); install: apt-get install {RUNTIME_PACKAGES}")
    })?;
    // Every handle, null until created; dropping it destroys them (step 12).
    let mut o = Objects::default();

    // 2. The instance.
    // SAFETY (every `unsafe` of this step): plain queries, and create infos
    // whose pointers borrow locals that outlive the calls.
    let version = unsafe { entry.try_enumerate_instance_version() }
        .map_err(failed("vkEnumerateInstanceVersion"))?
        .unwrap_or(vk::API_VERSION_1_0);
    if version < vk::API_VERSION_1_3 {
        return Err(format!(
            "the Vulkan loader is older than 1.3 ({version:#x})"
        ));
    }
    let mut layers: Vec<*const c_char> = Vec::new();
    let mut extensions: Vec<*const c_char> = Vec::new();
    let mut sync_validation = false;
    if validate {
        let installed = unsafe { entry.enumerate_instance_layer_properties() }
            .map_err(failed("vkEnumerateInstanceLayerProperties"))?;
        if !installed
            .iter()
            .any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER))
        {
            return Err(format!(
                "PHONGVK_VALIDATION=1, but VK_LAYER_KHRONOS_validation is not installed; \
                 install: apt-get install {VALIDATION_PACKAGE}"
            ));
        }
        layers.push(VALIDATION_LAYER.as_ptr());
        extensions.push(ash::ext::debug_utils::NAME.as_ptr());
        // Synchronization validation (hazards between commands) is switched
        // on through VK_EXT_validation_features, which the layer provides.
        let layer_extensions =
            unsafe { entry.enumerate_instance_extension_properties(Some(VALIDATION_LAYER)) }
                .map_err(failed("vkEnumerateInstanceExtensionProperties"))?;
        sync_validation = layer_extensions
            .iter()
            .any(|e| e.extension_name_as_c_str() == Ok(ash::ext::validation_features::NAME));
        if sync_validation {
            extensions.push(ash::ext::validation_features::NAME.as_ptr());
        }
    }
    let app_info = vk::ApplicationInfo::default()
        .application_name(c"lecture_in_one_file")
        .api_version(vk::API_VERSION_1_3);
    // Warnings and errors of every type; info and verbose report normal operation.
    let messenger_info = || {
        vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(
                vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                    | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
            )
            .message_type(
                vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                    | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                    | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
            )
            .pfn_user_callback(Some(on_message))
    };
    let mut chained_messenger = messenger_info();
    let sync = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut validation_features =
        vk::ValidationFeaturesEXT::default().enabled_validation_features(&sync);
    let mut instance_info = vk::InstanceCreateInfo::default()
        .application_info(&app_info)
        .enabled_layer_names(&layers)
        .enabled_extension_names(&extensions);
    if validate {
        // Chained into the create info, the messenger also hears
        // vkCreateInstance and vkDestroyInstance, which no messenger object can.
        instance_info = instance_info.push_next(&mut chained_messenger);
        if sync_validation {
            instance_info = instance_info.push_next(&mut validation_features);
        }
    }
    let instance = unsafe { entry.create_instance(&instance_info, None) }
        .map_err(failed("vkCreateInstance"))?;
    o.instance = Some(instance.clone());
    if validate {
        let debug_utils = ash::ext::debug_utils::Instance::new(&entry, &instance);
        // SAFETY: the callback is a plain function that touches only `MESSAGES`.
        o.messenger = unsafe { debug_utils.create_debug_utils_messenger(&messenger_info(), None) }
            .map_err(failed("vkCreateDebugUtilsMessengerEXT"))?;
        o.debug_utils = Some(debug_utils);
    }

    // 3. The physical device: lavapipe (driverID MESA_LLVMPIPE), the main
    // renderer's default, whose results the tests were derived for; or, as
    // for the main binary, the one PHONGVK_DEVICE names: an index of
    // vkEnumeratePhysicalDevices, or part of the device's name.
    // SAFETY (this step): queries on handles this instance returned; the
    // `p_next` chains borrow locals.
    let wanted = std::env::var("PHONGVK_DEVICE")
        .ok()
        .map(|v| v.trim().to_lowercase())
        .filter(|v| !v.is_empty() && v != "lavapipe");
    let physical_devices = unsafe { instance.enumerate_physical_devices() }
        .map_err(failed("vkEnumeratePhysicalDevices"))?;
    let mut chosen = None;
    for (index, &candidate) in physical_devices.iter().enumerate() {
        let mut driver = vk::PhysicalDeviceDriverProperties::default();
        let mut properties2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
        unsafe { instance.get_physical_device_properties2(candidate, &mut properties2) };
        let properties = properties2.properties;
        let name = properties.device_name_as_c_str().unwrap_or_default();
        let picked = match &wanted {
            None => driver.driver_id == vk::DriverId::MESA_LLVMPIPE,
            Some(w) => w.parse::<usize>().map_or_else(
                |_| name.to_string_lossy().to_lowercase().contains(w.as_str()),
                |i| i == index,
            ),
        };
        if picked && chosen.is_none() {
            chosen = Some((candidate, properties));
        }
    }
    let (physical, properties) = chosen.ok_or(format!(
        "{} is not among the {} device(s); install: apt-get install {RUNTIME_PACKAGES}",
        wanted
            .as_deref()
            .map_or("lavapipe".to_string(), |w| format!("PHONGVK_DEVICE={w}")),
        physical_devices.len()
    ))?;
    if properties.api_version < vk::API_VERSION_1_3 {
        return Err("the device supports less than Vulkan 1.3".into());
    }
    // The two 1.3 features this file uses, checked before they are enabled.
    let mut supported13 = vk::PhysicalDeviceVulkan13Features::default();
    let mut features2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut supported13);
    unsafe { instance.get_physical_device_features2(physical, &mut features2) };
    if supported13.dynamic_rendering != vk::TRUE || supported13.synchronization2 != vk::TRUE {
        return Err("the device lacks dynamicRendering or synchronization2".into());
    }
    let queue_family = unsafe { instance.get_physical_device_queue_family_properties(physical) }
        .iter()
        .position(|family| family.queue_flags.contains(vk::QueueFlags::GRAPHICS))
        .ok_or("the device has no graphics queue")? as u32;
    // D32_SFLOAT is not guaranteed (D16_UNORM is); the main renderer checks it too.
    #[rustfmt::skip]
    let formats = [
        (COLOR_FORMAT, vk::FormatFeatureFlags::COLOR_ATTACHMENT),
        (DEPTH_FORMAT, vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT),
    ];
    for (format, feature) in formats {
        let supported = unsafe { instance.get_physical_device_format_properties(physical, format) };
        if !supported.optimal_tiling_features.contains(feature) {
            return Err(format!("{format:?} lacks {feature:?} in optimal tiling"));
        }
    }
    let limits = properties.limits;
    let max_side = limits
        .max_image_dimension2_d
        .min(limits.max_framebuffer_width)
        .min(limits.max_framebuffer_height);
    if extent.width.max(extent.height) > max_side {
        return Err(format!(
            "each side must be at most {max_side} (maxImageDimension2D)"
        ));
    }
    let memory_properties = unsafe { instance.get_physical_device_memory_properties(physical) };
    // The first memory type the resource allows whose flags contain
    // `required | preferred`, else `required`: flags are searched by
    // "contains", as lavapipe's one type has them all.
    let memory_type = |needs: vk::MemoryRequirements, required, preferred| {
        let types = &memory_properties.memory_types[..memory_properties.memory_type_count as usize];
        let fits = |i: usize, flags: vk::MemoryPropertyFlags| {
            needs.memory_type_bits & (1 << i) != 0 && types[i].property_flags.contains(flags)
        };
        (0..types.len())
            .find(|&i| fits(i, required | preferred))
            .or_else(|| (0..types.len()).find(|&i| fits(i, required)))
            .map(|i| i as u32)
            .ok_or(format!("no memory type contains {required:?}"))
    };

    // 4. The logical device, with dynamic rendering (no render pass or
    // framebuffer objects) and synchronization2 (barriers that name stage
    // and access together), and its one queue.
    let priorities = [1.0];
    let queue_info = vk::DeviceQueueCreateInfo::default()
        .queue_family_index(queue_family)
        .queue_priorities(&priorities);
    let mut enabled13 = vk::PhysicalDeviceVulkan13Features::default()
        .dynamic_rendering(true)
        .synchronization2(true);
    let device_info = vk::DeviceCreateInfo::default()
        .queue_create_infos(from_ref(&queue_info))
        .push_next(&mut enabled13);
    // SAFETY: the physical device belongs to this instance; the info borrows locals.
    let device = unsafe { instance.create_device(physical, &device_info, None) }
        .map_err(failed("vkCreateDevice"))?;
    o.device = Some(device.clone());
    // SAFETY: family `queue_family`, queue 0 was requested above.
    let queue = unsafe { device.get_device_queue(queue_family, 0) };

    // SAFETY (every `unsafe` from here on, unless it says otherwise): the
    // handles are alive (owned by `o`), the create infos borrow locals, and
    // nothing is in flight on the GPU until step 11.

    // 5. The command pool, one primary command buffer (freed with the pool)
    // and the fence the host waits on.
    let pool_info = vk::CommandPoolCreateInfo::default().queue_family_index(queue_family);
    o.command_pool = unsafe { device.create_command_pool(&pool_info, None) }
        .map_err(failed("vkCreateCommandPool"))?;
    let command_buffer_info = vk::CommandBufferAllocateInfo::default()
        .command_pool(o.command_pool)
        .level(vk::CommandBufferLevel::PRIMARY)
        .command_buffer_count(1);
    let cmd = unsafe { device.allocate_command_buffers(&command_buffer_info) }
        .map_err(failed("vkAllocateCommandBuffers"))?[0];
    o.fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) }
        .map_err(failed("vkCreateFence"))?;

    // 6. Four buffers, the same calls each: create, allocate, bind, and for
    // the inputs map + copy + unmap. HOST_VISIBLE | HOST_COHERENT memory
    // (the spec guarantees such a type): no flush or invalidate needed. Host
    // writes before vkQueueSubmit are visible to it: no barrier for inputs.
    // SAFETY: `Vertex` is repr(C) of f32s only, so all its bytes are initialised.
    let vertex_bytes: &[u8] = unsafe {
        std::slice::from_raw_parts(
            mesh.vertices.as_ptr().cast(),
            size_of_val(mesh.vertices.as_slice()),
        )
    };
    let index_bytes: Vec<u8> = mesh.indices.iter().flat_map(|i| i.to_ne_bytes()).collect();
    let index_count = mesh.indices.len() as u32;
    let pixel_bytes = u64::from(extent.width) * u64::from(extent.height) * 4;
    let host = vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
    let device_local = vk::MemoryPropertyFlags::DEVICE_LOCAL;
    #[rustfmt::skip]
    let buffers = [
        (&mut o.vertex, vk::BufferUsageFlags::VERTEX_BUFFER, device_local, Some(vertex_bytes)),
        (&mut o.index, vk::BufferUsageFlags::INDEX_BUFFER, device_local, Some(&index_bytes[..])),
        // One `Lecture` block (272 bytes, std140), at dynamic offset 0.
        (&mut o.uniform, vk::BufferUsageFlags::UNIFORM_BUFFER, device_local, Some(block.as_bytes())),
        // Cached memory makes the host's read of the result fast.
        (&mut o.readback, vk::BufferUsageFlags::TRANSFER_DST, vk::MemoryPropertyFlags::HOST_CACHED, None),
    ];
    for ((buffer, memory), usage, preferred, contents) in buffers {
        let size = contents.map_or(pixel_bytes, |bytes| bytes.len() as u64);
        let info = vk::BufferCreateInfo::default()
            .size(size)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        *buffer = unsafe { device.create_buffer(&info, None) }.map_err(failed("vkCreateBuffer"))?;
        let requirements = unsafe { device.get_buffer_memory_requirements(*buffer) };
        let allocate_info = vk::MemoryAllocateInfo::default()
            .allocation_size(requirements.size)
            .memory_type_index(memory_type(requirements, host, preferred)?);
        *memory = unsafe { device.allocate_memory(&allocate_info, None) }
            .map_err(failed("vkAllocateMemory"))?;
        unsafe { device.bind_buffer_memory(*buffer, *memory, 0) }
            .map_err(failed("vkBindBufferMemory"))?;
        if let Some(bytes) = contents {
            let mapped =
                unsafe { device.map_memory(*memory, 0, size, vk::MemoryMapFlags::empty()) }
                    .map_err(failed("vkMapMemory"))?;
            // SAFETY: the mapping covers `size` = `bytes.len()` bytes.
            unsafe {
                std::ptr::copy_nonoverlapping(bytes.as_ptr(), mapped.cast::<u8>(), bytes.len());
                device.unmap_memory(*memory);
            }
        }
    }

    // 7. The attachments, each 2D, one mip, layer and sample, optimal tiling
    // (the copy to a buffer reads any tiling), in device-local memory, with a
    // view. Colour is also the copy's source.
    #[rustfmt::skip]
    let images = [
        (&mut o.color, &mut o.color_view, COLOR_FORMAT, vk::ImageAspectFlags::COLOR,
         vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC),
        (&mut o.depth, &mut o.depth_view, DEPTH_FORMAT, vk::ImageAspectFlags::DEPTH,
         vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT),
    ];
    for ((image, memory), view, format, aspect, usage) in images {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(extent.into())
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        *image = unsafe { device.create_image(&info, None) }.map_err(failed("vkCreateImage"))?;
        let requirements = unsafe { device.get_image_memory_requirements(*image) };
        let allocate_info = vk::MemoryAllocateInfo::default()
            .allocation_size(requirements.size)
            .memory_type_index(memory_type(requirements, device_local, device_local)?);
        *memory = unsafe { device.allocate_memory(&allocate_info, None) }
            .map_err(failed("vkAllocateMemory"))?;
        unsafe { device.bind_image_memory(*image, *memory, 0) }
            .map_err(failed("vkBindImageMemory"))?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(*image)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(whole(aspect));
        *view = unsafe { device.create_image_view(&view_info, None) }
            .map_err(failed("vkCreateImageView"))?;
    }

    // 8. Set 0, binding 0: the `Lecture` block, read by both stages. It is a
    // *dynamic* uniform buffer, as in the lecture program, where each draw
    // picks its slot of one buffer with the offset given at bind time.
    let binding = vk::DescriptorSetLayoutBinding::default()
        .binding(0)
        .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
        .descriptor_count(1)
        .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT);
    let set_layout_info = vk::DescriptorSetLayoutCreateInfo::default().bindings(from_ref(&binding));
    o.set_layout = unsafe { device.create_descriptor_set_layout(&set_layout_info, None) }
        .map_err(failed("vkCreateDescriptorSetLayout"))?;
    let pipeline_layout_info =
        vk::PipelineLayoutCreateInfo::default().set_layouts(from_ref(&o.set_layout));
    o.pipeline_layout = unsafe { device.create_pipeline_layout(&pipeline_layout_info, None) }
        .map_err(failed("vkCreatePipelineLayout"))?;
    let pool_size = vk::DescriptorPoolSize {
        ty: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
        descriptor_count: 1,
    };
    let descriptor_pool_info = vk::DescriptorPoolCreateInfo::default()
        .max_sets(1)
        .pool_sizes(from_ref(&pool_size));
    o.descriptor_pool = unsafe { device.create_descriptor_pool(&descriptor_pool_info, None) }
        .map_err(failed("vkCreateDescriptorPool"))?;
    let set_info = vk::DescriptorSetAllocateInfo::default()
        .descriptor_pool(o.descriptor_pool)
        .set_layouts(from_ref(&o.set_layout));
    // Freed with its pool.
    let set = unsafe { device.allocate_descriptor_sets(&set_info) }
        .map_err(failed("vkAllocateDescriptorSets"))?[0];
    let uniform_info = vk::DescriptorBufferInfo {
        buffer: o.uniform.0,
        offset: 0,
        range: block.as_bytes().len() as u64,
    };
    let write = vk::WriteDescriptorSet::default()
        .dst_set(set)
        .dst_binding(0)
        .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
        .buffer_info(from_ref(&uniform_info));
    unsafe { device.update_descriptor_sets(from_ref(&write), &[]) };

    // 9. The very SPIR-V the main renderer embeds (glsl/lecture.{vert,frag}).
    // `read_spv` copies it into u32 words (`include_bytes!` is not aligned).
    for (module, spirv) in [
        (&mut o.vert_module, LECTURE_VERT),
        (&mut o.frag_module, LECTURE_FRAG),
    ] {
        let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv))
            .map_err(|e| format!("the embedded SPIR-V is invalid: {e}"))?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        *module = unsafe { device.create_shader_module(&info, None) }
            .map_err(failed("vkCreateShaderModule"))?;
    }
    let stage = |stage, module| {
        vk::PipelineShaderStageCreateInfo::default()
            .stage(stage)
            .module(module)
            .name(c"main")
    };
    let stages = [
        stage(vk::ShaderStageFlags::VERTEX, o.vert_module),
        stage(vk::ShaderStageFlags::FRAGMENT, o.frag_module),
    ];
    // Binding 0: interleaved `Vertex`es, 32 bytes: position, texCoord, normal.
    let vertex_binding = vk::VertexInputBindingDescription {
        binding: 0,
        stride: size_of::<Vertex>() as u32,
        input_rate: vk::VertexInputRate::VERTEX,
    };
    let attribute = |location, format, offset: usize| vk::VertexInputAttributeDescription {
        location,
        binding: 0,
        format,
        offset: offset as u32,
    };
    #[rustfmt::skip]
    let attributes = [
        attribute(0, vk::Format::R32G32B32_SFLOAT, offset_of!(Vertex, position)),
        attribute(1, vk::Format::R32G32_SFLOAT, offset_of!(Vertex, tex_coord)),
        attribute(2, vk::Format::R32G32B32_SFLOAT, offset_of!(Vertex, normal)),
    ];
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
        .vertex_binding_descriptions(from_ref(&vertex_binding))
        .vertex_attribute_descriptions(&attributes);
    let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
        .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    // Viewport and scissor are dynamic, as in the lecture program (whose
    // frames hold several panels); only their count is fixed here.
    let viewport_state = vk::PipelineViewportStateCreateInfo::default()
        .viewport_count(1)
        .scissor_count(1);
    // No culling: the sphere's back faces lie behind its front faces and
    // lose the depth test. The main renderer culls them (a closed mesh seen
    // from outside); tests/one_file.rs shows the pixels are the same.
    let rasterization = vk::PipelineRasterizationStateCreateInfo::default()
        .polygon_mode(vk::PolygonMode::FILL)
        .cull_mode(vk::CullModeFlags::NONE)
        .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
        .line_width(1.0);
    let multisample = vk::PipelineMultisampleStateCreateInfo::default()
        .rasterization_samples(vk::SampleCountFlags::TYPE_1);
    let depth_stencil = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(true)
        .depth_write_enable(true)
        .depth_compare_op(vk::CompareOp::LESS);
    // Opaque: no blending, every channel written.
    let blend_attachment = vk::PipelineColorBlendAttachmentState::default()
        .color_write_mask(vk::ColorComponentFlags::RGBA);
    let color_blend =
        vk::PipelineColorBlendStateCreateInfo::default().attachments(from_ref(&blend_attachment));
    let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    // Dynamic rendering: the attachment formats are named here instead of
    // in a render pass object.
    let color_formats = [COLOR_FORMAT];
    let mut rendering_formats = vk::PipelineRenderingCreateInfo::default()
        .color_attachment_formats(&color_formats)
        .depth_attachment_format(DEPTH_FORMAT);
    let pipeline_info = vk::GraphicsPipelineCreateInfo::default()
        .stages(&stages)
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&input_assembly)
        .viewport_state(&viewport_state)
        .rasterization_state(&rasterization)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth_stencil)
        .color_blend_state(&color_blend)
        .dynamic_state(&dynamic)
        .layout(o.pipeline_layout)
        .push_next(&mut rendering_formats);
    o.pipeline = unsafe {
        device.create_graphics_pipelines(vk::PipelineCache::null(), &[pipeline_info], None)
    }
    .map_err(|(_, result)| failed("vkCreateGraphicsPipelines")(result))?[0];

    // 10. Recording.
    let begin_info =
        vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    unsafe { device.begin_command_buffer(cmd, &begin_info) }
        .map_err(failed("vkBeginCommandBuffer"))?;
    // Before rendering: both attachments from UNDEFINED (the load ops clear
    // them anyway) to the layouts rendering requires. Nothing ran before, so
    // the source scope is empty (NONE, NONE); the destination is where the
    // clear and the writes happen: colour output, and the fragment tests
    // that read and write depth. (A renderer reusing the images waits here
    // for the last frame's copy and depth writes: src/vulkan/barriers.rs.)
    let before_rendering = [
        vk::ImageMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::NONE)
            .src_access_mask(vk::AccessFlags2::NONE)
            .dst_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
            .dst_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
            .old_layout(vk::ImageLayout::UNDEFINED)
            .new_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(o.color.0)
            .subresource_range(whole(vk::ImageAspectFlags::COLOR)),
        vk::ImageMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::NONE)
            .src_access_mask(vk::AccessFlags2::NONE)
            .dst_stage_mask(
                vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
                    | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
            )
            .dst_access_mask(
                vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ
                    | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
            )
            .old_layout(vk::ImageLayout::UNDEFINED)
            // Not DEPTH_ATTACHMENT_OPTIMAL, which needs separateDepthStencilLayouts.
            .new_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(o.depth.0)
            .subresource_range(whole(vk::ImageAspectFlags::DEPTH)),
    ];
    let dependency = vk::DependencyInfo::default().image_memory_barriers(&before_rendering);
    unsafe { device.cmd_pipeline_barrier2(cmd, &dependency) };

    let color_attachment = vk::RenderingAttachmentInfo::default()
        .image_view(o.color_view)
        .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::STORE)
        .clear_value(vk::ClearValue {
            color: vk::ClearColorValue {
                float32: clear_color,
            },
        });
    let depth_attachment = vk::RenderingAttachmentInfo::default()
        .image_view(o.depth_view)
        .image_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        // Depth is needed only while rendering; nothing reads it after.
        .store_op(vk::AttachmentStoreOp::DONT_CARE)
        .clear_value(vk::ClearValue {
            depth_stencil: vk::ClearDepthStencilValue {
                depth: 1.0,
                stencil: 0,
            },
        });
    let rendering_info = vk::RenderingInfo::default()
        .render_area(extent.into())
        .layer_count(1)
        .color_attachments(from_ref(&color_attachment))
        .depth_attachment(&depth_attachment);
    // The whole image, which is the panel (at 0, 0): origin top-left,
    // positive height, as the scene's projection expects (Vulkan's y is down).
    let vk_viewport = vk::Viewport {
        width: extent.width as f32,
        height: extent.height as f32,
        max_depth: 1.0,
        ..Default::default()
    };
    let scissor = vk::Rect2D::from(extent);
    unsafe {
        device.cmd_begin_rendering(cmd, &rendering_info);
        device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, o.pipeline);
        device.cmd_set_viewport(cmd, 0, &[vk_viewport]);
        device.cmd_set_scissor(cmd, 0, &[scissor]);
        // Dynamic offset 0: the one block at the start of the uniform buffer.
        device.cmd_bind_descriptor_sets(
            cmd,
            vk::PipelineBindPoint::GRAPHICS,
            o.pipeline_layout,
            0,
            &[set],
            &[0],
        );
        device.cmd_bind_vertex_buffers(cmd, 0, &[o.vertex.0], &[0]);
        device.cmd_bind_index_buffer(cmd, o.index.0, 0, vk::IndexType::UINT32);
        device.cmd_draw_indexed(cmd, index_count, 1, 0, 0, 0);
        device.cmd_end_rendering(cmd);
    }

    // After rendering: colour to TRANSFER_SRC_OPTIMAL, the layout the copy is
    // given; the copy reads what rendering wrote (read-after-write), so the
    // attachment writes are made visible to the copy's reads.
    let before_copy = vk::ImageMemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
        .src_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
        .dst_stage_mask(vk::PipelineStageFlags2::COPY)
        .dst_access_mask(vk::AccessFlags2::TRANSFER_READ)
        .old_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .new_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(o.color.0)
        .subresource_range(whole(vk::ImageAspectFlags::COLOR));
    let dependency = vk::DependencyInfo::default().image_memory_barriers(from_ref(&before_copy));
    unsafe { device.cmd_pipeline_barrier2(cmd, &dependency) };
    // The whole image into packed rows (row length and image height 0):
    // row y at byte y × width × 4, whatever the image's own row pitch.
    let region = vk::BufferImageCopy::default()
        .image_subresource(vk::ImageSubresourceLayers {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        })
        .image_extent(extent.into());
    unsafe {
        device.cmd_copy_image_to_buffer(
            cmd,
            o.color.0,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            o.readback.0,
            &[region],
        );
    }
    // After the copy: its writes made visible to the host's reads. The fence
    // alone does not (spec: synchronization-fences-devicewrites), and not
    // even validation reports this barrier missing.
    let before_host = vk::BufferMemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::COPY)
        .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
        .dst_stage_mask(vk::PipelineStageFlags2::HOST)
        .dst_access_mask(vk::AccessFlags2::HOST_READ)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(o.readback.0)
        .offset(0)
        .size(vk::WHOLE_SIZE);
    let dependency = vk::DependencyInfo::default().buffer_memory_barriers(from_ref(&before_host));
    unsafe { device.cmd_pipeline_barrier2(cmd, &dependency) };
    unsafe { device.end_command_buffer(cmd) }.map_err(failed("vkEndCommandBuffer"))?;

    // 11. Submit, wait, read back.
    let command_buffer_info = vk::CommandBufferSubmitInfo::default().command_buffer(cmd);
    let submit = vk::SubmitInfo2::default().command_buffer_infos(from_ref(&command_buffer_info));
    unsafe { device.queue_submit2(queue, &[submit], o.fence) }.map_err(failed("vkQueueSubmit2"))?;
    unsafe { device.wait_for_fences(&[o.fence], true, u64::MAX) }
        .map_err(failed("vkWaitForFences"))?;
    let mapped =
        unsafe { device.map_memory(o.readback.1, 0, pixel_bytes, vk::MemoryMapFlags::empty()) }
            .map_err(failed("vkMapMemory"))?;
    // SAFETY: the mapping covers `pixel_bytes` bytes, which the fence and the
    // barrier above made complete and visible; copied out before the unmap.
    let mut pixels =
        unsafe { std::slice::from_raw_parts(mapped.cast::<u8>(), pixel_bytes as usize) }.to_vec();
    unsafe { device.unmap_memory(o.readback.1) };

    // 12. Teardown: `Objects::drop` (below) destroys every handle in reverse
    // creation order, the instance last, so the messenger hears it all.
    drop(o);

    // 13. On the CPU: the caption, as the default job draws it into its
    // read-back frame; the PNG, tagged with the shader's gamma, written to a
    // temporary file and renamed.
    let at = caption::position(viewport);
    caption::draw(&mut pixels, extent.width, viewport, &panel.label, at);
    let path = std::path::Path::new(&args.output);
    output::write_png_tagged(
        path,
        extent.width,
        extent.height,
        &pixels,
        PngCompression::Fast,
        PngColour::Gamma(panel.lighting.screen_gamma),
    )
    .map_err(|e| e.to_string())?;
    let messages = MESSAGES.lock().unwrap_or_else(PoisonError::into_inner);
    if !messages.is_empty() {
        return Err(format!(
            "the validation layer reported {} message(s):\n{}",
            messages.len(),
            messages.join("\n")
        ));
    }
    let (w, h, label) = (extent.width, extent.height, &panel.label);
    println!(
        "wrote {}: {w}x{h}, the lecture's panel 0, {label:?}",
        path.display()
    );
    Ok(())
}

/// Mip 0, layer 0 of an image: all there is of these attachments.
fn whole(aspect: vk::ImageAspectFlags) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: aspect,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    }
}

/// Every handle the run creates, in creation order; null (or `None`) until
/// created. Freed memory and destroyed objects of a null handle are no-ops in
/// Vulkan, so a run that stopped half-way destroys exactly what it made.
#[derive(Default)]
struct Objects {
    instance: Option<ash::Instance>,
    debug_utils: Option<ash::ext::debug_utils::Instance>,
    messenger: vk::DebugUtilsMessengerEXT,
    device: Option<ash::Device>,
    command_pool: vk::CommandPool,
    fence: vk::Fence,
    vertex: (vk::Buffer, vk::DeviceMemory),
    index: (vk::Buffer, vk::DeviceMemory),
    uniform: (vk::Buffer, vk::DeviceMemory),
    readback: (vk::Buffer, vk::DeviceMemory),
    color: (vk::Image, vk::DeviceMemory),
    color_view: vk::ImageView,
    depth: (vk::Image, vk::DeviceMemory),
    depth_view: vk::ImageView,
    set_layout: vk::DescriptorSetLayout,
    pipeline_layout: vk::PipelineLayout,
    descriptor_pool: vk::DescriptorPool,
    vert_module: vk::ShaderModule,
    frag_module: vk::ShaderModule,
    pipeline: vk::Pipeline,
}

impl Drop for Objects {
    /// Step 12: exactly the reverse of the creation order above. (The shader
    /// modules could go as soon as the pipeline exists; they are kept to here
    /// so that this list is the creation order read backwards.)
    fn drop(&mut self) {
        // SAFETY: the device is idle first, so no submitted work uses any of
        // these; each handle was made by this device or instance and is
        // destroyed once. Memory is freed before the object bound to it is
        // destroyed, which Vulkan allows (the object is not used again).
        unsafe {
            if let Some(d) = &self.device {
                let _ = d.device_wait_idle();
                d.destroy_pipeline(self.pipeline, None);
                d.destroy_shader_module(self.frag_module, None);
                d.destroy_shader_module(self.vert_module, None);
                d.destroy_descriptor_pool(self.descriptor_pool, None); // frees the set
                d.destroy_pipeline_layout(self.pipeline_layout, None);
                d.destroy_descriptor_set_layout(self.set_layout, None);
                d.destroy_image_view(self.depth_view, None);
                d.free_memory(self.depth.1, None);
                d.destroy_image(self.depth.0, None);
                d.destroy_image_view(self.color_view, None);
                d.free_memory(self.color.1, None);
                d.destroy_image(self.color.0, None);
                for (buffer, memory) in [self.readback, self.uniform, self.index, self.vertex] {
                    d.free_memory(memory, None); // unmaps it, if an error left it mapped
                    d.destroy_buffer(buffer, None);
                }
                d.destroy_fence(self.fence, None);
                d.destroy_command_pool(self.command_pool, None); // frees the command buffer
                d.destroy_device(None);
            }
            if let Some(debug_utils) = &self.debug_utils {
                debug_utils.destroy_debug_utils_messenger(self.messenger, None);
            }
            if let Some(instance) = &self.instance {
                instance.destroy_instance(None);
            }
        }
    }
}
