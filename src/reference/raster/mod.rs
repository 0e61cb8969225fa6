//! A reference rasterizer: for every sample of the framebuffer, which
//! triangles a conforming implementation may let own it, and, at a pixel
//! centre, the interval each interpolated input may take.
//!
//! Conventions (Vulkan, `chapters/primsrast.adoc`): framebuffer coordinates
//! with y down, pixel `(x, y)` has its centre at `(x + 0.5, y + 0.5)`, the
//! viewport maps NDC `[−1, 1]` onto `[0, width] × [0, height]` and depth
//! `[0, 1]` onto itself; the standard 4× sample positions are
//! [`STANDARD_4X`]. A triangle's signed area `a = −½ Σ xᵢyᵢ₊₁ − xᵢ₊₁yᵢ` is
//! positive for counter-clockwise in these coordinates.
//!
//! ## Why no pixel is decided by a rounding mode
//!
//! A GPU does not rasterize the triangle this module computes in f64: its
//! vertices come out of f32 vertex-shader arithmetic and are then snapped to
//! a grid of `2^-subPixelPrecisionBits` pixel, in a rounding direction the
//! spec leaves open ([`Snapping`]: either way, or to the nearest where the
//! implementation is known to). Each GPU vertex lies within `δ` per
//! coordinate of the f64 one, where `δ` = one grid step (half a step to
//! the nearest) + the f32 error of the window
//! coordinate (from [`interval`]'s bound on `projection · modelview · p`,
//! the divide by w and the viewport transform). With `r = √2·δ`:
//!
//! - **Coverage.** Moving both ends of an edge a→b by at most `r` changes
//!   its edge function `E(s) = (b − a) × (s − a)` by at most
//!   `r(2|s − a| + |b − a|) + 2r²`. A sample whose every edge function
//!   clears that bound is [`Cover::Inside`] the GPU's triangle, whatever the
//!   rounding; one that fails an edge by more is [`Cover::Outside`]; the rest
//!   are [`Cover::Maybe`]. The top-left rule decides only samples exactly on
//!   an edge, which are always `Maybe` here; [`ScreenTriangle::nominal`]
//!   applies it on the snapped f64 vertices to draw the expected image.
//! - **Interpolation.** If the GPU's vertices are `vᵢ + dᵢ`, its affine
//!   barycentrics at `p` are λ′ with `p = Σλ′ᵢ(vᵢ + dᵢ)`, so `λ′(p) = λ(p − s)`
//!   exactly, with `s = Σλ′ᵢdᵢ` and `|s| ≤ r·Σ|λ′ᵢ|` — the GPU's interpolant
//!   at `p` is this module's at a point within `r·S′` of `p`. For a point
//!   inside the GPU's triangle `S′ = 1`; in general
//!   `S′ ≤ S + G·|s|` (S = Σ|λᵢ(p)|, G = Σ|∇λᵢ|), so `|s| ≤ r·S/(1 − G·r)`.
//!   A perspective-correct attribute is `N/D` with `N = Σλᵢqᵢaᵢ` and
//!   `D = Σλᵢqᵢ` affine in `p` (`qᵢ = 1/wᵢ`), and moving `p` by `s` changes it by
//!   exactly `((D∇N − N∇D)·s) / (D(p)·D(p − s))`. That is the *linearized*
//!   bound, one radius for every pixel of the triangle. Per pixel,
//!   [`InterpolationPoint`] bounds the same thing exactly: each GPU corner
//!   lies in a box (the grid points its f32 window coordinate may snap to,
//!   [`Snapping::corner_range`]), and the interpolant at `p` takes its extremes over
//!   the boxes at their 2⁶ corners (the proof is there); about half the
//!   linearized width on ordinary triangles. [`ScreenTriangle::interpolate`]
//!   takes the intersection of the two and adds the f32 error of the `qᵢ`, of
//!   the vertex values `aᵢ` themselves, and of the plane-equation arithmetic
//!   ([`PlaneRounding`]).
//!   The interpolation lives in `interpolation.rs`.
//! - **Depth.** The same shift moves the screen-linear depth by `|∇z|·r`,
//!   plus each vertex depth's f32 error and the D32 rounding.

use glam::{DMat4, DVec2, DVec4};

use super::interval::{self, Iv};

mod interpolation;
mod snapping;
pub use interpolation::{InterpolationPoint, PlaneRounding};
pub use snapping::Snapping;

/// The unit roundoff of f32.
const U: f64 = 1.0 / 16_777_216.0;

