//! The outcome of a model cross-check ([`ModelReport`]) and what it keeps of
//! each pixel: the covered counts, the worst margins, the widest interval
//! code set, the failures, and the actual, expected and difference images.

use glam::DVec3;

use super::covered::Verdict;
use crate::pixels::failure::PixelFailure;

/// The outcome of one model cross-check.
#[derive(Clone, Debug, Default)]
pub struct ModelReport {
    /// Covered pixels checked, per shading (flat, Gouraud, Phong).
    pub covered: [usize; 3],
    /// Uncovered pixels checked to be the background.
    pub background: usize,
    /// Pixels where a branch was ambiguous and both sides were accepted.
    pub ambiguous: usize,
    /// Largest |gpu − ref| / tolerance over covered pixels.
    pub worst_margin: f64,
    /// Where it was, and the values.
    pub worst: String,
    /// Largest |normalInterp − interpolated reference| / bound (Phong pixels).
    pub worst_normal_margin: f64,
    /// Largest |code − expected code|.
    pub max_code_difference: u8,
    /// Every failing pixel.
    pub failures: Vec<PixelFailure>,
    /// The GPU's 8-bit image.
    pub actual: Vec<u8>,
    /// The expected 8-bit image.
    pub expected: Vec<u8>,
    /// |actual − expected| × 32.
    pub difference: Vec<u8>,
    /// Per pixel, how much of its allowance it used (> 1 fails), for heat maps.
    pub margins: Vec<f32>,
    /// The widest set of 8-bit codes the interval verdict allowed one channel
    /// of a pixel (width − 1), and where.
    pub widest_codes: (u8, String),
    /// The interval verdict's sets per channel of the covered pixels: 1, 2,
    /// 3–4, 5–16, more codes (the raster verdict's bins).
    pub width_histogram: [usize; 5],
}

impl ModelReport {
    /// Whether every pixel passed (and some were covered).
    #[must_use]
    pub fn passed(&self) -> bool {
        self.failures.is_empty() && self.covered.iter().sum::<usize>() > 0
    }
}

impl std::fmt::Display for ModelReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "covered pixels checked: {} flat, {} Gouraud, {} Phong ({} with an ambiguous branch); \
             {} background pixels; max 8-bit difference {}; worst margin {:.3} of the tolerance \
             (normalInterp {:.3} of its bound); {} failure(s)",
            self.covered[0],
            self.covered[1],
            self.covered[2],
            self.ambiguous,
            self.background,
            self.max_code_difference,
            self.worst_margin,
            self.worst_normal_margin,
            self.failures.len()
        )?;
        if !self.worst.is_empty() {
            writeln!(f, "worst: {}", self.worst)?;
        }
        for failure in self.failures.iter().take(20) {
            writeln!(f, "  FAIL {failure}")?;
        }
        Ok(())
    }
}

impl ModelReport {
    /// A report on the RGBA8 image `codes` with nothing recorded yet.
    pub(super) fn new(codes: &[u8]) -> Self {
        ModelReport {
            actual: codes.to_vec(),
            expected: vec![0; codes.len()],
            difference: vec![0; codes.len()],
            margins: vec![0.0; codes.len() / 4],
            ..ModelReport::default()
        }
    }

    /// A covered pixel's verdict `v` at `(x, y)` (pixel `i`), where the GPU
    /// wrote the linear colour `gpu`: its margin, its shading's count, and
    /// the worst margins so far.
    pub(super) fn record_covered(&mut self, i: usize, (x, y): (u32, u32), gpu: DVec3, v: &Verdict) {
        self.margins[i] = v.margin.max(v.input_margin) as f32;
        self.covered[v.shading.constant() as usize] += 1;
        self.ambiguous += usize::from(v.ambiguous);
        self.worst_normal_margin = self.worst_normal_margin.max(v.input_margin);
        if v.margin > self.worst_margin {
            self.worst_margin = v.margin;
            self.worst = format!(
                "({x}, {y}) {:?}: gpu {:?} reference {:?}, {:.3} of the tolerance",
                v.shading,
                gpu.to_array(),
                v.expect.middle().to_array(),
                v.margin
            );
        }
    }

    /// The interval verdict's allowed codes `lo..=hi` for channel `k` at
    /// `(x, y)`: the widest so far.
    pub(super) fn record_code_set(&mut self, (x, y): (u32, u32), k: usize, (lo, hi): (u8, u8)) {
        self.width_histogram[crate::suite::raster_verdict::bin(hi - lo)] += 1;
        if hi - lo > self.widest_codes.0 {
            self.widest_codes = (
                hi - lo,
                format!("({x}, {y}) channel {k}: codes {lo}..={hi}"),
            );
        }
    }

    /// Pixel `i` at `(x, y)`, with the GPU's `code` and the `expected`
    /// codes: each of `reasons` a failure, and the expected and difference
    /// images.
    pub(super) fn record_pixel(
        &mut self,
        i: usize,
        (x, y): (u32, u32),
        code: [u8; 4],
        expected: [u8; 3],
        reasons: Vec<String>,
    ) {
        let failed = !reasons.is_empty();
        for reason in reasons {
            self.failures.push(PixelFailure { x, y, reason });
        }
        if failed {
            self.margins[i] = self.margins[i].max(1.5);
        }
        for k in 0..3 {
            self.expected[4 * i + k] = expected[k];
            self.difference[4 * i + k] = code[k].abs_diff(expected[k]).saturating_mul(32);
        }
        self.expected[4 * i + 3] = 255;
        self.difference[4 * i + 3] = 255;
    }
}
