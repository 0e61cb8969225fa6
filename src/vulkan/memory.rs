//! Memory types: search by "contains the flags", never by equality.
//!
//! lavapipe has a single type that is DEVICE_LOCAL | HOST_VISIBLE |
//! HOST_COHERENT | HOST_CACHED, so asking for exactly HOST_VISIBLE would find
//! nothing, and excluding DEVICE_LOCAL for host memory would too.

use ash::vk;

use super::device::Device;
use crate::error::{Error, Result};

/// The index of the first memory type allowed by `type_bits` (from
/// `vkGet*MemoryRequirements`) whose flags contain `required`; the first one
/// that also contains `preferred` wins. `None` is an error for the caller,
/// never index 0.
#[must_use]
pub fn find_memory_type(
    properties: &vk::PhysicalDeviceMemoryProperties,
    type_bits: u32,
    required: vk::MemoryPropertyFlags,
    preferred: vk::MemoryPropertyFlags,
) -> Option<u32> {
    let types = &properties.memory_types[..properties.memory_type_count as usize];
    let allowed = |i: usize, flags: vk::MemoryPropertyFlags| {
        type_bits & (1 << i) != 0 && types[i].property_flags.contains(flags)
    };
    (0..types.len())
        .find(|&i| allowed(i, required | preferred))
        .or_else(|| (0..types.len()).find(|&i| allowed(i, required)))
        .map(|i| i as u32)
}

/// Allocates `requirements.size` bytes from a type containing `required`
/// (preferring `preferred`) and says which type it chose.
pub fn allocate(
    device: &Device,
    requirements: vk::MemoryRequirements,
    required: vk::MemoryPropertyFlags,
    preferred: vk::MemoryPropertyFlags,
    what: &str,
) -> Result<(vk::DeviceMemory, u32, vk::MemoryPropertyFlags)> {
    let index = find_memory_type(
        &device.memory_properties,
        requirements.memory_type_bits,
        required,
        preferred,
    )
    .ok_or_else(|| {
        Error::Unsupported(format!(
            "{}: no memory type for {what} contains {required:?} (allowed types {:#b})",
            device.physical.name, requirements.memory_type_bits
        ))
    })?;
    let flags = device.memory_properties.memory_types[index as usize].property_flags;
    let info = vk::MemoryAllocateInfo::default()
        .allocation_size(requirements.size)
        .memory_type_index(index);
    // SAFETY: valid device; the index was checked against the requirements.
    let memory = crate::trace::call(
        "vkAllocateMemory",
        format_args!(
            "{what}: {} bytes, memory type {index} {flags:?}",
            requirements.size
        ),
        || unsafe { device.device.allocate_memory(&info, None) },
    )
    .map_err(|result| Error::Vulkan {
        call: "vkAllocateMemory",
        result,
    })?;
    Ok((memory, index, flags))
}
