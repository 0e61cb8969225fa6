//! The level of detail λ a conforming sampler may use for an implicit-LOD
//! `texture()` at one pixel, from the Vulkan spec (`chapters/textures.adoc`).
//!
//! Three clauses bound it:
//!
//! 1. **Scale Factor Operation.** λ_base = log₂ ρ_max, with ρ_x approximated
//!    by any continuous, monotonic f_x with
//!    `max(|m_ux|, |m_vx|) ≤ f_x ≤ √2·(|m_ux| + |m_vx|)` (the same for y), and
//!    m_ux = |∂s/∂x|·w_base … the derivatives of the coordinate across the
//!    pixel's 2×2 quad, along either row or column (fine or coarse: "based
//!    on external factors"). [`scale_factor_range`] is that interval of λ.
//! 2. **"The LOD must be computed with `mipmapPrecisionBits` of accuracy"**
//!    (Scale Factor Operation, LOD Operation and Image Level(s) Selection):
//!    a computed λ may be off by ε = 2^−mipmapPrecisionBits, read as a bound
//!    on each computation's error.
//! 3. **LOD Query.** `OpImageQueryLod` "returns the LOD parameters that would
//!    be used in a sampling instruction with the given image and
//!    coordinates", performing the same steps "as if for
//!    OpImageSampleImplicitLod". Both instructions compute the same λ, each
//!    to the accuracy of (2): the λ the sample uses is within 2ε of the one
//!    the query returned.
//!
//! [`sampled_range`] intersects (1) widened by ε with (3). The tap verdict
//! uses it with the tapped `textureQueryLod`; the raster verdict, which has
//! no taps, uses (1) and (2) alone. The blend weight between the two levels
//! is then quantized to the same bits ("δ … quantized to the number of
//! mipmap precision bits", Image Level(s) Selection), which
//! [`crate::reference::texture::sample`] adds.
//!
//! Before Mesa 25 was tried (issue 13), the tap verdict took the queried λ as
//! exact. Mesa 25.0.7's lavapipe computes the query with an accurate log₂ and
//! the sample with `lp_build_fast_log2` (`gallivm/lp_bld_sample.c`,
//! `lp_build_lod_selector`), up to 0.043 lower; the manual's "Known
//! deviations" ([`crate::manual::two_implementations`]) gives what this bound makes of it.

use glam::DVec2;

use crate::reference::interval::Iv;
use crate::reference::raster::{ScreenTriangle, Setup};
use crate::reference::texture::Precision;

/// Clause (1): the interval of λ_base = log₂ ρ_max the spec allows at
/// pixel centre `p` of `t`, whose corners carry texture coordinates `tex`,
/// for a base level of `base` = (width, height) texels, before clamping to
/// the levels. Unbounded (−∞ or +∞) where the interpolation is.
///
/// - the derivatives are differences across the fragment's 2×2 quad, along
///   either of its rows (`dFdx`) or columns (`dFdy`) — fine or coarse — of
///   the interpolated coordinate at each quad pixel's centre (inside the
///   triangle or not: helper invocations interpolate there too), each within
///   its interpolation bound;
/// - in texels: `m_ux = width · ∂u/∂x` and so on;
/// - `λ = log₂(max(f_x, f_y))` over the f_x, f_y the clause allows, plus
///   2⁻²⁰ for the f64 log₂.
#[must_use]
pub fn scale_factor_range(
    t: &ScreenTriangle,
    tex: [DVec2; 3],
    base: (u32, u32),
    p: DVec2,
    setup: &Setup,
) -> (f64, f64) {
    let (w, h) = (f64::from(base.0), f64::from(base.1));
    let quad = DVec2::new((p.x / 2.0).floor() * 2.0, (p.y / 2.0).floor() * 2.0);
    let at = |dx: f64, dy: f64| {
        // The linearized bound, not the corner boxes' tighter one: with
        // that, Mesa 25's lavapipe samples up to 0.043 below the λ of every
        // derivative the boxes allow (`lp_build_fast_log2`, 2.75·2⁻⁶ where it
        // claims 6 bits). Whether "the LOD must be computed with
        // mipmapPrecisionBits of accuracy" bounds the error of the log2 or
        // only the snapping of the blend weight (the limit's own wording) is
        // not settled here, so the scale factors keep the looser interval
        // that both drivers meet.
        let q = quad + DVec2::new(dx + 0.5, dy + 0.5);
        (
            t.interpolate_linearized(q, tex.map(|c| c.x), 0.0, setup),
            t.interpolate_linearized(q, tex.map(|c| c.y), 0.0, setup),
        )
    };
    let (c00, c10, c01, c11) = (at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0), at(1.0, 1.0));
    let diff = |a: Iv, b: Iv, scale: f64| Iv {
        lo: (a.lo - b.hi) * scale,
        hi: (a.hi - b.lo) * scale,
    };
    // Along x: either row; along y: either column.
    let m_ux = diff(c10.0, c00.0, w).hull(diff(c11.0, c01.0, w));
    let m_vx = diff(c10.1, c00.1, h).hull(diff(c11.1, c01.1, h));
    let m_uy = diff(c01.0, c00.0, w).hull(diff(c11.0, c10.0, w));
    let m_vy = diff(c01.1, c00.1, h).hull(diff(c11.1, c10.1, h));
    let least = |m: Iv| {
        if m.lo <= 0.0 && m.hi >= 0.0 {
            0.0
        } else {
            m.lo.abs().min(m.hi.abs())
        }
    };
    let f_lo = |a: Iv, b: Iv| least(a).max(least(b));
    let f_hi = |a: Iv, b: Iv| std::f64::consts::SQRT_2 * (a.magnitude() + b.magnitude());
    let rho_lo = f_lo(m_ux, m_vx).max(f_lo(m_uy, m_vy));
    let rho_hi = f_hi(m_ux, m_vx).max(f_hi(m_uy, m_vy));
    // The log₂ of the f64 ρ bounds, a few ulps either way.
    let slack = 2f64.powi(-20);
    let (lo, hi) = (rho_lo.log2() - slack, rho_hi.log2() + slack);
    (
        if lo.is_nan() { f64::NEG_INFINITY } else { lo },
        if hi.is_nan() { f64::INFINITY } else { hi },
    )
}

