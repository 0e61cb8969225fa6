//! Twin of the sampler: GLSL `texture()` on a 2D image, as the Vulkan spec's
//! "Texel Filtering" chapter defines it, on the mip levels the GPU built.
//!
//! Each function returns the value and a per-channel bound on how far a
//! conforming implementation may be from it:
//!
//! - each texel is first decoded from the level's format ("Texel Decode"):
//!   exactly for a float format; for `R8G8B8A8_SRGB`, as UNORM and then
//!   through the sRGB EOTF, to within half a code on the sRGB side
//!   ([`srgb8_texel`] gives the derivation);
//! - texel coordinates are only kept to `subTexelPrecisionBits` (2⁻⁸ of a
//!   texel on lavapipe): a bilinear weight may be off by that much, which
//!   moves the result by 2⁻⁸ × the difference between neighbouring texels;
//!   nearest filtering may pick the neighbour within 2⁻⁸ of a texel edge;
//! - the weight between two mip levels is only kept to `mipmapPrecisionBits`
//!   (2⁻⁴ on Mesa 22's lavapipe, 2⁻⁶ on Mesa 25's), and the level of detail
//!   it comes from is known only as an interval ([`crate::reference::lod`]);
//! - the weighted sums round in f32: 4u × the largest texel.

use std::sync::OnceLock;

use glam::DVec4;

use crate::reference::model::{srgb_decode, srgb_encode};
// The levels are the shader interface's; the sampler's twin decodes their
// texels (`Level::decoded`, below).
pub use crate::shader_interface::mip_levels::{Level, LevelTexels};
use crate::shader_interface::texture::{Filter, Wrap};

impl Level {
    /// Texel `index` (row-major from the top): its linear value and how far a
    /// conforming decode may be from it, per channel.
    #[must_use]
    pub fn decoded(&self, index: usize) -> (DVec4, DVec4) {
        match &self.texels {
            LevelTexels::Float(texels) => {
                let t = texels[index];
                (
                    DVec4::new(t[0].into(), t[1].into(), t[2].into(), t[3].into()),
                    DVec4::ZERO,
                )
            }
            LevelTexels::Srgb8(codes) => {
                let c = codes[index];
                let [(r, sr), (g, sg), (b, sb)] = [c[0], c[1], c[2]].map(srgb8_texel);
                // Alpha is UNORM: c/255, rounded to f32.
                let a = f64::from(c[3]) / 255.0;
                (DVec4::new(r, g, b, a), DVec4::new(sr, sg, sb, a * U))
            }
        }
    }
}

/// An 8-bit sRGB code's linear value (the exact EOTF of c/255) and how far a
/// conforming sampler's decode may be from it.
///
/// The Vulkan spec's "Texel Decode" (`chapters/images.adoc`) converts the
/// code as UNORM and applies the sRGB EOTF of the Khronos Data Format
/// Specification, and states no precision for it. The bound taken here is
/// the weakest one that keeps the code's meaning: the decoded value, encoded
/// again exactly, lies within half a code of c — that is, in
/// [EOTF((c − ½)/255), EOTF((c + ½)/255)], with the linear segment carried
/// below 0 and the power segment above 1. A decode outside it would name
/// another code. It is D3D10's rule ("error on the srgb side not larger than
/// 0.5"), which llvmpipe's `lp_bld_format_srgb.c` cites for the cubic it
/// decodes with (±0.35 codes, its comment says; `tests/srgb_texels.rs`
/// measures every code on each driver). The bound is taken symmetric: the
/// larger of the two sides.
#[must_use]
pub fn srgb8_texel(code: u8) -> (f64, f64) {
    static TABLE: OnceLock<[(f64, f64); 256]> = OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|c| {
            let eotf = |v: f64| {
                if v < 0.0 {
                    v / 12.92
                } else {
                    srgb_decode(v)
                }
            };
            let value = srgb_decode(c as f64 / 255.0);
            let below = value - eotf((c as f64 - 0.5) / 255.0);
            let above = eotf((c as f64 + 0.5) / 255.0) - value;
            (value, below.max(above))
        })
    })[usize::from(code)]
}

