//! Writing images: PNG (8-bit codes) and OpenEXR (the shader's f32 output).
//!
//! Row 0 of every file is the top row, as the framebuffer stores it. Files are
//! written atomically: into a temporary file beside the target, then renamed
//! over it, so a failed or interrupted write never leaves a half-written image.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use image::{ExtendedColorType, ImageEncoder};

use crate::error::{Error, Result};

/// Which encoder a file name asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileFormat {
    /// `.png`: 8-bit RGBA.
    Png,
    /// `.exr`: 32-bit float RGBA.
    Exr,
}

impl FileFormat {
    /// From the extension of `path`; anything else is an error that says so.
    pub fn from_path(path: &Path) -> Result<Self> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(FileFormat::Png),
            Some("exr") => Ok(FileFormat::Exr),
            _ => Err(Error::InvalidParameter(format!(
                "{}: the output must end in .png (8-bit) or .exr (32-bit float)",
                path.display()
            ))),
        }
    }
}

/// How hard the PNG encoder works: the file size against the encoding time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PngCompression {
    /// fdeflate's fast mode with the Paeth filter: what a single render
    /// writes, and a batch by default ([`PngCompression::encoding`] says why).
    #[default]
    Fast,
    /// zlib's default level (6).
    Default,
    /// The smallest files, slowest.
    Best,
}

/// One setting of the PNG encoder: the deflate level and the row filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PngEncoding {
    /// The deflate level.
    pub compression: image::codecs::png::CompressionType,
    /// The filter applied to each row before deflate.
    pub filter: image::codecs::png::FilterType,
}

impl PngCompression {
    /// The encoder setting each level means. `Fast` is the fastest setting
    /// whose file is within 10 % of fdeflate-with-adaptive-filtering's (the
    /// size class of `crate::bench::png_choice`), measured by
    /// `phongvk bench --png` on a 1024² render of the 65 280-triangle
    /// sphere (the manual's table, `phongvk::manual::benchmark`): fdeflate with Paeth alone, instead of
    /// trying all five filters on every row, encodes it in 0.68–0.72 of the
    /// time (medians of 15 and 7 rounds), the file 2.5 % larger. `Default` and `Best` keep adaptive
    /// filtering, the `image` crate's choice for them.
    #[must_use]
    pub fn encoding(self) -> PngEncoding {
        use image::codecs::png::{CompressionType, FilterType};
        match self {
            PngCompression::Fast => PngEncoding {
                compression: CompressionType::Fast,
                filter: FilterType::Paeth,
            },
            PngCompression::Default => PngEncoding {
                compression: CompressionType::Default,
                filter: FilterType::Adaptive,
            },
            PngCompression::Best => PngEncoding {
                compression: CompressionType::Best,
                filter: FilterType::Adaptive,
            },
        }
    }
}

/// What a PNG's codes mean, so that a viewer decodes them as they were
/// encoded: without a chunk a viewer assumes sRGB, which is wrong for the
/// lecture's gamma codes and for linear data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PngColour {
    /// The exact sRGB curve's codes (the shader's or an `_SRGB` target's):
    /// an `sRGB` chunk, with the `gAMA` of 1/2.2 the PNG specification
    /// (11.3.2.5) asks for beside it, for decoders that know only `gAMA`.
    Srgb,
    /// `pow(c, 1/gamma)` codes: a `gAMA` chunk of 1/gamma.
    Gamma(f64),
    /// Linear values, or codes that are no colour at all (a heat map, a
    /// difference, a plot): no chunk, since none would be true.
    Linear,
}

/// `gAMA`'s value for the sRGB fallback, 1/2.2 as the specification writes it.
const SRGB_FALLBACK_GAMMA: u32 = 45_455;

/// Writes RGBA8 pixels as a PNG, atomically, at the one-image default
/// ([`PngCompression::Fast`]), with no colour chunk.
pub fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<()> {
    write_png_with(path, width, height, rgba, PngCompression::Fast)
}

/// Writes RGBA8 pixels as a PNG, atomically, with `compression` and no
/// colour chunk ([`write_png_tagged`] says what the codes hold).
pub fn write_png_with(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[u8],
    compression: PngCompression,
) -> Result<()> {
    write_png_tagged(path, width, height, rgba, compression, PngColour::Linear)
}

