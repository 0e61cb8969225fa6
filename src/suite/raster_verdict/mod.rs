//! The raster verdict: every pixel of an 8-bit image against the reference
//! rasterizer ([`crate::reference::raster`]) and the interval twin of the
//! shaders, with no help from the GPU (no taps), so it judges any shader
//! that keeps the model's interface, the user's own included
//! (`phongvk conformance --shaders DIR`).
//!
//! Each sample of a pixel is classified from the triangles that may cover it
//! and their depth intervals (depth test `LESS`, cleared to 1):
//!
//! - **empty**: no triangle may cover it; the pixel must be the background;
//! - **full**: one triangle covers it whatever the rounding and no other
//!   may be in front; the pixel must be in the shading verdict of that
//!   triangle at the pixel centre, on the reference's own interpolants
//!   widened by the interpolation bound of
//!   [`ScreenTriangle::interpolate`];
//! - **partial**: anything else; the sample may be the background (unless
//!   some triangle surely covers it) or any candidate triangle's shading
//!   verdict at the pixel centre (where the fragment shader runs, inside the
//!   triangle or not).
//!
//! One sample per pixel: the pixel's RGB must be one candidate's allowed
//! codes (all three channels from the same candidate). Four samples: the
//! resolve averages them, so each channel must lie between the mean of the
//! samples' lowest allowed codes and the mean of their highest, each
//! rounded outwards (the UNORM rule; the f32 average itself is off by
//! < 10⁻³ code, allowed for).
//!
//! The allowed codes of a candidate are [`interval::allowed_codes`] of the
//! encoded interval colour; for an `_SRGB` target, the exact sRGB curve of
//! the linear interval, widened by one code for the hardware's encoder
//! (the spec does not bound it tighter; lavapipe's polynomial is within 0.17).

use glam::{DVec2, DVec3};

use crate::codes::{expected_code, pixel_codes};
use crate::lecture::cross_check::PixelFailure;
use crate::model::params::{Shading, Transfer};
use crate::model::scene::{ModelScene, Prepared};
use crate::reference::interval::{self, with_relaxed, Iv, Iv3};
use crate::reference::model::{srgb_encode, FrameU, ObjectU};
use crate::reference::raster::{clip_position, Cover, ScreenTriangle, Setup};
use crate::reference::texture::{texture_range, Precision, SampledTexture};
use crate::suite::relaxed_precision::Stages;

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
    /// Per pixel: a full pixel's allowed codes per channel (the set nearest
    /// the GPU's), or `None` (the stress suite's stability check).
    pub full_sets: Vec<Option<Codes>>,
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

/// Allowed codes per channel, inclusive.
pub type Codes = [(u8, u8); 3];

/// What may own one sample.
enum SampleState {
    Empty,
    Full(usize),
    Partial {
        candidates: Vec<usize>,
        background: bool,
    },
    Unknown,
}

/// A vertex's (front, back) light parts (`other`, `diffuse`) as intervals.
type SideLights = ((Iv3, Iv3), (Iv3, Iv3));

/// The corners of one triangle as the vertex shader leaves them.
struct Corners {
    /// `vertPos` (interval: the f32 matrix product and divide).
    vert_pos: [Iv3; 3],
    /// `normalInterp`.
    normal: [Iv3; 3],
    /// `texCoord` (copied exactly).
    tex: [DVec2; 3],
    /// Flat and Gouraud: the front and back light, as intervals.
    lights: Option<[SideLights; 3]>,
}

