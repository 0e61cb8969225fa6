//! Interpolation at one point of a [`ScreenTriangle`]: the linearized bound
//! of the parent module's doc, the exact range over the corners' snapping
//! boxes ([`InterpolationPoint`]), and the f32 arithmetic of plane-equation
//! interpolation ([`PlaneRounding`]).

use glam::{DVec2, DVec4};

use super::{ScreenTriangle, Setup, U};
use crate::reference::interval::Iv;

impl ScreenTriangle {
    /// The interval a perspective-correct input whose corner values are
    /// `values` (each within `value_error` of the GPU's f32 value) may take
    /// when the GPU interpolates it at `p`. Unbounded where the triangle is too
    /// thin for the rounding of its corners. For several inputs at one
    /// point, [`ScreenTriangle::at`] sets the point up once.
    #[must_use]
    pub fn interpolate(&self, p: DVec2, values: [f64; 3], value_error: f64, setup: &Setup) -> Iv {
        self.at(p, setup).interpolate(values, value_error)
    }

    /// The interpolation at `p`, set up for any number of inputs.
    #[must_use]
    pub fn at(&self, p: DVec2, setup: &Setup) -> InterpolationPoint<'_> {
        InterpolationPoint::new(self, p, setup)
    }

    /// The linearized bound of the module doc alone, at `p`: looser than
    /// [`ScreenTriangle::interpolate`] (about 2× on ordinary triangles), and
    /// what the level of detail's scale factors keep (`lod.rs` says why).
    #[must_use]
    pub fn interpolate_linearized(
        &self,
        p: DVec2,
        values: [f64; 3],
        value_error: f64,
        setup: &Setup,
    ) -> Iv {
        let rounding = PlaneRounding::new(&self.clip, setup.width, setup.height, p);
        self.linearized(p, values, value_error, &rounding)
    }

    /// The linearized bound of the module doc: the GPU's point within
    /// `r·S/(1 − G·r)` of `p`, the value moved by at most that times its
    /// gradient. Sound for any triangle with `G·r < ½`, and the fallback
    /// where the corner boxes do not keep one orientation.
    fn linearized(
        &self,
        p: DVec2,
        values: [f64; 3],
        value_error: f64,
        rounding: &PlaneRounding,
    ) -> Iv {
        let unbounded = Iv {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        };
        let (lambda, grad) = self.barycentrics(p);
        let q = self.clip.map(|c| 1.0 / c.w);
        let d: f64 = (0..3).map(|i| lambda[i] * q[i]).sum();
        let n: f64 = (0..3).map(|i| lambda[i] * q[i] * values[i]).sum();
        let gd: DVec2 = (0..3).map(|i| grad[i] * q[i]).sum();
        let gn: DVec2 = (0..3).map(|i| grad[i] * (q[i] * values[i])).sum();
        let s: f64 = lambda.iter().map(|l| l.abs()).sum();
        let g: f64 = grad.iter().map(|v| v.length()).sum();
        let r = self.radius();
        if (g * r).is_nan() || g * r >= 0.5 || d.is_nan() || d <= 0.0 {
            return unbounded;
        }
        // How far the GPU's barycentrics may have moved the point.
        let shift = r * s / (1.0 - g * r);
        let d_min = d - gd.length() * shift;
        if d_min.is_nan() || d_min <= 0.0 {
            return unbounded;
        }
        let a = n / d;
        let moved = shift * (gn * d - gd * n).length() / (d * d_min);
        // Σ|perspective weights| at the moved point.
        let weights = (s + g * shift) * q.iter().fold(0.0f64, |m, v| m.max(v.abs())) / d_min;
        let spread = values.iter().fold(0.0f64, |m, v| m.max((v - a).abs()));
        let eps = self.inverse_w_error;
        if (eps * weights).is_nan() || eps * weights >= 0.5 {
            return unbounded;
        }
        let reweighted = eps * weights * spread / (1.0 - eps * weights);
        let corners = weights * value_error;
        let rounding = rounding.error(values);
        let bound = moved + reweighted + corners + rounding;
        if !bound.is_finite() {
            return unbounded;
        }
        Iv {
            lo: a - bound,
            hi: a + bound,
        }
    }
}

