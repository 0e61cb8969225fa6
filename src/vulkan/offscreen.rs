//! Steps 4 and 8–10: the offscreen frame. Owns the attachments, the command
//! buffer and the readback buffers for one image size, and wraps whatever
//! draws a program records in the barriers, the rendering scope, the copies
//! and the readback that every frame needs.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use super::barriers;
use super::buffer::Buffer;
use super::commands::Commands;
use super::device::Device;
use super::image::{whole_image_to_packed_rows, Image};
use super::pipeline::{Outputs, DEPTH_FORMAT, FLOAT_FORMAT};
use crate::error::{Error, Result};
use crate::trace;

/// A rectangle of the framebuffer, in pixels, origin top-left.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
}

/// One attachment read back to the host, row 0 at the top, rows packed.
#[derive(Clone, Debug, PartialEq)]
pub enum Pixels {
    /// RGBA8 codes, 4 per pixel.
    Unorm8(Vec<u8>),
    /// RGBA f32, 4 per pixel.
    Float(Vec<f32>),
}

/// A rendered frame: one [`Pixels`] per colour attachment, in location order.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The attachments.
    pub attachments: Vec<Pixels>,
}

/// Everything needed to render frames of one size and one set of outputs:
/// the attachments, and one frame's command buffer and readback buffers.
/// Fields are declared in reverse creation order, so they drop in it.
pub struct Offscreen {
    /// A batch's second frame in flight ([`Offscreen::add_second_frame`]);
    /// a single render has none.
    second: Option<InFlight>,
    frame: InFlight,
    attachments: Attachments,
}

/// What a frame needs of its own while it is in flight: the command buffer
/// and fence it is submitted with, and one readback buffer per colour
/// attachment for its copy. A second one lets the next frame render while
/// the host still reads this one.
struct InFlight {
    readbacks: Vec<Buffer>,
    commands: Commands,
}

/// The images rendering writes, shared by every frame: a frame's barriers
/// before rendering order it after the previous frame's copy and depth writes.
struct Attachments {
    depth: Image,
    /// With MSAA, the multisampled colour attachments rendering writes; the
    /// single-sample `colors` then receive their resolve.
    multisampled: Vec<Image>,
    colors: Vec<Image>,
    outputs: Outputs,
    extent: vk::Extent2D,
    /// Whether a frame was recorded: the first one's barriers wait on nothing.
    rendered: bool,
    device: Arc<Device>,
}

impl Offscreen {
    /// Creates the single-sample attachments (checked against the device
    /// limits before anything is allocated), then the command buffer and one
    /// readback buffer per colour attachment.
    pub fn new(device: &Arc<Device>, width: u32, height: u32, outputs: Outputs) -> Result<Self> {
        Self::multisampled(device, width, height, outputs, vk::SampleCountFlags::TYPE_1)
    }

    /// As [`Offscreen::new`], with `samples` per pixel: with 4, the colour
    /// and depth attachments are multisampled and each colour one is
    /// resolved (averaged) on the GPU into a single-sample image at the end
    /// of rendering (the full model's `msaa = 4`).
    pub fn multisampled(
        device: &Arc<Device>,
        width: u32,
        height: u32,
        outputs: Outputs,
        samples: vk::SampleCountFlags,
    ) -> Result<Self> {
        check_size(device, width, height, &outputs.formats(), 1)?;
        let attachments =
            Attachments::new(device, vk::Extent2D { width, height }, outputs, samples)?;
        let frame = InFlight::new(&attachments, "")?;
        Ok(Offscreen {
            second: None,
            frame,
            attachments,
        })
    }

    /// Adds a second command buffer and readback set, so frame k + 1 renders
    /// while the host reads frame k ([`Offscreen::submit`],
    /// [`Offscreen::collect`]): `render --frames N`.
    pub fn add_second_frame(&mut self) -> Result<()> {
        let a = &self.attachments;
        check_size(
            &a.device,
            a.extent.width,
            a.extent.height,
            &a.outputs.formats(),
            2,
        )?;
        if self.second.is_none() {
            self.second = Some(InFlight::new(a, " (second frame in flight)")?);
        }
        Ok(())
    }

    /// The device this renders on.
    #[must_use]
    pub fn device(&self) -> &Arc<Device> {
        &self.attachments.device
    }

    /// The attachments' formats.
    #[must_use]
    pub fn outputs(&self) -> Outputs {
        self.attachments.outputs
    }

    /// The image size.
    pub fn extent(&self) -> vk::Extent2D {
        self.attachments.extent
    }

