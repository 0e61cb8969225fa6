//! Step 6: uniform buffers and the descriptor set that points at them.
//!
//! Per-draw data lives in [`UniformSlots`]: one buffer of equal slots, bound
//! as a *dynamic* uniform buffer, so the set is written once and each draw
//! picks its slot with the offset passed to `vkCmdBindDescriptorSets`. Push
//! constants would not fit: three `mat4`s alone are 192 bytes, and lavapipe
//! guarantees 128.

use std::sync::Arc;

use ash::vk;

use super::buffer::Buffer;
use super::device::Device;
use crate::error::{Error, Result, VkResultExt};
use crate::trace;

/// A host-visible buffer of `capacity` slots of one uniform block each.
pub struct UniformSlots {
    /// The buffer.
    pub buffer: Buffer,
    /// The block's size in bytes (the descriptor's range).
    pub block_size: u64,
    /// Bytes between slots: the block size rounded up to
    /// `minUniformBufferOffsetAlignment`.
    pub stride: u64,
    /// How many slots there are.
    pub capacity: u32,
}

impl UniformSlots {
    /// A buffer for `capacity` blocks of `block_size` bytes.
    pub fn new(device: &Arc<Device>, block_size: u64, capacity: u32, what: &str) -> Result<Self> {
        let limits = &device.physical.limits;
        if u64::from(limits.max_uniform_buffer_range) < block_size {
            return Err(Error::Unsupported(format!(
                "maxUniformBufferRange {} < the {block_size}-byte {what}",
                limits.max_uniform_buffer_range
            )));
        }
        let align = limits.min_uniform_buffer_offset_alignment.max(1);
        let stride = block_size.div_ceil(align) * align;
        let capacity = capacity.max(1);
        let buffer = Buffer::new(
            device,
            stride * u64::from(capacity),
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
            &format!("uniform buffer ({capacity} x {what}, stride {stride} B)"),
        )?;
        Ok(UniformSlots {
            buffer,
            block_size,
            stride,
            capacity,
        })
    }

    /// Writes slot `index` and returns its dynamic offset.
    pub fn write(&mut self, index: u32, block: &[u8]) -> Result<u32> {
        if index >= self.capacity {
            return Err(Error::InvalidParameter(format!(
                "more than {} draws in one frame",
                self.capacity
            )));
        }
        if block.len() as u64 != self.block_size {
            return Err(Error::InvalidParameter(format!(
                "a {}-byte block for {}-byte slots",
                block.len(),
                self.block_size
            )));
        }
        let offset = u64::from(index) * self.stride;
        self.buffer.write(offset, block)?;
        u32::try_from(offset)
            .map_err(|_| Error::InvalidParameter("uniform offset exceeds u32".into()))
    }
}

/// One binding of a descriptor set to (the first `range` bytes of) a buffer.
pub struct UniformBinding<'a> {
    /// The binding number in the set layout.
    pub binding: u32,
    /// UNIFORM_BUFFER or UNIFORM_BUFFER_DYNAMIC.
    pub descriptor_type: vk::DescriptorType,
    /// The buffer.
    pub buffer: &'a Buffer,
    /// Bytes the shader sees (one block).
    pub range: u64,
}

/// A descriptor pool holding exactly one set, and that set, written.
pub struct DescriptorSet {
    /// The set to bind at set 0.
    pub set: vk::DescriptorSet,
    pool: vk::DescriptorPool,
    device: Arc<Device>,
}

