//! Diffuse textures on the CPU: where the texels come from, the format
//! they go to the device in, and the sampler settings the scene chose.
//!
//! Conventions, written once:
//!
//! - Texel (i, j) covers u ∈ [i/W, (i+1)/W), v ∈ [j/H, (j+1)/H); its centre
//!   is at ((i + 0.5)/W, (j + 0.5)/H), as Vulkan samples it.
//! - v = 0 is the **top** row of the file. (OBJ's v = 0 is the bottom; the
//!   OBJ loader flips it, see [`crate::mesh`].)
//! - An 8-bit PNG or JPEG holds sRGB codes. They go to the device as they
//!   are, in `R8G8B8A8_SRGB`, and the sampler decodes them (the spec's
//!   "Texel Decode": as UNORM, then the sRGB EOTF on R, G and B) before it
//!   filters. 4 bytes a texel, and no decode on the host.
//! - A source with more than 8 bits (a 16-bit PNG) or with floats (OpenEXR,
//!   scene-linear) needs more than `R8G8B8A8_SRGB` holds: it is decoded on the
//!   host (16-bit sRGB with the exact curve in f64, rounded once to f32) and
//!   goes as linear `R32G32B32A32_SFLOAT`, as the built-in textures do.
//! - Loading a file reads its header only (size, channels, bit depth), so a
//!   scene's mistakes are found before any Vulkan object exists; the texels
//!   are decoded once, at upload, a band of rows at a time straight into the
//!   staging memory ([`crate::shader_interface::texel_rows`]): the host never holds the
//!   whole image of a PNG.

use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::error::{Error, Result};

/// The largest side a file may claim before the device is asked: a guard
/// against a tiny file that claims a huge image. The device's own limit
/// (`maxImageDimension2D`) is checked at upload, and named when exceeded.
pub const MAX_TEXTURE_SIDE: u32 = 65_536;

/// Texture filtering, as the scene names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    /// The nearest texel of the base level.
    Nearest,
    /// Bilinear on the base level.
    Linear,
    /// Bilinear on the two nearest mip levels, blended (mipmaps built on the GPU).
    Trilinear,
}

/// What happens outside [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrap {
    /// `REPEAT`.
    Repeat,
    /// `CLAMP_TO_EDGE`.
    Clamp,
    /// `MIRRORED_REPEAT`.
    Mirror,
}

/// The format a texture's texels go to the device in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexelFormat {
    /// `R8G8B8A8_SRGB`: the file's 8-bit sRGB codes, decoded by the sampler.
    Srgb8,
    /// `R32G32B32A32_SFLOAT`: linear values, decoded on the host.
    LinearFloat,
}

impl TexelFormat {
    /// Bytes of one texel in this format.
    #[must_use]
    pub fn bytes(self) -> usize {
        match self {
            TexelFormat::Srgb8 => 4,
            TexelFormat::LinearFloat => 16,
        }
    }
}

/// The kinds of image file a texture is read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// PNG: rows decoded one after another (or whole, when interlaced).
    Png {
        /// Adam7-interlaced: its rows come in seven passes, so it is decoded whole.
        interlaced: bool,
    },
    /// JPEG, decoded whole.
    Jpeg,
    /// OpenEXR: scene-linear floats, decoded whole.
    Exr,
}

/// Where a texture's texels come from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// An image file, read again at upload.
    File {
        /// The file.
        path: PathBuf,
        /// What it is.
        kind: FileKind,
        /// 16 bits a sample (PNG only).
        sixteen_bit: bool,
    },
    /// Linear RGBA held in memory, `width × height`, row-major from the top
    /// (the built-in textures).
    Linear(Arc<Vec<[f32; 4]>>),
}

