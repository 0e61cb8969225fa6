//! Step 7–8: a command pool with one primary command buffer, recorded once per
//! frame, and the fence the host waits on after submitting it.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use super::device::Device;
use crate::error::{Result, VkResultExt};
use crate::trace;

/// The command pool, its command buffer and the submit fence.
pub struct Commands {
    /// The command buffer every frame is recorded into.
    pub command_buffer: vk::CommandBuffer,
    pool: vk::CommandPool,
    fence: vk::Fence,
    device: Arc<Device>,
}

impl Commands {
    /// `vkCreateCommandPool` (resettable buffers) + `vkAllocateCommandBuffers` + `vkCreateFence`.
    pub fn new(device: &Arc<Device>) -> Result<Self> {
        let started = Instant::now();
        let d = &device.device;
        let pool_info = vk::CommandPoolCreateInfo::default()
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER)
            .queue_family_index(device.queue_family);
        // SAFETY: valid device and create infos.
        let pool = unsafe { d.create_command_pool(&pool_info, None) }.vk("vkCreateCommandPool")?;
        let mut this = Commands {
            command_buffer: vk::CommandBuffer::null(),
            pool,
            fence: vk::Fence::null(),
            device: Arc::clone(device),
        };
        let alloc_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        this.command_buffer =
            unsafe { d.allocate_command_buffers(&alloc_info) }.vk("vkAllocateCommandBuffers")?[0];
        this.fence =
            unsafe { d.create_fence(&vk::FenceCreateInfo::default(), None) }.vk("vkCreateFence")?;
        trace::step(
            started,
            "vkCreateCommandPool",
            "1 primary command buffer, 1 fence",
        );
        Ok(this)
    }

    /// `vkBeginCommandBuffer` (one-time submit; the buffer is reset implicitly).
    pub fn begin(&self) -> Result<vk::CommandBuffer> {
        let info = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the previous submit of this buffer was waited for.
        unsafe {
            self.device
                .device
                .begin_command_buffer(self.command_buffer, &info)
        }
        .vk("vkBeginCommandBuffer")?;
        Ok(self.command_buffer)
    }

    /// `vkEndCommandBuffer`, `vkQueueSubmit2` with the fence, and
    /// `vkWaitForFences`, then resets the fence for the next frame.
    pub fn submit_and_wait(&self) -> Result<()> {
        let d = &self.device.device;
        unsafe { d.end_command_buffer(self.command_buffer) }.vk("vkEndCommandBuffer")?;
        let started = Instant::now();
        let buffer_info =
            vk::CommandBufferSubmitInfo::default().command_buffer(self.command_buffer);
        let submit =
            vk::SubmitInfo2::default().command_buffer_infos(std::slice::from_ref(&buffer_info));
        // SAFETY: the buffer is fully recorded; the fence is unsignalled.
        unsafe { d.queue_submit2(self.device.queue, std::slice::from_ref(&submit), self.fence) }
            .vk("vkQueueSubmit2")?;
        unsafe { d.wait_for_fences(&[self.fence], true, u64::MAX) }.vk("vkWaitForFences")?;
        unsafe { d.reset_fences(&[self.fence]) }.vk("vkResetFences")?;
        trace::step(
            started,
            "vkQueueSubmit2 + wait",
            "the frame is rendered and copied",
        );
        Ok(())
    }
}

impl Drop for Commands {
    fn drop(&mut self) {
        // SAFETY: every submit was waited for; destroying the pool frees its buffer.
        unsafe {
            let d = &self.device.device;
            d.destroy_fence(self.fence, None);
            d.destroy_command_pool(self.pool, None);
        }
    }
}
