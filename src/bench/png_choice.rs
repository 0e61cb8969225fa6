//! `phongvk bench --png FILE`: every deflate level × row filter of the PNG
//! encoder timed on one image, in memory, with the size of its file — the
//! measurement behind [`PngCompression::Fast`], the setting a one-image
//! render writes.
//!
//! The **size class** is the settings whose file is at most 10 % larger
//! than the reference's: fdeflate's fast mode with adaptive filtering, the
//! `image` crate's own choice for fast compression and what phongvk wrote
//! before the measurement. The choice is the fastest setting (median) in
//! it: a file as small as before, sooner. The class of the smallest file
//! is not the one: on a 1024² render its fastest member (zlib level 9,
//! Sub) takes 25 times fdeflate's time, half a one-image command's
//! whole run, for a file 4 times smaller; `--png-compression default` or
//! `best` is there for that trade.

use image::codecs::png::{CompressionType, FilterType};
use serde::Serialize;

use crate::error::{Error, Result};
use crate::output::{encode_png, PngCompression, PngEncoding};

use super::timing::{median, sorted};

/// How far above the reference's file a setting's may be and still be in
/// its size class: 10 %.
pub const SIZE_CLASS: f64 = 0.10;

/// The size class's reference: fdeflate with adaptive filtering.
pub const REFERENCE: PngEncoding = PngEncoding {
    compression: CompressionType::Fast,
    filter: FilterType::Adaptive,
};

/// One encoder setting measured.
#[derive(Clone, Debug, Serialize)]
pub struct PngTiming {
    /// The deflate level.
    pub compression: String,
    /// The row filter.
    pub filter: String,
    /// Encoding time, median of the runs, ms.
    pub median_ms: f64,
    /// Fastest run.
    pub min_ms: f64,
    /// Slowest run.
    pub max_ms: f64,
    /// The file's size, bytes.
    pub bytes: usize,
    /// `bytes` over the [`REFERENCE`]'s.
    pub size_ratio: f64,
    /// In the reference's size class (within [`SIZE_CLASS`]).
    pub in_class: bool,
    /// The fastest setting in that class.
    pub chosen: bool,
    /// The setting `PngCompression::Fast` (the one-image default) means.
    pub default: bool,
}

/// The settings measured: no compression (the png crate then writes no
/// filter either), and fdeflate's fast mode, zlib levels 1, 6 (default) and
/// 9 (best), each with every filter.
#[must_use]
pub fn settings() -> Vec<PngEncoding> {
    let filters = [
        FilterType::NoFilter,
        FilterType::Sub,
        FilterType::Up,
        FilterType::Avg,
        FilterType::Paeth,
        FilterType::Adaptive,
    ];
    let mut out = vec![PngEncoding {
        compression: CompressionType::Uncompressed,
        filter: FilterType::NoFilter,
    }];
    for compression in [
        CompressionType::Fast,
        CompressionType::Level(1),
        CompressionType::Default,
        CompressionType::Best,
    ] {
        out.extend(filters.map(|filter| PngEncoding {
            compression,
            filter,
        }));
    }
    out
}

