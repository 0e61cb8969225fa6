//! The vertex stage of every triangle the GPU draws: its screen triangle
//! for the reference rasterizer and its corners as the vertex shader leaves
//! them, in intervals ([`set_up`]).

use glam::{DVec2, DVec3};

use crate::model::params::Shading;
use crate::model::scene::Prepared;
use crate::reference::interval::conditioning::{self, Cause};
use crate::reference::interval::{self, Iv3};
use crate::reference::model::{FrameU, ObjectU};
use crate::reference::raster::{clip_position, ScreenTriangle, Setup};

/// A vertex's (front, back) light parts (`other`, `diffuse`) as intervals.
type SideLights = ((Iv3, Iv3), (Iv3, Iv3));

/// The corners of one triangle as the vertex shader leaves them.
pub(super) struct Corners {
    /// `vertPos` (interval: the f32 matrix product and divide).
    pub(super) vert_pos: [Iv3; 3],
    /// `normalInterp`.
    pub(super) normal: [Iv3; 3],
    /// `texCoord` (copied exactly).
    pub(super) tex: [DVec2; 3],
    /// Flat and Gouraud: the front and back light, as intervals.
    pub(super) lights: Option<[SideLights; 3]>,
    /// Flat and Gouraud: the places the vertex stage's lighting is
    /// ill-conditioned at these corners ([`conditioning`]).
    pub(super) light_causes: Vec<Cause>,
}

/// Every triangle the GPU draws, with its corners as the vertex shader
/// leaves them (back faces culled where the orientation is certain).
pub(super) fn set_up(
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
            let (lights, light_causes) = if d.shading == Shading::Phong {
                (None, Vec::new())
            } else {
                let (lights, causes) = conditioning::recording(|| {
                    [0, 1, 2].map(|k| {
                        let (_, front, back) = interval::model_vert(p[k], n[k], o, f);
                        (front, back)
                    })
                });
                (Some(lights), causes)
            };
            let tex = v.map(|v| DVec2::from(v.tex_coord.map(f64::from)));
            triangles.push((
                t,
                Corners {
                    vert_pos,
                    normal,
                    tex,
                    lights,
                    light_causes,
                },
            ));
        }
    }

    triangles
}
