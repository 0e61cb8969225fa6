//! Textures on the device: a sampled image with its mip chain built on the
//! GPU by `vkCmdBlitImage`, its sampler, and the levels read back, so the
//! cross-check samples exactly the texels the GPU samples.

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
        let levels = texture.mip_levels();
        let extent = vk::Extent2D {
            width: texture.width,
            height: texture.height,
        };
        let image = Image::with_levels(
            device,
            extent,
            FLOAT_FORMAT,
            vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_DST
                | vk::ImageUsageFlags::TRANSFER_SRC,
            vk::ImageAspectFlags::COLOR,
            levels,
            &format!("texture {} ({levels} levels)", texture.name),
        )?;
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
        let sizes: Vec<(u32, u32)> = (0..levels)
            .map(|l| ((texture.width >> l).max(1), (texture.height >> l).max(1)))
            .collect();
        let offsets: Vec<u64> = sizes
            .iter()
            .scan(0u64, |at, &(w, h)| {
                let here = *at;
                *at += u64::from(w) * u64::from(h) * 16;
                Some(here)
            })
            .collect();
        let total: u64 = sizes
            .iter()
            .map(|&(w, h)| u64::from(w) * u64::from(h) * 16)
            .sum();
        let readback = Buffer::new(
            device,
            total,
            vk::BufferUsageFlags::TRANSFER_DST,
            vk::MemoryPropertyFlags::HOST_CACHED,
            "texture readback buffer",
        )?;

        let mut commands = Commands::new(device)?;
        let d = &device.device;
        let cmd = commands.begin()?;
        barriers::record(
            d,
            cmd,
            "texture upload",
            &[barriers::undefined_to_transfer_dst(image.image, levels)],
            &[],
        );
        let layers = |level| vk::ImageSubresourceLayers {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            mip_level: level,
            base_array_layer: 0,
            layer_count: 1,
        };
        let copy = |(w, h): (u32, u32), level, offset| {
            vk::BufferImageCopy::default()
                .buffer_offset(offset)
                .image_subresource(layers(level))
                .image_extent(vk::Extent3D {
                    width: w,
                    height: h,
                    depth: 1,
                })
        };
        // SAFETY: the command buffer is recording; the image is in the layout given.
        unsafe {
            d.cmd_copy_buffer_to_image(
                cmd,
                staging.buffer,
                image.image,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[copy(sizes[0], 0, 0)],
            );
        }
        for level in 1..levels {
            barriers::record(
                d,
                cmd,
                "mip level written",
                &[barriers::mip_written_to_transfer_src(
                    image.image,
                    level - 1,
                )],
                &[],
            );
            let corner = |(w, h): (u32, u32)| vk::Offset3D {
                x: w as i32,
                y: h as i32,
                z: 1,
            };
            let blit = vk::ImageBlit2::default()
                .src_subresource(layers(level - 1))
                .src_offsets([vk::Offset3D::default(), corner(sizes[level as usize - 1])])
                .dst_subresource(layers(level))
                .dst_offsets([vk::Offset3D::default(), corner(sizes[level as usize])]);
            let info = vk::BlitImageInfo2::default()
                .src_image(image.image)
                .src_image_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
                .dst_image(image.image)
                .dst_image_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
                .regions(std::slice::from_ref(&blit))
                .filter(vk::Filter::LINEAR);
            unsafe { d.cmd_blit_image2(cmd, &info) };
        }
        barriers::record(
            d,
            cmd,
            "last mip level written",
            &[barriers::mip_written_to_transfer_src(
                image.image,
                levels - 1,
            )],
            &[],
        );
        let regions: Vec<_> = (0..levels)
            .map(|l| copy(sizes[l as usize], l, offsets[l as usize]))
            .collect();
        unsafe {
            d.cmd_copy_image_to_buffer(
                cmd,
                image.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                readback.buffer,
                &regions,
            );
        }
        barriers::record(
            d,
            cmd,
            "texture ready",
            &[barriers::transfer_src_to_shader_read(image.image, levels)],
            &[barriers::transfer_write_to_host_read(readback.buffer)],
        );
        commands.submit_and_wait()?;

        let bytes = readback.read()?;
        let levels_read = sizes
            .iter()
            .zip(&offsets)
            .map(|(&(width, height), &offset)| {
                let len = (u64::from(width) * u64::from(height) * 16) as usize;
                let texels = bytes[offset as usize..offset as usize + len]
                    .chunks_exact(16)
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
            .collect();

        let filter = if texture.filter == Filter::Nearest {
            vk::Filter::NEAREST
        } else {
            vk::Filter::LINEAR
        };
        let address = match texture.wrap {
            Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
            Wrap::Clamp => vk::SamplerAddressMode::CLAMP_TO_EDGE,
            Wrap::Mirror => vk::SamplerAddressMode::MIRRORED_REPEAT,
        };
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(filter)
            .min_filter(filter)
            .mipmap_mode(if texture.filter == Filter::Trilinear {
                vk::SamplerMipmapMode::LINEAR
            } else {
                vk::SamplerMipmapMode::NEAREST
            })
            .address_mode_u(address)
            .address_mode_v(address)
            .address_mode_w(address)
            .min_lod(0.0)
            // Nearest and linear sample the base level only.
            .max_lod((levels - 1) as f32)
            .anisotropy_enable(false)
            .unnormalized_coordinates(false);
        let sampler = unsafe { d.create_sampler(&info, None) }.vk("vkCreateSampler")?;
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

impl Drop for TextureImage {
    fn drop(&mut self) {
        // SAFETY: every submit that sampled this texture was waited for; the
        // image field drops after the sampler, which was created last.
        unsafe { self.device.device.destroy_sampler(self.sampler, None) };
    }
}