/// One point of one triangle, set up for interpolating its inputs: the
/// perspective weights the GPU may use there, corner by corner of the
/// vertices' boxes, and the plane-equation rounding.
///
/// **Why the corners of the boxes suffice.** Let the GPU's vertices be any
/// positions in their boxes ([`ScreenTriangle::corner_boxes`]). Its
/// perspective-correct interpolant at `p` is `f = P/Q` with
/// `P = Σ Aⱼ qⱼ aⱼ`, `Q = Σ Aⱼ qⱼ`, where `Aⱼ` is the signed area of `p` and
/// the two vertices other than `j` (the spec's barycentrics are `Aⱼ/A`, and
/// `A` cancels). Each `Aⱼ` is affine in each single vertex coordinate, so
/// `P` and `Q` are too. A function affine in each coordinate separately
/// takes its extremes over a box at the box's corners, so if `Q` has one
/// strict sign at all 2⁶ corners it has it everywhere; and along any one
/// coordinate `f = (α + βt)/(γ + δt)` with a denominator that does not
/// vanish is monotone. Moving one coordinate at a time to the better end,
/// the extremes of `f` over the boxes are at corners: the range below is
/// the exact range over every snapping (and every unsnapped f32 position),
/// with no linearization and no `√2`. It is intersected with the linearized
/// bound, which is also sound.
///
/// To it are added the same three f32 terms as the linearized bound: the
/// error of the 1/w factors (`inverse_w_error` relative, reweighting by at
/// most `ε·W·spread/(1 − ε·W)` with `W` = the largest `Σ|weightⱼ|` over the
/// corners), the corner values' own error (`W·value_error`), and the
/// plane-equation rounding ([`PlaneRounding::with_slack`], its magnitudes
/// bounded over the boxes).
pub struct InterpolationPoint<'t> {
    triangle: &'t ScreenTriangle,
    p: DVec2,
    /// Each corner combination's perspective weights, or `None` where `Q`
    /// changes sign over the boxes.
    weights: Option<Vec<[f64; 3]>>,
    /// The largest `Σ|weightⱼ|` over the combinations.
    weight_sum: f64,
    /// The smallest interpolated 1/w (`Q/A`) over the combinations.
    d_min: f64,
    /// The rounding at the f64 vertices (the linearized bound's).
    rounding: PlaneRounding,
    /// The rounding with the vertices anywhere in their boxes.
    box_rounding: PlaneRounding,
}

impl<'t> InterpolationPoint<'t> {
    fn new(triangle: &'t ScreenTriangle, p: DVec2, setup: &Setup) -> Self {
        let q = triangle.clip.map(|c| 1.0 / c.w);
        let boxes = &triangle.corner_boxes;
        let mut weights = Vec::with_capacity(64);
        let mut sign = (0.0f64, 0.0f64);
        let mut weight_sum = 0.0f64;
        let mut d_min = f64::INFINITY;
        let mut consistent = q.iter().all(|v| v.is_finite());
        for c in 0..64usize {
            if !consistent {
                break;
            }
            let bit = |k: usize| (c >> k) & 1;
            let corner = |i: usize| {
                let [(x0, x1), (y0, y1)] = boxes[i];
                DVec2::new(
                    if bit(2 * i) == 0 { x0 } else { x1 },
                    if bit(2 * i + 1) == 0 { y0 } else { y1 },
                )
            };
            let v = [corner(0), corner(1), corner(2)];
            // Aⱼ: the area opposite vertex j, with p in its place.
            let a =
                [0, 1, 2].map(|j| (v[(j + 2) % 3] - v[(j + 1) % 3]).perp_dot(p - v[(j + 1) % 3]));
            let big_q = a[0] * q[0] + a[1] * q[1] + a[2] * q[2];
            let area = a[0] + a[1] + a[2];
            // One strict sign of Q (and of the area) at every corner.
            let signs = (big_q.signum(), area.signum());
            if !(big_q.is_finite() && big_q != 0.0 && area.is_finite() && area != 0.0)
                || (sign != (0.0, 0.0) && signs != sign)
            {
                consistent = false;
                break;
            }
            sign = signs;
            // Q/A is the interpolated 1/w; A = ΣAⱼ (the areas of p's three
            // sub-triangles sum to the whole, with signs).
            d_min = d_min.min((big_q / area).abs());
            let w = [0, 1, 2].map(|j| a[j] * q[j] / big_q);
            weight_sum = weight_sum.max(w.iter().map(|x| x.abs()).sum());
            weights.push(w);
        }
        let slack = boxes
            .iter()
            .zip(&triangle.window)
            .flat_map(|([(x0, x1), (y0, y1)], w)| [w.x - x0, x1 - w.x, w.y - y0, y1 - w.y])
            .fold(0.0f64, f64::max);
        InterpolationPoint {
            triangle,
            p,
            weights: consistent.then_some(weights),
            weight_sum,
            d_min,
            rounding: PlaneRounding::new(&triangle.clip, setup.width, setup.height, p),
            box_rounding: PlaneRounding::new(&triangle.clip, setup.width, setup.height, p)
                .with_slack(slack),
        }
    }