/// The 8-bit sRGB code a linear value in [0, 1] encodes to, exactly
/// (rounded to nearest): what an ideal `R8G8B8A8_SRGB` store holds.
#[must_use]
pub fn srgb8_code(linear: f64) -> u8 {
    (srgb_encode(linear.clamp(0.0, 1.0)) * 255.0).round() as u8
}

/// The precision limits of the device the verdicts use, from
/// `VkPhysicalDeviceLimits`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Precision {
    /// 2^-subTexelPrecisionBits.
    pub sub_texel: f64,
    /// 2^-mipmapPrecisionBits.
    pub mipmap: f64,
    /// `subPixelPrecisionBits`.
    pub sub_pixel_bits: u32,
    /// How the implementation snaps to that grid (its named model's, or
    /// the spec's fallback).
    pub snapping: crate::reference::raster::Snapping,
}

const U: f64 = 1.0 / 16_777_216.0;

/// The texel index `i` wrapped into `0..n`.
#[must_use]
pub fn wrap_index(i: i64, n: u32, wrap: Wrap) -> u32 {
    let n = i64::from(n.max(1));
    let wrapped = match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            // MIRRORED_REPEAT: mirror(i) = i ≥ 0 ? i : −(1 + i), then a period of 2n.
            let t = i.rem_euclid(2 * n);
            if t < n {
                t
            } else {
                2 * n - 1 - t
            }
        }
    };
    wrapped as u32
}

/// Texel (i, j) after wrapping: its value and its decode's bound.
fn texel(level: &Level, i: i64, j: i64, wrap: Wrap) -> (DVec4, DVec4) {
    let (x, y) = (
        wrap_index(i, level.width, wrap),
        wrap_index(j, level.height, wrap),
    );
    level.decoded((y * level.width + x) as usize)
}

/// NEAREST on one level: the envelope (lo, hi) of the texels a conforming
/// implementation may pick.
#[must_use]
pub fn nearest(level: &Level, u: f64, v: f64, wrap: Wrap, p: Precision) -> (DVec4, DVec4) {
    let (x, y) = (u * f64::from(level.width), v * f64::from(level.height));
    let (mut lo, mut hi) = (DVec4::splat(f64::INFINITY), DVec4::splat(f64::NEG_INFINITY));
    for dx in [-p.sub_texel, p.sub_texel] {
        for dy in [-p.sub_texel, p.sub_texel] {
            let (t, slack) = texel(
                level,
                (x + dx).floor() as i64,
                (y + dy).floor() as i64,
                wrap,
            );
            lo = lo.min(t - slack);
            hi = hi.max(t + slack);
        }
    }
    (lo, hi)
}

/// LINEAR on one level: the bilinear value and its bound.
#[must_use]
pub fn bilinear(level: &Level, u: f64, v: f64, wrap: Wrap, p: Precision) -> (DVec4, DVec4) {
    let (x, y) = (
        u * f64::from(level.width) - 0.5,
        v * f64::from(level.height) - 0.5,
    );
    let (i0, j0) = (x.floor(), y.floor());
    let (alpha, beta) = (x - i0, y - j0);
    let (i0, j0) = (i0 as i64, j0 as i64);
    let (t00, s00) = texel(level, i0, j0, wrap);
    let (t10, s10) = texel(level, i0 + 1, j0, wrap);
    let (t01, s01) = texel(level, i0, j0 + 1, wrap);
    let (t11, s11) = texel(level, i0 + 1, j0 + 1, wrap);
    let value = (1.0 - alpha) * (1.0 - beta) * t00
        + alpha * (1.0 - beta) * t10
        + (1.0 - alpha) * beta * t01
        + alpha * beta * t11;
    // Each decoded texel within its slack: the weights sum to 1, so the sum
    // is within the largest slack, and neighbours differ by up to twice it more.
    let slack = s00.max(s10).max(s01).max(s11);
    let along_u = (t10 - t00).abs().max((t11 - t01).abs()) + 2.0 * slack;
    let along_v = (t01 - t00).abs().max((t11 - t10).abs()) + 2.0 * slack;
    let largest = t00.abs().max(t10.abs()).max(t01.abs()).max(t11.abs()) + slack;
    (
        value,
        slack + p.sub_texel * (along_u + along_v) + 4.0 * U * largest,
    )
}

