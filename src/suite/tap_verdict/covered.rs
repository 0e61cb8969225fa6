//! One covered pixel: from the tapped draw and primitive, the triangle and
//! what its vertex stage makes of it ([`TriangleWork`], once per triangle),
//! the tapped inputs against their interpolation bounds, and what the
//! pixel's shading expects of its linear colour under both verdicts
//! ([`check_covered`]).

use std::collections::hash_map::Entry;
use std::collections::HashMap;

use glam::{DVec2, DVec3, DVec4};

use super::expect::{candidates, combine, Expect};
use super::gouraud::{gouraud_expect, gouraud_lights};
use super::interpolation::{barycentrics, interpolation_margin, normal_interpolation_margin};
use crate::mesh::Mesh;
use crate::model::params::Shading;
use crate::model::scene::Prepared;
use crate::reference::interval::{self, Iv, Iv3};
use crate::reference::lod::{sampled_range, scale_factor_range};
use crate::reference::model::{model_vert, safe_normalize, FrameU, Lit, ModelVertexOut, ObjectU};
use crate::reference::raster::{clip_position, PlaneRounding, ScreenTriangle, Setup};
use crate::reference::texture::{sample, Precision, SampledTexture};
use crate::shader_interface::texture::Filter;

/// The frame's draws as the reference sees them, for every pixel.
pub(super) struct DrawnFrame<'a> {
    /// The scene as drawn.
    pub(super) prepared: &'a Prepared,
    /// Each draw's object block.
    pub(super) objects: &'a [ObjectU],
    /// The frame block.
    pub(super) f: &'a FrameU,
    /// What each draw sampled.
    pub(super) textures: &'a [SampledTexture],
    /// The sampler's arithmetic.
    pub(super) precision: Precision,
    /// The framebuffer's size.
    pub(super) size: (u32, u32),
}

impl DrawnFrame<'_> {
    /// The framebuffer for the reference rasterizer.
    fn raster_setup(&self) -> Setup {
        taps_setup(self.size, self.precision)
    }
}

/// The framebuffer of a `size` taps frame for the reference rasterizer: the
/// taps are one sample per pixel.
pub(super) fn taps_setup(size: (u32, u32), precision: Precision) -> Setup {
    Setup {
        width: size.0,
        height: size.1,
        samples: 1,
        sub_pixel_bits: precision.sub_pixel_bits,
        snapping: precision.snapping,
    }
}

/// What the TAPS pipeline wrote at one pixel.
#[derive(Clone, Copy, Debug)]
pub(super) struct Tapped {
    /// `tapColorLinear` (w = draw index).
    pub(super) color: DVec4,
    /// `vertPos` (w = the triangle's index in the draw + 1, 0 where nothing was drawn).
    pub(super) pos: DVec4,
    /// `normalInterp` (w = `gl_FrontFacing`).
    pub(super) normal: DVec4,
    /// `texCoord` (z = the level of detail).
    pub(super) tex: DVec4,
}

/// The verdict on one covered pixel.
pub(super) struct Verdict {
    /// The draw's shading.
    pub(super) shading: Shading,
    /// The tapped draw.
    pub(super) draw: usize,
    /// Whether a branch was ambiguous and both sides were accepted.
    pub(super) ambiguous: bool,
    /// The relative bound's interval.
    pub(super) expect: Expect,
    /// How far outside `expect` the tapped colour is (≤ 1 passes).
    pub(super) margin: f64,
    /// How far outside their bounds the tapped inputs are (≤ 1 passes).
    pub(super) input_margin: f64,
    /// The inputs against their expectations, for a failure message.
    pub(super) input_reason: String,
    /// The inputs, for a failure message.
    pub(super) inputs: String,
    /// The interval of the linear colour every conforming implementation may
    /// compute (see [`interval`]).
    pub(super) interval_color: Iv3,
}

/// What the vertex stage makes of one triangle (for one side), computed once
/// per triangle rather than once per pixel.
pub(super) struct TriangleWork {
    corners: [(DVec3, DVec3, DVec2); 3],
    /// The triangle as the rasterizer sees it, for the level of detail.
    screen: ScreenTriangle,
    outs: [ModelVertexOut; 3],
    /// Flat and Gouraud: each corner's candidate lights and tolerance exponent.
    per_vertex: Vec<(Vec<Lit>, f64)>,
    /// Whether any corner's branch was ambiguous.
    ambiguous: bool,
    /// Flat and Gouraud: each corner's light as intervals.
    lights: Option<[(Iv3, Iv3); 3]>,
}

