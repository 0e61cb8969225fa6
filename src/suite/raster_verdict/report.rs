//! The outcome of a raster verdict ([`RasterReport`]) and what it keeps of
//! each pixel: its class counted, a full pixel's code set (the width
//! histogram, the widest set and why), the expected image, the margin, the
//! failure.

use super::candidate::PixelCandidates;
use super::class::PixelClass;
use super::explain::{explain_case, FailingPixel};
use super::pass_rule::Codes;
use super::triangles::Corners;
use crate::pixels::failure::PixelFailure;
use crate::reference::interval::conditioning::Cause;
use crate::reference::raster::ScreenTriangle;

/// The outcome of one raster verdict.
#[derive(Clone, Debug, Default)]
pub struct RasterReport {
    /// Pixels whose every sample is fully covered by one triangle.
    pub full: usize,
    /// Pixels with some sample on an edge or a depth tie.
    pub partial: usize,
    /// Pixels no triangle may touch.
    pub empty: usize,
    /// Pixels no bound could be derived for (a triangle needing clipping,
    /// or one too thin for the rounding of its corners): anything passes.
    pub unconstrained: usize,
    /// Every failing pixel.
    pub failures: Vec<PixelFailure>,
    /// The widest allowed code set of a fully covered pixel's channel (width − 1), and where.
    pub widest_codes: (u8, String),
    /// The middle of each pixel's allowed codes.
    pub expected: Vec<u8>,
    /// Per pixel, codes outside the allowed set (0 passes), for heat maps.
    pub margins: Vec<f32>,
    /// Per pixel: the (draw, primitive) that surely owns it (full pixels),
    /// or `None`.
    pub owners: Vec<Option<(usize, usize)>>,
    /// Per pixel: whether no triangle may touch it.
    pub empty_pixels: Vec<bool>,
    /// Full-pixel channels whose allowed set has 1, 2, 3–4, 5–16, more codes.
    pub width_histogram: [usize; 5],
    /// The same with the owner's interpolated inputs taken as exact: what
    /// is left is the shading's own arithmetic, so the difference between
    /// the two is the interpolation bound's share.
    pub exact_histogram: [usize; 5],
    /// The floor under any sound verdict, per full-pixel channel it
    /// covers (`floor.rs`): the codes some conformant GPU may write at
    /// exact arithmetic, from the snapping and the UNORM rule alone.
    pub floor_histogram: [usize; 5],
    /// The verdict's own widths (`width_histogram`) on the channels the
    /// floor covers, to set beside it.
    pub floor_covered: [usize; 5],
    /// Full-pixel channels the floor leaves out (textured, multisampled,
    /// `_SRGB`, an uncertain side).
    pub floor_left_out: usize,
    /// Channels whose floor is not inside the verdict's set (described):
    /// each one a code some conformant GPU may write that the verdict
    /// refuses, so the verdict is unsound there (or the floor is wrong).
    pub floor_outside: Vec<String>,
    /// Per pixel: a full pixel's allowed codes per channel (the set nearest
    /// the GPU's), or `None` (the stress suite's stability check).
    pub full_sets: Vec<Option<Codes>>,
    /// Every full-pixel channel allowing more than [`WIDE`] codes, with why.
    pub wide: Vec<WideChannel>,
    /// Which single part of the reference's colour the failing pixels'
    /// codes fit, in one line (`explain.rs`); `None` where nothing failed
    /// or no failing pixel was judged against one triangle. The same line
    /// ends the first failure's reason, so it shows wherever the failures
    /// do.
    pub explanation: Option<String>,
    /// The failing pixels, for the explanation.
    failing: Vec<FailingPixel>,
}

/// A set wider than this many codes is reported apart, with its cause.
pub const WIDE: u8 = 16;

/// A full-pixel channel whose allowed set has more than [`WIDE`] codes.
#[derive(Clone, Debug)]
pub struct WideChannel {
    /// The pixel.
    pub at: (u32, u32),
    /// The channel (0 red, 1 green, 2 blue).
    pub channel: usize,
    /// The allowed codes.
    pub codes: (u8, u8),
    /// The same with the interpolated inputs taken as exact.
    pub exact: (u8, u8),
    /// The places the reference is ill-conditioned that the pixel's
    /// evaluation met; empty: the set is wide with no such place, which
    /// the verdict must not allow (a looseness to fix).
    pub causes: Vec<Cause>,
    /// The condition number: the set's width as a fraction of the code
    /// range (beyond its width with exact inputs) over the relative error
    /// of the input that made it (the largest relative half-width of an
    /// interpolated input; for a set as wide with exact inputs, f32's unit
    /// roundoff 2⁻²⁴, the shading's own arithmetic).
    pub kappa: f64,
}

