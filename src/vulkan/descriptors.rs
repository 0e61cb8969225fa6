//! Step 6c: the uniform buffer holding one `Lecture` block per draw, and the
//! one descriptor set that points at it.
//!
//! The binding is a *dynamic* uniform buffer: the set is written once, and
//! each draw picks its slot with the offset passed to
//! `vkCmdBindDescriptorSets`. Push constants would not fit: three `mat4`s
//! alone are 192 bytes, and lavapipe guarantees 128.

use std::sync::Arc;

use ash::vk;

use super::buffer::Buffer;
use super::device::Device;
use crate::error::{Error, Result, VkResultExt};
use crate::lighting::LectureBlock;

/// The per-draw uniform slots and their descriptor set.
pub struct UniformSlots {
    /// The set to bind at set 0.
    pub set: vk::DescriptorSet,
    /// Bytes between slots: the block size rounded up to
    /// `minUniformBufferOffsetAlignment`.
    pub stride: u64,
    /// How many draws fit.
    pub capacity: u32,
    /// The buffer (declared before the pool so the pool is destroyed first:
    /// reverse creation order).
    pub buffer: Buffer,
    pool: vk::DescriptorPool,
    device: Arc<Device>,
}

impl UniformSlots {
    /// A buffer for `capacity` blocks, a pool for one set, and the set, written.
    pub fn new(
        device: &Arc<Device>,
        set_layout: vk::DescriptorSetLayout,
        capacity: u32,
    ) -> Result<Self> {
        let limits = &device.physical.limits;
        let block = std::mem::size_of::<LectureBlock>() as u64;
        if u64::from(limits.max_uniform_buffer_range) < block {
            return Err(Error::Unsupported(format!(
                "maxUniformBufferRange {} < the {block}-byte Lecture block",
                limits.max_uniform_buffer_range
            )));
        }
        let align = limits.min_uniform_buffer_offset_alignment.max(1);
        let stride = block.div_ceil(align) * align;
        let buffer = Buffer::new(
            device,
            stride * u64::from(capacity.max(1)),
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
            &format!("uniform buffer ({capacity} Lecture blocks, stride {stride} B)"),
        )?;
        let d = &device.device;
        let pool_size = vk::DescriptorPoolSize {
            ty: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
            descriptor_count: 1,
        };
        let pool_info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(std::slice::from_ref(&pool_size));
        // SAFETY: valid device and create infos.
        let pool =
            unsafe { d.create_descriptor_pool(&pool_info, None) }.vk("vkCreateDescriptorPool")?;
        let mut this = UniformSlots {
            set: vk::DescriptorSet::null(),
            stride,
            capacity,
            buffer,
            pool,
            device: Arc::clone(device),
        };
        let alloc_info = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(std::slice::from_ref(&set_layout));
        this.set =
            unsafe { d.allocate_descriptor_sets(&alloc_info) }.vk("vkAllocateDescriptorSets")?[0];
        let buffer_info = vk::DescriptorBufferInfo {
            buffer: this.buffer.buffer,
            offset: 0,
            range: block,
        };
        let write = vk::WriteDescriptorSet::default()
            .dst_set(this.set)
            .dst_binding(0)
            .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
            .buffer_info(std::slice::from_ref(&buffer_info));
        unsafe { d.update_descriptor_sets(std::slice::from_ref(&write), &[]) };
        Ok(this)
    }

    /// Writes draw `index`'s block and returns its dynamic offset.
    pub fn write(&mut self, index: u32, block: &LectureBlock) -> Result<u32> {
        if index >= self.capacity {
            return Err(Error::InvalidParameter(format!(
                "more than {} draws in one frame",
                self.capacity
            )));
        }
        let offset = u64::from(index) * self.stride;
        self.buffer.write(offset, block.as_bytes())?;
        u32::try_from(offset)
            .map_err(|_| Error::InvalidParameter("uniform offset exceeds u32".into()))
    }
}

impl Drop for UniformSlots {
    fn drop(&mut self) {
        // SAFETY: every submit that used the set was waited for; destroying
        // the pool frees the set. The buffer field drops after this.
        unsafe { self.device.device.destroy_descriptor_pool(self.pool, None) };
    }
}