/// `texture(sampler, uv)` with the scene's filter, at any level of detail
/// in `lod` (after clamping to the levels; [`crate::reference::lod::sampled_range`]):
/// the envelope (lo, hi) of the values a conforming implementation may
/// return, bounds included.
#[must_use]
pub fn sample(
    levels: &[Level],
    filter: Filter,
    wrap: Wrap,
    u: f64,
    v: f64,
    lod: (f64, f64),
    p: Precision,
) -> (DVec4, DVec4) {
    let Some(base) = levels.first() else {
        return (DVec4::ZERO, DVec4::ZERO);
    };
    let around = |(value, bound): (DVec4, DVec4)| (value - bound, value + bound);
    match filter {
        Filter::Nearest => nearest(base, u, v, wrap, p),
        Filter::Linear => around(bilinear(base, u, v, wrap, p)),
        Filter::Trilinear => {
            // Between two integers the blend is linear in λ, so its extremes
            // over the interval are at the ends and at the integers inside.
            let q = (levels.len() - 1) as f64;
            let (lo, hi) = (lod.0.clamp(0.0, q), lod.1.clamp(0.0, q));
            let mut points = vec![lo, hi];
            let mut d = lo.floor() + 1.0;
            while d < hi {
                points.push(d);
                d += 1.0;
            }
            let (mut env_lo, mut env_hi) =
                (DVec4::splat(f64::INFINITY), DVec4::splat(f64::NEG_INFINITY));
            for d in points {
                let (a, b) = around(trilinear_at(levels, u, v, wrap, d, p));
                env_lo = env_lo.min(a);
                env_hi = env_hi.max(b);
            }
            (env_lo, env_hi)
        }
    }
}

/// The trilinear value at one level of detail `d` in `0..=q`, and its bound:
/// the bilinear bounds, the blend weight δ quantized to `mipmapPrecisionBits`
/// (Image Level(s) Selection) and the f32 rounding of the blend.
fn trilinear_at(
    levels: &[Level],
    u: f64,
    v: f64,
    wrap: Wrap,
    d: f64,
    p: Precision,
) -> (DVec4, DVec4) {
    let q = (levels.len() - 1) as f64;
    let lower = d.floor().min(q);
    let upper = (lower + 1.0).min(q);
    let w = d - lower;
    let (a, ab) = bilinear(&levels[lower as usize], u, v, wrap, p);
    let (b, bb) = bilinear(&levels[upper as usize], u, v, wrap, p);
    let value = (1.0 - w) * a + w * b;
    // (1 − w')a' + w'b' − ((1 − w)a + wb) = (1 − w')(a' − a) + w'(b' − b)
    // + (w − w')(a − b): within the larger level bound plus the weight's
    // quantization times the exact values' gap.
    let bound = ab.max(bb) + p.mipmap * (a - b).abs() + 4.0 * U * a.abs().max(b.abs());
    (value, bound)
}

