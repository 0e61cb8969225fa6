//! The expectations of the relative bound: the reference colour candidates
//! at a point (the primary, plus each ambiguous branch taken the other way,
//! [`candidates`]) and the per-channel interval they span, widened by
//! [`linear_tolerance`] ([`Expect`], [`combine`]).

use glam::DVec3;

use super::{linear_tolerance, SPOT_EDGE_AMBIGUITY};
use crate::lecture::cross_check::BRANCH_AMBIGUITY;
use crate::reference::model::{
    safe_normalize, shade, shade_parts, Flip, FrameU, LightU, Lit, ObjectU, TERMINATOR_RAMP,
};

/// Reference colour candidates at a point: the primary, plus each ambiguous
/// branch taken the other way. Returns (candidates, exponent n for the bound).
pub(super) fn candidates(
    vert_pos: DVec3,
    normal: DVec3,
    o: &ObjectU,
    f: &FrameU,
) -> (Vec<Lit>, f64, bool) {
    let (primary, branches) = shade(vert_pos, normal, o, f, None);
    let mut out = vec![primary];
    let mut ambiguous = false;
    let mut spot_sensitivity: f64 = 0.0;

    for j in o.lights(f.lights.len()) {
        let light = &f.lights[j];
        let light_dir = if light.kind().positional() {
            safe_normalize(light.position.truncate() - vert_pos)
        } else {
            safe_normalize(light.position.truncate())
        };
        if light_dir.dot(normal).abs() < BRANCH_AMBIGUITY {
            ambiguous = true;
            out.push(shade(vert_pos, normal, o, f, Some(Flip::Specular(j))).0);
        }
        let spot = spot_edge_terms(light, light_dir);
        if spot.near_edge {
            ambiguous = true;
            out.push(shade(vert_pos, normal, o, f, Some(Flip::SpotEdge(j))).0);
        }
        spot_sensitivity = spot_sensitivity.max(spot.sensitivity);
    }
    // The tolerance's exponent: the shininess (the single-light derivation),
    // or the specular pow's own sensitivity where that is larger (exponents
    // below 1 and small pow bases), plus the spot pow's.
    let exponent = o.blinn_exponent().max(branches.pow_sensitivity) + spot_sensitivity;
    let out = with_lambertian_error(out, vert_pos, normal, o, f);
    (out, exponent, ambiguous)
}

/// The candidates widened by the absolute error of the f32 `lambertian`.
///
/// The relative bound holds each term to a relative error, but
/// `lambertian = max(dot(lightDir, normal), 0)` is a sum of products of
/// mixed signs: near the terminator it cancels, and its f32 error is
/// absolute, at most δ = [`BRANCH_AMBIGUITY`] for unit vectors (the
/// derivation is there: ≈ 1e-6, with margin). Every point carries it, and
/// where the light is bright it is what dominates: SwiftShader's
/// `guard-hdr-intensity` (1e6 × k_d 0.5 × attenuation) lit a pixel at
/// lambertian ≈ 7e-7 with a dot off by 2e-8, 0.001 in the linear colour,
/// twelve times the relative bound and far inside δ. So each candidate
/// gains the two ends that δ reaches, all terms staying ≥ 0 (each light's
/// `diffuse` moves by at most δ · its `diffuse · attenuation`, so the sum
/// by δ · their sum, and never below 0); and where the specular term's
/// terminator ramp (`min(lambertian · TERMINATOR_RAMP, 1)`) may be
/// steep, its `other` moves by at most δ · TERMINATOR_RAMP · the
/// specular factors with `pow ≤ 1`. A light's attenuation is the primary
/// candidate's (a spot-edge flip at the terminator of a bright light is
/// not bounded further).
fn with_lambertian_error(
    candidates: Vec<Lit>,
    vert_pos: DVec3,
    normal: DVec3,
    o: &ObjectU,
    f: &FrameU,
) -> Vec<Lit> {
    let delta = BRANCH_AMBIGUITY;
    let (mut diffuse, mut other) = (DVec3::ZERO, DVec3::ZERO);
    for t in shade_parts(vert_pos, normal, o, f) {
        let light = &f.lights[t.j];
        diffuse += light.diffuse.abs() * t.attenuation.abs() * delta;
        if t.lambertian < 1.0 / TERMINATOR_RAMP + delta {
            other += o.spec_color.abs()
                * light.specular.abs()
                * t.attenuation.abs()
                * (TERMINATOR_RAMP * delta);
        }
    }
    let mut out = Vec::with_capacity(3 * candidates.len());
    for lit in candidates {
        out.push(Lit {
            other: lit.other + other,
            diffuse: lit.diffuse + diffuse,
        });
        out.push(Lit {
            other: (lit.other - other).max(DVec3::ZERO),
            diffuse: (lit.diffuse - diffuse).max(DVec3::ZERO),
        });
        out.push(lit);
    }
    out
}

