//! Textures on the device: a sampled image in the texture's format
//! (`R8G8B8A8_SRGB` for an 8-bit file, `R32G32B32A32_SFLOAT` otherwise, see
//! [`crate::shader_interface::texture`]), its mip chain built on the GPU by
//! `vkCmdBlitImage`, and its sampler.
//!
//! [`TextureImage::new`], in order:
//!
//! 1. check the format's features, and the size against `maxImageDimension2D`;
//! 2. create the image, all levels;
//! 3. level 0, a band of rows at a time: decode the band straight into the
//!    staging buffer ([`crate::shader_interface::texel_rows`]), copy it into the image,
//!    submit and wait (the one staging buffer is reused, so a 8192² texture
//!    needs 8 MiB of it, not 256);
//! 4. one submission: blit each level from the one above (the blit decodes
//!    an sRGB source before it filters and encodes for an sRGB destination,
//!    `chapters/copies.adoc`), then hand every level to the fragment shader;
//! 5. create the sampler.
//!
//! Nothing is read back then. A check that must sample exactly what the GPU
//! samples asks [`TextureImage::read_levels`].

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use super::barriers;
use super::buffer::Buffer;
use super::commands::Commands;
use super::device::Device;
use super::image::Image;
use crate::error::{Error, Result, VkResultExt};
use crate::shader_interface::mip_levels::{Level, LevelTexels};
use crate::shader_interface::texel_rows::TexelRows;
use crate::shader_interface::texture::{Filter, TexelFormat, Texture, Wrap};
use crate::trace;

/// The most bytes of level 0 one band of the upload carries.
const BAND_BYTES: usize = 8 << 20;

/// A texture image and its sampler.
pub struct TextureImage {
    /// The sampler (its filter and wrap mode are the texture's).
    pub sampler: vk::Sampler,
    /// The image and its view of all levels.
    pub image: Image,
    /// The texels' format.
    pub format: TexelFormat,
    /// Width and height of each level, level 0 first.
    sizes: Vec<(u32, u32)>,
    device: Arc<Device>,
}

/// The Vulkan format of a texel format.
#[must_use]
pub fn vk_format(format: TexelFormat) -> vk::Format {
    match format {
        TexelFormat::Srgb8 => vk::Format::R8G8B8A8_SRGB,
        TexelFormat::LinearFloat => vk::Format::R32G32B32A32_SFLOAT,
    }
}

impl TextureImage {
    /// Uploads `texture` a band of rows at a time, builds its mip chain on the
    /// GPU, and leaves the image ready to sample.
    pub fn new(device: &Arc<Device>, texture: &Texture) -> Result<Self> {
        let started = Instant::now();
        let format = vk_format(texture.format);
        check_supported(device, texture, format)?;
        let levels = texture.mip_levels();
        let sizes: Vec<(u32, u32)> = (0..levels)
            .map(|l| ((texture.width >> l).max(1), (texture.height >> l).max(1)))
            .collect();
        let image = create_image(device, texture, format, levels)?;
        let bands = upload_base_level(device, &image, texture)?;
        let mut commands = Commands::new(device)?;

        let d = &device.device;
        let cmd = commands.begin()?;
        record_mip_chain(d, cmd, image.image, &sizes);
        barriers::record(
            d,
            cmd,
            "texture ready",
            &[barriers::transfer_src_to_shader_read(image.image, levels)],
            &[],
        );
        commands.submit_and_wait()?;
        let sampler = create_sampler(d, texture, levels)?;
        trace::step(
            started,
            "texture upload + mipmaps",
            format_args!(
                "{}: {}x{} {format:?}, level 0 in {bands} band(s), {levels} levels by \
                 vkCmdBlitImage, {:?} filter, {:?} wrap",
                texture.name, texture.width, texture.height, texture.filter, texture.wrap
            ),
        );
        drop(commands);
        Ok(TextureImage {
            sampler,
            image,
            format: texture.format,
            sizes,
            device: Arc::clone(device),
        })
    }

