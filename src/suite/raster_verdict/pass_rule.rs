//! The pass rule of the raster verdict: where a pixel passes.
//!
//! Each sample of a pixel comes with its options: the allowed code sets of
//! the triangles that may own it, and the background's where it may show
//! (the sample classes of [`super`]). Then:
//!
//! - **one sample per pixel** ([`judge_one_sample`]): the pixel's RGB must be
//!   one option's allowed codes, all three channels from the same option;
//! - **four samples** ([`judge_resolved`]): the resolve averages them, so
//!   each channel must lie between the mean of the samples' lowest allowed
//!   codes and the mean of their highest, each rounded outwards (the UNORM
//!   rule; the f32 average itself is off by < 10⁻³ code, allowed for);
//! - in both, alpha must be 255 ([`judge_pixel`]).

/// Allowed codes per channel, inclusive.
pub type Codes = [(u8, u8); 3];

/// What the pass rule says of one pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Judgement {
    /// Whether the pixel passes.
    pub passed: bool,
    /// How many codes the pixel lies outside `nearest`, in its worst channel
    /// (0 inside).
    pub miss: u32,
    /// The allowed set nearest the pixel's codes: one sample's nearest
    /// option, or the resolved range of four.
    pub nearest: Codes,
}

/// Judges the RGBA `code` of a pixel whose samples have the allowed code
/// sets `samples` (one list of options per sample): one sample by
/// [`judge_one_sample`], more by [`judge_resolved`], and alpha must be 255.
#[must_use]
pub fn judge_pixel(samples: &[Vec<Codes>], code: [u8; 4]) -> Judgement {
    let colour = if samples.len() == 1 {
        judge_one_sample(&samples[0], code)
    } else {
        judge_resolved(samples, code)
    };
    Judgement {
        passed: colour.passed && code[3] == 255,
        ..colour
    }
}

/// One sample: the codes must be one option's, in all three channels; the
/// nearest option is the one they miss by least.
#[must_use]
pub fn judge_one_sample(options: &[Codes], code: [u8; 4]) -> Judgement {
    let best = options
        .iter()
        .min_by_key(|c| codes_outside(c, code))
        .copied()
        .unwrap_or([(0, 0); 3]);
    let miss = codes_outside(&best, code);
    Judgement {
        passed: miss == 0 && !options.is_empty(),
        miss,
        nearest: best,
    }
}

/// Several samples resolved: per channel, between the rounded-out means of
/// the samples' lowest and highest allowed codes.
#[must_use]
pub fn judge_resolved(sets: &[Vec<Codes>], code: [u8; 4]) -> Judgement {
    let n = sets.len() as f64;
    let range: Codes = std::array::from_fn(|k| {
        let (mut lo, mut hi) = (0.0, 0.0);
        for options in sets {
            lo += options
                .iter()
                .map(|c| f64::from(c[k].0))
                .fold(f64::INFINITY, f64::min);
            hi += options
                .iter()
                .map(|c| f64::from(c[k].1))
                .fold(f64::NEG_INFINITY, f64::max);
        }
        (
            (lo / n - 1e-3).floor().clamp(0.0, 255.0) as u8,
            (hi / n + 1e-3).ceil().clamp(0.0, 255.0) as u8,
        )
    });
    let miss = codes_outside(&range, code);
    Judgement {
        passed: miss == 0 && sets.iter().all(|s| !s.is_empty()),
        miss,
        nearest: range,
    }
}

/// How many codes `code` lies outside `allowed`, in its worst channel.
fn codes_outside(allowed: &Codes, code: [u8; 4]) -> u32 {
    (0..3)
        .map(|k| {
            let (lo, hi) = allowed[k];
            u32::from(lo.saturating_sub(code[k])) + u32::from(code[k].saturating_sub(hi))
        })
        .max()
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GREY: Codes = [(100, 102); 3];
    const RED: Codes = [(200, 201), (10, 10), (10, 10)];

    #[test]
    fn one_sample_takes_all_three_channels_from_one_option() {
        let options = [GREY, RED];
        assert!(judge_one_sample(&options, [101, 100, 102, 255]).passed);
        assert!(judge_one_sample(&options, [200, 10, 10, 255]).passed);
        // Red's first channel with grey's others is neither option.
        let mixed = judge_one_sample(&options, [200, 101, 101, 255]);
        assert!(!mixed.passed);
        assert_eq!((mixed.miss, mixed.nearest), (91, RED));
        // No option at all passes nothing.
        assert!(!judge_one_sample(&[], [0, 0, 0, 255]).passed);
    }

    #[test]
    fn four_samples_lie_between_the_rounded_out_means() {
        // Two samples grey, two red: channel 0 between (100 + 100 + 200 +
        // 200) / 4 = 150 and (102 + 102 + 201 + 201) / 4 = 151.5 → 152.
        let sets = vec![vec![GREY], vec![GREY], vec![RED], vec![RED]];
        let j = judge_resolved(&sets, [152, 55, 56, 255]);
        assert_eq!(j.nearest[0], (149, 152));
        assert!(j.passed, "{j:?}");
        assert_eq!(judge_resolved(&sets, [154, 55, 56, 255]).miss, 2);
    }

    #[test]
    fn a_pixel_must_be_opaque() {
        let j = judge_pixel(&[vec![GREY]], [101, 101, 101, 254]);
        assert!(!j.passed);
        assert_eq!(j.miss, 0);
    }
}
