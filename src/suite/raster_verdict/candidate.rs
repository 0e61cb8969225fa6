//! The candidate codes: what one triangle's fragment may write at a point,
//! from the interval twin of the fragment stage on the reference's
//! interpolants widened by their bounds ([`ScreenTriangle::interpolate`]),
//! the texture over its coordinate and level-of-detail intervals, and the
//! output's encoding ([`FragmentStage::codes_at`]); and, per pixel, each candidate
//! shaded once ([`PixelCandidates`]).

use std::cell::Cell;

use glam::{DVec2, DVec3};

use super::explain::PixelParts;
use super::pass_rule::Codes;
use super::triangles::Corners;
use crate::model::params::{Shading, Transfer};
use crate::model::scene::Prepared;
use crate::reference::interval::conditioning::{self, Cause};
use crate::reference::interval::{self, with_relaxed, Iv, Iv3, Relaxed};
use crate::reference::lod::{computed_range, scale_factor_range};
use crate::reference::model::{
    safe_normalize, shade_parts, srgb_encode, FrameU, LightTerms, ObjectU,
};
use crate::reference::raster::{InterpolationPoint, ScreenTriangle, Setup};
use crate::reference::texture::{texture_range, Precision, SampledTexture};

/// The fragment stage of every set-up triangle, as intervals.
pub(super) struct FragmentStage<'a> {
    /// The set-up triangles and their corners.
    pub(super) triangles: &'a [(ScreenTriangle, Corners)],
    /// Each draw's object block.
    pub(super) objects: &'a [ObjectU],
    /// The scene as drawn.
    pub(super) prepared: &'a Prepared,
    /// What each draw sampled.
    pub(super) textures: &'a [SampledTexture],
    /// The frame block.
    pub(super) f: &'a FrameU,
    /// Whether the target is `_SRGB` (the hardware encodes on store).
    pub(super) srgb_target: bool,
    /// The framebuffer.
    pub(super) setup: &'a Setup,
    /// The sampler's arithmetic.
    pub(super) precision: Precision,
    /// The operations of the fragment stage that take the half-precision
    /// column.
    pub(super) relaxed: Relaxed,
}