/// Writes RGBA8 pixels as a PNG, atomically, with `compression`, its
/// colour chunks saying what the codes hold (`colour`).
pub fn write_png_tagged(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[u8],
    compression: PngCompression,
    colour: PngColour,
) -> Result<()> {
    write_atomically(path, |file| {
        encode_png_tagged(file, width, height, rgba, compression.encoding(), colour)
    })
}

/// Encodes RGBA8 pixels as a PNG into `out` with `encoding` and no colour
/// chunk; the encoder's reason on failure.
pub fn encode_png(
    out: &mut impl Write,
    width: u32,
    height: u32,
    rgba: &[u8],
    encoding: PngEncoding,
) -> std::result::Result<(), String> {
    encode_png_tagged(out, width, height, rgba, encoding, PngColour::Linear)
}

/// Encodes RGBA8 pixels as a PNG into `out` with `encoding`, tagged with
/// `colour`. The `png` crate directly, not `image`'s encoder, because only
/// it writes `sRGB` and `gAMA`; the settings map as `image` maps them.
pub fn encode_png_tagged(
    out: &mut impl Write,
    width: u32,
    height: u32,
    rgba: &[u8],
    encoding: PngEncoding,
    colour: PngColour,
) -> std::result::Result<(), String> {
    use image::codecs::png::{CompressionType, FilterType};
    let expected = u64::from(width) * u64::from(height) * 4;
    if rgba.len() as u64 != expected {
        return Err(format!(
            "{} bytes of pixels for a {width}x{height} RGBA8 image ({expected} expected)",
            rgba.len()
        ));
    }
    if let PngColour::Gamma(gamma) = colour {
        if !(gamma.is_finite() && gamma > 0.0) {
            return Err(format!("gamma {gamma} must be finite and > 0 to be tagged"));
        }
    }
    let mut encoder = png::Encoder::new(out, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(match encoding.compression {
        CompressionType::Default => png::Compression::Balanced,
        CompressionType::Best => png::Compression::High,
        CompressionType::Uncompressed | CompressionType::Level(0) => {
            png::Compression::NoCompression
        }
        // Fast, and a level, which the deflate setting below overrides.
        _ => png::Compression::Fast,
    });
    if let CompressionType::Level(n @ 1..) = encoding.compression {
        encoder.set_deflate_compression(png::DeflateCompression::Level(n));
    }
    encoder.set_filter(match encoding.filter {
        FilterType::NoFilter => png::Filter::NoFilter,
        FilterType::Sub => png::Filter::Sub,
        FilterType::Up => png::Filter::Up,
        FilterType::Avg => png::Filter::Avg,
        FilterType::Paeth => png::Filter::Paeth,
        _ => png::Filter::Adaptive,
    });
    match colour {
        PngColour::Srgb => {
            encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
            encoder.set_source_gamma(png::ScaledFloat::from_scaled(SRGB_FALLBACK_GAMMA));
        }
        // gAMA holds the encoding exponent, 1/gamma, in units of 1e-5,
        // rounded (the crate's f32 constructor truncates 1/2.2 to 45454).
        PngColour::Gamma(gamma) => encoder.set_source_gamma(png::ScaledFloat::from_scaled(
            (100_000.0 / gamma).round().clamp(1.0, f64::from(u32::MAX)) as u32,
        )),
        PngColour::Linear => {}
    }
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgba).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}

