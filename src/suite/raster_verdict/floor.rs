//! The floor under any sound verdict: at a fully covered pixel, the codes
//! that some conformant GPU may write whatever a verdict's arithmetic, so a
//! set no verdict can narrow below (`RasterReport::floor_histogram`).
//!
//! Two freedoms of the spec alone make it, with every operation taken as
//! exact (f64, the shader's formulas of [`crate::reference::model`]):
//!
//! - **snapping**: the vertices' framebuffer coordinates keep
//!   `subPixelPrecisionBits` fractional bits, rounded either way (the spec
//!   does not say which; the fallback) or to the nearest (the named models
//!   of llvmpipe and SwiftShader, [`crate::reference::raster::Snapping`]),
//!   and barycentrics are taken from them; each of the 2⁶ corner
//!   combinations of the vertices' boxes
//!   ([`InterpolationPoint::snapping_weights`]) is a GPU the model allows;
//! - **the UNORM rule**: a value `r` (in codes) is stored as either of the
//!   two integers nearest it (fundamentals, "Conversion From Floating-Point
//!   to Normalized Fixed-Point"), so `r` = 3.2 may be 3 or 4.
//!
//! So the floor of a channel is `⌊min r⌋..=⌈max r⌉` over the snappings: a
//! verdict allowing fewer codes fails a conformant GPU (under the fallback)
//! or the implementation its model describes. (An exact GPU is a
//! limit, not a device: real ones round in f32, 10⁻⁷ relative, which moves
//! `r` by under 10⁻⁴ code.) The floor leaves out what needs more than these
//! two freedoms to bound, and counts it apart: textured draws (the level of
//! detail's fraction snapped to `mipmapPrecisionBits`, the texel's
//! fixed-point weights), multisampled targets, `_SRGB` targets (the spec
//! leaves the hardware's encoder unbounded), sides left open by an uncertain
//! winding, and points where the boxes' weights change sign.

use glam::{DVec2, DVec3};

use super::candidate::FragmentStage;
use super::pass_rule::Codes;
use crate::model::params::Shading;
use crate::reference::interval::Iv3;
use crate::reference::model::{encode, safe_normalize, shade};

/// Triangle `t`'s floor at `p` (see the module doc), or `None` where it is
/// left out.
pub(super) fn floor_codes(stage: &FragmentStage, t: usize, p: DVec2) -> Option<Codes> {
    let (tri, corners) = &stage.triangles[t];
    let o = &stage.objects[tri.draw];
    let draw = &stage.prepared.draws[tri.draw];
    if draw.texture.is_some() || stage.srgb_target || stage.setup.samples != 1 {
        return None;
    }
    // An untextured draw samples a 1×1 white texture: k_d · texel is k_d.
    let texel = DVec3::ONE;
    let back = match (o.flags[1] != 0, tri.front_facing) {
        (false, _) => false,
        (true, Some(front)) => !front,
        (true, None) => return None,
    };
    let at = tri.at(p, stage.setup);
    let weights = at.snapping_weights()?;
    let mid = |v: &Iv3| DVec3::from_array(v.map(|c| c.mid()));
    let mix = |w: &[f64; 3], v: [DVec3; 3]| w[0] * v[0] + w[1] * v[1] + w[2] * v[2];
    let shading = draw.shading;
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for w in weights {
        let color = match shading {
            Shading::Phong => {
                let pos = mix(w, corners.vert_pos.each_ref().map(mid));
                let n = safe_normalize(mix(w, corners.normal.each_ref().map(mid)));
                let n = if back { -n } else { n };
                let (lit, _) = shade(pos, n, o, stage.f, None);
                lit.color_linear(o.diffuse_color, texel)
            }
            Shading::Gouraud | Shading::Flat => {
                let lights = corners.lights.as_ref()?;
                let part = |k: usize| if back { lights[k].1 } else { lights[k].0 };
                let (other, diffuse) = if shading == Shading::Flat {
                    // The provoking vertex's light, the same at every snapping.
                    (mid(&part(0).0), mid(&part(0).1))
                } else {
                    (
                        mix(w, [0, 1, 2].map(|k| mid(&part(k).0))),
                        mix(w, [0, 1, 2].map(|k| mid(&part(k).1))),
                    )
                };
                other + (o.diffuse_color * texel) * diffuse
            }
        };
        let r = encode(color, stage.f) * 255.0;
        for k in 0..3 {
            lo[k] = lo[k].min(r[k]);
            hi[k] = hi[k].max(r[k]);
        }
    }
    if !(lo.iter().chain(&hi).all(|v| v.is_finite())) {
        return None;
    }
    Some(std::array::from_fn(|k| {
        (
            lo[k].floor().clamp(0.0, 255.0) as u8,
            hi[k].ceil().clamp(0.0, 255.0) as u8,
        )
    }))
}