impl FragmentStage<'_> {
    /// Triangle `t`'s allowed codes at point `p`, in the fragment stage's
    /// precision, or `None` where no bound follows (anything passes);
    /// `exact_inputs` takes the interpolated inputs as exact (to say why a
    /// set is wide).
    pub(super) fn codes_at(&self, t: usize, p: DVec2, exact_inputs: bool) -> Option<Codes> {
        let (tri, corners) = &self.triangles[t];
        with_relaxed(self.relaxed, || {
            self.candidate_codes(tri, corners, p, exact_inputs).0
        })
    }

    /// Why triangle `t`'s set at `p` is wide: the places the reference is
    /// ill-conditioned that its evaluation met ([`conditioning`]), and the
    /// largest relative half-width of an interpolated input there.
    pub(super) fn explain(&self, t: usize, p: DVec2) -> (Vec<Cause>, f64) {
        let (tri, corners) = &self.triangles[t];
        let ((_, widest), mut causes) = conditioning::recording(|| {
            with_relaxed(self.relaxed, || {
                self.candidate_codes(tri, corners, p, false)
            })
        });
        // Flat and Gouraud lit the corners in the vertex stage.
        causes.extend(&corners.light_causes);
        causes.sort();
        causes.dedup();
        (causes, widest)
    }

    /// The reference's parts of triangle `t`'s linear colour at `p`, point
    /// estimates: the interpolants' and the texel's middles, the model in
    /// f64 ([`shade_parts`]), for explaining a failing pixel.
    pub(super) fn parts_at(&self, t: usize, p: DVec2) -> PixelParts {
        let (tri, corners) = &self.triangles[t];
        let o = &self.objects[tri.draw];
        let inputs = Interpolants {
            at: tri.at(p, self.setup),
            p,
            exact: true,
            widest: Cell::new(0.0),
        };
        let texel = self.texel(tri, corners, &inputs);
        let texel = DVec3::new(texel[0].mid(), texel[1].mid(), texel[2].mid());
        // The side lit: the back where two-sided lighting surely sees it.
        let back = o.flags[1] != 0 && tri.front_facing == Some(false);
        let sign = if back { -1.0 } else { 1.0 };
        let mid = |v: &Iv3| DVec3::new(v[0].mid(), v[1].mid(), v[2].mid());
        let at_corner = |k: usize| {
            let normal = safe_normalize(mid(&corners.normal[k])) * sign;
            shade_parts(mid(&corners.vert_pos[k]), normal, o, self.f)
        };
        let lights = match self.prepared.draws[tri.draw].shading {
            Shading::Phong => {
                let pos = mid(&inputs.vector(&corners.vert_pos));
                let normal = safe_normalize(mid(&inputs.vector(&corners.normal))) * sign;
                shade_parts(pos, normal, o, self.f)
            }
            // The provoking vertex is the first.
            Shading::Flat => at_corner(0),
            Shading::Gouraud => {
                let c = [at_corner(0), at_corner(1), at_corner(2)];
                (0..c[0].len())
                    .map(|i| interpolated_terms(&inputs, [&c[0][i], &c[1][i], &c[2][i]]))
                    .collect()
            }
        };
        let kd_texel = o.diffuse_color * texel;
        PixelParts {
            triangle: (tri.draw, tri.primitive),
            emission: o.emission_color,
            kd_texel,
            diffuse_colours: lights
                .iter()
                .map(|l| self.f.lights[l.j].diffuse * kd_texel)
                .collect(),
            specular_colours: lights
                .iter()
                .map(|l| o.spec_color * self.f.lights[l.j].specular)
                .collect(),
            lights,
            phong: o.flags[0] == 2,
            transfer: self.transfer(),
        }
    }

    /// The output transfer the frame asks for, the `_SRGB` target's included.
    fn transfer(&self) -> Transfer {
        if self.srgb_target {
            return Transfer::SrgbTarget;
        }
        match self.f.counts[1] {
            1 => Transfer::Gamma(self.f.screen_gamma),
            2 => Transfer::Srgb,
            _ => Transfer::Linear,
        }
    }

    /// The allowed codes of triangle `t`'s fragment at `p`: the texel, the
    /// light of each side that may face the camera, their colours' hull,
    /// encoded.
    fn candidate_codes(
        &self,
        t: &ScreenTriangle,
        corners: &Corners,
        p: DVec2,
        exact_inputs: bool,
    ) -> (Option<Codes>, f64) {
        let o = &self.objects[t.draw];
        let inputs = Interpolants {
            at: t.at(p, self.setup),
            p,
            exact: exact_inputs,
            widest: Cell::new(0.0),
        };
        let texel = self.texel(t, corners, &inputs);
        let mut color: Option<Iv3> = None;
        for back in sides(o.flags[1] != 0, t.front_facing) {
            let Some((other, diffuse)) = self.light(t, corners, &inputs, back) else {
                return (None, inputs.widest.get());
            };
            let c = interval::model_color(&other, &diffuse, o.diffuse_color, &texel);
            color = Some(match color {
                None => c,
                Some(prev) => std::array::from_fn(|k| prev[k].hull(c[k])),
            });
        }
        (color.map(|c| self.encoded_codes(&c)), inputs.widest.get())
    }

    /// Every texel the sampler may return for `t`'s fragment.
    fn texel(&self, t: &ScreenTriangle, corners: &Corners, inputs: &Interpolants) -> Iv3 {
        let texture = &self.textures[t.draw];
        let u = inputs.scalar(corners.tex.map(|c| c.x));
        let v = inputs.scalar(corners.tex.map(|c| c.y));
        let lod = if let Some(base) = texture.levels.first().filter(|_| texture.levels.len() > 1) {
            let base = (base.width, base.height);
            let scale = scale_factor_range(t, corners.tex, base, inputs.p, self.setup);
            computed_range(scale, self.precision)
        } else {
            (0.0, 0.0)
        };
        let (t_lo, t_hi) = texture_range(texture, (u.lo, u.hi), (v.lo, v.hi), lod, self.precision);
        if (0..3).any(|k| t_hi[k] - t_lo[k] > 2.0 / 255.0) {
            // Wider than two codes of the texel: a texel or level boundary
            // inside the range (`conditioning`).
            conditioning::note(Cause::TextureFilter);
        }
        std::array::from_fn(|k| Iv {
            lo: t_lo[k],
            hi: t_hi[k],
        })
    }

    /// The light (`other`, `diffuse`) of `t`'s fragment for one side, as its
    /// shading computes it; `None` where an interpolated input is unbounded
    /// (a triangle too thin for its rounding), or the vertex lights are
    /// missing.
    fn light(
        &self,
        t: &ScreenTriangle,
        corners: &Corners,
        inputs: &Interpolants,
        back: bool,
    ) -> Option<(Iv3, Iv3)> {
        let o = &self.objects[t.draw];
        match self.prepared.draws[t.draw].shading {
            Shading::Phong => {
                let pos = inputs.vector(&corners.vert_pos);
                let normal = inputs.vector(&corners.normal);
                // An unbounded input bounds nothing; the arithmetic on
                // infinities would make up a narrow interval out of NaNs.
                if !bounded(&pos) || !bounded(&normal) {
                    return None;
                }
                let n = interval::safe_normalize(&normal);
                let n = if back { interval::neg3(&n) } else { n };
                Some(interval::model_shade(&pos, &n, o, self.f))
            }
            // The provoking vertex is the first.
            Shading::Flat => {
                let lights = corners.lights.as_ref()?;
                Some(if back { lights[0].1 } else { lights[0].0 })
            }
            Shading::Gouraud => {
                let lights = corners.lights.as_ref()?;
                let parts = [0, 1, 2].map(|k| if back { lights[k].1 } else { lights[k].0 });
                let lit = (
                    inputs.vector(&parts.map(|l| l.0)),
                    inputs.vector(&parts.map(|l| l.1)),
                );
                if !bounded(&lit.0) || !bounded(&lit.1) {
                    return None;
                }
                Some(lit)
            }
        }
    }

    /// The codes a linear colour in `color` may become: for an `_SRGB`
    /// target, the exact sRGB curve widened by one code for the hardware's
    /// encoder; otherwise the shader's own `encode()`.
    fn encoded_codes(&self, color: &Iv3) -> Codes {
        if self.srgb_target {
            std::array::from_fn(|k| {
                let (lo, hi) = (color[k].lo.max(0.0), color[k].hi.max(0.0));
                if !(lo.is_finite() && hi.is_finite()) {
                    return (0, 255);
                }
                let (a, b) = interval::allowed_codes(Iv {
                    lo: srgb_encode(lo.min(1.0)),
                    hi: srgb_encode(hi.min(1.0)),
                });
                (a.saturating_sub(1), b.saturating_add(1))
            })
        } else {
            let encoded = interval::model_encode(color, self.f);
            std::array::from_fn(|k| {
                if encoded[k].lo.is_nan() || encoded[k].hi.is_nan() {
                    (0, 255)
                } else {
                    interval::allowed_codes(encoded[k])
                }
            })
        }
    }
}

