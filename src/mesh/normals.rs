//! Vertex normals from the faces: flat (one per triangle), creased (smooth
//! within an angle), and the smooth fill the OBJ reader gives vertices whose
//! file has no normal. All are area-weighted sums of `e1 × e2`, in f64.

use glam::DVec3;

use super::{Mesh, Vertex, FALLBACK_NORMAL, TINY_LENGTH};

impl Mesh {
    /// Same geometry with every triangle's three vertices un-shared and given
    /// the true face normal (normalised cross product of the edges, in f64);
    /// zero-area triangles are dropped. This is the lecture's "flat shading"
    /// by geometry.
    ///
    /// Triangles with an index outside `vertices` (the fields are public, so
    /// such a mesh can exist) are dropped too, as are any beyond what `u32`
    /// indices can reach.
    #[must_use]
    pub fn with_flat_normals(&self) -> Mesh {
        let mut vertices = Vec::with_capacity(self.indices.len());
        let mut indices = Vec::with_capacity(self.indices.len());
        for triangle in self.indices.chunks_exact(3) {
            let Some(corners) = self.corners(triangle) else {
                continue;
            };
            let Some(normal) = face_normal(corners.map(|c| c.position)) else {
                continue;
            };
            let Ok(first) = u32::try_from(vertices.len()) else {
                break;
            };
            if first.checked_add(2).is_none() {
                break;
            }
            vertices.extend(corners.map(|corner| Vertex {
                normal: normal.as_vec3().to_array(),
                ..corner
            }));
            indices.extend([first, first + 1, first + 2]);
        }
        Mesh { vertices, indices }
    }

    /// The same triangles with vertex normals recomputed from the faces, the
    /// lecture's "corner cases": at each corner, the area-weighted average of
    /// the faces around the corner's position whose normals lie within
    /// `crease_degrees` of this face's. A cube with a 30° crease keeps its
    /// sharp edges (3 normals per corner), a sphere stays smooth (its
    /// neighbouring faces differ by a few degrees); 180° smooths everything.
    ///
    /// Positions are matched exactly (bit for bit), so an OBJ whose faces
    /// share vertices by index or by value is treated alike. Zero-area faces
    /// add nothing; a corner with no usable neighbour gets its own face's
    /// normal, or [`FALLBACK_NORMAL`] if that face has no area either.
    /// Corners that end up identical are shared again.
    #[must_use]
    pub fn with_crease_normals(&self, crease_degrees: f64) -> Mesh {
        let cos_crease = crease_degrees.clamp(0.0, 180.0).to_radians().cos();
        let triangles: Vec<[Vertex; 3]> = self
            .indices
            .chunks_exact(3)
            .filter_map(|t| self.corners(t))
            .collect();
        let key = |v: &Vertex| v.position.map(f32::to_bits);
        // Faces around each position: (area-weighted normal, unit normal).
        let mut around: std::collections::HashMap<[u32; 3], Vec<(DVec3, Option<DVec3>)>> =
            std::collections::HashMap::new();
        let faces: Vec<(DVec3, Option<DVec3>)> = triangles
            .iter()
            .map(|t| {
                let positions = t.map(|c| c.position);
                (face_cross(positions), face_normal(positions))
            })
            .collect();
        for (t, face) in triangles.iter().zip(&faces) {
            for corner in t {
                around.entry(key(corner)).or_default().push(*face);
            }
        }
        let mut vertices: Vec<Vertex> = Vec::new();
        let mut shared: std::collections::HashMap<[u32; 8], u32> = std::collections::HashMap::new();
        let mut indices = Vec::with_capacity(triangles.len() * 3);
        for (t, (_, unit)) in triangles.iter().zip(&faces) {
            for corner in t {
                let sum: DVec3 = match unit {
                    Some(own) => around[&key(corner)]
                        .iter()
                        .filter(|(_, other)| other.is_some_and(|o| o.dot(*own) >= cos_crease))
                        .map(|(cross, _)| *cross)
                        .sum(),
                    None => DVec3::ZERO,
                };
                let normal = if sum.length() > TINY_LENGTH {
                    sum.normalize()
                } else {
                    unit.unwrap_or(DVec3::from(FALLBACK_NORMAL.map(f64::from)))
                };
                let vertex = Vertex {
                    normal: normal.as_vec3().to_array(),
                    ..*corner
                };
                let bits = [
                    vertex.position[0].to_bits(),
                    vertex.position[1].to_bits(),
                    vertex.position[2].to_bits(),
                    vertex.tex_coord[0].to_bits(),
                    vertex.tex_coord[1].to_bits(),
                    vertex.normal[0].to_bits(),
                    vertex.normal[1].to_bits(),
                    vertex.normal[2].to_bits(),
                ];
                let Ok(next) = u32::try_from(vertices.len()) else {
                    return Mesh { vertices, indices };
                };
                let index = *shared.entry(bits).or_insert_with(|| {
                    vertices.push(vertex);
                    next
                });
                indices.push(index);
            }
        }
        Mesh { vertices, indices }
    }

    /// Gives each vertex flagged in `needs` its area-weighted smooth normal.
    pub(super) fn fill_smooth_normals(&mut self, needs: &[bool]) {
        let mut sums = vec![DVec3::ZERO; self.vertices.len()];
        for triangle in self.indices.chunks_exact(3) {
            let Some(corners) = self.corners(triangle) else {
                continue;
            };
            let cross = face_cross(corners.map(|c| c.position));
            for &index in triangle {
                if let Some(sum) = sums.get_mut(index as usize) {
                    *sum += cross;
                }
            }
        }
        for ((vertex, sum), &needed) in self.vertices.iter_mut().zip(sums).zip(needs) {
            if needed {
                let length = sum.length();
                vertex.normal = if length > TINY_LENGTH {
                    (sum / length).as_vec3().to_array()
                } else {
                    FALLBACK_NORMAL
                };
            }
        }
    }
}

/// `e1 × e2` of a triangle, un-normalised: its length is twice the area.
pub(super) fn face_cross(positions: [[f32; 3]; 3]) -> DVec3 {
    let [a, b, c] = positions.map(|p| DVec3::from(glam::Vec3::from(p)));
    (b - a).cross(c - a)
}

/// The unit normal of a triangle, or `None` if it has no area.
pub(super) fn face_normal(positions: [[f32; 3]; 3]) -> Option<DVec3> {
    let cross = face_cross(positions);
    let length = cross.length();
    // Written so that a NaN length also lands in `None`.
    (length > TINY_LENGTH).then(|| cross / length)
}