impl WideChannel {
    /// The channel in words, for the summary.
    #[must_use]
    pub fn describe(&self) -> String {
        let (lo, hi) = self.codes;
        let (a, b) = self.exact;
        let causes: Vec<&str> = self.causes.iter().map(|c| c.describe()).collect();
        format!(
            "({}, {}) channel {}: codes {lo}..={hi} ({a}..={b} with exact inputs), κ {:.1e}, {}",
            self.at.0,
            self.at.1,
            self.channel,
            self.kappa,
            if causes.is_empty() {
                "no ill-conditioned place met: unexplained".to_string()
            } else {
                causes.join(", ")
            }
        )
    }
}

impl RasterReport {
    /// Whether every pixel passed.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }
}

impl std::fmt::Display for RasterReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "raster verdict: {} full, {} partial, {} empty, {} unconstrained pixels; widest full-pixel code set {} ({}); {} failure(s)",
            self.full,
            self.partial,
            self.empty,
            self.unconstrained,
            u32::from(self.widest_codes.0) + 1,
            self.widest_codes.1,
            self.failures.len()
        )?;
        for failure in self.failures.iter().take(20) {
            writeln!(f, "  FAIL {failure}")?;
        }
        Ok(())
    }
}

impl RasterReport {
    /// A report on `pixels` pixels (`bytes` RGBA8 bytes) with nothing
    /// recorded yet.
    pub(super) fn new(pixels: usize, bytes: usize) -> Self {
        RasterReport {
            expected: vec![0; bytes],
            margins: vec![0.0; pixels],
            owners: vec![None; pixels],
            empty_pixels: vec![false; pixels],
            full_sets: vec![None; pixels],
            ..RasterReport::default()
        }
    }

    /// A pixel no bound could be derived for: it passes, and the expected
    /// image shows its own codes.
    pub(super) fn record_unconstrained(&mut self, pixel: usize, code: [u8; 4]) {
        self.unconstrained += 1;
        self.expected[4 * pixel..4 * pixel + 4].copy_from_slice(&code);
    }

    /// Counts `pixel` in its class (a full pixel with its owner's draw and
    /// primitive).
    pub(super) fn record_class(
        &mut self,
        pixel: usize,
        class: PixelClass,
        triangles: &[(ScreenTriangle, Corners)],
    ) {
        match class {
            PixelClass::Empty => {
                self.empty += 1;
                self.empty_pixels[pixel] = true;
            }
            PixelClass::Partial => self.partial += 1,
            PixelClass::Full { owner } => {
                self.full += 1;
                let t = &triangles[owner].0;
                self.owners[pixel] = Some((t.draw, t.primitive));
            }
        }
    }