/// The sides the fragment may be lit from (`true`: the back, with the
/// normal flipped): two-sided lighting lights the back; where the GPU's
/// winding is uncertain, either side.
fn sides(two_sided: bool, front_facing: Option<bool>) -> Vec<bool> {
    match (two_sided, front_facing) {
        (false, _) => vec![false],
        (true, Some(front)) => vec![!front],
        (true, None) => vec![false, true],
    }
}

/// One triangle's interpolated inputs at one point.
struct Interpolants<'a> {
    /// The triangle's interpolation there, set up once for every input.
    at: InterpolationPoint<'a>,
    p: DVec2,
    /// Whether to take each interpolated value as exact (its interval's
    /// middle).
    exact: bool,
    /// The largest relative half-width of an input interpolated so far.
    widest: Cell<f64>,
}

impl Interpolants<'_> {
    /// An interpolated vector input from corner intervals.
    fn vector(&self, values: &[Iv3; 3]) -> Iv3 {
        let interpolated: [Iv; 3] = std::array::from_fn(|k| {
            let mid = values.map(|v| v[k].mid());
            let half = values
                .iter()
                .map(|v| 0.5 * (v[k].hi - v[k].lo))
                .fold(0.0, f64::max);
            self.at.interpolate(mid, half)
        });
        // Relative to the vector's size, not a component's (which may be 0).
        let size = interpolated
            .iter()
            .map(|v| v.mid().abs())
            .fold(0.0, f64::max);
        for v in &interpolated {
            self.note_width(0.5 * (v.hi - v.lo), size);
        }
        interpolated.map(|v| {
            if self.exact {
                return Iv::point(v.mid());
            }
            // A relaxed input is kept to binary16 after interpolation.
            interval::input(v)
        })
    }

    /// Keeps the relative half-width `half / size` if it is the widest so far.
    fn note_width(&self, half: f64, size: f64) {
        let relative = half / size.max(1e-30);
        if relative > 1e-3 {
            conditioning::note(Cause::ThinTriangle);
        }
        if relative > self.widest.get() {
            self.widest.set(relative);
        }
    }

    /// An interpolated scalar input from exact corner values (`texCoord`).
    fn scalar(&self, values: [f64; 3]) -> Iv {
        let v = self.at.interpolate(values, 0.0);
        // A texture coordinate relative to the texture's size, 1.
        self.note_width(0.5 * (v.hi - v.lo), 1.0);
        if self.exact {
            Iv::point(v.mid())
        } else {
            v
        }
    }
}

