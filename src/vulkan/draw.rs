//! Step 8, inside the rendering scope: one indexed draw of a mesh.

use ash::vk;

use super::mesh_buffers::MeshBuffers;
use super::offscreen::Rect;
use crate::trace;

/// Everything one draw binds.
pub struct DrawCall<'a> {
    /// The pipeline (bound only when it changes from the previous draw).
    pub pipeline: vk::Pipeline,
    /// The pipeline layout of set 0.
    pub layout: vk::PipelineLayout,
    /// Set 0.
    pub set: vk::DescriptorSet,
    /// Set 1 (the material's texture), for programs that have one.
    pub texture_set: Option<vk::DescriptorSet>,
    /// Dynamic offsets, one per dynamic binding of set 0, in binding order.
    pub dynamic_offsets: &'a [u32],
    /// The mesh.
    pub mesh: &'a MeshBuffers,
    /// Viewport and scissor.
    pub viewport: Rect,
    /// `Some((cull mode, front face))` for pipelines with dynamic culling.
    pub culling: Option<(vk::CullModeFlags, vk::FrontFace)>,
}

/// Records `draws` in order.
pub fn record_draws(d: &ash::Device, cmd: vk::CommandBuffer, draws: &[DrawCall<'_>]) {
    let mut bound = vk::Pipeline::null();
    for draw in draws {
        let v = draw.viewport;
        let viewport = vk::Viewport {
            x: v.x as f32,
            y: v.y as f32,
            width: v.width as f32,
            height: v.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        let scissor = vk::Rect2D {
            offset: vk::Offset2D {
                x: v.x as i32,
                y: v.y as i32,
            },
            extent: vk::Extent2D {
                width: v.width,
                height: v.height,
            },
        };
        // SAFETY: called inside a rendering scope of a recording command
        // buffer; every handle outlives the submit.
        if draw.pipeline != bound {
            trace::call("vkCmdBindPipeline", "GRAPHICS", || unsafe {
                d.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, draw.pipeline)
            });
            bound = draw.pipeline;
        }
        trace::call(
            "vkCmdSetViewport",
            format_args!("{}x{} at ({}, {}), depth 0..1", v.width, v.height, v.x, v.y),
            || unsafe { d.cmd_set_viewport(cmd, 0, &[viewport]) },
        );
        trace::call("vkCmdSetScissor", "the viewport's rectangle", || unsafe {
            d.cmd_set_scissor(cmd, 0, &[scissor])
        });
        if let Some((cull_mode, front_face)) = draw.culling {
            trace::call(
                "vkCmdSetCullMode",
                format_args!("{cull_mode:?}"),
                || unsafe { d.cmd_set_cull_mode(cmd, cull_mode) },
            );
            trace::call(
                "vkCmdSetFrontFace",
                format_args!("{front_face:?}"),
                || unsafe { d.cmd_set_front_face(cmd, front_face) },
            );
        }
        trace::call(
            "vkCmdBindDescriptorSets",
            format_args!("set 0, dynamic offsets {:?}", draw.dynamic_offsets),
            || unsafe {
                d.cmd_bind_descriptor_sets(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    draw.layout,
                    0,
                    &[draw.set],
                    draw.dynamic_offsets,
                )
            },
        );
        if let Some(texture_set) = draw.texture_set {
            trace::call("vkCmdBindDescriptorSets", "set 1, the texture", || unsafe {
                d.cmd_bind_descriptor_sets(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    draw.layout,
                    1,
                    &[texture_set],
                    &[],
                )
            });
        }
        trace::call("vkCmdBindVertexBuffers", "binding 0, offset 0", || unsafe {
            d.cmd_bind_vertex_buffers(cmd, 0, &[draw.mesh.vertices.buffer], &[0])
        });
        trace::call("vkCmdBindIndexBuffer", "UINT32, offset 0", || unsafe {
            d.cmd_bind_index_buffer(cmd, draw.mesh.indices.buffer, 0, vk::IndexType::UINT32)
        });
        trace::call(
            "vkCmdDrawIndexed",
            format_args!("{} indices, 1 instance", draw.mesh.index_count),
            || unsafe { d.cmd_draw_indexed(cmd, draw.mesh.index_count, 1, 0, 0, 0) },
        );
    }
}