/// Vulkan's standard sample positions for 4 samples (`VkPhysicalDeviceLimits::standardSampleLocations`).
pub const STANDARD_4X: [DVec2; 4] = [
    DVec2::new(0.375, 0.125),
    DVec2::new(0.875, 0.375),
    DVec2::new(0.125, 0.625),
    DVec2::new(0.625, 0.875),
];

/// The framebuffer and the device's rasterization precision.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Setup {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Samples per pixel: 1 (the centre) or 4 ([`STANDARD_4X`]).
    pub samples: u32,
    /// `VkPhysicalDeviceLimits::subPixelPrecisionBits`.
    pub sub_pixel_bits: u32,
    /// How the implementation snaps to that grid ([`Snapping`]).
    pub snapping: Snapping,
}

impl Setup {
    /// The sample positions inside a pixel, relative to its top-left corner.
    #[must_use]
    pub fn sample_offsets(&self) -> Vec<DVec2> {
        if self.samples == 4 {
            STANDARD_4X.to_vec()
        } else {
            vec![DVec2::splat(0.5)]
        }
    }

    /// One step of the vertex snapping grid, in pixels.
    #[must_use]
    pub fn grid(&self) -> f64 {
        0.5f64.powi(self.sub_pixel_bits as i32)
    }
}

/// Whether a sample is covered by the GPU's version of a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cover {
    /// Covered whatever the rounding.
    Inside,
    /// Within the rounding of an edge: covered or not.
    Maybe,
    /// Not covered whatever the rounding.
    Outside,
}

impl Cover {
    /// Whether the GPU's triangle covers the sample whatever the rounding.
    #[must_use]
    pub fn surely(self) -> bool {
        match self {
            Cover::Inside => true,
            Cover::Maybe | Cover::Outside => false,
        }
    }

    /// Whether the GPU's triangle may cover the sample.
    #[must_use]
    pub fn possibly(self) -> bool {
        match self {
            Cover::Inside | Cover::Maybe => true,
            Cover::Outside => false,
        }
    }
}

/// `projection · modelview · p` as the vertex shader's `projection *
/// modelview * vec4(p, 1)` computes it in f32: GLSL's `*` is
/// left-associative, so the matrix product is formed first (each entry a
/// four-term dot product), then applied to the point.
#[must_use]
pub fn clip_position(projection: &DMat4, modelview: &DMat4, p: glam::DVec3) -> [Iv; 4] {
    let dot4 = |terms: [Iv; 4]| interval::sum_of(&terms);
    // pm[col][row]
    let pm: [[Iv; 4]; 4] = std::array::from_fn(|col| {
        std::array::from_fn(|row| {
            dot4(std::array::from_fn(|k| {
                Iv::point(projection.col(k)[row]).times(Iv::point(modelview.col(col)[k]))
            }))
        })
    });
    let v = p.extend(1.0);
    std::array::from_fn(|row| {
        dot4(std::array::from_fn(|col| {
            pm[col][row].times(Iv::point(v[col]))
        }))
    })
}

/// One triangle as the rasterizer sees it.
#[derive(Clone, Debug)]
pub struct ScreenTriangle {
    /// The draw it belongs to.
    pub draw: usize,
    /// Its index in the draw (what `gl_PrimitiveID` counts).
    pub primitive: usize,
    /// The f64 clip coordinates of its corners.
    pub clip: [DVec4; 3],
    /// The f64 framebuffer coordinates of its corners.
    pub window: [DVec2; 3],
    /// The f64 depth of its corners.
    pub depth: [f64; 3],
    /// Per-coordinate bound on how far the GPU's corner may be from `window` (pixels).
    pub delta: f64,
    /// Per corner, the x and y ranges its GPU position lies in: every grid
    /// point the f32 interval of its window coordinate may snap to, and
    /// that interval ([`Snapping::corner_range`]), so that a snapped and an
    /// unsnapped corner both lie inside ([`InterpolationPoint`]).
    pub corner_boxes: [[(f64, f64); 2]; 3],
    /// Bound on the f32 error of each corner's depth.
    pub depth_error: f64,
    /// Bound on the relative f32 error of each corner's 1/w.
    pub inverse_w_error: f64,
    /// `Some(front)` where the GPU's orientation cannot differ from this one.
    pub front_facing: Option<bool>,
    /// Whether some corner needs clipping (w ≤ 0, or depth outside [0, 1]):
    /// this rasterizer does not clip, so the triangle's samples are unknown.
    pub needs_clipping: bool,
}