/// A texture: where its texels come from, their size and device format,
/// and how to sample it.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Where it came from, for messages.
    pub name: String,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// The texels' source.
    pub source: Source,
    /// The format on the device.
    pub format: TexelFormat,
    /// Which source channel each of R, G, B, A takes (`[0, 1, 2, 3]` but
    /// for the metamorphic channel permutation), applied as the texels are
    /// written for upload.
    pub channels: [usize; 4],
    /// Filtering.
    pub filter: Filter,
    /// Wrapping, in both directions.
    pub wrap: Wrap,
}

/// The channel order that keeps every channel where it is.
pub const SAME_CHANNELS: [usize; 4] = [0, 1, 2, 3];

impl Texture {
    /// Opens a PNG, JPEG or OpenEXR file and reads its header: its size and
    /// the format its texels need. The texels are read at upload.
    pub fn load(path: &Path, filter: Filter, wrap: Wrap) -> Result<Self> {
        let (width, height, kind, sixteen_bit) = read_header(path)?;
        if width == 0 || height == 0 {
            return Err(Error::InvalidParameter(format!(
                "{}: the image is empty",
                path.display()
            )));
        }
        if width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
            return Err(Error::InvalidParameter(format!(
                "{}: {width}x{height} exceeds the limit of {MAX_TEXTURE_SIDE} texels a side \
                 phongvk reads (the device's maxImageDimension2D is checked at upload)",
                path.display()
            )));
        }
        let format = match (kind, sixteen_bit) {
            (FileKind::Exr, _) | (_, true) => TexelFormat::LinearFloat,
            _ => TexelFormat::Srgb8,
        };
        Ok(Texture {
            name: path.display().to_string(),
            width,
            height,
            source: Source::File {
                path: path.to_path_buf(),
                kind,
                sixteen_bit,
            },
            format,
            channels: SAME_CHANNELS,
            filter,
            wrap,
        })
    }

    /// A built-in checkerboard of `cells × cells` squares of `size × size`
    /// texels, alternating two colours given in linear RGB.
    #[must_use]
    pub fn checker(
        size: u32,
        cells: u32,
        a: [f32; 3],
        b: [f32; 3],
        filter: Filter,
        wrap: Wrap,
    ) -> Self {
        let side = (size * cells).max(1);
        let texels = (0..side * side)
            .map(|i| {
                let (x, y) = (i % side / size.max(1), i / side / size.max(1));
                let [r, g, bl] = if (x + y) % 2 == 0 { a } else { b };
                [r, g, bl, 1.0]
            })
            .collect();
        Texture::linear(
            format!("checker {cells}x{cells}"),
            side,
            side,
            texels,
            filter,
            wrap,
        )
    }

    /// The 1×1 white texture untextured materials sample: k_d × 1 = k_d exactly.
    #[must_use]
    pub fn white() -> Self {
        Texture::linear(
            "white".into(),
            1,
            1,
            vec![[1.0; 4]],
            Filter::Nearest,
            Wrap::Repeat,
        )
    }

    /// A texture of linear texels held in memory.
    #[must_use]
    pub fn linear(
        name: String,
        width: u32,
        height: u32,
        texels: Vec<[f32; 4]>,
        filter: Filter,
        wrap: Wrap,
    ) -> Self {
        Texture {
            name,
            width,
            height,
            source: Source::Linear(Arc::new(texels)),
            format: TexelFormat::LinearFloat,
            channels: SAME_CHANNELS,
            filter,
            wrap,
        }
    }

    /// How many mip levels the GPU builds: the full chain for trilinear, else 1.
    #[must_use]
    pub fn mip_levels(&self) -> u32 {
        match self.filter {
            Filter::Trilinear => 32 - self.width.max(self.height).leading_zeros(),
            Filter::Nearest | Filter::Linear => 1,
        }
    }
}

