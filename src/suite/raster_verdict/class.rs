//! The verdict's classes: which triangles may own each sample
//! ([`SampleClass`], from each triangle's [`Cover`] of it and its depth
//! interval; depth test `LESS`, cleared to 1), and the class of a pixel
//! from those of its samples ([`PixelClass`]).

use glam::DVec2;

use crate::reference::interval::Iv;
use crate::reference::raster::{Cover, ScreenTriangle, Setup};

/// A triangle that may cover one sample.
#[derive(Clone, Copy, Debug)]
struct Coverer {
    /// Its index among the set-up triangles.
    triangle: usize,
    /// How surely it covers the sample.
    cover: Cover,
    /// The interval of its depth there.
    depth: Iv,
}

/// Which triangles may cover each sample of the framebuffer.
pub(super) struct Coverage {
    /// Samples per pixel.
    samples: usize,
    /// Per sample (pixel-major), the triangles that may cover it.
    coverers: Vec<Vec<Coverer>>,
    /// Per pixel: whether a triangle this rasterizer cannot set up (one
    /// needing clipping) may touch it, so that nothing is known there.
    pub(super) unknown: Vec<bool>,
}

impl Coverage {
    /// The coverage of every sample by `triangles` (indexed in order).
    pub(super) fn of<'a>(
        triangles: impl Iterator<Item = &'a ScreenTriangle>,
        setup: &Setup,
    ) -> Self {
        let offsets = setup.sample_offsets();
        let samples = offsets.len();
        let pixels = (setup.width * setup.height) as usize;
        let mut coverers: Vec<Vec<Coverer>> = vec![Vec::new(); pixels * samples];
        let mut unknown = vec![false; pixels];
        for (index, t) in triangles.enumerate() {
            if t.needs_clipping {
                let all_w_positive = t.clip.iter().all(|c| c.w > 0.0);
                let (x0, y0, x1, y1) = if all_w_positive {
                    t.pixel_bounds(setup)
                } else {
                    (0, 0, setup.width, setup.height)
                };
                for y in y0..y1 {
                    for x in x0..x1 {
                        unknown[(y * setup.width + x) as usize] = true;
                    }
                }
                continue;
            }
            let (x0, y0, x1, y1) = t.pixel_bounds(setup);
            for y in y0..y1 {
                for x in x0..x1 {
                    for (k, offset) in offsets.iter().enumerate() {
                        let s = DVec2::new(f64::from(x), f64::from(y)) + *offset;
                        let cover = t.cover(s);
                        if cover.possibly() {
                            let i = (y * setup.width + x) as usize;
                            coverers[i * samples + k].push(Coverer {
                                triangle: index,
                                cover,
                                depth: t.depth_at(s),
                            });
                        }
                    }
                }
            }
        }
        Coverage {
            samples,
            coverers,
            unknown,
        }
    }

    /// The class of each sample of pixel `pixel`.
    pub(super) fn sample_classes(&self, pixel: usize) -> Vec<SampleClass> {
        (0..self.samples)
            .map(|k| SampleClass::of(&self.coverers[pixel * self.samples + k]))
            .collect()
    }
}

/// What may own one sample.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum SampleClass {
    /// No triangle may cover it: the background.
    Empty,
    /// This triangle covers it whatever the rounding, and no other may be
    /// in front.
    Full(usize),
    /// Any of `candidates`, or the background where `background` (no
    /// triangle surely covers it).
    Partial {
        /// The triangles that may own it.
        candidates: Vec<usize>,
        /// Whether it may be the background.
        background: bool,
    },
    /// A surely covering triangle's depth has no bound: anything.
    Unknown,
}

impl SampleClass {
    /// One sample's class from the triangles that may cover it.
    fn of(coverers: &[Coverer]) -> Self {
        if coverers.is_empty() {
            return SampleClass::Empty;
        }
        // The nearest depth a surely-covering triangle surely beats.
        let front = coverers
            .iter()
            .filter(|e| e.cover.surely())
            .map(|e| e.depth.hi)
            .fold(f64::INFINITY, f64::min);
        if !front.is_finite() && coverers.iter().any(|e| e.cover.surely()) {
            return SampleClass::Unknown;
        }
        // Depth outside [0, 1] is clipped: such a triangle is not set up here
        // (needs_clipping), so every remaining depth may pass the test.
        let candidates: Vec<usize> = coverers
            .iter()
            .filter(|e| e.depth.lo <= front)
            .map(|e| e.triangle)
            .collect();
        let surely_covered = front.is_finite();
        if candidates.len() == 1 && surely_covered {
            SampleClass::Full(candidates[0])
        } else {
            SampleClass::Partial {
                candidates,
                background: !surely_covered,
            }
        }
    }

    /// Whether the background may show at this sample.
    pub(super) fn may_be_background(&self) -> bool {
        match self {
            SampleClass::Empty => true,
            SampleClass::Partial { background, .. } => *background,
            SampleClass::Full(_) | SampleClass::Unknown => false,
        }
    }
}

/// The class of a pixel, from the classes of its samples (the report counts
/// each).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum PixelClass {
    /// No triangle may touch any sample (an unknown sample aside).
    Empty,
    /// Some sample on an edge or a depth tie, or owned by another triangle.
    Partial,
    /// Every sample fully covered by `owner`.
    Full {
        /// The index of the triangle that surely owns the pixel.
        owner: usize,
    },
}

impl PixelClass {
    /// The class of a pixel whose samples have the classes `samples`.
    pub(super) fn of(samples: &[SampleClass]) -> Self {
        let (mut full_owner, mut any_partial, mut any_empty, mut all_empty) =
            (None, false, false, true);
        for sample in samples {
            match sample {
                SampleClass::Empty => any_empty = true,
                SampleClass::Full(t) => {
                    all_empty = false;
                    full_owner = full_owner.or(Some(*t));
                    if full_owner != Some(*t) {
                        any_partial = true;
                    }
                }
                SampleClass::Partial { .. } => {
                    all_empty = false;
                    any_partial = true;
                }
                // An unknown sample leaves the pixel unconstrained, whatever
                // its class.
                SampleClass::Unknown => any_partial = true,
            }
        }
        if all_empty {
            return PixelClass::Empty;
        }
        match full_owner {
            Some(owner) if !any_partial && !any_empty => PixelClass::Full { owner },
            _ => PixelClass::Partial,
        }
    }

    /// The class's name in the failure message.
    pub(super) fn name(self) -> &'static str {
        match self {
            PixelClass::Empty => "empty",
            PixelClass::Partial => "partial",
            PixelClass::Full { .. } => "full",
        }
    }
}
