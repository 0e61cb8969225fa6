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