/// Runs the raster verdict on `codes` (RGBA8, `setup.width × setup.height`);
/// `relaxed` says which operations of each stage take the half-precision
/// column.
#[must_use]
pub fn check_raster(
    scene: &ModelScene,
    prepared: &Prepared,
    textures: &[SampledTexture],
    setup: Setup,
    codes: &[u8],
    relaxed: Stages,
    precision: Precision,
) -> RasterReport {
    let f = FrameU::from_block(&prepared.frame);
    let objects = prepared.object_uniforms();
    let srgb_target = scene.transfer == Transfer::SrgbTarget;
    let clear = DVec3::from_array(prepared.clear.map(f64::from));
    let background: Codes = std::array::from_fn(|k| {
        if srgb_target {
            // The hardware encodes the clear value too.
            let c = expected_code(srgb_encode(clear[k]));
            (c.saturating_sub(1), c.saturating_add(1))
        } else {
            let c = expected_code(clear[k]);
            (c, c)
        }
    });

    // Set up every triangle the GPU draws (back faces culled where the
    // orientation is certain), in the vertex stage's precision.
    let triangles = with_relaxed(relaxed.vertex, || set_up(prepared, &objects, &f, &setup));

    // Which triangles may own each sample, with their depth intervals.
    let offsets = setup.sample_offsets();
    let samples = offsets.len();
    let pixels = (setup.width * setup.height) as usize;
    let mut entries: Vec<Vec<(usize, Cover, Iv)>> = vec![Vec::new(); pixels * samples];
    let mut unknown = vec![false; pixels];
    for (index, (t, _)) in triangles.iter().enumerate() {
        if t.needs_clipping {
            let all_w_positive = t.clip.iter().all(|c| c.w > 0.0);
            let (x0, y0, x1, y1) = if all_w_positive {
                t.pixel_bounds(&setup)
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
        let (x0, y0, x1, y1) = t.pixel_bounds(&setup);
        for y in y0..y1 {
            for x in x0..x1 {
                for (k, offset) in offsets.iter().enumerate() {
                    let s = DVec2::new(f64::from(x), f64::from(y)) + *offset;
                    let cover = t.cover(s);
                    if cover != Cover::Outside {
                        let i = (y * setup.width + x) as usize;
                        entries[i * samples + k].push((index, cover, t.depth_at(s)));
                    }
                }
            }
        }
    }

    let mut report = RasterReport {
        expected: vec![0; codes.len()],
        margins: vec![0.0; pixels],
        owners: vec![None; pixels],
        empty_pixels: vec![false; pixels],
        full_sets: vec![None; pixels],
        ..RasterReport::default()
    };
    // Triangle t's allowed codes at point p, in the fragment stage's
    // precision; `exact` takes the interpolated inputs as exact (to say why
    // a set is wide).
    let codes_at = |t: usize, p: DVec2, exact: bool| -> Option<Codes> {
        let (tri, corners) = &triangles[t];
        with_relaxed(relaxed.fragment, || {
            candidate_codes(
                tri,
                corners,
                &objects[tri.draw],
                prepared.draws[tri.draw].shading,
                &textures[tri.draw],
                &f,
                srgb_target,
                p,
                &setup,
                precision,
                exact,
            )
        })
    };
    for y in 0..setup.height {
        for x in 0..setup.width {
            let i = (y * setup.width + x) as usize;
            let code = pixel_codes(codes, i);
            if unknown[i] {
                report.unconstrained += 1;
                report.expected[4 * i..4 * i + 4].copy_from_slice(&code);
                continue;
            }
            let states: Vec<SampleState> = (0..samples)
                .map(|k| classify(&entries[i * samples + k]))
                .collect();
            let centre = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
            let mut shaded: Vec<(usize, Option<Codes>)> = Vec::new();
            let mut allowed_for = |t: usize| -> Option<Codes> {
                if let Some((_, c)) = shaded.iter().find(|(u, _)| *u == t) {
                    return *c;
                }
                let c = codes_at(t, centre, false);
                shaded.push((t, c));
                c
            };
            // Each sample's options: lists of allowed code sets (None = anything).
            let mut options: Vec<Vec<Option<Codes>>> = Vec::new();
            let (mut full_owner, mut any_partial, mut all_empty) = (None, false, true);
            for state in &states {
                let mut o = Vec::new();
                match state {
                    SampleState::Empty => o.push(Some(background)),
                    SampleState::Full(t) => {
                        all_empty = false;
                        full_owner = full_owner.or(Some(*t));
                        if full_owner != Some(*t) {
                            any_partial = true;
                        }
                        o.push(allowed_for(*t));
                    }
                    SampleState::Partial {
                        candidates,
                        background: bg,
                    } => {
                        all_empty = false;
                        any_partial = true;
                        if *bg {
                            o.push(Some(background));
                        }
                        for t in candidates {
                            o.push(allowed_for(*t));
                        }
                    }
                    SampleState::Unknown => {
                        any_partial = true;
                        o.push(None);
                    }
                }
                options.push(o);
            }
            let unconstrained = options.iter().any(|o| o.iter().any(Option::is_none));
            let kind = if all_empty {
                report.empty += 1;
                report.empty_pixels[i] = true;
                "empty"
            } else if any_partial
                || full_owner.is_none()
                || states.iter().any(|s| matches!(s, SampleState::Empty))
            {
                report.partial += 1;
                "partial"
            } else {
                report.full += 1;
                report.owners[i] =
                    full_owner.map(|t| (triangles[t].0.draw, triangles[t].0.primitive));
                "full"
            };
            if unconstrained {
                report.unconstrained += 1;
                report.expected[4 * i..4 * i + 4].copy_from_slice(&code);
                continue;
            }
            let sets: Vec<Vec<Codes>> = options
                .into_iter()
                .map(|o| o.into_iter().flatten().collect())
                .collect();
            let (ok, miss, nearest) = if samples == 1 {
                judge_single(&sets[0], code)
            } else {
                judge_resolved(&sets, code)
            };
            if kind == "full" {
                report.full_sets[i] = Some(nearest);
                for (k, (lo, hi)) in nearest.iter().enumerate() {
                    let bin = match hi - lo {
                        0 => 0,
                        1 => 1,
                        2 | 3 => 2,
                        4..=15 => 3,
                        _ => 4,
                    };
                    report.width_histogram[bin] += 1;
                    if hi - lo > report.widest_codes.0 {
                        // Why so wide: the same set with the reference's
                        // interpolants taken as exact.
                        let why = full_owner
                            .and_then(|t| codes_at(t, centre, true))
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
                        report.widest_codes = (
                            hi - lo,
                            format!("({x}, {y}) channel {k}: codes {lo}..={hi}; {why}"),
                        );
                    }
                }
            }
            // The expected image: an exact rasterizer's choice. For one
            // sample on an edge, the nearest candidate the top-left rule
            // gives the centre to (or the background); otherwise the set
            // nearest the GPU's codes.
            let mut shown = nearest;
            if let (1, Some(SampleState::Partial { candidates, .. })) = (samples, states.first()) {
                let owner = candidates
                    .iter()
                    .filter(|t| triangles[**t].0.nominal(centre, &setup))
                    .min_by(|a, b| {
                        let depth = |t: usize| triangles[t].0.depth_at(centre).lo;
                        depth(**a).total_cmp(&depth(**b))
                    });
                shown = match owner {
                    Some(t) => shaded
                        .iter()
                        .find(|(u, _)| u == t)
                        .and_then(|(_, c)| *c)
                        .unwrap_or(nearest),
                    None => background,
                };
            }
            for (k, (lo, hi)) in shown.iter().enumerate() {
                report.expected[4 * i + k] = ((u16::from(*lo) + u16::from(*hi)) / 2) as u8;
            }
            report.expected[4 * i + 3] = 255;
            report.margins[i] = miss as f32;
            if !ok || code[3] != 255 {
                let owners: Vec<String> = shaded
                    .iter()
                    .map(|(t, c)| {
                        let tri = &triangles[*t].0;
                        format!(
                            "draw {} triangle {}: {}",
                            tri.draw,
                            tri.primitive,
                            c.map_or("any".into(), |c| format!("{c:?}"))
                        )
                    })
                    .collect();
                report.failures.push(PixelFailure {
                    x,
                    y,
                    reason: format!(
                        "raster verdict ({kind} pixel): codes {code:?} outside the allowed set by {miss} code(s); candidates: {}{}",
                        if owners.is_empty() { "none".into() } else { owners.join("; ") },
                        if states.iter().any(|s| matches!(s, SampleState::Empty | SampleState::Partial { background: true, .. })) {
                            format!("; background {background:?}")
                        } else {
                            String::new()
                        }
                    ),
                });
            }
        }
    }
    report
}

/// Every triangle the GPU draws, with its corners as the vertex shader
/// leaves them (back faces culled where the orientation is certain).
fn set_up(
    prepared: &Prepared,
    objects: &[ObjectU],
    f: &FrameU,
    setup: &Setup,
) -> Vec<(ScreenTriangle, Corners)> {
    let mut triangles: Vec<(ScreenTriangle, Corners)> = Vec::new();
    for (draw, d) in prepared.draws.iter().enumerate() {
        let o = &objects[draw];
        let mesh = &prepared.meshes[d.mesh];
        let (cull, front_face) = d.culling;
        let ccw_front = front_face == ash::vk::FrontFace::COUNTER_CLOCKWISE;
        for (primitive, idx) in mesh.indices.chunks_exact(3).enumerate() {
            let v = [0, 1, 2].map(|k| &mesh.vertices[idx[k] as usize]);
            let p = v.map(|v| DVec3::from(v.position.map(f64::from)));
            let n = v.map(|v| DVec3::from(v.normal.map(f64::from)));
            let clip = p.map(|p| o.projection * o.modelview * p.extend(1.0));
            let clip_iv = p.map(|p| clip_position(&o.projection, &o.modelview, p));
            let t = ScreenTriangle::new(draw, primitive, clip, clip_iv, setup, ccw_front);
            if cull.contains(ash::vk::CullModeFlags::BACK) && t.front_facing == Some(false) {
                continue;
            }
            let vert_pos = [0, 1, 2].map(|k| {
                let v4 = interval::mat_vec(&o.modelview, p[k].extend(1.0));
                std::array::from_fn(|c| v4[c].over(v4[3]))
            });
            let normal = [0, 1, 2].map(|k| {
                let n4 = interval::mat_vec(&o.normal_mat, n[k].extend(0.0));
                [n4[0], n4[1], n4[2]]
            });
            let lights = (d.shading != Shading::Phong).then(|| {
                [0, 1, 2].map(|k| {
                    let (_, front, back) = interval::model_vert(p[k], n[k], o, f);
                    (front, back)
                })
            });
            let tex = v.map(|v| DVec2::from(v.tex_coord.map(f64::from)));
            triangles.push((
                t,
                Corners {
                    vert_pos,
                    normal,
                    tex,
                    lights,
                },
            ));
        }
    }

    triangles
}

/// One sample's owner from its entries (triangle, cover, depth interval).
fn classify(entries: &[(usize, Cover, Iv)]) -> SampleState {
    if entries.is_empty() {
        return SampleState::Empty;
    }
    // The nearest depth a surely-covering triangle surely beats.
    let front = entries
        .iter()
        .filter(|e| e.1 == Cover::Inside)
        .map(|e| e.2.hi)
        .fold(f64::INFINITY, f64::min);
    if !front.is_finite() && entries.iter().any(|e| e.1 == Cover::Inside) {
        return SampleState::Unknown;
    }
    // Depth outside [0, 1] is clipped: such a triangle is not set up here
    // (needs_clipping), so every remaining depth may pass the test.
    let candidates: Vec<usize> = entries
        .iter()
        .filter(|e| e.2.lo <= front)
        .map(|e| e.0)
        .collect();
    let surely_covered = front.is_finite();
    if candidates.len() == 1 && surely_covered {
        SampleState::Full(candidates[0])
    } else {
        SampleState::Partial {
            candidates,
            background: !surely_covered,
        }
    }
}

/// One sample: the codes must be one option's, in all three channels.
/// Returns (passed, codes outside the nearest option, that option).
fn judge_single(options: &[Codes], code: [u8; 4]) -> (bool, u32, Codes) {
    let miss = |c: &Codes| -> u32 {
        (0..3)
            .map(|k| {
                let (lo, hi) = c[k];
                u32::from(lo.saturating_sub(code[k])) + u32::from(code[k].saturating_sub(hi))
            })
            .max()
            .unwrap_or(0)
    };
    let best = options
        .iter()
        .min_by_key(|c| miss(c))
        .copied()
        .unwrap_or([(0, 0); 3]);
    let m = miss(&best);
    (m == 0 && !options.is_empty(), m, best)
}

/// Four samples resolved: per channel, between the rounded-out means of the
/// samples' lowest and highest allowed codes.
fn judge_resolved(sets: &[Vec<Codes>], code: [u8; 4]) -> (bool, u32, Codes) {
    let n = sets.len() as f64;
    let range: Codes = std::array::from_fn(|k| {
        let (mut lo, mut hi) = (0.0, 0.0);
        for options in sets {
            lo += options
                .iter()
                .map(|c| f64::from(c[k].0))
                .fold(f64::INFINITY, f64::min);
            hi += options
                .iter()
                .map(|c| f64::from(c[k].1))
                .fold(f64::NEG_INFINITY, f64::max);
        }
        (
            (lo / n - 1e-3).floor().clamp(0.0, 255.0) as u8,
            (hi / n + 1e-3).ceil().clamp(0.0, 255.0) as u8,
        )
    });
    let miss = (0..3)
        .map(|k| {
            let (lo, hi) = range[k];
            u32::from(lo.saturating_sub(code[k])) + u32::from(code[k].saturating_sub(hi))
        })
        .max()
        .unwrap_or(0);
    (miss == 0 && sets.iter().all(|s| !s.is_empty()), miss, range)
}

/// The interval of the level of detail the GPU may compute for triangle
/// `t`'s fragment at `p` (`chapters/textures.adoc`, "Scale Factor and Level
/// of Detail"), before clamping to the levels:
///
/// - the derivatives are differences across the fragment's 2×2 quad, along
///   either of its rows (`dFdx`) or columns (`dFdy`) — fine or coarse — of
///   the interpolated coordinate at each quad pixel's centre (inside the
///   triangle or not: helper invocations interpolate there too), each within
///   its interpolation bound;
/// - in texels: `m_ux = width · ∂u/∂x` and so on;
/// - the spec lets `ρ_x = √(m_ux² + m_vx²)` be approximated by any `f_x`
///   with `max(|m_ux|, |m_vx|) ≤ f_x ≤ √2·(|m_ux| + |m_vx|)`, likewise `ρ_y`;
///   `λ = log2(max(ρ_x, ρ_y))`, plus 2⁻²⁰ for the f32 log2.
fn level_of_detail(
    t: &ScreenTriangle,
    corners: &Corners,
    texture: &SampledTexture,
    p: DVec2,
    setup: &Setup,
) -> (f64, f64) {
    let base = &texture.levels[0];
    let (w, h) = (f64::from(base.width), f64::from(base.height));
    let quad = DVec2::new((p.x / 2.0).floor() * 2.0, (p.y / 2.0).floor() * 2.0);
    let at = |dx: f64, dy: f64| {
        let q = quad + DVec2::new(dx + 0.5, dy + 0.5);
        (
            t.interpolate(q, corners.tex.map(|c| c.x), 0.0, setup),
            t.interpolate(q, corners.tex.map(|c| c.y), 0.0, setup),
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
    let slack = 2f64.powi(-20);
    (rho_lo.log2() - slack, rho_hi.log2() + slack)
}

/// Whether every component is a finite interval.
fn bounded(v: &Iv3) -> bool {
    v.iter().all(|c| c.lo.is_finite() && c.hi.is_finite())
}

/// The allowed codes of triangle `t`'s fragment at `p`, or `None` where no
/// bound follows (anything passes).
#[allow(clippy::too_many_arguments)]
fn candidate_codes(
    t: &ScreenTriangle,
    corners: &Corners,
    o: &ObjectU,
    shading: Shading,
    texture: &SampledTexture,
    f: &FrameU,
    srgb_target: bool,
    p: DVec2,
    setup: &Setup,
    precision: Precision,
    exact_inputs: bool,
) -> Option<Codes> {
    // An interpolated vector input from corner intervals.
    let interpolate3 = |values: &[Iv3; 3]| -> Iv3 {
        std::array::from_fn(|k| {
            let mid = values.map(|v| 0.5 * (v[k].lo + v[k].hi));
            let half = values
                .iter()
                .map(|v| 0.5 * (v[k].hi - v[k].lo))
                .fold(0.0, f64::max);
            let v = t.interpolate(p, mid, half, setup);
            if exact_inputs {
                return Iv::point(0.5 * (v.lo + v.hi));
            }
            // A relaxed input is kept to binary16 after interpolation.
            interval::input(v)
        })
    };
    let exact = |v: Iv| {
        if exact_inputs {
            Iv::point(0.5 * (v.lo + v.hi))
        } else {
            v
        }
    };
    let u = exact(t.interpolate(p, corners.tex.map(|c| c.x), 0.0, setup));
    let v = exact(t.interpolate(p, corners.tex.map(|c| c.y), 0.0, setup));
    let lod = if texture.levels.len() > 1 {
        level_of_detail(t, corners, texture, p, setup)
    } else {
        (0.0, 0.0)
    };
    let (t_lo, t_hi) = texture_range(texture, (u.lo, u.hi), (v.lo, v.hi), lod, precision);
    let texel: Iv3 = std::array::from_fn(|k| Iv {
        lo: t_lo[k],
        hi: t_hi[k],
    });
    // Two-sided lighting lights the back with the normal flipped; where the
    // GPU's winding is uncertain, either side.
    let two_sided = o.flags[1] != 0;
    let sides: Vec<bool> = match (two_sided, t.front_facing) {
        (false, _) => vec![false],
        (true, Some(front)) => vec![!front],
        (true, None) => vec![false, true],
    };
    let mut color: Option<Iv3> = None;
    for back in sides {
        let (other, diffuse) = match shading {
            Shading::Phong => {
                let pos = interpolate3(&corners.vert_pos);
                let normal = interpolate3(&corners.normal);
                // An unbounded input (a triangle too thin for its rounding)
                // bounds nothing; the arithmetic on infinities would make up
                // a narrow interval out of NaNs.
                if !bounded(&pos) || !bounded(&normal) {
                    return None;
                }
                let n = interval::safe_normalize(&normal);
                let n = if back { interval::neg3(&n) } else { n };
                interval::model_shade(&pos, &n, o, f)
            }
            Shading::Flat | Shading::Gouraud => {
                let lights = corners.lights.as_ref()?;
                let pick = |k: usize| if back { lights[k].1 } else { lights[k].0 };
                if shading == Shading::Flat {
                    // The provoking vertex is the first.
                    pick(0)
                } else {
                    let parts = [pick(0), pick(1), pick(2)];
                    let lit = (
                        interpolate3(&parts.map(|l| l.0)),
                        interpolate3(&parts.map(|l| l.1)),
                    );
                    if !bounded(&lit.0) || !bounded(&lit.1) {
                        return None;
                    }
                    lit
                }
            }
        };
        let c = interval::model_color(&other, &diffuse, o.diffuse_color, &texel);
        color = Some(match color {
            None => c,
            Some(prev) => std::array::from_fn(|k| prev[k].hull(c[k])),
        });
    }
    let color = color?;
    let codes: Codes = if srgb_target {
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
        let encoded = interval::model_encode(&color, f);
        std::array::from_fn(|k| {
            if encoded[k].lo.is_nan() || encoded[k].hi.is_nan() {
                (0, 255)
            } else {
                interval::allowed_codes(encoded[k])
            }
        })
    };
    Some(codes)
}