    /// Records, submits and waits for one frame, then reads it back.
    ///
    /// `record` records the draws, inside the rendering scope. `clear` is
    /// the clear value of the colour outputs, RGBA: the background with
    /// alpha 1, or transparent black for coverage alpha
    /// ([`crate::model::alpha`]); the taps' position and normal attachments
    /// clear to 0, whose w = 0 marks a pixel no triangle covered.
    pub fn render(
        &mut self,
        clear: [f32; 4],
        record: impl FnOnce(&ash::Device, vk::CommandBuffer) -> Result<()>,
    ) -> Result<Frame> {
        self.attachments.record(&mut self.frame, clear, record)?;
        self.frame.commands.submit()?;
        self.frame.commands.wait()?;
        self.attachments.read_back(&self.frame)
    }

    /// How many frames may be in flight: 1, or 2 after
    /// [`add_second_frame`](Offscreen::add_second_frame).
    #[must_use]
    pub fn frames_in_flight(&self) -> usize {
        1 + usize::from(self.second.is_some())
    }

    /// A batch's frame `index` (0, or 1 with a second frame) and the
    /// attachments, borrowed apart.
    fn in_flight(&mut self, index: usize) -> Result<(&mut Attachments, &mut InFlight)> {
        let count = self.frames_in_flight();
        let frame = match (index, self.second.as_mut()) {
            (0, _) => &mut self.frame,
            (1, Some(second)) => second,
            _ => {
                return Err(Error::InvalidParameter(format!(
                    "frame in flight {index}: there are {count}"
                )))
            }
        };
        Ok((&mut self.attachments, frame))
    }

    /// Records and submits frame `index` of a batch, which the host must have
    /// [collected](Offscreen::collect) since its last submit; returns at once.
    /// `clear` as for [`Offscreen::render`].
    pub fn submit(
        &mut self,
        index: usize,
        clear: [f32; 4],
        record: impl FnOnce(&ash::Device, vk::CommandBuffer) -> Result<()>,
    ) -> Result<()> {
        let (attachments, frame) = self.in_flight(index)?;
        attachments.record(frame, clear, record)?;
        frame.commands.submit()
    }

    /// Waits for a batch's frame `index` and reads it back.
    pub fn collect(&mut self, index: usize) -> Result<Frame> {
        let (attachments, frame) = self.in_flight(index)?;
        frame.commands.wait()?;
        attachments.read_back(frame)
    }
}

impl InFlight {
    /// The command buffer with its fence, and a host-visible readback buffer
    /// per colour attachment of `attachments`.
    fn new(attachments: &Attachments, which: &str) -> Result<Self> {
        let device = &attachments.device;
        let commands = Commands::new(device)?;
        let extent = attachments.extent;
        let mut readbacks = Vec::with_capacity(attachments.colors.len());
        for (location, image) in attachments.colors.iter().enumerate() {
            readbacks.push(Buffer::new(
                device,
                u64::from(extent.width) * u64::from(extent.height) * bytes_per_pixel(image.format),
                vk::BufferUsageFlags::TRANSFER_DST,
                // Cached memory makes the host's reads of the result fast.
                vk::MemoryPropertyFlags::HOST_CACHED,
                &format!("readback buffer {location}{which}"),
            )?);
        }
        Ok(InFlight {
            readbacks,
            commands,
        })
    }
}

impl Attachments {
    /// The colour and depth images, each with its memory and view.
    fn new(
        device: &Arc<Device>,
        extent: vk::Extent2D,
        outputs: Outputs,
        samples: vk::SampleCountFlags,
    ) -> Result<Self> {
        let limits = &device.physical.limits;
        if !(limits.framebuffer_color_sample_counts.contains(samples)
            && limits.framebuffer_depth_sample_counts.contains(samples))
        {
            return Err(Error::Unsupported(format!(
                "{}: {samples:?} samples are not supported (colour {:?}, depth {:?})",
                device.physical.name,
                limits.framebuffer_color_sample_counts,
                limits.framebuffer_depth_sample_counts
            )));
        }
        let formats = outputs.formats();
        let mut colors = Vec::with_capacity(formats.len());
        for (location, &format) in formats.iter().enumerate() {
            colors.push(Image::new(
                device,
                extent,
                format,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
                vk::ImageAspectFlags::COLOR,
                &format!("colour attachment {location}"),
            )?);
        }
        let multisampled = if samples == vk::SampleCountFlags::TYPE_1 {
            Vec::new()
        } else {
            multisampled_colors(device, extent, &formats, samples)?
        };
        let depth = Image::multisampled(
            device,
            extent,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            vk::ImageAspectFlags::DEPTH,
            samples,
            "depth attachment",
        )?;
        Ok(Attachments {
            depth,
            multisampled,
            colors,
            outputs,
            extent,
            rendered: false,
            device: Arc::clone(device),
        })
    }