    /// Every mip level as the GPU holds it, copied back: what the
    /// cross-check samples. Call only while no submitted work samples the image.
    pub fn read_levels(&self) -> Result<Vec<Level>> {
        let started = Instant::now();
        let texel_bytes = self.format.bytes() as u64;
        let level_bytes = |(w, h): (u32, u32)| u64::from(w) * u64::from(h) * texel_bytes;
        let offsets: Vec<u64> = self
            .sizes
            .iter()
            .scan(0u64, |at, &size| {
                let here = *at;
                *at += level_bytes(size);
                Some(here)
            })
            .collect();
        let total: u64 = self.sizes.iter().map(|&size| level_bytes(size)).sum();
        let readback = Buffer::new(
            &self.device,
            total,
            vk::BufferUsageFlags::TRANSFER_DST,
            vk::MemoryPropertyFlags::HOST_CACHED,
            "texture readback buffer",
        )?;
        let levels = self.sizes.len() as u32;
        let mut commands = Commands::new(&self.device)?;
        let d = &self.device.device;
        let cmd = commands.begin()?;
        let image = self.image.image;
        barriers::record(
            d,
            cmd,
            "texture to readback",
            &[barriers::shader_read_to_transfer_src(image, levels)],
            &[],
        );
        let regions: Vec<_> = (0..levels)
            .map(|l| level_copy(self.sizes[l as usize], l, offsets[l as usize]))
            .collect();
        // SAFETY: the command buffer is recording; every level is in TRANSFER_SRC.
        trace::call(
            "vkCmdCopyImageToBuffer",
            format_args!("{levels} levels to packed rows"),
            || unsafe {
                d.cmd_copy_image_to_buffer(
                    cmd,
                    image,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    readback.buffer,
                    &regions,
                )
            },
        );
        barriers::record(
            d,
            cmd,
            "texture read back",
            &[barriers::transfer_src_to_shader_read(image, levels)],
            &[barriers::transfer_write_to_host_read(readback.buffer)],
        );
        commands.submit_and_wait()?;
        let bytes = readback.read()?;
        let read = self
            .sizes
            .iter()
            .zip(&offsets)
            .map(|(&(width, height), &offset)| {
                let level =
                    &bytes[offset as usize..(offset + level_bytes((width, height))) as usize];
                let texels = match self.format {
                    TexelFormat::Srgb8 => LevelTexels::Srgb8(
                        level
                            .chunks_exact(4)
                            .map(|t| [t[0], t[1], t[2], t[3]])
                            .collect(),
                    ),
                    TexelFormat::LinearFloat => LevelTexels::Float(
                        level
                            .chunks_exact(16)
                            .map(|t| {
                                std::array::from_fn(|k| {
                                    f32::from_ne_bytes([
                                        t[4 * k],
                                        t[4 * k + 1],
                                        t[4 * k + 2],
                                        t[4 * k + 3],
                                    ])
                                })
                            })
                            .collect(),
                    ),
                };
                Level {
                    width,
                    height,
                    texels,
                }
            })
            .collect();
        trace::step(
            started,
            "texture readback",
            format_args!("{levels} levels, {total} B"),
        );
        Ok(read)
    }
}

/// The device can sample, copy and blit `format` images, and one of the
/// texture's size (`maxImageDimension2D`, named when exceeded).
fn check_supported(device: &Device, texture: &Texture, format: vk::Format) -> Result<()> {
    let needed = vk::FormatFeatureFlags::SAMPLED_IMAGE
        | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR
        | vk::FormatFeatureFlags::TRANSFER_SRC
        | vk::FormatFeatureFlags::TRANSFER_DST
        | vk::FormatFeatureFlags::BLIT_SRC
        | vk::FormatFeatureFlags::BLIT_DST;
    device.require_format(format, needed)?;
    let max = device.physical.limits.max_image_dimension2_d;
    if texture.width > max || texture.height > max {
        return Err(Error::Unsupported(format!(
            "texture {}: {}x{} exceeds the largest 2D image {} takes, \
             maxImageDimension2D = {max} texels a side",
            texture.name, texture.width, texture.height, device.physical.name
        )));
    }
    Ok(())
}

/// The image and its memory, with `levels` mip levels: sampled by the
/// shader, written by the upload and the blits, read by the blits and the
/// readback.
fn create_image(
    device: &Arc<Device>,
    texture: &Texture,
    format: vk::Format,
    levels: u32,
) -> Result<Image> {
    let extent = vk::Extent2D {
        width: texture.width,
        height: texture.height,
    };
    Image::with_levels(
        device,
        extent,
        format,
        vk::ImageUsageFlags::SAMPLED
            | vk::ImageUsageFlags::TRANSFER_DST
            | vk::ImageUsageFlags::TRANSFER_SRC,
        vk::ImageAspectFlags::COLOR,
        levels,
        &format!("texture {} ({levels} levels)", texture.name),
    )
}