impl ScreenTriangle {
    /// Sets up a triangle from its corners' clip coordinates in f64 and as
    /// f32 intervals; `ccw_front` is `VK_FRONT_FACE_COUNTER_CLOCKWISE`.
    #[must_use]
    pub fn new(
        draw: usize,
        primitive: usize,
        clip: [DVec4; 3],
        clip_iv: [[Iv; 4]; 3],
        setup: &Setup,
        ccw_front: bool,
    ) -> Self {
        let (w, h) = (f64::from(setup.width), f64::from(setup.height));
        let needs_clipping = clip
            .iter()
            .any(|c| !c.is_finite() || c.w <= 0.0 || c.z < 0.0 || c.z > c.w);
        let window =
            clip.map(|c| DVec2::new((c.x / c.w * 0.5 + 0.5) * w, (c.y / c.w * 0.5 + 0.5) * h));
        let depth = clip.map(|c| c.z / c.w);
        let (mut delta, mut depth_error, mut inverse_w_error) = (0.0f64, 0.0f64, 0.0f64);
        let mut corner_boxes = [[(0.0, 0.0); 2]; 3];
        let g = setup.grid();
        let s = Iv::point;
        for i in 0..3 {
            let c = clip_iv[i];
            // The viewport transform x_f = (width/2)·x_d + width/2, in f32.
            let xf = c[0].over(c[3]).times(s(w * 0.5)).plus(s(w * 0.5));
            let yf = c[1].over(c[3]).times(s(h * 0.5)).plus(s(h * 0.5));
            let zf = c[2].over(c[3]);
            let off = |iv: Iv, x: f64| (iv.hi - x).max(x - iv.lo);
            delta = delta.max(off(xf, window[i].x)).max(off(yf, window[i].y));
            corner_boxes[i] = [xf, yf].map(|c| setup.snapping.corner_range(c, g));
            depth_error = depth_error.max(off(zf, depth[i]));
            inverse_w_error = inverse_w_error.max(off(c[3], clip[i].w) / clip[i].w.abs() + 6.0 * U);
        }
        // Snapping to the grid: up to one whole step either way, half a
        // step to the nearest.
        delta += setup.snapping.max_move(g);
        let r = std::f64::consts::SQRT_2 * delta;
        let area2 = (window[1] - window[0]).perp_dot(window[2] - window[0]);
        let (e1, e2) = (window[1] - window[0], window[2] - window[0]);
        let area_slack = 2.0 * r * (e1.length() + e2.length()) + 4.0 * r * r;
        // Vulkan's a = −½·area2 in y-down framebuffer coordinates.
        let ccw = area2 < 0.0;
        let front_facing =
            (area2.abs() > area_slack && area2.is_finite()).then_some(ccw == ccw_front);
        ScreenTriangle {
            draw,
            primitive,
            clip,
            window,
            depth,
            delta,
            corner_boxes,
            depth_error,
            inverse_w_error,
            front_facing,
            needs_clipping,
        }
    }

    /// `√2·δ`: how far (Euclidean) the GPU's corner may be from `window`.
    #[must_use]
    pub fn radius(&self) -> f64 {
        std::f64::consts::SQRT_2 * self.delta
    }

    /// The pixel rectangle `(x0, y0, x1, y1)` (exclusive ends) the GPU's
    /// triangle may touch, clipped to the framebuffer.
    #[must_use]
    pub fn pixel_bounds(&self, setup: &Setup) -> (u32, u32, u32, u32) {
        let r = self.radius() + 1.0;
        let lo = self
            .window
            .iter()
            .fold(DVec2::splat(f64::INFINITY), |a, b| a.min(*b))
            - r;
        let hi = self
            .window
            .iter()
            .fold(DVec2::splat(f64::NEG_INFINITY), |a, b| a.max(*b))
            + r;
        let clamp = |v: f64, n: u32| v.clamp(0.0, f64::from(n)) as u32;
        (
            clamp(lo.x.floor(), setup.width),
            clamp(lo.y.floor(), setup.height),
            clamp(hi.x.ceil(), setup.width),
            clamp(hi.y.ceil(), setup.height),
        )
    }

    /// Whether sample point `s` is covered by the GPU's triangle (see the module docs).
    #[must_use]
    pub fn cover(&self, s: DVec2) -> Cover {
        let r = self.radius();
        let w = self.window;
        let sigma = (w[1] - w[0]).perp_dot(w[2] - w[0]).signum();
        let (mut all_inside, mut any_outside, mut any_inside) = (true, false, false);
        for i in 0..3 {
            let (a, b) = (w[i], w[(i + 1) % 3]);
            let e = sigma * (b - a).perp_dot(s - a);
            let slack = r * (2.0 * (s - a).length() + (b - a).length()) + 2.0 * r * r;
            all_inside &= e > slack;
            any_outside |= e < -slack;
            any_inside |= e > slack;
        }
        match self.front_facing {
            Some(_) if all_inside => Cover::Inside,
            Some(_) if any_outside => Cover::Outside,
            // The GPU's triangle may be wound the other way: outside only if
            // outside for both windings.
            None if any_outside && any_inside => Cover::Outside,
            _ => Cover::Maybe,
        }
    }

