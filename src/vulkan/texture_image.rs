//! Textures on the device: a sampled image with its mip chain built on the
//! GPU by `vkCmdBlitImage`, its sampler, and the levels read back, so the
//! cross-check samples exactly the texels the GPU samples.
//!
//! [`TextureImage::new`] is one submission, in these steps: check the format
//! and size, create the image (all levels, TRANSFER_DST), fill a staging
//! buffer, copy it into level 0, blit each level from the one above, copy
//! every level into a readback buffer, hand the image to the fragment shader,
//! and after the wait read the levels and create the sampler.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use super::barriers;
use super::buffer::Buffer;
use super::commands::Commands;
use super::device::Device;
use super::image::Image;
use super::pipeline::FLOAT_FORMAT;
use crate::error::{Error, Result, VkResultExt};
use crate::model::texture::{Filter, Texture, Wrap};
use crate::reference::texture::Level;
use crate::trace;

/// Bytes per texel of [`FLOAT_FORMAT`] (RGBA, four f32).
const TEXEL_BYTES: u64 = 16;

/// A texture image, its sampler, and its levels as the GPU holds them.
pub struct TextureImage {
    /// The sampler (its filter and wrap mode are the texture's).
    pub sampler: vk::Sampler,
    /// Every mip level, read back after the GPU built them.
    pub levels: Vec<Level>,
    /// The image and its view of all levels.
    pub image: Image,
    device: Arc<Device>,
}

impl TextureImage {
    /// Uploads `texture` through a staging buffer, builds its mip chain on the
    /// GPU, reads every level back, and leaves the image ready to sample.
    pub fn new(device: &Arc<Device>, texture: &Texture) -> Result<Self> {
        let started = Instant::now();
        check_supported(device, texture)?;
        let levels = texture.mip_levels();
        let image = create_image(device, texture, levels)?;
        let staging = staging_buffer(device, texture)?;
        let layout = LevelLayout::new(texture, levels);
        let readback = Buffer::new(
            device,
            layout.total,
            vk::BufferUsageFlags::TRANSFER_DST,
            vk::MemoryPropertyFlags::HOST_CACHED,
            "texture readback buffer",
        )?;

        let mut commands = Commands::new(device)?;
        let d = &device.device;
        let cmd = commands.begin()?;
        record_upload(d, cmd, image.image, &staging, &layout);
        record_mip_chain(d, cmd, image.image, &layout);
        record_readback(d, cmd, image.image, &readback, &layout);
        commands.submit_and_wait()?;

        let levels_read = layout.read_levels(readback.read()?);
        let sampler = create_sampler(d, texture, levels)?;
        trace::step(
            started,
            "texture upload + mipmaps",
            format_args!(
                "{}: {}x{} {FLOAT_FORMAT:?}, {levels} levels by vkCmdBlitImage, {:?} filter, {:?} wrap",
                texture.name, texture.width, texture.height, texture.filter, texture.wrap
            ),
        );
        drop(commands);
        Ok(TextureImage {
            sampler,
            levels: levels_read,
            image,
            device: Arc::clone(device),
        })
    }
}

/// The device can sample, copy and blit [`FLOAT_FORMAT`] images, and one of
/// the texture's size.
fn check_supported(device: &Device, texture: &Texture) -> Result<()> {
    let needed = vk::FormatFeatureFlags::SAMPLED_IMAGE
        | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR
        | vk::FormatFeatureFlags::TRANSFER_SRC
        | vk::FormatFeatureFlags::TRANSFER_DST
        | vk::FormatFeatureFlags::BLIT_SRC
        | vk::FormatFeatureFlags::BLIT_DST;
    device.require_format(FLOAT_FORMAT, needed)?;
    let max = device.physical.limits.max_image_dimension2_d;
    if texture.width > max || texture.height > max {
        return Err(Error::InvalidParameter(format!(
            "texture {}: {}x{} exceeds maxImageDimension2D {max}",
            texture.name, texture.width, texture.height
        )));
    }
    Ok(())
}

