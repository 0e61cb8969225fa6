//! Step 4: the offscreen attachments: an image in device-local memory and its view.

use std::sync::Arc;

use ash::vk;

use super::device::Device;
use super::memory;
use crate::error::{Result, VkResultExt};
use crate::trace;

/// An attachment image, its memory and a view of its one mip level.
pub struct Image {
    /// The image handle.
    pub image: vk::Image,
    /// The view rendering writes through.
    pub view: vk::ImageView,
    /// Its format.
    pub format: vk::Format,
    /// Its size.
    pub extent: vk::Extent2D,
    /// COLOR or DEPTH.
    pub aspect: vk::ImageAspectFlags,
    memory: vk::DeviceMemory,
    /// What it is for, as the trace and the errors name it.
    name: String,
    device: Arc<Device>,
}

impl Image {
    /// `vkCreateImage` (2D, optimal tiling, one mip, one layer, initial layout
    /// UNDEFINED) + device-local memory + `vkCreateImageView`.
    pub fn new(
        device: &Arc<Device>,
        extent: vk::Extent2D,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
        what: &str,
    ) -> Result<Self> {
        Self::with_levels(device, extent, format, usage, aspect, 1, what)
    }

    /// The same with `levels` mip levels; the view covers all of them.
    pub fn with_levels(
        device: &Arc<Device>,
        extent: vk::Extent2D,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
        levels: u32,
        what: &str,
    ) -> Result<Self> {
        Self::build(
            device,
            extent,
            format,
            usage,
            aspect,
            (levels, vk::SampleCountFlags::TYPE_1),
            what,
        )
    }

    /// A multisampled attachment (one level): rendering writes its samples,
    /// and a resolve averages them into a single-sample image.
    pub fn multisampled(
        device: &Arc<Device>,
        extent: vk::Extent2D,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
        samples: vk::SampleCountFlags,
        what: &str,
    ) -> Result<Self> {
        Self::build(device, extent, format, usage, aspect, (1, samples), what)
    }

    fn build(
        device: &Arc<Device>,
        extent: vk::Extent2D,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
        (levels, samples): (u32, vk::SampleCountFlags),
        what: &str,
    ) -> Result<Self> {
        let d = &device.device;
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D {
                width: extent.width,
                height: extent.height,
                depth: 1,
            })
            .mip_levels(levels.max(1))
            .array_layers(1)
            .samples(samples)
            // Optimal tiling with a copy to a buffer works for every format;
            // linear tiling is optional for many.
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid device and create info.
        let image = trace::call(
            "vkCreateImage",
            format_args!(
                "{what}: {}x{} {format:?}, {levels} level(s), {samples:?} sample(s), {usage:?}",
                extent.width, extent.height
            ),
            || unsafe { d.create_image(&info, None) },
        )
        .vk("vkCreateImage")?;
        let requirements = trace::call("vkGetImageMemoryRequirements", what, || unsafe {
            d.get_image_memory_requirements(image)
        });
        let (memory, _, _) = match memory::allocate(
            device,
            requirements,
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
            vk::MemoryPropertyFlags::empty(),
            what,
        ) {
            Ok(m) => m,
            Err(e) => {
                trace::call("vkDestroyImage", what, || unsafe {
                    d.destroy_image(image, None)
                });
                return Err(e);
            }
        };
        let mut this = Image {
            image,
            view: vk::ImageView::null(),
            format,
            extent,
            aspect,
            memory,
            name: what.to_owned(),
            device: Arc::clone(device),
        };
        trace::call("vkBindImageMemory", what, || unsafe {
            d.bind_image_memory(image, memory, 0)
        })
        .vk("vkBindImageMemory")?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(image)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(subresource_levels(aspect, 0, levels.max(1)));
        this.view = trace::call("vkCreateImageView", what, || unsafe {
            d.create_image_view(&view_info, None)
        })
        .vk("vkCreateImageView")?;
        Ok(this)
    }
}

/// The whole image: mip 0, layer 0.
pub fn subresource_range(aspect: vk::ImageAspectFlags) -> vk::ImageSubresourceRange {
    subresource_levels(aspect, 0, 1)
}

/// Mip levels `base..base + count` of layer 0.
pub fn subresource_levels(
    aspect: vk::ImageAspectFlags,
    base: u32,
    count: u32,
) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: aspect,
        base_mip_level: base,
        level_count: count,
        base_array_layer: 0,
        layer_count: 1,
    }
}

/// The copy of a whole colour image into a buffer with packed rows.
///
/// Row length and image height 0 mean "tightly packed": each row is width ×
/// pixel size bytes in the buffer, whatever row pitch the image uses inside,
/// so the host reads rows without a stride.
pub fn whole_image_to_packed_rows(extent: vk::Extent2D) -> vk::BufferImageCopy {
    vk::BufferImageCopy::default()
        .buffer_offset(0)
        .buffer_row_length(0)
        .buffer_image_height(0)
        .image_subresource(vk::ImageSubresourceLayers {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        })
        .image_extent(vk::Extent3D {
            width: extent.width,
            height: extent.height,
            depth: 1,
        })
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: the caller waited for every submit that used this image.
        let d = &self.device.device;
        if self.view != vk::ImageView::null() {
            trace::call("vkDestroyImageView", &self.name, || unsafe {
                d.destroy_image_view(self.view, None)
            });
        }
        trace::call("vkFreeMemory", &self.name, || unsafe {
            d.free_memory(self.memory, None)
        });
        trace::call("vkDestroyImage", &self.name, || unsafe {
            d.destroy_image(self.image, None)
        });
    }
}