/// A spot light's terms at one point; zero for any other light.
#[derive(Clone, Copy, Debug)]
struct SpotTerms {
    /// Whether f32 may put the point on the other side of the cone's edge
    /// ([`SPOT_EDGE_AMBIGUITY`]).
    near_edge: bool,
    /// The sensitivity of `pow(spotCos, e)`, in units of the exponent the
    /// tolerance widens by.
    sensitivity: f64,
}

/// The spot-edge terms of `light` seen along `light_dir`: the one place the
/// tap verdict tells a light with a cone from the others.
fn spot_edge_terms(light: &LightU, light_dir: DVec3) -> SpotTerms {
    let mut terms = SpotTerms {
        near_edge: false,
        sensitivity: 0.0,
    };
    if light.kind().cone() {
        let spot_cos = (-light_dir).dot(light.spot_direction.truncate());
        terms.near_edge = (spot_cos - light.spot_direction.w).abs() < SPOT_EDGE_AMBIGUITY;
        // pow(spotCos, e): an error δ ≈ 2e-7 in spotCos is a relative
        // error e·δ/spotCos, which RELATIVE_PER_EXPONENT covers per unit
        // of e / spotCos.
        if spot_cos > 0.0 && light.spot_params.x > 0.0 {
            terms.sensitivity = light.spot_params.x / spot_cos.max(1e-3);
        }
    }
    terms
}

/// A per-channel interval the value must lie in, widened by `slack`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Expect {
    /// Lower end per channel.
    pub(super) lo: DVec3,
    /// Upper end per channel.
    pub(super) hi: DVec3,
    /// How far outside the value may still pass, per channel.
    pub(super) slack: DVec3,
}

impl Expect {
    /// How far outside the interval `gpu` is, in units of the slack (≤ 1 passes).
    pub(super) fn margin(&self, gpu: DVec3) -> f64 {
        (0..3)
            .map(|k| {
                let miss = if gpu[k] < self.lo[k] {
                    self.lo[k] - gpu[k]
                } else if gpu[k] > self.hi[k] {
                    gpu[k] - self.hi[k]
                } else {
                    0.0
                };
                miss / self.slack[k]
            })
            .fold(0.0, f64::max)
    }

    /// The middle of the interval.
    pub(super) fn middle(&self) -> DVec3 {
        (self.lo + self.hi) * 0.5
    }
}

/// `other + (k_d × texel) × diffuse` over every candidate light and every
/// texel value the sampler may return; all factors are ≥ 0, so the ends of
/// the interval come from the ends of the factors.
pub(super) fn combine(lits: &[Lit], kd: DVec3, texel: (DVec3, DVec3), n: f64) -> Expect {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for l in lits {
        lo = lo.min(l.color_linear(kd, texel.0.max(DVec3::ZERO)));
        hi = hi.max(l.color_linear(kd, texel.1));
    }
    let slack = DVec3::from_array(hi.to_array().map(|h| linear_tolerance(h, n)));
    Expect { lo, hi, slack }
}