impl DescriptorSet {
    /// `vkCreateDescriptorPool` sized for one set of `types` +
    /// `vkAllocateDescriptorSets`; the caller writes the set.
    fn allocate(
        device: &Arc<Device>,
        layout: vk::DescriptorSetLayout,
        types: &[vk::DescriptorType],
    ) -> Result<Self> {
        let d = &device.device;
        let sizes: Vec<vk::DescriptorPoolSize> = types
            .iter()
            .map(|&ty| vk::DescriptorPoolSize {
                ty,
                descriptor_count: 1,
            })
            .collect();
        let pool_info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&sizes);
        // SAFETY: valid device and create infos.
        let pool = trace::call(
            "vkCreateDescriptorPool",
            format_args!("1 set of {types:?}"),
            || unsafe { d.create_descriptor_pool(&pool_info, None) },
        )
        .vk("vkCreateDescriptorPool")?;
        let mut this = DescriptorSet {
            set: vk::DescriptorSet::null(),
            pool,
            device: Arc::clone(device),
        };
        let alloc_info = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(std::slice::from_ref(&layout));
        this.set = trace::call("vkAllocateDescriptorSets", "1 set", || unsafe {
            d.allocate_descriptor_sets(&alloc_info)
        })
        .vk("vkAllocateDescriptorSets")?[0];
        Ok(this)
    }

    /// A set of uniform buffers: pool, set, `vkUpdateDescriptorSets`.
    pub fn new(
        device: &Arc<Device>,
        layout: vk::DescriptorSetLayout,
        bindings: &[UniformBinding<'_>],
    ) -> Result<Self> {
        let types: Vec<vk::DescriptorType> = bindings.iter().map(|b| b.descriptor_type).collect();
        let this = Self::allocate(device, layout, &types)?;
        let infos: Vec<vk::DescriptorBufferInfo> = bindings
            .iter()
            .map(|b| vk::DescriptorBufferInfo {
                buffer: b.buffer.buffer,
                offset: 0,
                range: b.range,
            })
            .collect();
        let writes: Vec<vk::WriteDescriptorSet<'_>> = bindings
            .iter()
            .zip(&infos)
            .map(|(b, info)| {
                vk::WriteDescriptorSet::default()
                    .dst_set(this.set)
                    .dst_binding(b.binding)
                    .descriptor_type(b.descriptor_type)
                    .buffer_info(std::slice::from_ref(info))
            })
            .collect();
        // SAFETY: the set and every buffer are alive; no submit uses the set yet.
        trace::call(
            "vkUpdateDescriptorSets",
            trace::lazy(|f| {
                for b in bindings {
                    write!(
                        f,
                        "binding {}: {:?}, {} B of the buffer; ",
                        b.binding, b.descriptor_type, b.range
                    )?;
                }
                Ok(())
            }),
            || unsafe { device.device.update_descriptor_sets(&writes, &[]) },
        );
        Ok(this)
    }

    /// A set whose binding 0 is one combined image sampler, in
    /// SHADER_READ_ONLY_OPTIMAL.
    pub fn with_texture(
        device: &Arc<Device>,
        layout: vk::DescriptorSetLayout,
        view: vk::ImageView,
        sampler: vk::Sampler,
    ) -> Result<Self> {
        let this = Self::allocate(
            device,
            layout,
            &[vk::DescriptorType::COMBINED_IMAGE_SAMPLER],
        )?;
        let image_info = vk::DescriptorImageInfo {
            sampler,
            image_view: view,
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        };
        let write = vk::WriteDescriptorSet::default()
            .dst_set(this.set)
            .dst_binding(0)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .image_info(std::slice::from_ref(&image_info));
        // SAFETY: the set, view and sampler are alive; no submit uses the set yet.
        trace::call(
            "vkUpdateDescriptorSets",
            "binding 0: COMBINED_IMAGE_SAMPLER, SHADER_READ_ONLY_OPTIMAL",
            || unsafe {
                device
                    .device
                    .update_descriptor_sets(std::slice::from_ref(&write), &[])
            },
        );
        Ok(this)
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        // SAFETY: every submit that used the set was waited for; destroying
        // the pool frees the set.
        trace::call("vkDestroyDescriptorPool", "and its set", || unsafe {
            self.device.device.destroy_descriptor_pool(self.pool, None)
        });
    }
}