    /// The perspective weights at this point for each of the 2⁶ corner
    /// combinations of the vertices' boxes (each a snapping the spec
    /// allows), or `None` where `Q` changes sign over the boxes.
    #[must_use]
    pub fn snapping_weights(&self) -> Option<&[[f64; 3]]> {
        self.weights.as_deref()
    }

    /// The interval of the input whose corner values are `values` (each
    /// within `value_error` of the GPU's f32 value) at this point.
    #[must_use]
    pub fn interpolate(&self, values: [f64; 3], value_error: f64) -> Iv {
        let linearized = self
            .triangle
            .linearized(self.p, values, value_error, &self.rounding);
        let Some(weights) = &self.weights else {
            return linearized;
        };
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for w in weights {
            let f = w[0] * values[0] + w[1] * values[1] + w[2] * values[2];
            lo = lo.min(f);
            hi = hi.max(f);
        }
        let spread = values
            .iter()
            .fold(0.0f64, |m, v| m.max((v - lo).abs()).max((v - hi).abs()));
        let eps = self.triangle.inverse_w_error;
        let big_w = self.weight_sum;
        if !(lo.is_finite() && hi.is_finite()) || (eps * big_w).is_nan() || eps * big_w >= 0.5 {
            return linearized;
        }
        let extra = eps * big_w * spread / (1.0 - eps * big_w)
            + big_w * value_error
            + self
                .box_rounding
                .error_within(values, lo.abs().max(hi.abs()), self.d_min);
        if !extra.is_finite() {
            return linearized;
        }
        Iv {
            lo: (lo - extra).max(linearized.lo),
            hi: (hi + extra).min(linearized.hi),
        }
    }
}

/// The f32 arithmetic of perspective-correct interpolation at one point of
/// one triangle, for bounding how far an interpolated value may be from the
/// exact Σλᵢaᵢ. Vulkan states no bound on interpolation precision, so this
/// is the bound of the arithmetic a plane-equation rasterizer does, step by
/// step as llvmpipe does it (`lp_state_setup.c`, whose own comment warns that
/// interpolating "wrt fb origin (0/0)" loses accuracy far from the origin):
///
/// - each vertex value is premultiplied by 1/w (2u);
/// - the gradients are vertex differences times the screen-space edges over
///   twice the area: the differences round (u each), the area itself rounds
///   relative to |Δx₀₁Δy₂₀| + |Δx₂₀Δy₀₁| (which is large for a triangle seen
///   edge-on), and so do the products and the sum;
/// - the value at the framebuffer origin F₀ = f₀ − fₓx₀ − f_yy₀ and its
///   evaluation F₀ + fₓx + f_yy at the pixel centre round relative to the
///   magnitudes of their terms, which grow with the distance from the origin;
/// - the interpolated a/w is divided by the interpolated 1/w (2u).
pub struct PlaneRounding {
    screen: [DVec2; 3],
    inverse_w: [f64; 3],
    pixel: DVec2,
    /// How far (per coordinate) the GPU's vertices may be from `screen`:
    /// every magnitude the bound uses is its largest over those positions.
    slack: f64,
}

impl PlaneRounding {
    /// The arithmetic at point `pixel` (framebuffer coordinates) of the
    /// triangle with clip coordinates `clip`.
    #[must_use]
    pub fn new(clip: &[DVec4; 3], width: u32, height: u32, pixel: DVec2) -> Self {
        let px = |c: DVec4| {
            DVec2::new(
                (c.x / c.w * 0.5 + 0.5) * f64::from(width),
                (c.y / c.w * 0.5 + 0.5) * f64::from(height),
            )
        };
        PlaneRounding {
            screen: clip.map(px),
            inverse_w: clip.map(|c| 1.0 / c.w),
            pixel,
            slack: 0.0,
        }
    }

