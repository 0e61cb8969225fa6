//! Steps 4, 8 and 9: a command pool with one primary command buffer,
//! recorded once per frame, and the fence the host waits on after submitting it.

use std::sync::Arc;

use ash::vk;

use super::device::Device;
use crate::error::{Result, VkResultExt};
use crate::trace;

/// A command pool, its one command buffer and the buffer's submit fence. A
/// single render has one; work that overlaps the host and the device (a
/// batch's two frames in flight, a texture's two staging bands) has one per
/// piece in flight.
pub struct Commands {
    /// The command buffer.
    pub command_buffer: vk::CommandBuffer,
    fence: vk::Fence,
    pool: vk::CommandPool,
    /// Whether the buffer was submitted and not yet waited for.
    pending: bool,
    device: Arc<Device>,
}

impl Commands {
    /// `vkCreateCommandPool` (resettable buffers) +
    /// `vkAllocateCommandBuffers` + `vkCreateFence`.
    pub fn new(device: &Arc<Device>) -> Result<Self> {
        let d = &device.device;
        let pool_info = vk::CommandPoolCreateInfo::default()
            // Reset by each vkBeginCommandBuffer: one buffer re-recorded per frame.
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER)
            .queue_family_index(device.queue_family);
        // SAFETY: valid device and create infos.
        let pool = trace::call(
            "vkCreateCommandPool",
            format_args!("queue family {}, RESET_COMMAND_BUFFER", device.queue_family),
            || unsafe { d.create_command_pool(&pool_info, None) },
        )
        .vk("vkCreateCommandPool")?;
        // From here on, Drop destroys whatever was created.
        let mut this = Commands {
            command_buffer: vk::CommandBuffer::null(),
            fence: vk::Fence::null(),
            pool,
            pending: false,
            device: Arc::clone(device),
        };
        let alloc_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is alive; the buffer is freed with it.
        this.command_buffer = trace::call("vkAllocateCommandBuffers", "1 primary", || unsafe {
            d.allocate_command_buffers(&alloc_info)
        })
        .vk("vkAllocateCommandBuffers")?[0];
        // SAFETY: valid device and create info.
        this.fence = trace::call("vkCreateFence", "unsignalled", || unsafe {
            d.create_fence(&vk::FenceCreateInfo::default(), None)
        })
        .vk("vkCreateFence")?;
        Ok(this)
    }

    /// `vkBeginCommandBuffer`; the buffer must not be in flight.
    #[track_caller]
    pub fn begin(&self) -> Result<vk::CommandBuffer> {
        let info = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        let cmd = self.command_buffer;
        // SAFETY: the buffer is not pending (its fence was waited for).
        trace::call("vkBeginCommandBuffer", "ONE_TIME_SUBMIT", || unsafe {
            self.device.device.begin_command_buffer(cmd, &info)
        })
        .vk("vkBeginCommandBuffer")?;
        Ok(cmd)
    }

    /// Ends, submits and waits.
    #[track_caller]
    pub fn submit_and_wait(&mut self) -> Result<()> {
        self.submit()?;
        self.wait()
    }

    /// `vkEndCommandBuffer` + `vkQueueSubmit2`, signalling the fence.
    #[track_caller]
    pub fn submit(&mut self) -> Result<()> {
        let d = &self.device.device;
        let cmd = self.command_buffer;
        // SAFETY: the buffer is recording.
        trace::call("vkEndCommandBuffer", "", || unsafe {
            d.end_command_buffer(cmd)
        })
        .vk("vkEndCommandBuffer")?;
        let buffer_info = vk::CommandBufferSubmitInfo::default().command_buffer(cmd);
        let submit =
            vk::SubmitInfo2::default().command_buffer_infos(std::slice::from_ref(&buffer_info));
        // SAFETY: the buffer is executable and the fence unsignalled.
        trace::call(
            "vkQueueSubmit2",
            "1 command buffer, no semaphores, signals the fence",
            || unsafe {
                d.queue_submit2(self.device.queue, std::slice::from_ref(&submit), self.fence)
            },
        )
        .vk("vkQueueSubmit2")?;
        self.pending = true;
        Ok(())
    }

    /// Ends the buffer without submitting it: recording failed half-way, and
    /// a buffer must be ended before it can be begun again.
    pub fn abandon(&mut self) {
        // SAFETY: the buffer is recording; it is not submitted.
        let _ = trace::call(
            "vkEndCommandBuffer",
            "recording failed: not submitted",
            || unsafe { self.device.device.end_command_buffer(self.command_buffer) },
        );
    }

    /// `vkWaitForFences` + `vkResetFences`: the submitted work is done (what
    /// the host may then read is the barriers' business). Nothing to wait for
    /// if nothing was submitted.
    #[track_caller]
    pub fn wait(&mut self) -> Result<()> {
        if !self.pending {
            return Ok(());
        }
        let d = &self.device.device;
        let fence = self.fence;
        // SAFETY: the fence was submitted with the buffer.
        trace::call("vkWaitForFences", "the submitted work is done", || unsafe {
            d.wait_for_fences(&[fence], true, u64::MAX)
        })
        .vk("vkWaitForFences")?;
        // SAFETY: the fence is signalled and no longer in use.
        trace::call("vkResetFences", "", || unsafe { d.reset_fences(&[fence]) })
            .vk("vkResetFences")?;
        self.pending = false;
        Ok(())
    }
}

impl Drop for Commands {
    fn drop(&mut self) {
        let d = &self.device.device;
        // Work still in flight must finish before its buffer and fence go.
        if self.pending {
            // SAFETY: the fence was submitted; waiting has no other effect.
            let _ = trace::call("vkWaitForFences", "before the fence goes", || unsafe {
                d.wait_for_fences(&[self.fence], true, u64::MAX)
            });
        }
        // SAFETY: nothing is pending; the pool frees its buffer.
        if self.fence != vk::Fence::null() {
            trace::call("vkDestroyFence", "the submit fence", || unsafe {
                d.destroy_fence(self.fence, None)
            });
        }
        trace::call(
            "vkDestroyCommandPool",
            "and its command buffer",
            || unsafe { d.destroy_command_pool(self.pool, None) },
        );
    }
}
