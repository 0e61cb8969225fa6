//! Step 7: a mesh's vertex and index buffers.

use std::sync::Arc;

use ash::vk;

use super::buffer::Buffer;
use super::device::Device;
use crate::error::{Error, Result};
use crate::mesh::{Mesh, Vertex};

/// A mesh uploaded for drawing.
pub struct MeshBuffers {
    /// Interleaved [`Vertex`] data, binding 0.
    pub vertices: Buffer,
    /// `u32` triangle-list indices.
    pub indices: Buffer,
    /// How many indices to draw.
    pub index_count: u32,
}

impl MeshBuffers {
    /// Copies `mesh` into two new host-visible buffers (preferring
    /// device-local memory, which lavapipe's one memory type is).
    ///
    /// No barrier is needed before drawing: host writes made before
    /// `vkQueueSubmit` are visible to the commands it submits.
    pub fn new(device: &Arc<Device>, mesh: &Mesh) -> Result<Self> {
        if mesh.indices.is_empty() {
            return Err(Error::InvalidParameter("the mesh has no triangles".into()));
        }
        let index_count = u32::try_from(mesh.indices.len()).map_err(|_| {
            Error::InvalidParameter(format!(
                "{} indices do not fit a u32 count",
                mesh.indices.len()
            ))
        })?;
        // SAFETY: `Vertex` is `repr(C)` of f32s only; its bytes are all initialised.
        let vertex_bytes = unsafe {
            std::slice::from_raw_parts(
                mesh.vertices.as_ptr().cast::<u8>(),
                std::mem::size_of_val(mesh.vertices.as_slice()),
            )
        };
        let index_bytes: Vec<u8> = mesh.indices.iter().flat_map(|i| i.to_ne_bytes()).collect();
        let mut vertices = Buffer::new(
            device,
            vertex_bytes.len() as u64,
            vk::BufferUsageFlags::VERTEX_BUFFER,
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
            &format!(
                "vertex buffer ({} vertices of {} B)",
                mesh.vertices.len(),
                std::mem::size_of::<Vertex>()
            ),
        )?;
        vertices.write(0, vertex_bytes)?;
        let mut indices = Buffer::new(
            device,
            index_bytes.len() as u64,
            vk::BufferUsageFlags::INDEX_BUFFER,
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
            &format!("index buffer ({index_count} u32)"),
        )?;
        indices.write(0, &index_bytes)?;
        Ok(MeshBuffers {
            vertices,
            indices,
            index_count,
        })
    }
}
