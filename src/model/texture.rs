//! Diffuse textures on the CPU: loaded from PNG or JPEG (or built in), decoded
//! from sRGB to linear, with the sampler settings the scene chose.
//!
//! Conventions, written once:
//!
//! - Texel (i, j) covers u ∈ [i/W, (i+1)/W), v ∈ [j/H, (j+1)/H); its centre
//!   is at ((i + 0.5)/W, (j + 0.5)/H), as Vulkan samples it.
//! - v = 0 is the **top** row of the file. (OBJ's v = 0 is the bottom; the
//!   OBJ loader flips it, see [`crate::mesh`].)
//! - Files are sRGB-encoded; they are decoded here with the exact sRGB curve
//!   (in f64, rounded once to f32) and uploaded as linear
//!   `R32G32B32A32_SFLOAT`, so the GPU filters linear values and no
//!   hardware decoder's approximation enters the picture.

use std::path::Path;

use crate::error::{Error, Result};
use crate::reference::model::srgb_decode;

/// The largest texture side accepted from a file.
pub const MAX_TEXTURE_SIDE: u32 = 8192;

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

/// A texture: linear RGBA texels, row 0 at the top, and how to sample it.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Where it came from, for messages.
    pub name: String,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Linear RGBA, `width × height`, row-major from the top.
    pub texels: Vec<[f32; 4]>,
    /// Filtering.
    pub filter: Filter,
    /// Wrapping, in both directions.
    pub wrap: Wrap,
}

impl Texture {
    /// Loads a PNG or JPEG file and decodes it from sRGB.
    pub fn load(path: &Path, filter: Filter, wrap: Wrap) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
            .with_guessed_format()
            .map_err(|source| Error::Io {
                path: path.to_path_buf(),
                source,
            })?;
        let mut reader = reader;
        // Bound the decoder's allocation before it is made: a tiny file may claim a huge image.
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(MAX_TEXTURE_SIDE);
        limits.max_image_height = Some(MAX_TEXTURE_SIDE);
        limits.max_alloc = Some(1 << 30);
        reader.limits(limits);
        let decoded = reader
            .decode()
            .map_err(|e| Error::InvalidParameter(format!("{}: {e}", path.display())))?;
        let rgba = decoded.to_rgba8();
        let (width, height) = rgba.dimensions();
        if width == 0 || height == 0 {
            return Err(Error::InvalidParameter(format!(
                "{}: the image is empty",
                path.display()
            )));
        }
        let texels = rgba
            .pixels()
            .map(|p| {
                let c = |k: usize| srgb_decode(f64::from(p[k]) / 255.0) as f32;
                [c(0), c(1), c(2), f32::from(p[3]) / 255.0]
            })
            .collect();
        Ok(Texture {
            name: path.display().to_string(),
            width,
            height,
            texels,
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
        Texture {
            name: format!("checker {cells}x{cells}"),
            width: side,
            height: side,
            texels,
            filter,
            wrap,
        }
    }

    /// The 1×1 white texture untextured materials sample: k_d × 1 = k_d exactly.
    #[must_use]
    pub fn white() -> Self {
        Texture {
            name: "white".into(),
            width: 1,
            height: 1,
            texels: vec![[1.0; 4]],
            filter: Filter::Nearest,
            wrap: Wrap::Repeat,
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

#[cfg(test)]
mod tests {
    use super::*;
    use image::ImageEncoder;

    fn temp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("phongvk-texture-{}-{name}", std::process::id()))
    }

    #[test]
    fn png_and_jpeg_load_and_decode_srgb() {
        let mut rgb = image::RgbImage::new(8, 4);
        for (x, y, p) in rgb.enumerate_pixels_mut() {
            *p = image::Rgb([(x * 30) as u8, (y * 60) as u8, 128]);
        }
        let png = temp("t.png");
        let jpeg = temp("t.jpg");
        rgb.save(&png).expect("png");
        rgb.save(&jpeg).expect("jpeg");
        let a = Texture::load(&png, Filter::Linear, Wrap::Repeat).expect("load png");
        assert_eq!((a.width, a.height), (8, 4));
        // Code 128 decodes to the exact sRGB value 0.2158605, not 128/255.
        assert!(
            (a.texels[0][2] - 0.215_860_5).abs() < 1e-6,
            "{}",
            a.texels[0][2]
        );
        assert_eq!(a.texels[0][3], 1.0);
        let b = Texture::load(&jpeg, Filter::Linear, Wrap::Repeat).expect("load jpeg");
        assert_eq!((b.width, b.height), (8, 4));
        // JPEG is lossy: the same picture within a few codes.
        assert!((b.texels[0][2] - a.texels[0][2]).abs() < 0.05);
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
            e.to_string().contains("huge.png") && e.to_string().to_lowercase().contains("limit"),
            "{e}"
        );
        let missing = temp("missing.png");
        let e = Texture::load(&missing, Filter::Linear, Wrap::Repeat).expect_err("missing");
        assert!(e.to_string().contains("missing.png"), "{e}");
    }
}