    /// The same bound for vertices anywhere within `slack` of these (per
    /// coordinate): each edge component's magnitude grows by at most
    /// `2·slack`, each vertex coordinate's by `slack`, and twice the area
    /// shrinks by at most `2r(|e₁| + |e₂|) + 4r²` (`r = √2·slack`), so each
    /// term below is bounded by its value with those magnitudes.
    #[must_use]
    pub fn with_slack(self, slack: f64) -> Self {
        PlaneRounding { slack, ..self }
    }

    /// (value at the pixel, bound on its f32 error) of the plane through `f`.
    fn plane(&self, f: [f64; 3]) -> (f64, f64) {
        let [s0, s1, s2] = self.screen;
        let (d1, d2) = (s1 - s0, s2 - s0);
        let area2 = d1.perp_dot(d2);
        // Magnitudes over the vertices' slack (exact when it is 0).
        let rho = self.slack;
        let r = std::f64::consts::SQRT_2 * rho;
        let area_mag = area2.abs() - (2.0 * r * (d1.length() + d2.length()) + 4.0 * r * r);
        if area2 == 0.0 || !area2.is_finite() || area_mag <= 0.0 {
            return (f[0], f64::INFINITY);
        }
        let (d1m, d2m) = (d1.abs() + 2.0 * rho, d2.abs() + 2.0 * rho);
        let (s0m, pm) = (s0.abs() + rho, self.pixel.abs());
        let (g1, g2) = (f[1] - f[0], f[2] - f[0]);
        let fx = (g1 * d2.y - g2 * d1.y) / area2;
        let fy = (g2 * d1.x - g1 * d2.x) / area2;
        let (fxm, fym) = if rho == 0.0 {
            (fx.abs(), fy.abs())
        } else {
            (
                (g1.abs() * d2m.y + g2.abs() * d1m.y) / area_mag,
                (g2.abs() * d1m.x + g1.abs() * d2m.x) / area_mag,
            )
        };
        // The area's own rounding scales both gradients.
        let area_relative = 3.0 * U * (d1m.x * d2m.y + d1m.y * d2m.x) / area_mag + U;
        let rounding = |ga: f64, fa: f64, da: f64, gb: f64, fb: f64, db: f64| {
            (U * (fa.abs() + f[0].abs()) * da
                + U * (fb.abs() + f[0].abs()) * db
                + 3.0 * U * (ga.abs() * da + gb.abs() * db))
                / area_mag
        };
        let dfx = rounding(g1, f[1], d2m.y, g2, f[2], d1m.y) + (U + area_relative) * fxm;
        let dfy = rounding(g2, f[2], d1m.x, g1, f[1], d2m.x) + (U + area_relative) * fym;
        let origin = f[0] - fx * s0.x - fy * s0.y;
        let d_origin =
            3.0 * U * (f[0].abs() + fxm * s0m.x + fym * s0m.y) + dfx * s0m.x + dfy * s0m.y;
        let p = self.pixel;
        let value = origin + fx * p.x + fy * p.y;
        let origin_mag = if rho == 0.0 {
            origin.abs()
        } else {
            f[0].abs() + fxm * s0m.x + fym * s0m.y
        };
        let error = 3.0 * U * (origin_mag + fxm * pm.x + fym * pm.y)
            + d_origin
            + dfx * pm.x
            + dfy * pm.y
            // The premultiplied vertex values carry 2u each.
            + 2.0 * U * (f[0].abs() + f[1].abs() + f[2].abs());
        (value, error)
    }

    /// Bound on the f32 error of the perspective-interpolated `a` at the pixel.
    #[must_use]
    pub fn error(&self, a: [f64; 3]) -> f64 {
        let q = self.inverse_w;
        let (n, dn) = self.plane([a[0] * q[0], a[1] * q[1], a[2] * q[2]]);
        let (d, dd) = self.plane(q);
        let value = n / d;
        (dn + value.abs() * dd) / d.abs() + 2.0 * U * value.abs()
    }

    /// [`PlaneRounding::error`] where the vertices may be anywhere within the
    /// slack: the interpolated value's magnitude is at most `value_mag`
    /// there, and the interpolated 1/w at least `d_min`.
    #[must_use]
    pub fn error_within(&self, a: [f64; 3], value_mag: f64, d_min: f64) -> f64 {
        let q = self.inverse_w;
        let (_, dn) = self.plane([a[0] * q[0], a[1] * q[1], a[2] * q[2]]);
        let (_, dd) = self.plane(q);
        (dn + value_mag * dd) / d_min + 2.0 * U * value_mag
    }
}