/// Times every [`settings`] entry on the RGBA8 image: `runs` rounds, each
/// encoding once with every setting in turn (so the shared machine's load
/// falls on all of them alike), into a buffer in memory (no disk in the
/// time); `progress(done, total)` after each round.
pub fn measure(
    width: u32,
    height: u32,
    rgba: &[u8],
    runs: usize,
    progress: &dyn Fn(usize, usize),
) -> Result<Vec<PngTiming>> {
    let settings = settings();
    let runs = runs.max(1);
    let mut times = vec![Vec::with_capacity(runs); settings.len()];
    let mut sizes = vec![0; settings.len()];
    let mut buffer = Vec::new();
    for round in 0..runs {
        for (i, &encoding) in settings.iter().enumerate() {
            buffer.clear();
            let started = std::time::Instant::now();
            encode_png(&mut buffer, width, height, rgba, encoding).map_err(|reason| {
                Error::InvalidParameter(format!("encoding with {encoding:?}: {reason}"))
            })?;
            times[i].push(started.elapsed().as_secs_f64() * 1e3);
            sizes[i] = buffer.len();
        }
        progress(round + 1, runs);
    }
    let reference = settings
        .iter()
        .position(|&e| e == REFERENCE)
        .map_or(1, |i| sizes[i].max(1));
    let default = PngCompression::Fast.encoding();
    let mut out: Vec<PngTiming> = settings
        .iter()
        .zip(times)
        .zip(&sizes)
        .map(|((encoding, times), &bytes)| {
            let times = sorted(times);
            let size_ratio = bytes as f64 / reference as f64;
            PngTiming {
                compression: format!("{:?}", encoding.compression),
                filter: format!("{:?}", encoding.filter),
                median_ms: median(&times),
                min_ms: times[0],
                max_ms: times[times.len() - 1],
                bytes,
                size_ratio,
                in_class: size_ratio <= 1.0 + SIZE_CLASS,
                chosen: false,
                default: *encoding == default,
            }
        })
        .collect();
    if let Some(best) = out
        .iter_mut()
        .filter(|t| t.in_class)
        .min_by(|a, b| a.median_ms.total_cmp(&b.median_ms))
    {
        best.chosen = true;
    }
    Ok(out)
}

/// The table `phongvk bench --png` prints.
#[must_use]
pub fn table(timings: &[PngTiming]) -> String {
    let mut text = format!(
        "{:<14} {:<9} {:>9} {:>17} {:>10} {:>7}  {}\n",
        "compression", "filter", "median", "range ms", "bytes", "×ref", "class"
    );
    for t in timings {
        let mut notes = Vec::new();
        if t.compression == format!("{:?}", REFERENCE.compression)
            && t.filter == format!("{:?}", REFERENCE.filter)
        {
            notes.push("the reference");
        }
        if t.in_class {
            notes.push("in class");
        }
        if t.chosen {
            notes.push("fastest in class");
        }
        if t.default {
            notes.push("the one-image default");
        }
        text.push_str(&format!(
            "{:<14} {:<9} {:>7.2}ms {:>8.2}..{:<8.2} {:>10} {:>7.3}  {}\n",
            t.compression,
            t.filter,
            t.median_ms,
            t.min_ms,
            t.max_ms,
            t.bytes,
            t.size_ratio,
            notes.join(", ")
        ));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_setting_decodes_to_the_same_pixels() {
        // A gradient with a flat region: each filter has rows it suits.
        let (w, h) = (37u32, 23u32);
        let rgba: Vec<u8> = (0..w * h)
            .flat_map(|i| {
                let (x, y) = (i % w, i / w);
                [
                    (x * 7) as u8,
                    (y * 11) as u8,
                    if x > 20 { 9 } else { (x ^ y) as u8 },
                    255,
                ]
            })
            .collect();
        for encoding in settings() {
            let mut file = Vec::new();
            encode_png(&mut file, w, h, &rgba, encoding).unwrap();
            let back = image::load_from_memory(&file).unwrap().to_rgba8();
            assert_eq!(back.as_raw(), &rgba, "{encoding:?}");
        }
    }

    #[test]
    fn the_choice_is_in_the_reference_class_and_the_default_is_measured() {
        let rgba = vec![128u8; 64 * 64 * 4];
        let timings = measure(64, 64, &rgba, 1, &|_, _| {}).unwrap();
        assert_eq!(timings.len(), settings().len());
        assert_eq!(timings.iter().filter(|t| t.chosen).count(), 1);
        assert!(timings.iter().filter(|t| t.chosen).all(|t| t.in_class));
        assert_eq!(timings.iter().filter(|t| t.default).count(), 1);
        let reference = timings
            .iter()
            .filter(|t| t.filter == "Adaptive" && t.compression == "Fast")
            .collect::<Vec<_>>();
        assert_eq!(reference.len(), 1);
        assert!((reference[0].size_ratio - 1.0).abs() < 1e-12 && reference[0].in_class);
    }
}