/// The size, kind and sample depth of an image file, from its header.
fn read_header(path: &Path) -> Result<(u32, u32, FileKind, bool)> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let bad =
        |e: &dyn std::fmt::Display| Error::InvalidParameter(format!("{}: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(io)?;
    let reader = image::ImageReader::new(BufReader::new(file))
        .with_guessed_format()
        .map_err(io)?;
    match reader.format() {
        Some(image::ImageFormat::Png) => {
            let file = std::fs::File::open(path).map_err(io)?;
            let png = png::Decoder::new(BufReader::new(file))
                .read_info()
                .map_err(|e| bad(&e))?;
            let info = png.info();
            Ok((
                info.width,
                info.height,
                FileKind::Png {
                    interlaced: info.interlaced,
                },
                info.bit_depth == png::BitDepth::Sixteen,
            ))
        }
        Some(format @ (image::ImageFormat::Jpeg | image::ImageFormat::OpenExr)) => {
            let (width, height) = reader.into_dimensions().map_err(|e| bad(&e))?;
            let kind = if format == image::ImageFormat::Jpeg {
                FileKind::Jpeg
            } else {
                FileKind::Exr
            };
            Ok((width, height, kind, false))
        }
        Some(other) => Err(bad(&format_args!(
            "{other:?} images are not read as textures (PNG, JPEG or OpenEXR)"
        ))),
        None => Err(bad(&"not a PNG, JPEG or OpenEXR image")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shader_interface::srgb::srgb_decode;
    use crate::shader_interface::texel_rows::TexelRows;
    use image::ImageEncoder;

    fn temp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("phongvk-texture-{}-{name}", std::process::id()))
    }

    /// Every row of `texture`, in its device format.
    fn all_rows(texture: &Texture) -> Vec<u8> {
        let mut rows = TexelRows::open(texture).expect("open");
        let mut out = vec![0u8; rows.row_bytes() * texture.height as usize];
        rows.read(&mut out).expect("read");
        out
    }

    fn picture() -> image::RgbImage {
        let mut rgb = image::RgbImage::new(8, 4);
        for (x, y, p) in rgb.enumerate_pixels_mut() {
            *p = image::Rgb([(x * 30) as u8, (y * 60) as u8, 128]);
        }
        rgb
    }

    #[test]
    fn an_8_bit_png_or_jpeg_goes_as_its_srgb_codes() {
        let rgb = picture();
        let (png, jpeg) = (temp("t.png"), temp("t.jpg"));
        rgb.save(&png).expect("png");
        rgb.save(&jpeg).expect("jpeg");
        let a = Texture::load(&png, Filter::Linear, Wrap::Repeat).expect("load png");
        assert_eq!((a.width, a.height, a.format), (8, 4, TexelFormat::Srgb8));
        let codes = all_rows(&a);
        let expected: Vec<u8> = rgb.pixels().flat_map(|p| [p[0], p[1], p[2], 255]).collect();
        assert_eq!(
            codes, expected,
            "the codes as the file holds them, alpha 255"
        );
        let b = Texture::load(&jpeg, Filter::Linear, Wrap::Repeat).expect("load jpeg");
        assert_eq!((b.width, b.height, b.format), (8, 4, TexelFormat::Srgb8));
        // JPEG is lossy: the same picture within a few codes.
        for (x, y) in all_rows(&b).iter().zip(&expected) {
            assert!(x.abs_diff(*y) <= 12, "{x} vs {y}");
        }
        // The channel permutation of the metamorphic check: R ← G ← B ← R.
        let mut rotated = a.clone();
        rotated.channels = [1, 2, 0, 3];
        let turned = all_rows(&rotated);
        for (t, e) in turned.chunks(4).zip(expected.chunks(4)) {
            assert_eq!(t, [e[1], e[2], e[0], e[3]]);
        }
    }

    #[test]
    fn a_16_bit_png_is_decoded_exactly_to_linear_floats() {
        let mut rgb = image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::new(3, 2);
        for (x, y, p) in rgb.enumerate_pixels_mut() {
            *p = image::Rgb([(x * 20_000) as u16, (y * 50_000) as u16, 32_768]);
        }
        let path = temp("t16.png");
        rgb.save(&path).expect("png16");
        let t = Texture::load(&path, Filter::Linear, Wrap::Repeat).expect("load");
        assert_eq!(
            t.format,
            TexelFormat::LinearFloat,
            "more than 8 bits needs float"
        );
        let floats: Vec<f32> = all_rows(&t)
            .chunks_exact(4)
            .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        for (texel, p) in floats.chunks(4).zip(rgb.pixels()) {
            for k in 0..3 {
                let exact = srgb_decode(f64::from(p[k]) / 65535.0) as f32;
                assert_eq!(texel[k], exact, "code {}", p[k]);
            }
            assert_eq!(texel[3], 1.0);
        }
    }

    #[test]
    fn an_exr_goes_as_its_linear_floats() {
        let values: Vec<f32> = vec![0.25, 2.5, 0.0, 1.0, 7.0, 0.125, 0.5, 0.5];
        let bytes = crate::output::encode_exr(2, 1, &values).expect("encode");
        let path = temp("t.exr");
        std::fs::write(&path, bytes).expect("write");
        let t = Texture::load(&path, Filter::Linear, Wrap::Repeat).expect("load");
        assert_eq!(
            (t.width, t.height, t.format),
            (2, 1, TexelFormat::LinearFloat)
        );
        let floats: Vec<f32> = all_rows(&t)
            .chunks_exact(4)
            .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        assert_eq!(floats, values, "scene-linear, unclamped, as stored");
    }

    #[test]
    fn broken_and_oversized_images_are_refused_with_the_file() {
        let garbage = temp("garbage.png");
        std::fs::write(&garbage, [0x89, b'P', b'N', b'G', 0, 1, 2, 3]).expect("write");
        let e = Texture::load(&garbage, Filter::Linear, Wrap::Repeat).expect_err("garbage");
        assert!(e.to_string().contains("garbage.png"), "{e}");
        // A valid header claiming 100000 x 100000 pixels: refused before decoding.
        let mut big = Vec::new();
        image::codecs::png::PngEncoder::new(&mut big)
            .write_image(&[0u8; 3], 1, 1, image::ExtendedColorType::Rgb8)
            .expect("encode");
        big[16..20].copy_from_slice(&100_000u32.to_be_bytes());
        big[20..24].copy_from_slice(&100_000u32.to_be_bytes());
        // Re-seal the IHDR chunk (type + data, bytes 12..29) with its CRC-32,
        // so the decoder reads the claimed size and the limit must refuse it.
        let crc = big[12..29].iter().fold(!0u32, |mut c, &b| {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    (c >> 1) ^ 0xEDB8_8320
                } else {
                    c >> 1
                };
            }
            c
        });
        big[29..33].copy_from_slice(&(!crc).to_be_bytes());
        let huge = temp("huge.png");
        std::fs::write(&huge, &big).expect("write");
        let e = Texture::load(&huge, Filter::Linear, Wrap::Repeat).expect_err("huge");
        assert!(
            e.to_string().contains("huge.png") && e.to_string().contains("limit of 65536"),
            "{e}"
        );
        // A header that is fine and data that ends early: the upload's read
        // fails naming the file and the row.
        let good = temp("cut.png");
        picture().save(&good).expect("png");
        let mut bytes = std::fs::read(&good).expect("read");
        bytes.truncate(bytes.len() - 30);
        std::fs::write(&good, &bytes).expect("write");
        let t = Texture::load(&good, Filter::Linear, Wrap::Repeat).expect("the header is fine");
        let mut rows = TexelRows::open(&t).expect("open");
        let mut out = vec![0u8; rows.row_bytes() * 4];
        let e = rows.read(&mut out).expect_err("cut");
        assert!(e.to_string().contains("cut.png"), "{e}");
        let missing = temp("missing.png");
        let e = Texture::load(&missing, Filter::Linear, Wrap::Repeat).expect_err("missing");
        assert!(e.to_string().contains("missing.png"), "{e}");
    }
}