/// Each (draw, primitive, back) triangle's work, once.
pub(super) type TriangleCache = HashMap<(usize, usize, bool), TriangleWork>;

fn triangle_work(
    mesh: &Mesh,
    (draw, primitive): (usize, usize),
    back: bool,
    shading: Shading,
    o: &ObjectU,
    f: &FrameU,
    setup: &Setup,
) -> Result<TriangleWork, String> {
    let corners = triangle(mesh, primitive)
        .ok_or_else(|| format!("primitive {primitive} is not a triangle of its mesh"))?;
    let outs = corners.map(|(p, n, uv)| model_vert(p, n, uv, o, f, shading));
    let screen = screen_triangle(&corners, o, (draw, primitive), setup);
    let (mut per_vertex, mut ambiguous, mut lights) = (Vec::new(), false, None);
    if shading != Shading::Phong {
        per_vertex = outs
            .iter()
            .map(|v| {
                let nn = safe_normalize(v.normal_interp);
                let (c, e, amb) = candidates(v.vert_pos, if back { -nn } else { nn }, o, f);
                ambiguous |= amb;
                (c, e)
            })
            .collect();
        // The interval verdict: the vertex shader's light at each corner as
        // intervals (its matrix products included).
        lights = Some(corners.map(|(p, n, _)| {
            let (_, front_lit, back_lit) = interval::model_vert(p, n, o, f);
            if back {
                back_lit
            } else {
                front_lit
            }
        }));
    }
    Ok(TriangleWork {
        corners,
        screen,
        outs,
        per_vertex,
        ambiguous,
        lights,
    })
}

/// The three (position, normal, texture coordinate) corners of triangle `primitive`.
pub(super) fn triangle(mesh: &Mesh, primitive: usize) -> Option<[(DVec3, DVec3, DVec2); 3]> {
    let idx = mesh.indices.get(3 * primitive..3 * primitive + 3)?;
    let corner = |k: usize| {
        let v = mesh.vertices.get(idx[k] as usize)?;
        Some((
            DVec3::from(v.position.map(f64::from)),
            DVec3::from(v.normal.map(f64::from)),
            DVec2::from(v.tex_coord.map(f64::from)),
        ))
    };
    Some([corner(0)?, corner(1)?, corner(2)?])
}

/// What one shading expects of a pixel's linear colour.
struct ShadingExpectation {
    /// The relative bound's interval.
    expect: Expect,
    /// The interval verdict's.
    interval_color: Iv3,
    /// Whether a branch was ambiguous.
    ambiguous: bool,
}

/// The verdict on the covered pixel `pixel` with taps `tapped`: its
/// triangle, its inputs, its texel, and what its shading expects.
pub(super) fn check_covered(
    drawn: &DrawnFrame,
    cache: &mut TriangleCache,
    pixel: (u32, u32),
    tapped: &Tapped,
) -> Result<Verdict, String> {
    let draw = tapped.color.w as usize;
    let primitive = tapped.pos.w as usize - 1;
    let front = tapped.normal.w != 0.0;
    let (Some(d), Some(o), Some(texture)) = (
        drawn.prepared.draws.get(draw),
        drawn.objects.get(draw),
        drawn.textures.get(draw),
    ) else {
        return Err(format!("tapped draw index {draw} does not exist"));
    };
    let mesh = &drawn.prepared.meshes[d.mesh];
    let back = o.flags[1] != 0 && !front;
    let shading = d.shading;
    let work = match cache.entry((draw, primitive, back)) {
        Entry::Occupied(e) => e.into_mut(),
        Entry::Vacant(e) => e.insert(triangle_work(
            mesh,
            (draw, primitive),
            back,
            shading,
            o,
            drawn.f,
            &drawn.raster_setup(),
        )?),
    };
    let vert_pos = tapped.pos.truncate();
    let raster = PlaneRounding::new(
        &work.outs.map(|v| v.gl_position),
        drawn.size.0,
        drawn.size.1,
        DVec2::new(f64::from(pixel.0) + 0.5, f64::from(pixel.1) + 0.5),
    );
    let (input_margin, input_reason) =
        check_inputs(work, o, shading, tapped, &raster, (draw, primitive))?;
    let lod = sampled_lod(
        &work.screen,
        work.corners.map(|(_, _, uv)| uv),
        texture,
        tapped.tex.z,
        pixel,
        &drawn.raster_setup(),
        drawn.precision,
    )?;
    let (t_lo, t_hi) = sample(
        &texture.levels,
        texture.filter,
        texture.wrap,
        tapped.tex.x,
        tapped.tex.y,
        lod,
        drawn.precision,
    );
    let texel = (t_lo.truncate(), t_hi.truncate());
    let expected = match shading {
        Shading::Phong => {
            phong_expected(vert_pos, tapped.normal.truncate(), back, o, drawn.f, texel)
        }
        Shading::Flat => flat_expected(work, o, texel)?,
        Shading::Gouraud => gouraud_expected(vert_pos, work, o, texel, &raster)?,
    };
    let margin = expected.expect.margin(tapped.color.truncate());
    let inputs = format!(
        "triangle {primitive}, vertPos {:?}, normalInterp {:?}, texCoord {:?}, queried lod {} (sampled lod {:.5}..{:.5}), front {front}",
        vert_pos.to_array(),
        tapped.normal.truncate().to_array(),
        [tapped.tex.x, tapped.tex.y],
        tapped.tex.z,
        lod.0,
        lod.1
    );
    Ok(Verdict {
        shading,
        draw,
        ambiguous: expected.ambiguous,
        expect: expected.expect,
        margin,
        input_margin,
        input_reason,
        inputs,
        interval_color: expected.interval_color,
    })
}

