//! The scene's meshes and textures on the device: vertex and index buffers,
//! and each texture's image with the descriptor set that binds it (its
//! levels read back only when a check asks).

use std::cell::OnceCell;
use std::sync::Arc;
use std::time::Instant;

use crate::error::{Error, Result};
use crate::model::scene::Prepared;
use crate::reference::texture::SampledTexture;
use crate::shader_interface::texture::{Filter, Texture, Wrap};
use crate::trace;
use crate::vulkan::descriptors::DescriptorSet;
use crate::vulkan::device::Device;
use crate::vulkan::mesh_buffers::MeshBuffers;
use crate::vulkan::pipeline::PipelineLayout;
use crate::vulkan::texture_image::TextureImage;

/// A texture on the device, and its levels as the GPU holds them, read
/// back the first time a check asks ([`ModelRenderer::draw_textures`]).
pub(super) struct DeviceTexture {
    image: TextureImage,
    filter: Filter,
    wrap: Wrap,
    sampled: OnceCell<SampledTexture>,
}

impl DeviceTexture {
    /// The levels, read back on first use.
    pub(super) fn sampled(&self) -> Result<&SampledTexture> {
        if let Some(sampled) = self.sampled.get() {
            return Ok(sampled);
        }
        let levels = self.image.read_levels()?;
        Ok(self.sampled.get_or_init(|| SampledTexture {
            levels,
            filter: self.filter,
            wrap: self.wrap,
        }))
    }
}

/// The scene's textures on the device, each with the descriptor set that
/// binds it: slot 0 is the white texture of untextured materials, slot
/// i + 1 the scene's texture i.
pub(super) fn upload_textures(
    device: &Arc<Device>,
    layout: &PipelineLayout,
    scene_textures: &[Texture],
) -> Result<(Vec<DeviceTexture>, Vec<DescriptorSet>)> {
    let mut textures = Vec::with_capacity(scene_textures.len() + 1);
    for texture in std::iter::once(&Texture::white()).chain(scene_textures) {
        let image = TextureImage::new(device, texture)?;
        textures.push(DeviceTexture {
            image,
            filter: texture.filter,
            wrap: texture.wrap,
            sampled: OnceCell::new(),
        });
    }
    let texture_sets = textures
        .iter()
        .map(|DeviceTexture { image, .. }| {
            DescriptorSet::with_texture(
                device,
                layout.set_layouts[1],
                image.image.view,
                image.sampler,
            )
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((textures, texture_sets))
}

/// How a mesh's vertices go to the device.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stream {
    /// As the mesh holds them: each vertex once, shared by its triangles.
    Indexed,
    /// [`crate::mesh::Mesh::unwelded`]: three vertices of its own per
    /// triangle, so the taps' vertex shader can name the triangle by its
    /// first vertex (`gl_VertexIndex / 3`) where `gl_PrimitiveID` would
    /// need `geometryShader`. The same triangles in the same order, so the
    /// same rasterization and the same inputs per fragment.
    Unwelded,
}

/// The prepared meshes in vertex and index buffers, as `stream` says.
pub(super) fn upload_meshes(
    device: &Arc<Device>,
    prepared: &Prepared,
    stream: Stream,
) -> Result<Vec<MeshBuffers>> {
    let started = Instant::now();
    let meshes = prepared
        .meshes
        .iter()
        .map(|m| match stream {
            Stream::Indexed => MeshBuffers::new(device, m),
            Stream::Unwelded => MeshBuffers::new(device, &m.unwelded().map_err(Error::Mesh)?),
        })
        .collect::<Result<Vec<_>>>()?;
    let triangles: usize = prepared.meshes.iter().map(|m| m.triangle_count()).sum();
    trace::step(
        started,
        "upload meshes",
        format_args!(
            "{} meshes, {triangles} triangles{}",
            meshes.len(),
            match stream {
                Stream::Indexed => "",
                Stream::Unwelded => ", unwelded for the taps",
            }
        ),
    );
    Ok(meshes)
}
