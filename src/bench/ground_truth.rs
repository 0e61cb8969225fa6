//! The exact answer: every pixel centre's ray cast in f64 at the exact
//! surface (the unit sphere, or the tilted square), and the model evaluated
//! there ([`crate::reference::model::shade`]). Tessellation, interpolation,
//! MSAA and the GPU's arithmetic are what the bench's error measures against
//! it.

use glam::{DMat4, DVec3, DVec4};

use crate::error::Result;
use crate::model::params::{Shading, Transfer};
use crate::reference::model::{encode, shade, srgb_encode, FrameU, ObjectU};

use super::config::{scene, Config, Program, Shape};

/// The exact encoded colour (0..1 per channel) at every pixel centre whose
/// ray hits the exact surface, row 0 at the top.
pub fn ground_truth(config: &Config) -> Result<Vec<Option<DVec3>>> {
    let mut scene = scene(config)?;
    // The local viewer and every light, culled or not: the exact answer.
    scene.camera.infinite_viewer = false;
    let prepared = scene.prepare_with(false, false)?;
    let f = FrameU::from_block(&prepared.frame);
    let o = ObjectU::from_block(&prepared.draws[0].block);
    let (w, h) = (scene.width, scene.height);
    let view = scene.camera.view();
    let modelview = view * scene.objects[0].transform.matrix();
    let inverse = scene
        .camera
        .projection(f64::from(w) / f64::from(h))
        .inverse();
    let unproject = |x: f64, y: f64, z: f64| {
        let p = inverse * DVec4::new(x, y, z, 1.0);
        p.truncate() / p.w
    };
    let mut out = Vec::with_capacity((w * h) as usize);
    for py in 0..h {
        for px in 0..w {
            let ndc_x = (f64::from(px) + 0.5) / f64::from(w) * 2.0 - 1.0;
            let ndc_y = (f64::from(py) + 0.5) / f64::from(h) * 2.0 - 1.0;
            let (near, far) = (unproject(ndc_x, ndc_y, 0.0), unproject(ndc_x, ndc_y, 1.0));
            let d = (far - near).normalize();
            out.push(hit(config.shape, &modelview, near, d).map(|(p, n)| {
                let (lit, _) = shade(p, n, &o, &f, None);
                let linear = lit.color_linear(o.diffuse_color, DVec3::ONE);
                if config.transfer == Transfer::SrgbTarget {
                    DVec3::from_array(linear.to_array().map(srgb_encode))
                } else {
                    encode(linear, &f)
                }
            }));
        }
    }
    Ok(out)
}

/// Where the ray `origin + t·d` (view space) first meets the exact surface,
/// and the unit normal there.
fn hit(shape: Shape, modelview: &DMat4, origin: DVec3, d: DVec3) -> Option<(DVec3, DVec3)> {
    match shape {
        Shape::Sphere => {
            let c = modelview.transform_point3(DVec3::ZERO);
            let oc = origin - c;
            let b = oc.dot(d);
            let disc = b * b - (oc.length_squared() - 1.0);
            if disc < 0.0 {
                return None;
            }
            let t = -b - disc.sqrt();
            (t > 0.0).then(|| {
                let p = origin + t * d;
                (p, (p - c).normalize())
            })
        }
        Shape::Plane => {
            let c = modelview.transform_point3(DVec3::ZERO);
            let n = modelview.transform_vector3(DVec3::Z).normalize();
            let denom = n.dot(d);
            if denom.abs() < 1e-12 {
                return None;
            }
            let t = n.dot(c - origin) / denom;
            let p = origin + t * d;
            let local = modelview.inverse().transform_point3(p);
            (t > 0.0 && local.x.abs() <= 1.0 && local.y.abs() <= 1.0).then_some((p, n))
        }
    }
}

/// The ground truths computed so far in one run, one per surface, model and
/// resolution: the configurations that differ only in how they approximate
/// the surface share one.
#[derive(Default)]
pub struct GroundTruths {
    /// Each truth under the configuration that stands for its class.
    truths: Vec<(Config, Vec<Option<DVec3>>)>,
}

impl GroundTruths {
    /// The ground truth of `config`, computed at the first configuration of
    /// its class.
    pub fn of(&mut self, config: &Config) -> Result<&[Option<DVec3>]> {
        // The truth depends on the surface, the model and the resolution only.
        let key = Config {
            program: Program::Model,
            shading: Shading::Phong,
            tessellation: (0, 0),
            msaa: 1,
            cull: false,
            generic: false,
            infinite_viewer: false,
            ..*config
        };
        let at = match self.truths.iter().position(|(c, _)| *c == key) {
            Some(at) => at,
            None => {
                self.truths.push((key, ground_truth(config)?));
                self.truths.len() - 1
            }
        };
        Ok(&self.truths[at].1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ground_truth_sees_the_sphere_where_it_is() {
        let config = Config {
            tessellation: (8, 16),
            size: 64,
            ..Config::BASE
        };
        let truth = ground_truth(&config).unwrap();
        // The centre hits, the corner misses; the unit sphere at distance 3
        // with a 45° field of view spans 2·asin(1/3)/45° of the height.
        assert!(truth[32 * 64 + 32].is_some());
        assert!(truth[0].is_none());
        let across = (0..64).filter(|x| truth[32 * 64 + x].is_some()).count() as f64;
        let expected = 64.0 * (1.0f64 / 3.0).asin().tan() / 22.5f64.to_radians().tan();
        assert!((across - expected).abs() <= 2.0, "{across} vs {expected}");
        // The plane: the tilted square covers the centre.
        let plane = ground_truth(&Config {
            shape: Shape::Plane,
            ..config
        })
        .unwrap();
        assert!(plane[32 * 64 + 32].is_some());
    }
}
