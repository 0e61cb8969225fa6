//! Every barrier the renderer records, by name. Each one spells out both
//! layouts and all four stage/access masks (synchronization2), and says why
//! it is needed.

use ash::vk;

use super::image::{subresource_levels, subresource_range};
use crate::trace;

/// Before the first frame: a colour attachment from "never used" to
/// COLOR_ATTACHMENT_OPTIMAL.
///
/// Why: rendering requires the attachment layout. Nothing has touched the
/// new image, so there is nothing to wait for (source stage and access
/// NONE); a frame after the first waits for the previous copy instead
/// ([`undefined_to_color_attachment`]).
pub fn first_use_to_color_attachment(image: vk::Image) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier(
        image,
        vk::ImageAspectFlags::COLOR,
        (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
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

/// Before the first frame: the depth attachment from "never used" to
/// DEPTH_STENCIL_ATTACHMENT_OPTIMAL.
///
/// Why: the depth clear and test need the attachment layout; no earlier
/// frame wrote it, so there is nothing to wait for (source NONE). Later
/// frames: [`undefined_to_depth_attachment`].
pub fn first_use_to_depth_attachment(image: vk::Image) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier(
        image,
        vk::ImageAspectFlags::DEPTH,
        (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
        (
            vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
                | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
            vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ
                | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
        ),
        (
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
        ),
    )
}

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

/// Before a later frame: a multisampled colour attachment back to
/// COLOR_ATTACHMENT_OPTIMAL.
///
/// Why: its samples are never copied (the resolve image is), so the last
/// access was the previous frame's attachment write, its store at the end of
/// rendering. This frame's clear writes it again: write-after-write, which
/// needs the source access (not the copy's execution dependency of
/// [`undefined_to_color_attachment`]; found by the synchronization
/// validation of Vulkan-ValidationLayers 1.4 on a batch with MSAA).
pub fn samples_to_color_attachment(image: vk::Image) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier(
        image,
        vk::ImageAspectFlags::COLOR,
        (
            vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
        ),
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

/// Texture upload: every mip level from "nothing" to TRANSFER_DST_OPTIMAL.
///
/// Why: the copy of the texels into level 0 and the blits into levels 1..
/// need the transfer-destination layout. The image is new, so there is
/// nothing to wait for and nothing to keep.
pub fn undefined_to_transfer_dst(
    image: vk::Image,
    levels: u32,
) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier_levels(
        image,
        (0, levels),
        (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
        (
            vk::PipelineStageFlags2::COPY | vk::PipelineStageFlags2::BLIT,
            vk::AccessFlags2::TRANSFER_WRITE,
        ),
        (
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        ),
    )
}

/// Texture upload: level 0 stays in TRANSFER_DST_OPTIMAL between two bands.
///
/// Why: each band of rows is copied in a submission of its own, and two
/// may be in flight at once (two staging buffers take turns). The copies
/// write the same level (other rows, but one subresource), so the later one
/// waits for the earlier one's write (write-after-write).
pub fn band_to_next_band(image: vk::Image) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier_levels(
        image,
        (0, 1),
        (
            vk::PipelineStageFlags2::COPY,
            vk::AccessFlags2::TRANSFER_WRITE,
        ),
        (
            vk::PipelineStageFlags2::COPY,
            vk::AccessFlags2::TRANSFER_WRITE,
        ),
        (
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        ),
    )
}

/// Texture readback: every level from SHADER_READ_ONLY to TRANSFER_SRC_OPTIMAL.
///
/// Why: a check asks for the levels after frames sampled them; the copy to
/// the readback buffer needs the transfer-source layout. The frames only
/// read the image (write-after-read: an execution dependency on the
/// fragment shader, source access NONE), and the upload's writes were made
/// visible to all reads by the barrier that ended it.
pub fn shader_read_to_transfer_src(
    image: vk::Image,
    levels: u32,
) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier_levels(
        image,
        (0, levels),
        (
            vk::PipelineStageFlags2::FRAGMENT_SHADER,
            vk::AccessFlags2::NONE,
        ),
        (
            vk::PipelineStageFlags2::COPY,
            vk::AccessFlags2::TRANSFER_READ,
        ),
        (
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        ),
    )
}

/// Mipmap generation: one level from TRANSFER_DST to TRANSFER_SRC_OPTIMAL,
/// after it was written and before it is read.
///
/// Why: level `level` was just written (by the copy for level 0, by a blit
/// for the others) and is next read by the blit that makes the level below,
/// or by the readback copy: read-after-write, with a layout change.
pub fn mip_written_to_transfer_src(
    image: vk::Image,
    level: u32,
) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier_levels(
        image,
        (level, 1),
        (
            vk::PipelineStageFlags2::COPY | vk::PipelineStageFlags2::BLIT,
            vk::AccessFlags2::TRANSFER_WRITE,
        ),
        (
            vk::PipelineStageFlags2::BLIT | vk::PipelineStageFlags2::COPY,
            vk::AccessFlags2::TRANSFER_READ,
        ),
        (
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        ),
    )
}

/// Texture upload done: every level from TRANSFER_SRC to SHADER_READ_ONLY_OPTIMAL.
///
/// Why: fragment shaders sample in the read-only layout. The last accesses
/// were transfer reads (the blits and the readback copy), so the layout
/// change only has to wait for them (write-after-read: an execution
/// dependency, source access NONE); the fragment shader's reads in later
/// submissions are after this barrier in submission order.
pub fn transfer_src_to_shader_read(
    image: vk::Image,
    levels: u32,
) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier_levels(
        image,
        (0, levels),
        (
            vk::PipelineStageFlags2::COPY | vk::PipelineStageFlags2::BLIT,
            vk::AccessFlags2::NONE,
        ),
        (
            vk::PipelineStageFlags2::FRAGMENT_SHADER,
            vk::AccessFlags2::SHADER_SAMPLED_READ,
        ),
        (
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        ),
    )
}

fn image_barrier_levels(
    image: vk::Image,
    (base, count): (u32, u32),
    src: Scope,
    dst: Scope,
    layouts: (vk::ImageLayout, vk::ImageLayout),
) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier(image, vk::ImageAspectFlags::COLOR, src, dst, layouts)
        .subresource_range(subresource_levels(vk::ImageAspectFlags::COLOR, base, count))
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

/// `vkCmdPipelineBarrier2` with these barriers, each traced by `name` at
/// the caller's line.
#[track_caller]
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
                    "{name}: {:?} -> {:?}, {}/{} -> {}/{}",
                    b.old_layout,
                    b.new_layout,
                    named(b.src_stage_mask),
                    named(b.src_access_mask),
                    named(b.dst_stage_mask),
                    named(b.dst_access_mask)
                ),
            );
        }
        for b in buffers {
            trace::note(
                "vkCmdPipelineBarrier2",
                format_args!(
                    "{name}: buffer {}/{} -> {}/{}",
                    named(b.src_stage_mask),
                    named(b.src_access_mask),
                    named(b.dst_stage_mask),
                    named(b.dst_access_mask)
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

/// A stage or access mask as the trace prints it: its flags, or NONE (ash
/// prints an empty mask as nothing).
fn named<T: std::fmt::Debug + PartialEq + Default>(mask: T) -> String {
    if mask == T::default() {
        "NONE".into()
    } else {
        format!("{mask:?}")
    }
}
