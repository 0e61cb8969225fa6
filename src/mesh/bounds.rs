//! Where a mesh is and how big: its bounding sphere, and the mesh fitted into
//! the unit sphere.

use glam::DVec3;

use super::{Mesh, Vertex};

impl Mesh {
    /// A sphere holding every vertex: the centre of the bounding box and the
    /// largest distance from it, in object space. An empty mesh gives radius 0.
    #[must_use]
    pub fn bounding_sphere(&self) -> (glam::DVec3, f64) {
        let point = |v: &Vertex| glam::DVec3::from(v.position.map(f64::from));
        let (lo, hi) = self.vertices.iter().fold(
            (
                glam::DVec3::splat(f64::INFINITY),
                glam::DVec3::splat(f64::NEG_INFINITY),
            ),
            |(lo, hi), v| (lo.min(point(v)), hi.max(point(v))),
        );
        if self.vertices.is_empty() {
            return (glam::DVec3::ZERO, 0.0);
        }
        let centre = (lo + hi) * 0.5;
        let radius = self
            .vertices
            .iter()
            .map(|v| (point(v) - centre).length())
            .fold(0.0, f64::max);
        (centre, radius)
    }

    /// The same mesh moved and uniformly scaled so that its bounding box is
    /// centred on the origin and every vertex lies within radius 1: the frame
    /// the default camera at (0, 0, 3) shows whole, whatever units the file
    /// was written in. A uniform positive scale and a translation leave
    /// normals unchanged. A mesh whose vertices all coincide is returned as is.
    #[must_use]
    pub fn fitted_to_unit_sphere(&self) -> Mesh {
        let mut fitted = self.clone();
        fitted.fit_to_unit_sphere();
        fitted
    }

    /// [`Mesh::fitted_to_unit_sphere`] in place, with no copy of the mesh.
    pub fn fit_to_unit_sphere(&mut self) {
        let (centre, radius) = self.bounding_sphere();
        if !(radius > 0.0 && radius.is_finite() && centre.is_finite()) {
            return;
        }
        for v in &mut self.vertices {
            let p = DVec3::from(v.position.map(f64::from));
            v.position = ((p - centre) / radius).as_vec3().to_array();
        }
    }

    /// The mesh moved by `−centre` and scaled by `1 / radius`: the fit of a
    /// whole model applied to one of its parts. A radius that is not
    /// positive and finite returns the mesh as is.
    #[must_use]
    pub fn fitted_by(&self, centre: DVec3, radius: f64) -> Mesh {
        if !(radius > 0.0 && radius.is_finite() && centre.is_finite()) {
            return self.clone();
        }
        let position = |v: &Vertex| DVec3::from(v.position.map(f64::from));
        let vertices = self
            .vertices
            .iter()
            .map(|v| Vertex {
                position: ((position(v) - centre) / radius).as_vec3().to_array(),
                ..*v
            })
            .collect();
        Mesh {
            vertices,
            indices: self.indices.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use crate::mesh::Mesh;

    #[test]
    fn fitting_in_place_is_fitting_by_the_bounding_sphere() {
        let mesh = Mesh::uv_sphere(6, 9)
            .unwrap()
            .fitted_by(DVec3::new(-3.0, 2.0, 0.5), 0.25);
        let (centre, radius) = mesh.bounding_sphere();
        let mut fitted = mesh.clone();
        fitted.fit_to_unit_sphere();
        assert_eq!(fitted, mesh.fitted_by(centre, radius));
    }

    #[test]
    fn fitting_centres_and_scales_into_the_unit_sphere() {
        let mut mesh = Mesh::cube();
        for v in &mut mesh.vertices {
            v.position = [
                v.position[0] * 500.0 + 1000.0,
                v.position[1] * 100.0,
                v.position[2] - 7.0,
            ];
        }
        let fitted = mesh.fitted_to_unit_sphere();
        let radius = fitted
            .vertices
            .iter()
            .map(|v| DVec3::from(v.position.map(f64::from)).length())
            .fold(0.0, f64::max);
        assert!((radius - 1.0).abs() < 1e-6, "farthest vertex at {radius}");
        let centre = fitted
            .vertices
            .iter()
            .map(|v| DVec3::from(v.position.map(f64::from)))
            .sum::<DVec3>()
            / fitted.vertices.len() as f64;
        assert!(centre.length() < 1e-6, "centre {centre}");
        assert_eq!(fitted.indices, mesh.indices);
        assert!(fitted
            .vertices
            .iter()
            .zip(&mesh.vertices)
            .all(|(a, b)| a.normal == b.normal));
    }
}
