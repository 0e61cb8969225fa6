//! Step 7–8: a command pool with one primary command buffer per frame in
//! flight, recorded once per frame, and the fence the host waits on after
//! submitting it.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use super::device::Device;
use crate::error::{Result, VkResultExt};
use crate::trace;

/// The command pool, its command buffers and their submit fences: one pair
/// per frame that may be in flight at once (1 for a single render, 2 for a
/// batch, whose next frame renders while the host reads the last).
pub struct Commands {
    /// One command buffer per frame in flight.
    pub command_buffers: Vec<vk::CommandBuffer>,
    pool: vk::CommandPool,
    fences: Vec<vk::Fence>,
    /// Whether each slot was submitted and not yet waited for.
    pending: Vec<bool>,
    device: Arc<Device>,
}

impl Commands {
    /// One slot: `vkCreateCommandPool` (resettable buffers) +
    /// `vkAllocateCommandBuffers` + `vkCreateFence`.
    pub fn new(device: &Arc<Device>) -> Result<Self> {
        Self::with_slots(device, 1)
    }

    /// `slots` command buffers and fences from one pool.
    pub fn with_slots(device: &Arc<Device>, slots: u32) -> Result<Self> {
        let started = Instant::now();
        let d = &device.device;
        let pool_info = vk::CommandPoolCreateInfo::default()
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER)
            .queue_family_index(device.queue_family);
        // SAFETY: valid device and create infos.
        let pool = unsafe { d.create_command_pool(&pool_info, None) }.vk("vkCreateCommandPool")?;
        // From here on, Drop destroys whatever was created.
        let mut this = Commands {
            command_buffers: Vec::new(),
            pool,
            fences: Vec::new(),
            pending: vec![false; slots as usize],
            device: Arc::clone(device),
        };
        let alloc_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(slots);
        // SAFETY: the pool is alive; the buffers are freed with it.
        this.command_buffers =
            unsafe { d.allocate_command_buffers(&alloc_info) }.vk("vkAllocateCommandBuffers")?;
        for _ in 0..slots {
            // SAFETY: valid device and create info.
            let fence = unsafe { d.create_fence(&vk::FenceCreateInfo::default(), None) }
                .vk("vkCreateFence")?;
            this.fences.push(fence);
        }
        trace::step(
            started,
            "vkCreateCommandPool",
            format_args!("{slots} primary command buffer(s), {slots} fence(s)"),
        );
        Ok(this)
    }

    /// `vkBeginCommandBuffer` on slot 0.
    pub fn begin(&self) -> Result<vk::CommandBuffer> {
        self.begin_slot(0)
    }

    /// `vkBeginCommandBuffer` on `slot`, which must not be in flight.
    pub fn begin_slot(&self, slot: usize) -> Result<vk::CommandBuffer> {
        let info = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        let cmd = self.command_buffers[slot];
        // SAFETY: the buffer is not pending (its fence was waited for).
        unsafe { self.device.device.begin_command_buffer(cmd, &info) }
            .vk("vkBeginCommandBuffer")?;
        Ok(cmd)
    }

    /// Ends, submits and waits for slot 0.
    pub fn submit_and_wait(&mut self) -> Result<()> {
        self.submit(0)?;
        self.wait(0)
    }

    /// `vkEndCommandBuffer` + `vkQueueSubmit2` of `slot`, signalling its fence.
    pub fn submit(&mut self, slot: usize) -> Result<()> {
        let d = &self.device.device;
        let cmd = self.command_buffers[slot];
        // SAFETY: the buffer is recording.
        unsafe { d.end_command_buffer(cmd) }.vk("vkEndCommandBuffer")?;
        let buffer_info = vk::CommandBufferSubmitInfo::default().command_buffer(cmd);
        let submit =
            vk::SubmitInfo2::default().command_buffer_infos(std::slice::from_ref(&buffer_info));
        // SAFETY: the buffer is executable and the fence unsignalled.
        unsafe {
            d.queue_submit2(
                self.device.queue,
                std::slice::from_ref(&submit),
                self.fences[slot],
            )
        }
        .vk("vkQueueSubmit2")?;
        self.pending[slot] = true;
        Ok(())
    }

    /// `vkWaitForFences` + `vkResetFences` of `slot`: its frame is rendered
    /// and copied (what the host may read is the barrier's business).
    pub fn wait(&mut self, slot: usize) -> Result<()> {
        if !self.pending[slot] {
            return Ok(());
        }
        let started = Instant::now();
        let d = &self.device.device;
        let fence = self.fences[slot];
        // SAFETY: the fence was submitted with the slot's buffer.
        unsafe { d.wait_for_fences(&[fence], true, u64::MAX) }.vk("vkWaitForFences")?;
        // SAFETY: the fence is signalled and no longer in use.
        unsafe { d.reset_fences(&[fence]) }.vk("vkResetFences")?;
        self.pending[slot] = false;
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
        let d = &self.device.device;
        // A frame still in flight must finish before its buffer and fence go.
        for slot in 0..self.fences.len() {
            if self.pending[slot] {
                // SAFETY: the fence was submitted; waiting has no other effect.
                let _ = unsafe { d.wait_for_fences(&[self.fences[slot]], true, u64::MAX) };
            }
        }
        // SAFETY: nothing is pending; the pool frees its buffers.
        unsafe {
            for fence in &self.fences {
                d.destroy_fence(*fence, None);
            }
            d.destroy_command_pool(self.pool, None);
        }
    }
}