    /// Records a frame into `frame`'s command buffer: the barriers to the
    /// attachment layouts, the rendering scope around `record`'s draws, the
    /// copies to the readback buffers and the barrier that lets the host
    /// read them. Submitting is the caller's.
    fn record(
        &mut self,
        frame: &mut InFlight,
        clear: [f32; 4],
        record: impl FnOnce(&ash::Device, vk::CommandBuffer) -> Result<()>,
    ) -> Result<()> {
        let started = Instant::now();
        let d = &self.device.device;
        let cmd = frame.commands.begin()?;

        // With MSAA the resolve images are written in the attachment stage too.
        // The first frame has nothing to wait for; a later one waits for the
        // previous frame's copy and depth writes.
        let first = !self.rendered;
        type Barrier = fn(vk::Image) -> vk::ImageMemoryBarrier2<'static>;
        let (color, samples, depth): (Barrier, Barrier, Barrier) = if first {
            (
                barriers::first_use_to_color_attachment,
                barriers::first_use_to_color_attachment,
                barriers::first_use_to_depth_attachment,
            )
        } else {
            (
                barriers::undefined_to_color_attachment,
                barriers::samples_to_color_attachment,
                barriers::undefined_to_depth_attachment,
            )
        };
        let mut to_attachment: Vec<_> = self.colors.iter().map(|c| color(c.image)).collect();
        to_attachment.extend(self.multisampled.iter().map(|m| samples(m.image)));
        to_attachment.push(depth(self.depth.image));
        let name = if first {
            "before the first frame"
        } else {
            "before rendering"
        };
        barriers::record(d, cmd, name, &to_attachment, &[]);
        self.rendered = true;

        let color_attachments: Vec<_> = self
            .colors
            .iter()
            .enumerate()
            .map(|(location, image)| {
                let clear = match (self.outputs, location) {
                    // Past the float colour, the taps clear to 0: w = 0 marks "not covered".
                    (Outputs::Taps(..), 2..) => [0.0; 4],
                    _ => clear,
                };
                let info = vk::RenderingAttachmentInfo::default()
                    .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                    .load_op(vk::AttachmentLoadOp::CLEAR)
                    .clear_value(vk::ClearValue {
                        color: vk::ClearColorValue { float32: clear },
                    });
                match self.multisampled.get(location) {
                    // Render into the samples, average them into `image` at
                    // the end; the samples themselves are not kept.
                    Some(samples) => info
                        .image_view(samples.view)
                        .store_op(vk::AttachmentStoreOp::DONT_CARE)
                        .resolve_mode(vk::ResolveModeFlags::AVERAGE)
                        .resolve_image_view(image.view)
                        .resolve_image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
                    None => info
                        .image_view(image.view)
                        .store_op(vk::AttachmentStoreOp::STORE),
                }
            })
            .collect();
        let depth_attachment = vk::RenderingAttachmentInfo::default()
            .image_view(self.depth.view)
            .image_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            // Depth is only needed while rendering; nothing reads it after.
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .clear_value(vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            });
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D {
                offset: vk::Offset2D { x: 0, y: 0 },
                extent: self.extent,
            })
            .layer_count(1)
            .color_attachments(&color_attachments)
            .depth_attachment(&depth_attachment);
        // SAFETY: the command buffer is recording; every handle is alive and
        // in the layout the barriers above put it in.
        trace::call(
            "vkCmdBeginRendering",
            format_args!(
                "{}x{}, {} colour attachment(s){} cleared to {clear:?} and stored, depth cleared to 1.0, not stored",
                self.extent.width,
                self.extent.height,
                color_attachments.len(),
                if self.multisampled.is_empty() { "" } else { " resolved (AVERAGE)" },
            ),
            || unsafe { d.cmd_begin_rendering(cmd, &rendering) },
        );
        let recorded = record(d, cmd);
        trace::call("vkCmdEndRendering", "", || unsafe {
            d.cmd_end_rendering(cmd)
        });
        if let Err(e) = recorded {
            frame.commands.abandon();
            return Err(e);
        }

        let to_transfer: Vec<_> = self
            .colors
            .iter()
            .map(|c| barriers::color_attachment_to_transfer_src(c.image))
            .collect();
        barriers::record(d, cmd, "before the copy", &to_transfer, &[]);
        for (image, readback) in self.colors.iter().zip(&frame.readbacks) {
            let region = whole_image_to_packed_rows(image.extent);
            trace::call(
                "vkCmdCopyImageToBuffer",
                format_args!(
                    "{}x{} {:?} to packed rows",
                    image.extent.width, image.extent.height, image.format
                ),
                || unsafe {
                    d.cmd_copy_image_to_buffer(
                        cmd,
                        image.image,
                        vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                        readback.buffer,
                        &[region],
                    )
                },
            );
        }
        let to_host: Vec<_> = frame
            .readbacks
            .iter()
            .map(|b| barriers::transfer_write_to_host_read(b.buffer))
            .collect();
        barriers::record(d, cmd, "before the host reads", &[], &to_host);
        trace::step(started, "record frame", "from vkBeginCommandBuffer to here");
        Ok(())
    }

    /// The frame `frame` copied, read from its readback buffers; its fence
    /// must have been waited for.
    fn read_back(&self, frame: &InFlight) -> Result<Frame> {
        let started = Instant::now();
        let mut attachments = Vec::with_capacity(frame.readbacks.len());
        for (image, readback) in self.colors.iter().zip(&frame.readbacks) {
            let bytes = readback.read()?;
            attachments.push(if image.format == FLOAT_FORMAT {
                Pixels::Float(
                    bytes
                        .chunks_exact(4)
                        .map(|c| f32::from_ne_bytes([c[0], c[1], c[2], c[3]]))
                        .collect(),
                )
            } else {
                Pixels::Unorm8(bytes.to_vec())
            });
        }
        trace::step(
            started,
            "read back",
            format_args!("{} attachments", attachments.len()),
        );
        Ok(Frame {
            width: self.extent.width,
            height: self.extent.height,
            attachments,
        })
    }
}