/// The image and its memory, with `levels` mip levels: sampled by the
/// shader, written by the upload and the blits, read by the blits and the
/// readback.
fn create_image(device: &Arc<Device>, texture: &Texture, levels: u32) -> Result<Image> {
    let extent = vk::Extent2D {
        width: texture.width,
        height: texture.height,
    };
    Image::with_levels(
        device,
        extent,
        FLOAT_FORMAT,
        vk::ImageUsageFlags::SAMPLED
            | vk::ImageUsageFlags::TRANSFER_DST
            | vk::ImageUsageFlags::TRANSFER_SRC,
        vk::ImageAspectFlags::COLOR,
        levels,
        &format!("texture {} ({levels} levels)", texture.name),
    )
}

/// A host-visible buffer holding the texels of level 0, rows packed.
fn staging_buffer(device: &Arc<Device>, texture: &Texture) -> Result<Buffer> {
    let bytes: Vec<u8> = texture
        .texels
        .iter()
        .flatten()
        .flat_map(|c| c.to_ne_bytes())
        .collect();
    let mut staging = Buffer::new(
        device,
        bytes.len() as u64,
        vk::BufferUsageFlags::TRANSFER_SRC,
        vk::MemoryPropertyFlags::empty(),
        "texture staging buffer",
    )?;
    staging.write(0, &bytes)?;
    Ok(staging)
}

/// The mip levels' sizes, and where each lies in the readback buffer: one
/// after another from level 0, rows packed.
struct LevelLayout {
    /// Width and height of each level, level 0 first.
    sizes: Vec<(u32, u32)>,
    /// Byte offset of each level.
    offsets: Vec<u64>,
    /// Bytes of all levels.
    total: u64,
}

impl LevelLayout {
    /// Level `l` is the texture halved `l` times, at least 1×1.
    fn new(texture: &Texture, levels: u32) -> Self {
        let sizes: Vec<(u32, u32)> = (0..levels)
            .map(|l| ((texture.width >> l).max(1), (texture.height >> l).max(1)))
            .collect();
        let offsets: Vec<u64> = sizes
            .iter()
            .scan(0u64, |at, &size| {
                let here = *at;
                *at += level_bytes(size);
                Some(here)
            })
            .collect();
        let total: u64 = sizes.iter().map(|&size| level_bytes(size)).sum();
        LevelLayout {
            sizes,
            offsets,
            total,
        }
    }

    /// How many levels there are.
    fn levels(&self) -> u32 {
        // At most 32, one per bit of a u32 size.
        self.sizes.len() as u32
    }

    /// Each level's texels from the readback buffer's `bytes`.
    fn read_levels(&self, bytes: &[u8]) -> Vec<Level> {
        self.sizes
            .iter()
            .zip(&self.offsets)
            .map(|(&(width, height), &offset)| {
                let len = level_bytes((width, height)) as usize;
                let texels = bytes[offset as usize..offset as usize + len]
                    .chunks_exact(TEXEL_BYTES as usize)
                    .map(|t| {
                        std::array::from_fn(|k| {
                            f32::from_ne_bytes([t[4 * k], t[4 * k + 1], t[4 * k + 2], t[4 * k + 3]])
                        })
                    })
                    .collect();
                Level {
                    width,
                    height,
                    texels,
                }
            })
            .collect()
    }
}

/// Bytes of one level of this size.
fn level_bytes((width, height): (u32, u32)) -> u64 {
    u64::from(width) * u64::from(height) * TEXEL_BYTES
}

/// Mip level `level` of the colour aspect, one layer.
fn color_layers(level: u32) -> vk::ImageSubresourceLayers {
    vk::ImageSubresourceLayers {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        mip_level: level,
        base_array_layer: 0,
        layer_count: 1,
    }
}

/// A copy between mip level `level` (of size `(w, h)`) and packed rows at
/// `offset` in a buffer.
fn level_copy((w, h): (u32, u32), level: u32, offset: u64) -> vk::BufferImageCopy {
    vk::BufferImageCopy::default()
        .buffer_offset(offset)
        .image_subresource(color_layers(level))
        .image_extent(vk::Extent3D {
            width: w,
            height: h,
            depth: 1,
        })
}

/// Records: every level to TRANSFER_DST, then the staging buffer into level 0.
fn record_upload(
    d: &ash::Device,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    staging: &Buffer,
    layout: &LevelLayout,
) {
    let levels = layout.levels();
    barriers::record(
        d,
        cmd,
        "texture upload",
        &[barriers::undefined_to_transfer_dst(image, levels)],
        &[],
    );
    // SAFETY: the command buffer is recording; the image is in the layout given.
    unsafe {
        d.cmd_copy_buffer_to_image(
            cmd,
            staging.buffer,
            image,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            &[level_copy(layout.sizes[0], 0, 0)],
        );
    }
}

