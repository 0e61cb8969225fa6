//! A texture's texels a band of rows at a time, in the format they go to
//! the device in ([`TexelFormat`]): what the upload writes into its staging
//! buffer ([`crate::vulkan::texture_image`]).
//!
//! A non-interlaced PNG is decoded row by row, so the host holds one row of
//! the file and one band of the staging buffer, never the image. JPEG,
//! interlaced PNG and OpenEXR are decoded whole first (their decoders give
//! no rows in order), then handed out the same way.

use std::fs::File;
use std::io::BufReader;
use std::sync::{Arc, OnceLock};

use image::GenericImageView;

use crate::error::{Error, Result};
use crate::shader_interface::srgb::srgb_decode;
use crate::shader_interface::texture::{FileKind, Source, TexelFormat, Texture, SAME_CHANNELS};

/// The texels of one texture, handed out a band of rows at a time, top row first.
pub struct TexelRows {
    width: u32,
    height: u32,
    format: TexelFormat,
    channels: [usize; 4],
    /// The next row to hand out.
    next: u32,
    name: String,
    reader: Reader,
}

/// Where the rows come from.
enum Reader {
    /// A non-interlaced PNG, decoded as it is read; its colour type and
    /// sample depth after expansion (palette to RGB, low bit depths to 8).
    Png {
        reader: Box<png::Reader<BufReader<File>>>,
        samples: usize,
        sixteen_bit: bool,
    },
    /// An 8-bit image decoded whole (JPEG, interlaced PNG).
    Whole8(image::DynamicImage),
    /// Linear RGBA decoded whole (OpenEXR, interlaced 16-bit PNG).
    WholeLinear(image::Rgba32FImage),
    /// Linear RGBA in memory.
    Linear(Arc<Vec<[f32; 4]>>),
}

impl TexelRows {
    /// Opens the texture's source for reading from its top row.
    pub fn open(texture: &Texture) -> Result<Self> {
        let reader = match &texture.source {
            Source::Linear(texels) => Reader::Linear(Arc::clone(texels)),
            Source::File {
                path,
                kind: FileKind::Png { interlaced: false },
                sixteen_bit,
            } => {
                let file = File::open(path).map_err(|source| Error::Io {
                    path: path.clone(),
                    source,
                })?;
                let mut decoder = png::Decoder::new(BufReader::new(file));
                // Palette to RGB(A), tRNS to alpha, 1–4-bit grey to 8 bits.
                decoder.set_transformations(png::Transformations::EXPAND);
                let reader = decoder.read_info().map_err(|e| bad(texture, &e))?;
                let (colour, depth) = reader.output_color_type();
                Reader::Png {
                    samples: colour.samples(),
                    sixteen_bit: *sixteen_bit && depth == png::BitDepth::Sixteen,
                    reader: Box::new(reader),
                }
            }
            Source::File { path, kind, .. } => {
                let mut reader = image::ImageReader::open(path)
                    .and_then(image::ImageReader::with_guessed_format)
                    .map_err(|source| Error::Io {
                        path: path.clone(),
                        source,
                    })?;
                // The decoder may allocate what the header's size needs (checked
                // against the device's limit before the upload opens this), and
                // no more: twice the decoded image, within 8 GiB.
                let need = u64::from(texture.width) * u64::from(texture.height) * 16;
                let mut limits = image::Limits::default();
                limits.max_alloc = Some((2 * need).clamp(64 << 20, 8 << 30));
                reader.limits(limits);
                let decoded = reader.decode().map_err(|e| bad(texture, &e))?;
                let size = (decoded.width(), decoded.height());
                if size != (texture.width, texture.height) {
                    return Err(bad(
                        texture,
                        &format_args!(
                            "decodes to {}x{}, its header said otherwise",
                            size.0, size.1
                        ),
                    ));
                }
                match (texture.format, kind) {
                    (TexelFormat::Srgb8, _) => Reader::Whole8(decoded),
                    (TexelFormat::LinearFloat, FileKind::Exr) => {
                        Reader::WholeLinear(decoded.into_rgba32f())
                    }
                    (TexelFormat::LinearFloat, _) => {
                        // 16-bit sRGB codes, decoded with the exact curve.
                        let codes = decoded.into_rgba16();
                        let mut linear = image::Rgba32FImage::new(size.0, size.1);
                        for (to, from) in linear.pixels_mut().zip(codes.pixels()) {
                            let [r, g, b, a] = from.0;
                            to.0 = [
                                decode16(r),
                                decode16(g),
                                decode16(b),
                                f32::from(a) / 65535.0,
                            ];
                        }
                        Reader::WholeLinear(linear)
                    }
                }
            }
        };
        Ok(TexelRows {
            width: texture.width,
            height: texture.height,
            format: texture.format,
            channels: texture.channels,
            next: 0,
            name: texture.name.clone(),
            reader,
        })
    }

    /// Bytes of one row in the device format.
    #[must_use]
    pub fn row_bytes(&self) -> usize {
        self.width as usize * self.format.bytes()
    }

    /// Fills `out` (a whole number of rows) with the next rows.
    pub fn read(&mut self, out: &mut [u8]) -> Result<()> {
        let row_bytes = self.row_bytes();
        debug_assert_eq!(out.len() % row_bytes, 0, "a whole number of rows");
        for row in out.chunks_exact_mut(row_bytes) {
            if self.next >= self.height {
                return Err(Error::InvalidParameter(format!(
                    "{}: asked for row {} of {}",
                    self.name, self.next, self.height
                )));
            }
            self.read_row(row)?;
            self.next += 1;
        }
        Ok(())
    }