/// The envelope of `filter` (nearest, or bilinear for the other two) on
/// one level over every coordinate in `u × v`: a bilinear function takes
/// its extremes over a rectangle at the rectangle's corners, so it is
/// evaluated at the corners of the pieces the texel-centre lines cut the
/// box into; a box wider than a few texels falls back to [`envelope`].
#[must_use]
pub fn level_range(
    level: &Level,
    nearest_filter: bool,
    wrap: Wrap,
    u: (f64, f64),
    v: (f64, f64),
    p: Precision,
) -> (DVec4, DVec4) {
    let (w, h) = (f64::from(level.width), f64::from(level.height));
    let too_wide = |a: f64, b: f64, n: f64| !(a.is_finite() && b.is_finite()) || (b - a) * n > 4.0;
    if too_wide(u.0, u.1, w) || too_wide(v.0, v.1, h) {
        return envelope(std::slice::from_ref(level), wrap, u, v);
    }
    let (mut lo, mut hi) = (DVec4::splat(f64::INFINITY), DVec4::splat(f64::NEG_INFINITY));
    if nearest_filter {
        // Every texel a coordinate in the box, moved by the sub-texel fuzz, falls in.
        let span = |a: f64, b: f64, n: f64| {
            ((a * n - p.sub_texel).floor() as i64)..=((b * n + p.sub_texel).floor() as i64)
        };
        for j in span(v.0, v.1, h) {
            for i in span(u.0, u.1, w) {
                let (t, slack) = texel(level, i, j, wrap);
                lo = lo.min(t - slack);
                hi = hi.max(t + slack);
            }
        }
        return (lo, hi);
    }
    // The corners of the pieces, in texel space (centres at integers after −0.5).
    let cuts = |a: f64, b: f64, n: f64| {
        let (x0, x1) = (a * n - 0.5, b * n - 0.5);
        let mut xs = vec![x0, x1];
        let mut c = x0.floor() + 1.0;
        while c < x1 {
            xs.push(c);
            c += 1.0;
        }
        xs.into_iter().map(move |x| (x + 0.5) / n)
    };
    for vv in cuts(v.0, v.1, h) {
        for uu in cuts(u.0, u.1, w) {
            let (value, bound) = bilinear(level, uu, vv, wrap, p);
            lo = lo.min(value - bound);
            hi = hi.max(value + bound);
        }
    }
    (lo, hi)
}

/// `texture()` over every coordinate in `u × v` and every level of detail
/// in `lod` (before clamping to the levels): the envelope of the levels
/// the sampler may blend there. Nearest and linear read the base level only
/// (the sampler's `maxLod` is 0 for them).
#[must_use]
pub fn texture_range(
    texture: &SampledTexture,
    u: (f64, f64),
    v: (f64, f64),
    lod: (f64, f64),
    p: Precision,
) -> (DVec4, DVec4) {
    let Some(base) = texture.levels.first() else {
        return (DVec4::ZERO, DVec4::ZERO);
    };
    match texture.filter {
        Filter::Nearest => level_range(base, true, texture.wrap, u, v, p),
        Filter::Linear => level_range(base, false, texture.wrap, u, v, p),
        Filter::Trilinear => {
            let q = (texture.levels.len() - 1) as f64;
            let (first, last) = if lod.0.is_nan() || lod.1.is_nan() {
                (0.0, q)
            } else {
                (lod.0.clamp(0.0, q).floor(), lod.1.clamp(0.0, q).ceil())
            };
            let (mut lo, mut hi) = (DVec4::splat(f64::INFINITY), DVec4::splat(f64::NEG_INFINITY));
            for d in first as usize..=last as usize {
                let (a, b) = level_range(&texture.levels[d], false, texture.wrap, u, v, p);
                lo = lo.min(a);
                hi = hi.max(b);
            }
            // The blend of two levels rounds in f32.
            let slack = 4.0 * U * hi.abs().max(lo.abs());
            (lo - slack, hi + slack)
        }
    }
}