    /// A full pixel's allowed set `nearest`, at `(x, y)`: its channels in the
    /// width histogram, and the widest so far, with why it is so wide
    /// (`exact`: the owner's set with the reference's interpolants taken as
    /// exact; `floor`: the codes no sound verdict can narrow below, `None`
    /// where it is left out). With `explained` false (`Widths::Verdict`)
    /// neither histogram is kept, and `exact` is only asked for at a set
    /// wider than [`WIDE`] or wider than any before.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn record_full_set(
        &mut self,
        pixel: usize,
        (x, y): (u32, u32),
        nearest: Codes,
        explained: bool,
        exact: impl Fn() -> Option<Codes>,
        floor: impl Fn() -> Option<Codes>,
        explain: impl Fn() -> (Vec<Cause>, f64),
    ) {
        self.full_sets[pixel] = Some(nearest);
        let widest = nearest.iter().map(|(lo, hi)| hi - lo).max().unwrap_or(0);
        let exact_set = if explained || widest >= WIDE || widest > self.widest_codes.0 {
            exact()
        } else {
            None
        };
        if explained {
            for k in 0..3 {
                let (lo, hi) = exact_set.map_or((0, 255), |c| c[k]);
                self.exact_histogram[bin(hi - lo)] += 1;
            }
            match floor() {
                Some(set) => {
                    for (k, ((lo, hi), (a, b))) in set.iter().zip(nearest).enumerate() {
                        self.floor_histogram[bin(hi - lo)] += 1;
                        self.floor_covered[bin(b - a)] += 1;
                        if *lo < a || *hi > b {
                            self.floor_outside.push(format!(
                                "({x}, {y}) channel {k}: floor {lo}..={hi}, verdict {a}..={b}"
                            ));
                        }
                    }
                }
                None => self.floor_left_out += 3,
            }
        }
        let mut explained_causes: Option<(Vec<Cause>, f64)> = None;
        for (k, (lo, hi)) in nearest.iter().enumerate() {
            self.width_histogram[bin(hi - lo)] += 1;
            let (a, b) = exact_set.map_or((0, 255), |c| c[k]);
            if hi - lo >= WIDE {
                let (causes, input) = explained_causes.get_or_insert_with(&explain).clone();
                let beyond = f64::from((hi - lo).saturating_sub(b - a)) / 255.0;
                let kappa = if beyond > 0.0 {
                    beyond / input.max(f64::MIN_POSITIVE)
                } else {
                    f64::from(b - a) / 255.0 / 2f64.powi(-24)
                };
                self.wide.push(WideChannel {
                    at: (x, y),
                    channel: k,
                    codes: (*lo, *hi),
                    exact: (a, b),
                    causes,
                    kappa,
                });
            }
            if hi - lo > self.widest_codes.0 {
                // Why so wide: the same set with the reference's
                // interpolants taken as exact.
                let why = exact_set
                    .map(|c| {
                        let (a, b) = c[k];
                        if b - a < hi - lo {
                            format!(
                                "{a}..={b} with the interpolated inputs taken as exact: the rest is the interpolation bound"
                            )
                        } else {
                            "as wide with the inputs exact: the shader's own arithmetic, a branch it may take either way, or the texture's level-of-detail range".into()
                        }
                    })
                    .unwrap_or_default();
                self.widest_codes = (
                    hi - lo,
                    format!("({x}, {y}) channel {k}: codes {lo}..={hi}; {why}"),
                );
            }
        }
    }

    /// The expected image at `pixel` (the middle of `shown`, opaque) and
    /// its margin, `miss` codes.
    pub(super) fn record_expected(&mut self, pixel: usize, shown: Codes, miss: u32) {
        for (k, (lo, hi)) in shown.iter().enumerate() {
            self.expected[4 * pixel + k] = ((u16::from(*lo) + u16::from(*hi)) / 2) as u8;
        }
        self.expected[4 * pixel + 3] = 255;
        self.margins[pixel] = miss as f32;
    }

    /// A failing pixel of class `class`, with every candidate shaded there
    /// and the background's codes where it may show: its channels, the
    /// reference's parts (`explain.rs`), and, at a pixel with several
    /// options, each candidate's codes.
    pub(super) fn record_failure(
        &mut self,
        class: PixelClass,
        pixel: FailingPixel,
        shaded: &PixelCandidates,
        background: Option<Codes>,
    ) {
        let mut reason = format!("raster verdict: {}", pixel.describe(class.name()));
        let options: Vec<String> = shaded
            .shaded()
            .map(|(tri, c)| {
                format!(
                    "draw {} triangle {}: {}",
                    tri.draw,
                    tri.primitive,
                    c.map_or("any".into(), |c| format!("{c:?}"))
                )
            })
            .collect();
        if options.len() > 1 || background.is_some() {
            reason.push_str(&format!("; candidates: {}", options.join("; ")));
            if let Some(background) = background {
                reason.push_str(&format!("; background {background:?}"));
            }
        }
        self.failures.push(PixelFailure {
            x: pixel.at.0,
            y: pixel.at.1,
            reason,
        });
        self.failing.push(pixel);
    }

    /// Once every pixel is judged: which part the failing pixels' codes
    /// fit, kept in `explanation` (the case's first detail, before its
    /// failing pixels: `CaseOutcome::add_raster`).
    pub(super) fn explain_failures(&mut self) {
        let failing = std::mem::take(&mut self.failing);
        self.explanation = explain_case(&failing).map(|line| format!("diagnosis: {line}"));
    }
}

/// A width histogram ([`bin`]'s five bins) as every report writes it, with
/// its share of sets at most 2 codes wide.
#[must_use]
pub fn describe_histogram(h: [usize; 5]) -> String {
    format!(
        "1 code {}, 2 codes {}, 3-4 codes {}, 5-16 codes {}, more {}; {:.1} % at most 2 codes",
        h[0],
        h[1],
        h[2],
        h[3],
        h[4],
        100.0 * (h[0] + h[1]) as f64 / h.iter().sum::<usize>().max(1) as f64
    )
}

/// The histogram bin of a set `hi − lo` wide: 1, 2, 3–4, 5–16, more codes
/// (every width histogram of the reports, the tap verdict's too).
#[must_use]
pub fn bin(width: u8) -> usize {
    match width {
        0 => 0,
        1 => 1,
        2 | 3 => 2,
        4..=15 => 3,
        _ => 4,
    }
}