/// `primitive` of `draw` as the rasterizer sees it, for the level of detail.
pub(super) fn screen_triangle(
    corners: &[(DVec3, DVec3, DVec2); 3],
    o: &ObjectU,
    (draw, primitive): (usize, usize),
    setup: &Setup,
) -> ScreenTriangle {
    let clip = corners.map(|(p, _, _)| o.projection * o.modelview * p.extend(1.0));
    let clip_iv = corners.map(|(p, _, _)| clip_position(&o.projection, &o.modelview, p));
    // The orientation does not matter to interpolation.
    ScreenTriangle::new(draw, primitive, clip, clip_iv, setup, true)
}

/// The levels of detail the sample may have used at `pixel` of `screen`
/// (corners' coordinates `tex`) where `textureQueryLod` returned `query`
/// ([`sampled_range`]); an error where the query itself returned a λ the
/// spec does not allow there.
pub(super) fn sampled_lod(
    screen: &ScreenTriangle,
    tex: [DVec2; 3],
    texture: &SampledTexture,
    query: f64,
    pixel: (u32, u32),
    setup: &Setup,
    precision: Precision,
) -> Result<(f64, f64), String> {
    // Only a trilinear sampler has levels to choose between.
    let mipmapped = texture.filter == Filter::Trilinear && texture.levels.len() > 1;
    let (Some(base), true) = (texture.levels.first(), mipmapped) else {
        return Ok((query, query));
    };
    let centre = DVec2::new(f64::from(pixel.0) + 0.5, f64::from(pixel.1) + 0.5);
    let scale = scale_factor_range(screen, tex, (base.width, base.height), centre, setup);
    let last = (texture.levels.len() - 1) as f64;
    sampled_range(query, scale, last, precision).ok_or_else(|| {
        format!(
            "textureQueryLod returned lod {query}, but the spec's scale factor allows \
             {:.5}..{:.5} here (± 2^-mipmapPrecisionBits, clamped to 0..={last}): \
             the query does not return a level of detail a sample may use",
            scale.0, scale.1
        )
    })
}