/// Clause (2) on clause (1): the λ a sampler may use without taps.
#[must_use]
pub fn computed_range(scale_factor: (f64, f64), p: Precision) -> (f64, f64) {
    (scale_factor.0 - p.mipmap, scale_factor.1 + p.mipmap)
}

/// The λ the sample may use where `textureQueryLod` returned `query` (its x:
/// clamped to the levels `0..=last`): within 2ε of `query` (clause 3), and
/// inside [`computed_range`] of `scale_factor` clamped the same way (clauses
/// 1 and 2; "d' = level_base + clamp(λ, 0, q)"). `None` where the
/// two do not meet: the query itself returned a λ no conforming computation
/// gives, and the pixel fails for that.
#[must_use]
pub fn sampled_range(
    query: f64,
    scale_factor: (f64, f64),
    last: f64,
    p: Precision,
) -> Option<(f64, f64)> {
    let (lo, hi) = computed_range(scale_factor, p);
    let (lo, hi) = (lo.clamp(0.0, last), hi.clamp(0.0, last));
    let both = (
        (query - 2.0 * p.mipmap).max(lo),
        (query + 2.0 * p.mipmap).min(hi),
    );
    (both.0 <= both.1).then_some(both)
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: Precision = Precision {
        sub_texel: 1.0 / 256.0,
        mipmap: 1.0 / 64.0,
        sub_pixel_bits: 8,
        snapping: crate::reference::raster::Snapping::EitherWay,
    };

    #[test]
    fn the_query_narrows_the_scale_factor_range_to_two_accuracies() {
        let range = sampled_range(1.0, (0.5, 2.0), 4.0, P);
        assert_eq!(range, Some((1.0 - 2.0 / 64.0, 1.0 + 2.0 / 64.0)));
    }

    #[test]
    fn the_scale_factor_bound_cuts_a_query_at_its_edge() {
        // Mesa 25: the query at the least ρ the spec allows, log₂ max|m|.
        let range = sampled_range(1.0, (1.0, 2.0), 4.0, P);
        assert_eq!(range, Some((1.0 - 1.0 / 64.0, 1.0 + 2.0 / 64.0)));
    }

    #[test]
    fn a_query_outside_the_scale_factor_range_leaves_no_lod() {
        assert_eq!(sampled_range(3.0, (0.5, 2.0), 4.0, P), None);
    }

    /// llvmpipe's `lp_build_fast_log2`: exponent plus mantissa − 1.
    fn fast_log2(x: f64) -> f64 {
        let e = x.log2().floor();
        e + x / e.exp2() - 1.0
    }

    #[test]
    fn mesa_25_s_fast_log2_sample_fits_the_band_of_its_accurate_query() {
        // The finding of issue 13, kept: Mesa 25.0.7 samples at
        // ½·fast_log2(ρ²) and answers the query with ½·log2(ρ²). The gap
        // peaks at 0.0430 (mantissa 1/ln 2): beyond the two computations'
        // 2ε alone, inside 3ε with the weight's quantization.
        let gap = (0..=100_000)
            .map(|i| 1.0 + f64::from(i) / 100_000.0)
            .map(|x| 0.5 * (x.log2() - fast_log2(x)))
            .fold(0.0, f64::max);
        assert!((gap - 0.0430).abs() < 1e-4, "{gap}");
        assert!(gap > 2.0 * P.mipmap && gap < 3.0 * P.mipmap);
        // Its pixel (88, 42) of texture-odd-trilinear: queried 1.35398.
        let query: f64 = 1.353_982_925_415_039;
        let sampled = 0.5 * fast_log2((2.0 * query).exp2());
        assert!((sampled - 1.3165).abs() < 1e-3, "{sampled}");
    }

    #[test]
    fn a_query_clamped_to_the_last_level_meets_a_larger_lod() {
        let range = sampled_range(3.0, (5.0, 6.0), 3.0, P);
        assert_eq!(range, Some((3.0, 3.0)));
    }
}