/// Gouraud: a light's terms at the corners, interpolated term by term (each
/// part is what the vertex stage hands on, interpolated).
fn interpolated_terms(inputs: &Interpolants, c: [&LightTerms; 3]) -> LightTerms {
    let s = |f: fn(&LightTerms) -> f64| inputs.scalar(c.map(f)).mid();
    let v = |f: fn(&LightTerms) -> DVec3| {
        DVec3::new(
            inputs.scalar(c.map(|t| f(t).x)).mid(),
            inputs.scalar(c.map(|t| f(t).y)).mid(),
            inputs.scalar(c.map(|t| f(t).z)).mid(),
        )
    };
    LightTerms {
        j: c[0].j,
        lambertian: s(|t| t.lambertian),
        spec_angle: s(|t| t.spec_angle),
        spot: s(|t| t.spot),
        attenuation: s(|t| t.attenuation),
        specular: s(|t| t.specular),
        ambient: v(|t| t.ambient),
        specular_term: v(|t| t.specular_term),
        diffuse: v(|t| t.diffuse),
    }
}

/// Whether every component is a finite interval.
fn bounded(v: &Iv3) -> bool {
    v.iter().all(|c| c.lo.is_finite() && c.hi.is_finite())
}

/// The candidates shaded at one pixel centre, each once, in the order first
/// asked for (the failure message lists them in that order).
pub(super) struct PixelCandidates<'s, 'a> {
    stage: &'s FragmentStage<'a>,
    centre: DVec2,
    shaded: Vec<(usize, Option<Codes>)>,
}

impl<'s, 'a> PixelCandidates<'s, 'a> {
    /// None shaded yet at `centre`.
    pub(super) fn new(stage: &'s FragmentStage<'a>, centre: DVec2) -> Self {
        PixelCandidates {
            stage,
            centre,
            shaded: Vec::new(),
        }
    }

    /// Triangle `t`'s allowed codes at the centre.
    pub(super) fn allowed(&mut self, t: usize) -> Option<Codes> {
        if let Some((_, c)) = self.shaded.iter().find(|(u, _)| *u == t) {
            return *c;
        }
        let c = self.stage.codes_at(t, self.centre, false);
        self.shaded.push((t, c));
        c
    }

    /// The nearest of `owners` the top-left rule gives the centre to, on the
    /// snapped f64 corners (what an exact rasterizer would draw).
    pub(super) fn nominal_owner(&self, owners: &[usize]) -> Option<usize> {
        let triangles = self.stage.triangles;
        let centre = self.centre;
        owners
            .iter()
            .filter(|t| triangles[**t].0.nominal(centre, self.stage.setup))
            .min_by(|a, b| {
                let depth = |t: usize| triangles[t].0.depth_at(centre).lo;
                depth(**a).total_cmp(&depth(**b))
            })
            .copied()
    }

    /// The allowed codes of triangle `t`, if it was shaded here and bounded.
    pub(super) fn shaded_codes(&self, t: usize) -> Option<Codes> {
        self.shaded
            .iter()
            .find(|(u, _)| *u == t)
            .and_then(|(_, c)| *c)
    }

    /// The triangle whose allowed codes are `nearest`, among those shaded
    /// here (the one the failing pixel was judged against).
    pub(super) fn judged_against(&self, nearest: Codes) -> Option<usize> {
        self.shaded
            .iter()
            .find(|(_, c)| *c == Some(nearest))
            .map(|(t, _)| *t)
    }

    /// The point the candidates are shaded at.
    pub(super) fn centre(&self) -> DVec2 {
        self.centre
    }

    /// Every triangle shaded here, in order, with its allowed codes.
    pub(super) fn shaded(&self) -> impl Iterator<Item = (&ScreenTriangle, Option<Codes>)> {
        self.shaded
            .iter()
            .map(|(t, c)| (&self.stage.triangles[*t].0, *c))
    }
}