/// Checks that the folder `path` would be written into exists and is a
/// writable folder, before any work is spent on what goes into it; nothing
/// is created. `path` is the output file (its folder is checked), or a file
/// name alone (the current folder).
///
/// # Errors
///
/// [`Error::Io`] naming the folder, with the OS's reason (not found, not a
/// folder, permission denied, read-only file system).
pub fn check_output_dir(path: &Path) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let io = |source| Error::Io {
        path: dir.to_path_buf(),
        source,
    };
    let meta = std::fs::metadata(dir).map_err(io)?;
    if !meta.is_dir() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::NotADirectory,
            "not a folder, so the output cannot be written into it",
        )));
    }
    // Permission bits do not say it all (root, ACLs, a read-only mount):
    // creating and removing a probe file is the one true test, and the
    // same step the atomic write takes first.
    let probe = dir.join(format!(".phongvk-probe.{}.tmp", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(true)
        .open(&probe)
        .map_err(io)?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Writes the three images of a comparison, `<prefix>actual.png`,
/// `<prefix>expected.png` and `<prefix>difference.png`, in `dir`.
pub fn write_comparison(
    dir: &Path,
    prefix: &str,
    (width, height): (u32, u32),
    [actual, expected, difference]: [&[u8]; 3],
) -> Result<()> {
    for (suffix, pixels) in [
        ("actual", actual),
        ("expected", expected),
        ("difference", difference),
    ] {
        write_png(
            &dir.join(format!("{prefix}{suffix}.png")),
            width,
            height,
            pixels,
        )?;
    }
    Ok(())
}

/// Writes RGBA f32 pixels as an OpenEXR file, atomically.
pub fn write_exr(path: &Path, width: u32, height: u32, rgba: &[f32]) -> Result<()> {
    let bytes: Vec<u8> = rgba.iter().flat_map(|v| v.to_le_bytes()).collect();
    write_atomically(path, |file| {
        image::codecs::openexr::OpenExrEncoder::new(file)
            .write_image(&bytes, width, height, ExtendedColorType::Rgba32F)
            .map_err(|e| e.to_string())
    })
}

/// RGBA f32 pixels as an OpenEXR file in memory (a batch's frames are
/// encoded on worker threads and written by others).
pub fn encode_exr(width: u32, height: u32, rgba: &[f32]) -> std::result::Result<Vec<u8>, String> {
    let bytes: Vec<u8> = rgba.iter().flat_map(|v| v.to_le_bytes()).collect();
    let mut out = std::io::Cursor::new(Vec::with_capacity(bytes.len() / 2));
    image::codecs::openexr::OpenExrEncoder::new(&mut out)
        .write_image(&bytes, width, height, ExtendedColorType::Rgba32F)
        .map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

/// Writes `bytes` (a report) atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomically(path, |file| {
        file.write_all(bytes).map_err(|e| e.to_string())
    })
}

fn write_atomically(
    path: &Path,
    encode: impl FnOnce(&mut BufWriter<std::fs::File>) -> std::result::Result<(), String>,
) -> Result<()> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    let temp = temp_path(path);
    // Named after the file the user asked for: the temporary name is ours.
    let file = std::fs::File::create(&temp).map_err(io(path))?;
    let mut writer = BufWriter::new(file);
    let result = encode(&mut writer)
        .map_err(|reason| Error::Encode {
            path: path.to_path_buf(),
            reason,
        })
        .and_then(|()| writer.flush().map_err(io(&temp)))
        .and_then(|()| writer.get_ref().sync_all().map_err(io(&temp)))
        .and_then(|()| std::fs::rename(&temp, path).map_err(io(path)));
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_output_folder_is_checked_and_nothing_is_created() {
        let base = std::env::temp_dir().join(format!("phongvk-outdir-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        std::fs::create_dir_all(&base).expect("create");
        assert!(check_output_dir(&base.join("a.png")).is_ok());
        // A bare file name is the current folder's.
        assert!(check_output_dir(Path::new("a.png")).is_ok());
        let missing = base.join("missing");
        match check_output_dir(&missing.join("a.png")) {
            Err(Error::Io { path, source }) => {
                assert_eq!(path, missing);
                assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
            }
            other => panic!("{other:?}"),
        }
        assert!(!missing.exists());
        // A file where the folder should be.
        std::fs::write(base.join("file"), b"x").expect("write");
        assert!(matches!(
            check_output_dir(&base.join("file").join("a.png")),
            Err(Error::Io { .. })
        ));
        // The probe is gone again.
        let left: Vec<_> = std::fs::read_dir(&base).expect("list").collect();
        assert_eq!(left.len(), 1, "{left:?}");
        let _ = std::fs::remove_dir_all(&base);
    }

    #[test]
    fn a_gamma_that_cannot_be_tagged_is_refused() {
        let mut out = Vec::new();
        let encoding = PngCompression::Fast.encoding();
        let colour = PngColour::Gamma(0.0);
        assert!(encode_png_tagged(&mut out, 1, 1, &[0; 4], encoding, colour).is_err());
        assert!(encode_png_tagged(&mut out, 2, 1, &[0; 4], encoding, PngColour::Linear).is_err());
    }
}
