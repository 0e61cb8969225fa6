//! The uniform blocks of one frame in flight: the `Object` block of each
//! draw (one dynamic uniform buffer, binding 0) and the `Frame` block
//! (binding 1) of [`crate::model::blocks`], the descriptor set that points
//! at them, and which draws the frame records, how culled. The host
//! rewrites a slot only after that slot's frame was collected
//! ([`crate::model::render::ModelRenderer::update`]).

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::model::blocks::{FrameBlock, ObjectBlock, UniformBlock};
use crate::model::scene::Prepared;
use crate::vulkan::descriptors::{DescriptorSet, UniformBinding, UniformSlots};
use crate::vulkan::device::Device;

/// The `Object` and `Frame` blocks of one frame slot and the descriptor set
/// that points at them. Fields drop in reverse creation order.
pub struct Uniforms {
    /// Set 0: binding 0 the `Object` blocks, binding 1 the `Frame` block.
    pub set: DescriptorSet,
    /// One `Object` block per draw (a dynamic offset of `stride` each).
    pub objects: UniformSlots,
    frame: UniformSlots,
    /// Which draws may make a fragment with these blocks (frustum culling).
    pub visible: Vec<bool>,
    /// Each draw's cull mode and front face with these blocks' camera.
    pub culling: Vec<(vk::CullModeFlags, vk::FrontFace)>,
}

impl Uniforms {
    /// The slot's buffers and set, with `objects` and `frame` written.
    fn new(
        device: &Arc<Device>,
        layout: vk::DescriptorSetLayout,
        objects: &[ObjectBlock],
        frame: &FrameBlock,
    ) -> Result<Self> {
        let object_size = std::mem::size_of::<ObjectBlock>() as u64;
        let frame_size = std::mem::size_of::<FrameBlock>() as u64;
        let object_slots =
            UniformSlots::new(device, object_size, objects.len() as u32, "Object block")?;
        let frame_slot = UniformSlots::new(device, frame_size, 1, "Frame block")?;
        let set = DescriptorSet::new(
            device,
            layout,
            &[
                UniformBinding {
                    binding: 0,
                    descriptor_type: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                    buffer: &object_slots.buffer,
                    range: object_size,
                },
                UniformBinding {
                    binding: 1,
                    descriptor_type: vk::DescriptorType::UNIFORM_BUFFER,
                    buffer: &frame_slot.buffer,
                    range: frame_size,
                },
            ],
        )?;
        let mut this = Uniforms {
            set,
            objects: object_slots,
            frame: frame_slot,
            visible: vec![true; objects.len()],
            culling: vec![
                (vk::CullModeFlags::NONE, vk::FrontFace::COUNTER_CLOCKWISE);
                objects.len()
            ],
        };
        this.write(objects, frame)?;
        Ok(this)
    }

    /// The blocks of `prepared`, and which of its draws are recorded, how
    /// culled.
    pub fn for_prepared(
        device: &Arc<Device>,
        layout: vk::DescriptorSetLayout,
        prepared: &Prepared,
    ) -> Result<Self> {
        let blocks: Vec<ObjectBlock> = prepared.draws.iter().map(|d| d.block).collect();
        let mut this = Uniforms::new(device, layout, &blocks, &prepared.frame)?;
        this.visible = prepared.draws.iter().map(|d| d.visible).collect();
        this.culling = prepared.draws.iter().map(|d| d.culling).collect();
        Ok(this)
    }

    /// Host writes to coherent memory; the next submit makes them visible
    /// to the device (`vkQueueSubmit`'s implicit host-write ordering).
    pub fn write(&mut self, objects: &[ObjectBlock], frame: &FrameBlock) -> Result<()> {
        self.frame.write(0, frame.as_bytes())?;
        for (i, block) in objects.iter().enumerate() {
            self.objects.write(i as u32, block.as_bytes())?;
        }
        Ok(())
    }
}