    /// Coverage of `s` by the triangle with its corners snapped to the grid
    /// (round to nearest), with the top-left rule for samples exactly on an
    /// edge: what an exact rasterizer of the f64 vertices would draw.
    #[must_use]
    pub fn nominal(&self, s: DVec2, setup: &Setup) -> bool {
        let scale = 1.0 / setup.grid();
        let v = self
            .window
            .map(|p| [(p.x * scale).round() as i64, (p.y * scale).round() as i64]);
        let p = [(s.x * scale).round() as i64, (s.y * scale).round() as i64];
        let area2 =
            (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[1][1] - v[0][1]) * (v[2][0] - v[0][0]);
        if area2 == 0 {
            return false;
        }
        let sigma = area2.signum();
        (0..3).all(|i| {
            let (a, b) = (v[i], v[(i + 1) % 3]);
            let e = sigma * ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]));
            // In y-down coordinates with the interior on the positive side
            // (after σ), a top edge is horizontal with the interior below it,
            // a left edge has the interior to its right.
            let (dx, dy) = (sigma * (b[0] - a[0]), sigma * (b[1] - a[1]));
            let top_left = (dy == 0 && dx > 0) || dy < 0;
            e > 0 || (e == 0 && top_left)
        })
    }

    /// The screen-space barycentrics at `p` and their gradients.
    fn barycentrics(&self, p: DVec2) -> ([f64; 3], [DVec2; 3]) {
        let w = self.window;
        let area2 = (w[1] - w[0]).perp_dot(w[2] - w[0]);
        let mut lambda = [0.0; 3];
        let mut grad = [DVec2::ZERO; 3];
        for i in 0..3 {
            let (a, b) = (w[(i + 1) % 3], w[(i + 2) % 3]);
            lambda[i] = (b - a).perp_dot(p - a) / area2;
            // ∇ of (b − a) × (p − a) is perp(b − a) rotated: (−(b−a).y, (b−a).x).
            grad[i] = DVec2::new(-(b - a).y, (b - a).x) / area2;
        }
        (lambda, grad)
    }

    /// The interval of the depth the GPU may compute at sample `s`.
    #[must_use]
    pub fn depth_at(&self, s: DVec2) -> Iv {
        let (lambda, grad) = self.barycentrics(s);
        let z: f64 = (0..3).map(|i| lambda[i] * self.depth[i]).sum();
        let gz: DVec2 = (0..3).map(|i| grad[i] * self.depth[i]).sum();
        let top = self.depth.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let bound =
            gz.length() * self.radius() + self.depth_error + 4.0 * U * top + 2.0 * interval::ulp(z);
        Iv {
            lo: z - bound,
            hi: z + bound,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 16×16 framebuffer with lavapipe's 8 subpixel bits.
    const SETUP: Setup = Setup {
        width: 16,
        height: 16,
        samples: 1,
        sub_pixel_bits: 8,
        snapping: Snapping::EitherWay,
    };

    fn triangle(window: [DVec2; 3]) -> ScreenTriangle {
        let setup = SETUP;
        let clip = window.map(|p| DVec4::new(p.x / 8.0 - 1.0, p.y / 8.0 - 1.0, 0.5, 1.0));
        let clip_iv = clip.map(|c| c.to_array().map(Iv::point));
        ScreenTriangle::new(0, 0, clip, clip_iv, &setup, true)
    }

    #[test]
    fn coverage_is_certain_away_from_edges_and_open_near_them() {
        let t = triangle([
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 9.0),
            DVec2::new(9.0, 1.0),
        ]);
        assert_eq!(t.cover(DVec2::new(2.5, 2.5)), Cover::Inside);
        assert_eq!(t.cover(DVec2::new(9.5, 9.5)), Cover::Outside);
        // On the hypotenuse x + y = 10, and one grid step beside it.
        assert_eq!(t.cover(DVec2::new(5.0, 5.0)), Cover::Maybe);
        assert_eq!(t.cover(DVec2::new(5.0, 5.0 - 1.0 / 256.0)), Cover::Maybe);
        assert_eq!(t.cover(DVec2::new(4.9, 4.9)), Cover::Inside);
    }

    #[test]
    fn top_left_rule_gives_a_shared_edge_to_one_triangle() {
        let setup = SETUP;
        // Two triangles sharing the diagonal through the sample (4.5, 4.5).
        let a = triangle([
            DVec2::new(0.5, 0.5),
            DVec2::new(0.5, 8.5),
            DVec2::new(8.5, 8.5),
        ]);
        let b = triangle([
            DVec2::new(0.5, 0.5),
            DVec2::new(8.5, 8.5),
            DVec2::new(8.5, 0.5),
        ]);
        let s = DVec2::new(4.5, 4.5);
        assert!(a.nominal(s, &setup) ^ b.nominal(s, &setup));
        // A horizontal edge with the interior below it (y down) is a top
        // edge and owns its samples; with the interior above, it does not.
        let on_edge = DVec2::new(6.5, 4.5);
        let below = triangle([
            DVec2::new(0.0, 4.5),
            DVec2::new(8.0, 12.0),
            DVec2::new(8.0, 4.5),
        ]);
        let above = triangle([
            DVec2::new(0.0, 4.5),
            DVec2::new(8.0, 4.5),
            DVec2::new(8.0, 0.0),
        ]);
        assert!(below.nominal(on_edge, &setup));
        assert!(!above.nominal(on_edge, &setup));
    }

    #[test]
    fn interpolation_is_exact_at_a_corner_and_bounded_inside() {
        let setup = SETUP;
        let t = triangle([
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 9.0),
            DVec2::new(9.0, 1.0),
        ]);
        let iv = t.interpolate(DVec2::new(3.0, 3.0), [0.0, 8.0, 0.0], 0.0, &setup);
        // The attribute is y − 1 = 2 there. The corners sit on grid points,
        // so each may snap one step either way; all three moving by ±2⁻⁸ in
        // y move the attribute by ∓2⁻⁸: the range is 2 ± 2⁻⁸ exactly, plus
        // the plane arithmetic's rounding (the linearized bound alone would
        // give about ±√2·2⁻⁸).
        let g = 1.0 / 256.0;
        assert!(iv.contains(2.0 - g) && iv.contains(2.0 + g), "{iv:?}");
        assert!(iv.hi - iv.lo < 2.0 * g + 1e-4, "{iv:?}");
    }

    #[test]
    fn every_snapping_of_the_corners_interpolates_inside_the_bound() {
        let setup = Setup {
            width: 64,
            height: 64,
            samples: 1,
            sub_pixel_bits: 8,
            snapping: Snapping::EitherWay,
        };
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200 {
            // A perspective triangle (w from 1 to 3) with a thin one now and then.
            let window = [0, 1, 2].map(|_| DVec2::new(4.0 + 56.0 * next(), 4.0 + 56.0 * next()));
            let w = [0, 1, 2].map(|_| 1.0 + 2.0 * next());
            let clip: [DVec4; 3] = std::array::from_fn(|i| {
                let ndc = window[i] / 32.0 - DVec2::ONE;
                DVec4::new(ndc.x * w[i], ndc.y * w[i], 0.5 * w[i], w[i])
            });
            let clip_iv = clip.map(|c| c.to_array().map(Iv::point));
            let t = ScreenTriangle::new(0, 0, clip, clip_iv, &setup, true);
            let values = [0, 1, 2].map(|_| 10.0 * next() - 5.0);
            let (a, b, c) = (next(), next(), next());
            let sum = a + b + c;
            let p = (window[0] * a + window[1] * b + window[2] * c) / sum;
            let iv = t.interpolate(p, values, 0.0, &setup);
            // The GPU's corners: any position in each box (snapped or not).
            for _ in 0..20 {
                let v = t.corner_boxes.map(|[(x0, x1), (y0, y1)]| {
                    DVec2::new(x0 + (x1 - x0) * next(), y0 + (y1 - y0) * next())
                });
                let area2 = (v[1] - v[0]).perp_dot(v[2] - v[0]);
                let lambda: [f64; 3] = std::array::from_fn(|j| {
                    (v[(j + 2) % 3] - v[(j + 1) % 3]).perp_dot(p - v[(j + 1) % 3]) / area2
                });
                let d: f64 = (0..3).map(|j| lambda[j] / w[j]).sum();
                let n: f64 = (0..3).map(|j| lambda[j] / w[j] * values[j]).sum();
                if d > 0.0 && lambda.iter().all(|l| *l >= 0.0) {
                    assert!(
                        iv.contains(n / d),
                        "{iv:?} misses {} at {p} of {window:?}",
                        n / d
                    );
                }
            }
        }
    }
}