/// Step 3: level 0, a band of rows at a time. Two staging buffers take
/// turns: while the device copies one band into the image, the host decodes
/// the next into the other, once that buffer's previous copy is waited for.
/// Every level is left in TRANSFER_DST. Returns how many bands it took.
fn upload_base_level(device: &Arc<Device>, image: &Image, texture: &Texture) -> Result<u32> {
    let mut rows = TexelRows::open(texture)?;
    let row_bytes = rows.row_bytes();
    let band_rows = (BAND_BYTES / row_bytes).clamp(1, texture.height as usize) as u32;
    let bands = texture.height.div_ceil(band_rows);
    // One command buffer and staging buffer per band in flight.
    let mut in_flight = (0..bands.min(2))
        .map(|slot| {
            Ok((
                Commands::new(device)?,
                Buffer::new(
                    device,
                    u64::from(band_rows) * row_bytes as u64,
                    vk::BufferUsageFlags::TRANSFER_SRC,
                    vk::MemoryPropertyFlags::empty(),
                    &format!("texture staging band {slot}"),
                )?,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    let d = &device.device;
    let levels = texture.mip_levels();
    let slots = in_flight.len();
    for band in 0..bands {
        let (commands, staging) = &mut in_flight[band as usize % slots];
        let top = band * band_rows;
        let count = band_rows.min(texture.height - top);
        // The copy that last read this buffer is done before the host overwrites it.
        commands.wait()?;
        staging.write_with(0, count as usize * row_bytes, |out| rows.read(out))?;
        let cmd = commands.begin()?;
        let barrier = if band == 0 {
            barriers::undefined_to_transfer_dst(image.image, levels)
        } else {
            barriers::band_to_next_band(image.image)
        };
        barriers::record(d, cmd, "texture band", &[barrier], &[]);
        let copy = vk::BufferImageCopy::default()
            .buffer_offset(0)
            .image_subresource(color_layers(0))
            .image_offset(vk::Offset3D {
                x: 0,
                y: top as i32,
                z: 0,
            })
            .image_extent(vk::Extent3D {
                width: texture.width,
                height: count,
                depth: 1,
            });
        // SAFETY: the command buffer is recording; level 0 is in TRANSFER_DST.
        trace::call(
            "vkCmdCopyBufferToImage",
            format_args!("band {band}: rows {top}..{} of level 0", top + count),
            || unsafe {
                d.cmd_copy_buffer_to_image(
                    cmd,
                    staging.buffer,
                    image.image,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[copy],
                )
            },
        );
        commands.submit()?;
    }
    for (commands, _) in &mut in_flight {
        commands.wait()?;
    }
    Ok(bands)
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

/// Records the mip chain: each level blitted (linear) from the one above,
/// once that one is written and turned TRANSFER_SRC; the last level is
/// turned too, so every level ends in TRANSFER_SRC_OPTIMAL.
fn record_mip_chain(
    d: &ash::Device,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    sizes: &[(u32, u32)],
) {
    let levels = sizes.len() as u32;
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
            .src_offsets([vk::Offset3D::default(), corner(sizes[level as usize - 1])])
            .dst_subresource(color_layers(level))
            .dst_offsets([vk::Offset3D::default(), corner(sizes[level as usize])]);
        let info = vk::BlitImageInfo2::default()
            .src_image(image)
            .src_image_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
            .dst_image(image)
            .dst_image_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .regions(std::slice::from_ref(&blit))
            .filter(vk::Filter::LINEAR);
        // SAFETY: the command buffer is recording; the source level is in
        // TRANSFER_SRC and the destination level in TRANSFER_DST.
        trace::call(
            "vkCmdBlitImage2",
            format_args!(
                "level {} {:?} to level {level} {:?}, LINEAR",
                level - 1,
                sizes[level as usize - 1],
                sizes[level as usize]
            ),
            || unsafe { d.cmd_blit_image2(cmd, &info) },
        );
    }
    barriers::record(
        d,
        cmd,
        "last mip level written",
        &[barriers::mip_written_to_transfer_src(image, levels - 1)],
        &[],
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
    trace::call(
        "vkCreateSampler",
        format_args!(
            "{filter:?}, mipmaps {mipmap_mode:?}, {address:?}, LOD 0..={}",
            levels - 1
        ),
        || unsafe { d.create_sampler(&info, None) },
    )
    .vk("vkCreateSampler")
}

impl Drop for TextureImage {
    fn drop(&mut self) {
        // SAFETY: every submit that sampled this texture was waited for; the
        // image field drops after the sampler, which was created last.
        trace::call("vkDestroySampler", "the texture's", || unsafe {
            self.device.device.destroy_sampler(self.sampler, None)
        });
    }
}