/// Records the mip chain: each level blitted (linear) from the one above,
/// once that one is written and turned TRANSFER_SRC; the last level is
/// turned too, so every level ends in TRANSFER_SRC_OPTIMAL.
fn record_mip_chain(
    d: &ash::Device,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    layout: &LevelLayout,
) {
    let levels = layout.levels();
    let corner = |(w, h): (u32, u32)| vk::Offset3D {
        x: w as i32,
        y: h as i32,
        z: 1,
    };
    for level in 1..levels {
        barriers::record(
            d,
            cmd,
            "mip level written",
            &[barriers::mip_written_to_transfer_src(image, level - 1)],
            &[],
        );
        let blit = vk::ImageBlit2::default()
            .src_subresource(color_layers(level - 1))
            .src_offsets([
                vk::Offset3D::default(),
                corner(layout.sizes[level as usize - 1]),
            ])
            .dst_subresource(color_layers(level))
            .dst_offsets([
                vk::Offset3D::default(),
                corner(layout.sizes[level as usize]),
            ]);
        let info = vk::BlitImageInfo2::default()
            .src_image(image)
            .src_image_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
            .dst_image(image)
            .dst_image_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .regions(std::slice::from_ref(&blit))
            .filter(vk::Filter::LINEAR);
        // SAFETY: the command buffer is recording; the source level is in
        // TRANSFER_SRC and the destination level in TRANSFER_DST.
        unsafe { d.cmd_blit_image2(cmd, &info) };
    }
    barriers::record(
        d,
        cmd,
        "last mip level written",
        &[barriers::mip_written_to_transfer_src(image, levels - 1)],
        &[],
    );
}

/// Records: every level into the readback buffer, then the image to the
/// fragment shader's layout and the buffer to the host.
fn record_readback(
    d: &ash::Device,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    readback: &Buffer,
    layout: &LevelLayout,
) {
    let levels = layout.levels();
    let regions: Vec<_> = (0..levels)
        .map(|l| level_copy(layout.sizes[l as usize], l, layout.offsets[l as usize]))
        .collect();
    // SAFETY: the command buffer is recording; every level is in TRANSFER_SRC.
    unsafe {
        d.cmd_copy_image_to_buffer(
            cmd,
            image,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            readback.buffer,
            &regions,
        );
    }
    barriers::record(
        d,
        cmd,
        "texture ready",
        &[barriers::transfer_src_to_shader_read(image, levels)],
        &[barriers::transfer_write_to_host_read(readback.buffer)],
    );
}

/// `vkCreateSampler` with the texture's filter and wrap mode, over its
/// `levels` mip levels.
fn create_sampler(d: &ash::Device, texture: &Texture, levels: u32) -> Result<vk::Sampler> {
    let (filter, mipmap_mode) = match texture.filter {
        Filter::Nearest => (vk::Filter::NEAREST, vk::SamplerMipmapMode::NEAREST),
        Filter::Linear => (vk::Filter::LINEAR, vk::SamplerMipmapMode::NEAREST),
        Filter::Trilinear => (vk::Filter::LINEAR, vk::SamplerMipmapMode::LINEAR),
    };
    let address = match texture.wrap {
        Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
        Wrap::Clamp => vk::SamplerAddressMode::CLAMP_TO_EDGE,
        Wrap::Mirror => vk::SamplerAddressMode::MIRRORED_REPEAT,
    };
    let info = vk::SamplerCreateInfo::default()
        .mag_filter(filter)
        .min_filter(filter)
        .mipmap_mode(mipmap_mode)
        .address_mode_u(address)
        .address_mode_v(address)
        .address_mode_w(address)
        .min_lod(0.0)
        // Nearest and linear sample the base level only (they have one).
        .max_lod((levels - 1) as f32)
        .anisotropy_enable(false)
        .unnormalized_coordinates(false);
    // SAFETY: valid device and create info.
    unsafe { d.create_sampler(&info, None) }.vk("vkCreateSampler")
}

impl Drop for TextureImage {
    fn drop(&mut self) {
        // SAFETY: every submit that sampled this texture was waited for; the
        // image field drops after the sampler, which was created last.
        unsafe { self.device.device.destroy_sampler(self.sampler, None) };
    }
}
