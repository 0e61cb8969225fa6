//! Buffers in host-visible memory, mapped for their whole life: the vertex,
//! index and uniform data the host writes, and the readback buffers it reads.
//!
//! Host-visible memory keeps the flow short (no staging copy for a few
//! kilobytes of vertices). On a device without DEVICE_LOCAL | HOST_VISIBLE
//! memory the vertex data stays in host memory, which is legal and only
//! slower; `--trace` shows the type chosen.

use std::sync::Arc;

use ash::vk;

use super::device::Device;
use super::memory;
use crate::error::{Error, Result, VkResultExt};
use crate::trace;

/// A buffer, its memory and the mapping of that memory.
pub struct Buffer {
    /// The buffer handle.
    pub buffer: vk::Buffer,
    /// Its size in bytes.
    pub size: vk::DeviceSize,
    memory: vk::DeviceMemory,
    mapped: *mut u8,
    coherent: bool,
    /// What it is for, as the trace and the errors name it.
    name: String,
    device: Arc<Device>,
}

// SAFETY: `mapped` is the host mapping of memory this buffer alone owns,
// valid until it is dropped, and reached only through `&self`/`&mut self`;
// Vulkan handles are not tied to the thread that made them. So a buffer may
// move to another thread with its owner (a renderer made on a second thread
// while the mesh is read, `cli/render/mod.rs`). It is not `Sync`: two threads
// writing one mapping at once would race.
unsafe impl Send for Buffer {}

impl Buffer {
    /// `vkCreateBuffer` + `vkAllocateMemory` (HOST_VISIBLE, preferring
    /// `preferred`) + `vkBindBufferMemory` + `vkMapMemory`.
    pub fn new(
        device: &Arc<Device>,
        size: vk::DeviceSize,
        usage: vk::BufferUsageFlags,
        preferred: vk::MemoryPropertyFlags,
        what: &str,
    ) -> Result<Self> {
        // Refused before anything is allocated, with the limit named: a
        // huge mesh must not end in an out-of-memory error of some later call.
        let largest = device.largest_heap();
        if size > largest {
            return Err(Error::InvalidParameter(format!(
                "{what}: {} MiB exceed the largest memory heap of {}, {} MiB",
                size >> 20,
                device.physical.name,
                largest >> 20
            )));
        }
        let d = &device.device;
        let info = vk::BufferCreateInfo::default()
            .size(size.max(1))
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid device and create info.
        let buffer = trace::call(
            "vkCreateBuffer",
            format_args!("{what}: {size} B, {usage:?}"),
            || unsafe { d.create_buffer(&info, None) },
        )
        .vk("vkCreateBuffer")?;
        let requirements = trace::call("vkGetBufferMemoryRequirements", what, || unsafe {
            d.get_buffer_memory_requirements(buffer)
        });
        let (memory, _, flags) = match memory::allocate(
            device,
            requirements,
            vk::MemoryPropertyFlags::HOST_VISIBLE,
            preferred,
            what,
        ) {
            Ok(m) => m,
            Err(e) => {
                trace::call("vkDestroyBuffer", what, || unsafe {
                    d.destroy_buffer(buffer, None)
                });
                return Err(e);
            }
        };
        // From here on, `Drop` cleans up whatever was created.
        let mut this = Buffer {
            buffer,
            size,
            memory,
            mapped: std::ptr::null_mut(),
            coherent: flags.contains(vk::MemoryPropertyFlags::HOST_COHERENT),
            name: what.to_owned(),
            device: Arc::clone(device),
        };
        trace::call("vkBindBufferMemory", what, || unsafe {
            d.bind_buffer_memory(buffer, memory, 0)
        })
        .vk("vkBindBufferMemory")?;
        // Mapped once, for the buffer's whole life.
        this.mapped = trace::call(
            "vkMapMemory",
            format_args!("{what}: the whole buffer, kept mapped"),
            || unsafe { d.map_memory(memory, 0, vk::WHOLE_SIZE, vk::MemoryMapFlags::empty()) },
        )
        .vk("vkMapMemory")?
        .cast::<u8>();
        Ok(this)
    }

    /// Copies `bytes` to `offset` and, for non-coherent memory, flushes the
    /// whole mapping so the device sees the write at the next submit.
    pub fn write(&mut self, offset: vk::DeviceSize, bytes: &[u8]) -> Result<()> {
        self.write_with(offset, bytes.len(), |mapped| {
            mapped.copy_from_slice(bytes);
            Ok(())
        })
    }

    /// Lets `fill` write `len` bytes at `offset` straight into the mapping
    /// (a texture band decoded in place, no copy on the host) and, for
    /// non-coherent memory, flushes the mapping after.
    pub fn write_with(
        &mut self,
        offset: vk::DeviceSize,
        len: usize,
        fill: impl FnOnce(&mut [u8]) -> Result<()>,
    ) -> Result<()> {
        assert!(
            offset + len as u64 <= self.size,
            "write past the end of the buffer"
        );
        // SAFETY: the range was checked against the mapped size; the caller
        // waited for every submit that read this buffer; `&mut self` keeps
        // every other view of the mapping away while `fill` runs.
        let bytes =
            unsafe { std::slice::from_raw_parts_mut(self.mapped.add(offset as usize), len) };
        fill(bytes)?;
        if !self.coherent {
            let range = vk::MappedMemoryRange::default()
                .memory(self.memory)
                .size(vk::WHOLE_SIZE);
            trace::call("vkFlushMappedMemoryRanges", &self.name, || unsafe {
                self.device.device.flush_mapped_memory_ranges(&[range])
            })
            .vk("vkFlushMappedMemoryRanges")?;
        }
        Ok(())
    }

    /// The buffer's bytes as the device left them. Call only after the fence
    /// of a submit that ended with a TRANSFER_WRITE → HOST_READ barrier.
    pub fn read(&self) -> Result<&[u8]> {
        if !self.coherent {
            // Coherent memory (lavapipe's only kind) hides a missing
            // invalidate; this path is what other devices need.
            let range = vk::MappedMemoryRange::default()
                .memory(self.memory)
                .size(vk::WHOLE_SIZE);
            trace::call("vkInvalidateMappedMemoryRanges", &self.name, || unsafe {
                self.device.device.invalidate_mapped_memory_ranges(&[range])
            })
            .vk("vkInvalidateMappedMemoryRanges")?;
        }
        // SAFETY: the mapping covers `size` bytes and lives as long as `self`.
        Ok(unsafe { std::slice::from_raw_parts(self.mapped, self.size as usize) })
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: the caller waited for every submit that used this buffer.
        let d = &self.device.device;
        if !self.mapped.is_null() {
            trace::call("vkUnmapMemory", &self.name, || unsafe {
                d.unmap_memory(self.memory)
            });
        }
        trace::call("vkFreeMemory", &self.name, || unsafe {
            d.free_memory(self.memory, None)
        });
        trace::call("vkDestroyBuffer", &self.name, || unsafe {
            d.destroy_buffer(self.buffer, None)
        });
    }
}
