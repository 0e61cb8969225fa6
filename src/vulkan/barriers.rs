//! Every barrier the renderer records, by name. Each one spells out both
//! layouts and all four stage/access masks (synchronization2), and says why
//! it is needed.

use ash::vk;

use super::image::subresource_range;
use crate::trace;

/// Before rendering: a colour attachment from "whatever it held" to
/// COLOR_ATTACHMENT_OPTIMAL.
///
/// Why: rendering requires the attachment layout, and the previous frame's
/// copy may still be reading the image. That is a write-after-read hazard,
/// which needs only an execution dependency, so the source access is NONE.
/// UNDEFINED as the old layout lets the driver drop the old contents: the
/// load op clears them anyway.
pub fn undefined_to_color_attachment(image: vk::Image) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier(
        image,
        vk::ImageAspectFlags::COLOR,
        (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::NONE),
        (
            vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
        ),
        (
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        ),
    )
}

/// Before rendering: the depth attachment to DEPTH_STENCIL_ATTACHMENT_OPTIMAL.
///
/// Why: the depth clear and test need the attachment layout, and the previous
/// frame's depth writes must finish before this frame's clear overwrites them
/// (write-after-write needs the source access). DEPTH_STENCIL rather than
/// DEPTH_ATTACHMENT_OPTIMAL: the latter needs `separateDepthStencilLayouts`.
pub fn undefined_to_depth_attachment(image: vk::Image) -> vk::ImageMemoryBarrier2<'static> {
    let tests = vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
        | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS;
    image_barrier(
        image,
        vk::ImageAspectFlags::DEPTH,
        (
            vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
            vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
        ),
        (
            tests,
            vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ
                | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
        ),
        (
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
        ),
    )
}

/// After rendering: a colour attachment to TRANSFER_SRC_OPTIMAL for the copy.
///
/// Why: `vkCmdCopyImageToBuffer` must read the finished colour writes
/// (read-after-write), in the layout it is given
/// (VUID-vkCmdCopyImageToBuffer-srcImageLayout-00189). lavapipe renders
/// right without this barrier; validation and real GPUs do not forgive it.
pub fn color_attachment_to_transfer_src(image: vk::Image) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier(
        image,
        vk::ImageAspectFlags::COLOR,
        (
            vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
        ),
        (
            vk::PipelineStageFlags2::COPY,
            vk::AccessFlags2::TRANSFER_READ,
        ),
        (
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        ),
    )
}

/// After the copy: the readback buffer from the copy's writes to the host's reads.
///
/// Why: a fence wait alone "does not guarantee that the results of memory
/// accesses will be visible to the host" (spec, synchronization-fences-devicewrites).
/// Nothing, not even validation, catches this one when it is missing.
pub fn transfer_write_to_host_read(buffer: vk::Buffer) -> vk::BufferMemoryBarrier2<'static> {
    vk::BufferMemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::COPY)
        .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
        .dst_stage_mask(vk::PipelineStageFlags2::HOST)
        .dst_access_mask(vk::AccessFlags2::HOST_READ)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(buffer)
        .offset(0)
        .size(vk::WHOLE_SIZE)
}

type Scope = (vk::PipelineStageFlags2, vk::AccessFlags2);

fn image_barrier(
    image: vk::Image,
    aspect: vk::ImageAspectFlags,
    (src_stage, src_access): Scope,
    (dst_stage, dst_access): Scope,
    (old_layout, new_layout): (vk::ImageLayout, vk::ImageLayout),
) -> vk::ImageMemoryBarrier2<'static> {
    vk::ImageMemoryBarrier2::default()
        .src_stage_mask(src_stage)
        .src_access_mask(src_access)
        .dst_stage_mask(dst_stage)
        .dst_access_mask(dst_access)
        .old_layout(old_layout)
        .new_layout(new_layout)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(subresource_range(aspect))
}

/// `vkCmdPipelineBarrier2` with these barriers, each traced by `name`.
pub fn record(
    device: &ash::Device,
    command_buffer: vk::CommandBuffer,
    name: &str,
    images: &[vk::ImageMemoryBarrier2<'_>],
    buffers: &[vk::BufferMemoryBarrier2<'_>],
) {
    if trace::enabled() {
        for b in images {
            trace::note(
                "vkCmdPipelineBarrier2",
                format_args!(
                    "{name}: {:?} -> {:?}, {:?}/{:?} -> {:?}/{:?}",
                    b.old_layout,
                    b.new_layout,
                    b.src_stage_mask,
                    b.src_access_mask,
                    b.dst_stage_mask,
                    b.dst_access_mask
                ),
            );
        }
        for b in buffers {
            trace::note(
                "vkCmdPipelineBarrier2",
                format_args!(
                    "{name}: buffer {:?}/{:?} -> {:?}/{:?}",
                    b.src_stage_mask, b.src_access_mask, b.dst_stage_mask, b.dst_access_mask
                ),
            );
        }
    }
    let dependency = vk::DependencyInfo::default()
        .image_memory_barriers(images)
        .buffer_memory_barriers(buffers);
    // SAFETY: the command buffer is recording; the barriers name live objects.
    unsafe { device.cmd_pipeline_barrier2(command_buffer, &dependency) };
}