/// The tapped inputs against the reference vertex shader interpolated with
/// the barycentrics of the tapped `vertPos`: `texCoord`, and Phong's
/// `normalInterp`. Returns the larger margin and the message that shows both.
fn check_inputs(
    work: &TriangleWork,
    o: &ObjectU,
    shading: Shading,
    tapped: &Tapped,
    raster: &PlaneRounding,
    (draw, primitive): (usize, usize),
) -> Result<(f64, String), String> {
    let (vert_pos, tap_tex, tap_normal) = (tapped.pos.truncate(), tapped.tex, tapped.normal);
    let outs = &work.outs;
    let positions = outs.map(|v| v.vert_pos);
    let tap_uv = DVec3::new(tap_tex.x, tap_tex.y, 0.0);
    let (uv_margin, uv_expected) = interpolation_margin(
        tap_uv,
        vert_pos,
        &positions,
        &outs.map(|v| v.tex_coord.extend(0.0)),
        raster,
    )?;
    let (normal_margin, normal_expected) = match shading {
        Shading::Phong => normal_interpolation_margin(
            tap_normal.truncate(),
            vert_pos,
            &positions,
            &outs.map(|v| v.normal_interp),
            o.normal_mat,
            &work.corners.map(|(_, n, _)| n),
            raster,
        )?,
        // The vertex stage's normal is not interpolated into the light.
        Shading::Flat | Shading::Gouraud => (0.0, DVec3::ZERO),
    };
    let input_reason = format!(
        "texCoord {:?} vs interpolated {:?} ({uv_margin:.3} of its bound), normalInterp {:?} vs {:?} \
         ({normal_margin:.3}); draw {draw}, triangle {primitive}",
        [tap_tex.x, tap_tex.y],
        [uv_expected.x, uv_expected.y],
        tap_normal.truncate().to_array(),
        normal_expected.to_array()
    );
    Ok((uv_margin.max(normal_margin), input_reason))
}

/// Phong: the reference `shade()` at the tapped `vertPos` and
/// `normalInterp` (flipped for a two-sided back face), and its interval twin
/// on the same exact inputs.
fn phong_expected(
    vert_pos: DVec3,
    tap_normal: DVec3,
    back: bool,
    o: &ObjectU,
    f: &FrameU,
    texel: (DVec3, DVec3),
) -> ShadingExpectation {
    let n = safe_normalize(tap_normal);
    let (lits, exponent, ambiguous) = candidates(vert_pos, if back { -n } else { n }, o, f);
    // The interval verdict on the same exact inputs.
    let mut n_iv = interval::safe_normalize(&interval::point3(tap_normal));
    if back {
        n_iv = interval::neg3(&n_iv);
    }
    let pos_iv = interval::point3(vert_pos);
    let (other, diffuse) = interval::model_shade(&pos_iv, &n_iv, o, f);
    ShadingExpectation {
        expect: combine(&lits, o.diffuse_color, texel, exponent),
        interval_color: interval::model_color(
            &other,
            &diffuse,
            o.diffuse_color,
            &texel_interval(texel),
        ),
        ambiguous,
    }
}

/// Flat: the light of the triangle's provoking (first) vertex, the same for
/// every pixel of it.
fn flat_expected(
    work: &TriangleWork,
    o: &ObjectU,
    texel: (DVec3, DVec3),
) -> Result<ShadingExpectation, String> {
    let lights = vertex_lights(work)?;
    let (other, diffuse) = &lights[0];
    let (lits, e) = &work.per_vertex[0];
    Ok(ShadingExpectation {
        expect: combine(lits, o.diffuse_color, texel, *e),
        interval_color: interval::model_color(
            other,
            diffuse,
            o.diffuse_color,
            &texel_interval(texel),
        ),
        ambiguous: work.ambiguous,
    })
}

/// Gouraud: the vertex lights interpolated with the barycentrics of the
/// tapped `vertPos` ([`super::gouraud`]).
fn gouraud_expected(
    vert_pos: DVec3,
    work: &TriangleWork,
    o: &ObjectU,
    texel: (DVec3, DVec3),
    raster: &PlaneRounding,
) -> Result<ShadingExpectation, String> {
    let lights = vertex_lights(work)?;
    let positions = work.outs.map(|v| v.vert_pos);
    let (lambda, dlambda) = barycentrics(vert_pos, &positions, raster)?;
    let (other, diffuse) = gouraud_lights(lambda, dlambda, &lights, raster);
    let interval_color =
        interval::model_color(&other, &diffuse, o.diffuse_color, &texel_interval(texel));
    Ok(ShadingExpectation {
        expect: gouraud_expect(
            vert_pos,
            &positions,
            &work.per_vertex,
            o.diffuse_color,
            texel,
            raster,
        )?,
        interval_color,
        ambiguous: work.ambiguous,
    })
}

/// Flat and Gouraud: each corner's light as intervals.
fn vertex_lights(work: &TriangleWork) -> Result<[(Iv3, Iv3); 3], String> {
    work.lights
        .ok_or_else(|| "no vertex lights for a flat or Gouraud triangle".into())
}

/// The texel range as intervals.
fn texel_interval(texel: (DVec3, DVec3)) -> Iv3 {
    std::array::from_fn(|k| Iv {
        lo: texel.0[k],
        hi: texel.1[k],
    })
}
