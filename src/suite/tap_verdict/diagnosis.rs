//! The diagnosis of a failing Phong pixel: the first of light 0's
//! intermediates, as the DIAG variant of `model.frag` writes them, that left
//! its interval ([`diagnose`]).

use glam::{DVec3, DVec4};

use super::covered::{sampled_lod, screen_triangle, taps_setup, triangle};
use crate::model::params::Shading;
use crate::model::scene::Prepared;
use crate::pixels::codes::rgba;
use crate::reference::interval::{self, Iv};
use crate::reference::model::{FrameU, ObjectU};
use crate::reference::texture::{sample, Precision, SampledTexture};
use crate::vulkan::offscreen::{Frame, Pixels};

/// Names, for each of `pixels`, the first of light 0's intermediates that
/// left its interval, from a frame rendered with
/// [`crate::model::render::Target::Diagnostics`] beside the taps frame (same
/// geometry and vertex shader, so the same fragment inputs). Phong pixels
/// only: flat and Gouraud evaluate the light in the vertex shader.
#[must_use]
pub fn diagnose(
    prepared: &Prepared,
    textures: &[SampledTexture],
    precision: Precision,
    taps: &Frame,
    diag: &Frame,
    pixels: &[(u32, u32)],
) -> Vec<String> {
    let at = |frame: &Frame, k: usize, i: usize| match frame.attachments.get(k) {
        Some(Pixels::Float(v)) => rgba(v, i),
        _ => DVec4::ZERO,
    };
    let f = FrameU::from_block(&prepared.frame);
    let mut out = Vec::new();
    for &(x, y) in pixels {
        let i = (y * taps.width + x) as usize;
        let (color, pos, normal, tex) = (
            at(taps, 1, i),
            at(taps, 2, i),
            at(taps, 3, i),
            at(taps, 4, i),
        );
        if pos.w == 0.0 || at(diag, 5, i).w != pos.w {
            continue;
        }
        let draw = color.w as usize;
        let (Some(d), Some(texture)) = (prepared.draws.get(draw), textures.get(draw)) else {
            continue;
        };
        if d.shading != Shading::Phong {
            continue;
        }
        let o = ObjectU::from_block(&d.block);
        let back = o.flags[1] != 0 && normal.w == 0.0;
        let pi = interval::point3;
        let mut n = interval::safe_normalize(&pi(normal.truncate()));
        if back {
            n = interval::neg3(&n);
        }
        let (other, diffuse, lz) = interval::model_shade_diagnosed(&pi(pos.truncate()), &n, &o, &f);
        // The same levels of detail as the verdict's.
        let primitive = pos.w as usize - 1;
        let Some(corners) = triangle(&prepared.meshes[d.mesh], primitive) else {
            continue;
        };
        let setup = taps_setup((taps.width, taps.height), precision);
        let screen = screen_triangle(&corners, &o, (draw, primitive), &setup);
        let uv = corners.map(|(_, _, uv)| uv);
        let Ok(lod) = sampled_lod(&screen, uv, texture, tex.z, (x, y), &setup, precision) else {
            out.push(format!(
                "({x}, {y}): textureQueryLod returned lod {}, which no sample may use here",
                tex.z
            ));
            continue;
        };
        let (t_lo, t_hi) = sample(
            &texture.levels,
            texture.filter,
            texture.wrap,
            tex.x,
            tex.y,
            lod,
            precision,
        );
        let texel: interval::Iv3 = std::array::from_fn(|k| Iv {
            lo: t_lo[k],
            hi: t_hi[k],
        });
        let colour = interval::model_color(&other, &diffuse, o.diffuse_color, &texel);
        let (dn, dl, dv, dh, dc) = (
            at(diag, 1, i),
            at(diag, 2, i),
            at(diag, 3, i),
            at(diag, 4, i),
            at(diag, 5, i),
        );
        let vector = |iv: &interval::Iv3, got: DVec3| (0..3).all(|k| iv[k].contains(got[k]));
        let show = |iv: &interval::Iv3| format!("{:?}", iv.map(|c| [c.lo, c.hi]));
        let checks: [(&str, bool, String, String); 9] = [
            ("normalize(normalInterp)", vector(&n, dn.truncate()), format!("{:?}", dn.truncate().to_array()), show(&n)),
            ("viewDir = normalize(-vertPos)", vector(&lz.view_dir, dv.truncate()), format!("{:?}", dv.truncate().to_array()), show(&lz.view_dir)),
            ("lightDir = normalize(lightPos - vertPos)", vector(&lz.light_dir, dl.truncate()), format!("{:?}", dl.truncate().to_array()), show(&lz.light_dir)),
            ("attenuation", lz.attenuation.contains(dh.w), dh.w.to_string(), format!("[{}, {}]", lz.attenuation.lo, lz.attenuation.hi)),
            ("lambertian = max(dot(lightDir, normal), 0)", lz.lambertian.contains(dn.w), dn.w.to_string(), format!("[{}, {}]", lz.lambertian.lo, lz.lambertian.hi)),
            ("halfDir = normalize(lightDir + viewDir)", vector(&lz.half_dir, dh.truncate()), format!("{:?}", dh.truncate().to_array()), show(&lz.half_dir)),
            ("specAngle = max(dot(halfDir, normal) | dot(reflect(-lightDir, normal), viewDir), 0)", lz.spec_angle.contains(dv.w), dv.w.to_string(), format!("[{}, {}]", lz.spec_angle.lo, lz.spec_angle.hi)),
            ("specular = pow(specAngle, exponent)", lz.specular.contains(dl.w), dl.w.to_string(), format!("[{}, {}]", lz.specular.lo, lz.specular.hi)),
            ("colorLinear", vector(&colour, dc.truncate()), format!("{:?}", dc.truncate().to_array()), show(&colour)),
        ];
        match checks.iter().find(|(_, inside, _, _)| !inside) {
            Some((op, _, got, allowed)) => out.push(format!("`{op}` at ({x}, {y}): got {got}, allowed {allowed}")),
            None => out.push(format!(
                "({x}, {y}): light 0's intermediates and colorLinear all inside their intervals; the fault is after them (the output encoding)"
            )),
        }
    }
    out
}