/// Every value `texture()` may return for a coordinate anywhere in
/// `u × v`, at any level of detail, with either filter: the envelope of the
/// texels a nearest or bilinear footprint there can touch, on every level.
///
/// The raster verdict needs this because it knows the coordinate only as an
/// interval and the level of detail not at all: the GPU derives it from
/// differences across its 2×2 quad, which the spec lets it approximate
/// (`chapters/textures.adoc`, "Scale Factor and Level of Detail"). A blend
/// of levels stays inside the envelope of the levels it blends.
#[must_use]
pub fn envelope(levels: &[Level], wrap: Wrap, u: (f64, f64), v: (f64, f64)) -> (DVec4, DVec4) {
    let (mut lo, mut hi) = (DVec4::splat(f64::INFINITY), DVec4::splat(f64::NEG_INFINITY));
    for level in levels {
        // A bilinear footprint reaches half a texel beyond the coordinate,
        // a nearest one the sub-texel fuzz: one texel either side covers both.
        let span = |a: f64, b: f64, n: u32| -> (i64, i64) {
            let n = f64::from(n);
            if !(a.is_finite() && b.is_finite()) || (b - a) * n > n + 2.0 {
                return (0, n as i64 - 1);
            }
            ((a * n - 1.0).floor() as i64, (b * n + 1.0).floor() as i64)
        };
        let (i0, i1) = span(u.0, u.1, level.width);
        let (j0, j1) = span(v.0, v.1, level.height);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let (t, slack) = texel(level, i, j, wrap);
                lo = lo.min(t - slack);
                hi = hi.max(t + slack);
            }
        }
    }
    // The weighted sums round in f32.
    let slack = 4.0 * U * hi.abs().max(lo.abs());
    (lo - slack, hi + slack)
}

/// A texture as the GPU holds it: its levels (read back) and sampler settings.
#[derive(Clone, Debug, PartialEq)]
pub struct SampledTexture {
    /// Every mip level.
    pub levels: Vec<Level>,
    /// The filter.
    pub filter: Filter,
    /// The wrap mode.
    pub wrap: Wrap,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2×2 checker (1 at the top left) over its 1×1 mean, 0.5.
    fn two_levels() -> Vec<Level> {
        let t = |v: f32| [v, v, v, 1.0];
        vec![
            Level {
                width: 2,
                height: 2,
                texels: LevelTexels::Float(vec![t(1.0), t(0.0), t(0.0), t(1.0)]),
            },
            Level {
                width: 1,
                height: 1,
                texels: LevelTexels::Float(vec![t(0.5)]),
            },
        ]
    }

    const P: Precision = Precision {
        sub_texel: 1.0 / 256.0,
        mipmap: 1.0 / 64.0,
        sub_pixel_bits: 8,
        snapping: crate::reference::raster::Snapping::EitherWay,
    };

    /// The trilinear value at the top-left texel's centre: 1 − λ/2.
    fn exact(lambda: f64) -> f64 {
        1.0 - lambda / 2.0
    }

    #[test]
    fn trilinear_accepts_the_lod_band_and_rejects_beyond_it() {
        // The band the tap verdict gives a query of 0.5 on 6 mipmap bits.
        let band = (0.5 - 2.0 / 64.0, 0.5 + 2.0 / 64.0);
        let (lo, hi) = sample(
            &two_levels(),
            Filter::Trilinear,
            Wrap::Repeat,
            0.25,
            0.25,
            band,
            P,
        );
        // Mesa 25's fast log2 sits up to 0.043 below the query: inside,
        // with the weight's quantization.
        for lambda in [0.5, 0.5 - 0.043, 0.5 + 2.0 / 64.0] {
            assert!(lo.x <= exact(lambda) && exact(lambda) <= hi.x, "λ {lambda}");
        }
        // A sampler a tenth of a level off is caught.
        for lambda in [0.5 - 0.1, 0.5 + 0.1] {
            assert!(exact(lambda) < lo.x || exact(lambda) > hi.x, "λ {lambda}");
        }
    }

    #[test]
    fn trilinear_over_a_band_across_a_level_takes_both_sides() {
        // λ ∈ [0.9, 1.1] on two levels: clamped at 1, the top level alone.
        let (lo, hi) = sample(
            &two_levels(),
            Filter::Trilinear,
            Wrap::Repeat,
            0.25,
            0.25,
            (0.9, 1.1),
            P,
        );
        assert!(lo.x <= exact(0.9) && hi.x >= exact(0.9));
        assert!(lo.x <= 0.5 && 0.5 <= hi.x);
    }
}
