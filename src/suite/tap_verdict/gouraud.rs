//! The Gouraud expectation: the GPU interpolates its vertex lights with the
//! same perspective-correct barycentrics it interpolates `vertPos` with, so
//! the barycentrics of the tapped `vertPos` in the reference triangle give
//! both verdicts' expectation ([`gouraud_expect`], [`gouraud_lights`]).

use glam::DVec3;

use super::expect::Expect;
use super::interpolation::{attribute_bound, barycentrics};
use super::{linear_tolerance, ABSOLUTE_LINEAR};
use crate::reference::interval::{Iv, Iv3};
use crate::reference::model::Lit;
use crate::reference::raster::PlaneRounding;

/// Gouraud: the GPU interpolates its vertex lights (`other`, `diffuse`)
/// with the same perspective-correct barycentrics it interpolates `vertPos`
/// with, so the barycentrics λ of the tapped `vertPos` in the reference
/// triangle give the expected Σ λᵢ·lightᵢ, then `other + k_d·texel·diffuse`.
///
/// Bound, per channel: each vertex light carries the shading bound
/// (`linear_tolerance` at that vertex), plus [`attribute_bound`] for the
/// interpolation.
pub(super) fn gouraud_expect(
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    per_vertex: &[(Vec<Lit>, f64)],
    kd: DVec3,
    texel: (DVec3, DVec3),
    raster: &PlaneRounding,
) -> Result<Expect, String> {
    let (lambda, dlambda) = barycentrics(vert_pos, corners, raster)?;
    let (mut lo, mut hi, mut slack) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for k in 0..3 {
        // The interval of an interpolated part over every vertex's candidates.
        let part = |pick: fn(&Lit) -> DVec3| {
            let (mut plo, mut phi, mut bound) = (0.0, 0.0, 0.0);
            let mut tops = [0.0; 3];
            for (vertex, (l, (lits, e))) in lambda.iter().zip(per_vertex).enumerate() {
                let (vmin, vmax) = lits
                    .iter()
                    .map(|lit| pick(lit)[k])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(v), b.max(v))
                    });
                let (a, b) = if *l >= 0.0 {
                    (l * vmin, l * vmax)
                } else {
                    (l * vmax, l * vmin)
                };
                plo += a;
                phi += b;
                bound += l.abs() * linear_tolerance(vmax, *e);
                tops[vertex] = vmax;
            }
            (plo, phi, bound + attribute_bound(tops, dlambda, raster))
        };
        let (olo, ohi, ob) = part(|l| l.other);
        let (dlo, dhi, db) = part(|l| l.diffuse);
        let (tlo, thi) = (texel.0[k].max(0.0), texel.1[k]);
        lo[k] = olo + kd[k] * tlo * dlo.max(0.0);
        hi[k] = ohi + kd[k] * thi * dhi;
        slack[k] = ob + kd[k] * thi * db + ABSOLUTE_LINEAR;
    }
    Ok(Expect { lo, hi, slack })
}

/// Gouraud's interval verdict: the corners' vertex lights (`other`,
/// `diffuse`) as intervals, interpolated with the barycentrics `lambda` of
/// the tapped `vertPos` — Σ λᵢ·[loᵢ, hiᵢ] — and widened by
/// [`attribute_bound`] for the barycentrics' error `dlambda`.
pub(super) fn gouraud_lights(
    lambda: [f64; 3],
    dlambda: f64,
    lights: &[(Iv3, Iv3); 3],
    raster: &PlaneRounding,
) -> (Iv3, Iv3) {
    let interpolate = |pick: fn(&(Iv3, Iv3)) -> Iv3| -> Iv3 {
        std::array::from_fn(|k| {
            let (mut lo, mut hi) = (0.0, 0.0);
            for (l, light) in lambda.iter().zip(lights) {
                let v = pick(light)[k];
                let (a, b) = if *l >= 0.0 {
                    (l * v.lo, l * v.hi)
                } else {
                    (l * v.hi, l * v.lo)
                };
                lo += a;
                hi += b;
            }
            let tops = [0, 1, 2].map(|i| pick(&lights[i])[k].magnitude());
            Iv { lo, hi }.widen_abs(attribute_bound(tops, dlambda, raster))
        })
    };
    (interpolate(|l| l.0), interpolate(|l| l.1))
}
