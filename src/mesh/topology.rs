//! Whether a mesh is closed: welded by position, every edge shared by two
//! triangles, once each way. `crate::visibility::culling` culls the back faces
//! of a closed mesh seen from outside.

use super::Mesh;

/// An edge of a triangle between welded vertices: `(lo, hi, forward)`, the
/// lower and the higher id, and whether the triangle runs it `lo → hi`.
type Edge = (u32, u32, bool);

impl Mesh {
    /// Whether the mesh is closed: with vertices welded by position, every
    /// edge of a triangle of non-zero area is shared by exactly two such
    /// triangles, once in each direction (consistently wound, no boundary).
    /// UV spheres duplicate their seam and pole vertices and have zero-area
    /// pole triangles, hence the welding and the skipping.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        // A hash map for the weld and a counting sort for the edges, both
        // linear: this runs at the first render of a mesh seen from outside.
        let (welded, ids) = self.welded_by_position();
        let Some(edges) = self.directed_edges(&welded) else {
            return false;
        };
        !edges.is_empty() && every_edge_once_each_way(&edges, ids)
    }

    /// Each vertex's id after welding, in `0..ids`, and `ids`: vertices whose
    /// positions round to one point share an id (the first such vertex's
    /// place in a hash map: one pass, linear in the mesh).
    fn welded_by_position(&self) -> (Vec<u32>, usize) {
        // Welded on a grid of 2⁻²⁰ of the mesh's size: a seam vertex computed
        // from angle 2π is a rounding away from the one from angle 0, and a
        // pole may be at −0 or +0.
        let (centre, radius) = self.bounding_sphere();
        let step = radius.max(f64::MIN_POSITIVE) * 2f64.powi(-20);
        // Fixed seeds: the ids are the same on every run (they are only
        // compared with each other, but a reproducible run is easier to debug).
        let state = ahash::RandomState::with_seeds(1, 2, 3, 4);
        let mut ids: std::collections::HashMap<u64, u32, _> =
            std::collections::HashMap::with_capacity_and_hasher(self.vertices.len(), state);
        // Every coordinate lies within the radius of the bounding sphere's
        // centre, so within ±2²⁰ steps of it (rounding adds at most one):
        // offset by 2²¹, each fits in 22 bits, and the three make one 64-bit
        // key, hashed in a few instructions.
        let welded = self
            .vertices
            .iter()
            .map(|v| {
                let grid = v
                    .position
                    .map(f64::from)
                    .iter()
                    .zip(centre.to_array())
                    .map(|(c, o)| ((c - o) / step).round() as i64 + (1 << 21))
                    .fold(0u64, |key, g| (key << 22) | (g as u64 & ((1 << 22) - 1)));
                let next = ids.len() as u32;
                *ids.entry(grid).or_insert(next)
            })
            .collect();
        (welded, ids.len())
    }

    /// The edges of the triangles of non-zero area, between welded vertices;
    /// `None` if an index is out of range or such a triangle has an edge
    /// welded shut, either of which leaves the mesh not closed.
    fn directed_edges(&self, welded: &[u32]) -> Option<Vec<Edge>> {
        let n = self.vertices.len();
        let mut edges: Vec<Edge> = Vec::with_capacity(self.indices.len());
        for t in self.indices.chunks_exact(3) {
            if t.iter().any(|&i| i as usize >= n) {
                return None;
            }
            let w = [t[0], t[1], t[2]].map(|i| welded[i as usize]);
            let p = [t[0], t[1], t[2]]
                .map(|i| glam::DVec3::from(self.vertices[i as usize].position.map(f64::from)));
            if (p[1] - p[0]).cross(p[2] - p[0]).length_squared() == 0.0 {
                continue;
            }
            for k in 0..3 {
                let (a, b) = (w[k], w[(k + 1) % 3]);
                if a == b {
                    return None;
                }
                edges.push((a.min(b), a.max(b), a < b));
            }
        }
        Some(edges)
    }
}

/// Whether every edge, between welded ids `0..ids`, is there exactly twice:
/// once each way.
fn every_edge_once_each_way(edges: &[Edge], ids: usize) -> bool {
    // Bucketed by lo (a counting sort): then each bucket is a vertex's few
    // edges.
    let mut start = vec![0usize; ids + 1];
    for &(lo, _, _) in edges {
        start[lo as usize + 1] += 1;
    }
    for v in 1..start.len() {
        start[v] += start[v - 1];
    }
    let mut fill = start.clone();
    let mut bucketed = vec![(0u32, false); edges.len()];
    for &(lo, hi, forward) in edges {
        bucketed[fill[lo as usize]] = (hi, forward);
        fill[lo as usize] += 1;
    }
    // Within each bucket (a vertex's few edges, about six on a triangle
    // mesh), every edge must be there exactly twice: once each way. Counted
    // in place, with no sort: quadratic in a bucket of six is a few dozen
    // comparisons.
    start.windows(2).all(|range| {
        let bucket = &bucketed[range[0]..range[1]];
        bucket.iter().all(|&(hi, _)| {
            let (mut forward, mut backward) = (0, 0);
            for &(h, f) in bucket {
                if h == hi {
                    if f {
                        forward += 1;
                    } else {
                        backward += 1;
                    }
                }
            }
            forward == 1 && backward == 1
        })
    })
}

#[cfg(test)]
mod tests {
    use crate::mesh::Mesh;

    #[test]
    fn spheres_and_cubes_are_closed_grids_are_not() {
        assert!(Mesh::uv_sphere(8, 16).unwrap().is_closed());
        assert!(Mesh::uv_sphere(2, 3).unwrap().is_closed());
        assert!(Mesh::cube().is_closed());
        assert!(!Mesh::grid(4).unwrap().is_closed());
        // Far from the origin and tiny: the weld's key is relative to the
        // mesh's own centre and size.
        let far = Mesh::uv_sphere(8, 16)
            .unwrap()
            .fitted_by(glam::DVec3::new(-4.0e4, 2.5e4, 1.0e4), 1.0e-4);
        assert!(far.is_closed());
        // A sphere with one triangle removed has a hole.
        let mut open = Mesh::uv_sphere(8, 16).unwrap();
        open.indices.truncate(open.indices.len() - 3);
        assert!(!open.is_closed());
        // One triangle turned over: its edges now run the same way as their
        // neighbours' (each edge still used twice, but not once each way).
        let mut flipped = Mesh::cube();
        flipped.indices.swap(0, 1);
        assert!(!flipped.is_closed());
        // A triangle drawn twice: three edges used three times.
        let mut doubled = Mesh::cube();
        doubled.indices.extend_from_within(0..3);
        assert!(!doubled.is_closed());
        // An index past the vertices: not a mesh that can be closed.
        let mut broken = Mesh::cube();
        broken.indices[0] = broken.vertices.len() as u32;
        assert!(!broken.is_closed());
    }
}