/// With MSAA, one multisampled image per colour attachment: rendering
/// writes its samples, and the resolve averages them into the
/// single-sample attachment.
fn multisampled_colors(
    device: &Arc<Device>,
    extent: vk::Extent2D,
    formats: &[vk::Format],
    samples: vk::SampleCountFlags,
) -> Result<Vec<Image>> {
    formats
        .iter()
        .enumerate()
        .map(|(location, &format)| {
            Image::multisampled(
                device,
                extent,
                format,
                vk::ImageUsageFlags::COLOR_ATTACHMENT,
                vk::ImageAspectFlags::COLOR,
                samples,
                &format!("multisampled colour attachment {location}"),
            )
        })
        .collect()
}

fn bytes_per_pixel(format: vk::Format) -> u64 {
    if format == FLOAT_FORMAT {
        16
    } else {
        4
    }
}

/// Refuses sizes the device cannot render, before allocating anything.
fn check_size(
    device: &Device,
    width: u32,
    height: u32,
    formats: &[vk::Format],
    frames: u32,
) -> Result<()> {
    let limits = &device.physical.limits;
    let max = limits
        .max_image_dimension2_d
        .min(limits.max_framebuffer_width)
        .min(limits.max_framebuffer_height);
    if width == 0 || height == 0 {
        return Err(Error::InvalidParameter(format!(
            "image size {width}x{height}: each side must be 1..={max}"
        )));
    }
    // Beyond the device's own limits: another device may take it, so the
    // suite reports such a case NotSupported, not as a crash.
    if width > max || height > max {
        return Err(Error::Unsupported(format!(
            "image size {width}x{height}: each side must be 1..={max} (maxImageDimension2D / maxFramebuffer* of {})",
            device.physical.name
        )));
    }
    // Each colour attachment has a readback buffer of the same size per
    // frame in flight; depth is 4 B.
    let pixels = u64::from(width) * u64::from(height);
    let copies = 1 + u64::from(frames);
    let needed: u64 = pixels
        * (4 + formats
            .iter()
            .map(|&f| copies * bytes_per_pixel(f))
            .sum::<u64>());
    let largest = device.largest_heap();
    if needed > largest {
        return Err(Error::InvalidParameter(format!(
            "image size {width}x{height} needs {} MiB of attachments and readback buffers; \
             the largest memory heap of {} has {} MiB",
            needed >> 20,
            device.physical.name,
            largest >> 20
        )));
    }
    Ok(())
}

/// Refuses a viewport that is empty or leaves the image.
pub fn check_viewport(v: Rect, extent: vk::Extent2D) -> Result<()> {
    let inside = v.width > 0
        && v.height > 0
        && u64::from(v.x) + u64::from(v.width) <= u64::from(extent.width)
        && u64::from(v.y) + u64::from(v.height) <= u64::from(extent.height);
    if inside {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!(
            "viewport {v:?} is empty or leaves the {}x{} image",
            extent.width, extent.height
        )))
    }
}