    /// Row `self.next`, converted to the device format into `out`.
    fn read_row(&mut self, out: &mut [u8]) -> Result<()> {
        let (y, width, format, channels) = (self.next, self.width, self.format, self.channels);
        match &mut self.reader {
            Reader::Png {
                reader,
                samples,
                sixteen_bit,
            } => {
                let (samples, sixteen_bit) = (*samples, *sixteen_bit);
                let row = reader
                    .next_row()
                    .map_err(|e| Error::InvalidParameter(format!("{}: row {y}: {e}", self.name)))?
                    .ok_or_else(|| {
                        Error::InvalidParameter(format!(
                            "{}: the image data ends before row {y} of {}",
                            self.name, self.height
                        ))
                    })?;
                let data = row.data();
                let depth = if sixteen_bit { 2 } else { 1 };
                if data.len() < width as usize * samples * depth {
                    return Err(Error::InvalidParameter(format!(
                        "{}: row {y} holds {} bytes, fewer than its {width} texels need",
                        self.name,
                        data.len()
                    )));
                }
                match (format, samples) {
                    // The common cases, without a branch a texel: 8-bit RGB
                    // and RGBA copied code for code.
                    (TexelFormat::Srgb8, 3) if channels == SAME_CHANNELS => {
                        for (to, from) in out.chunks_exact_mut(4).zip(data.chunks_exact(3)) {
                            to[..3].copy_from_slice(from);
                            to[3] = 255;
                        }
                    }
                    (TexelFormat::Srgb8, 4) if channels == SAME_CHANNELS => {
                        out.copy_from_slice(&data[..out.len()]);
                    }
                    _ => {
                        let sample = |k: usize| -> u16 {
                            if sixteen_bit {
                                u16::from_be_bytes([data[2 * k], data[2 * k + 1]])
                            } else {
                                u16::from(data[k])
                            }
                        };
                        let max = if sixteen_bit { 65535 } else { 255 };
                        for x in 0..width as usize {
                            let s = |c: usize| sample(x * samples + c);
                            let rgba = match samples {
                                1 => [s(0), s(0), s(0), max],
                                2 => [s(0), s(0), s(0), s(1)],
                                3 => [s(0), s(1), s(2), max],
                                _ => [s(0), s(1), s(2), s(3)],
                            };
                            let texel = swizzle(rgba, channels);
                            write_texel(out, x, format, texel, sixteen_bit);
                        }
                    }
                }
            }
            Reader::Whole8(image) => {
                for x in 0..width {
                    let rgba = image.get_pixel(x, y).0.map(u16::from);
                    write_texel(out, x as usize, format, swizzle(rgba, channels), false);
                }
            }
            Reader::WholeLinear(image) => {
                for x in 0..width {
                    let texel = swizzle(image.get_pixel(x, y).0, channels);
                    put_floats(out, x as usize, texel);
                }
            }
            Reader::Linear(texels) => {
                let start = (y * width) as usize;
                for (x, t) in texels[start..start + width as usize].iter().enumerate() {
                    put_floats(out, x, swizzle(*t, channels));
                }
            }
        }
        Ok(())
    }
}

/// The channels in the order `channels` names.
fn swizzle<T: Copy>(rgba: [T; 4], channels: [usize; 4]) -> [T; 4] {
    channels.map(|c| rgba[c])
}

/// Texel `x` of a row of codes (8 or 16 bits) in the device format: the
/// codes themselves for `Srgb8`, their exact decode for `LinearFloat`.
fn write_texel(out: &mut [u8], x: usize, format: TexelFormat, rgba: [u16; 4], sixteen: bool) {
    match format {
        // 8-bit sources only (a 16-bit one is always LinearFloat).
        TexelFormat::Srgb8 => {
            for (k, c) in rgba.iter().enumerate() {
                out[4 * x + k] = *c as u8;
            }
        }
        TexelFormat::LinearFloat => {
            let [r, g, b, a] = rgba;
            let texel = if sixteen {
                [
                    decode16(r),
                    decode16(g),
                    decode16(b),
                    f32::from(a) / 65535.0,
                ]
            } else {
                let d = |c: u16| srgb_decode(f64::from(c) / 255.0) as f32;
                [d(r), d(g), d(b), f32::from(a) / 255.0]
            };
            put_floats(out, x, texel);
        }
    }
}

/// Texel `x` of a row of four native-endian f32.
fn put_floats(out: &mut [u8], x: usize, texel: [f32; 4]) {
    for (k, c) in texel.iter().enumerate() {
        out[16 * x + 4 * k..16 * x + 4 * k + 4].copy_from_slice(&c.to_ne_bytes());
    }
}

/// A 16-bit sRGB code's exact linear value, rounded once to f32 (a table of
/// all 65536, made on first use).
fn decode16(code: u16) -> f32 {
    static TABLE: OnceLock<Vec<f32>> = OnceLock::new();
    TABLE.get_or_init(|| {
        (0..=u16::MAX)
            .map(|c| srgb_decode(f64::from(c) / 65535.0) as f32)
            .collect()
    })[usize::from(code)]
}

/// A decoding error, naming the file.
fn bad(texture: &Texture, e: &dyn std::fmt::Display) -> Error {
    Error::InvalidParameter(format!("{}: {e}", texture.name))
}
