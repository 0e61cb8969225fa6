//! Whether a mesh is closed: welded by position, every edge shared by two
//! triangles, once each way. `crate::transform::visibility::culling` culls the back faces
//! of a closed mesh seen from outside.

use super::Mesh;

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
        let Some(triangles) = self.welded_triangles(&welded) else {
            return false;
        };
        !triangles.is_empty() && every_edge_once_each_way(&triangles, ids)
    }

    /// Each vertex's id after welding, in `0..ids`, and `ids`: vertices whose
    /// positions round to one point share an id (the first such vertex's
    /// place in a hash map: one pass, linear in the mesh).
    fn welded_by_position(&self) -> (Vec<u32>, usize) {
        // Welded on a grid of 2⁻¹⁹ of the mesh's size: a seam vertex computed
        // from angle 2π is a rounding away from the one from angle 0, and a
        // pole may be at −0 or +0.
        let (centre, radius) = self.bounding_sphere();
        let per_step = 2f64.powi(19) / radius.max(f64::MIN_POSITIVE);
        // Fixed seeds: the ids are the same on every run (they are only
        // compared with each other, but a reproducible run is easier to debug).
        let state = ahash::RandomState::with_seeds(1, 2, 3, 4);
        let mut ids: std::collections::HashMap<u64, u32, _> =
            std::collections::HashMap::with_capacity_and_hasher(self.vertices.len(), state);
        // Every coordinate lies within the radius of the bounding sphere's
        // centre, so within ±2¹⁹ steps of it: offset by 2²⁰, each is positive
        // and below 2²¹, and the three make one key of 63 bits, hashed in a
        // few instructions. (Three of 22 bits would not fit in 64: the top
        // bits of x were lost, and points a radius apart in x shared a key.)
        // Positive, `+ 0.5` then truncation rounds to the nearest step
        // without a call to libm's `round`.
        let offset = f64::from(1u32 << 20) + 0.5;
        let welded = self
            .vertices
            .iter()
            .map(|v| {
                let grid = |axis: usize| {
                    let steps = (f64::from(v.position[axis]) - centre[axis]) * per_step;
                    (steps + offset) as u64 & ((1 << 21) - 1)
                };
                let key = grid(0) << 42 | grid(1) << 21 | grid(2);
                let next = ids.len() as u32;
                *ids.entry(key).or_insert(next)
            })
            .collect();
        (welded, ids.len())
    }

    /// The welded ids of the triangles of non-zero area; `None` if an index
    /// is out of range or such a triangle has an edge welded shut, either of
    /// which leaves the mesh not closed.
    fn welded_triangles(&self, welded: &[u32]) -> Option<Vec<[u32; 3]>> {
        let mut triangles = Vec::with_capacity(self.indices.len() / 3);
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| welded.get(i as usize).copied());
            let (Some(a), Some(b), Some(c)) = (a, b, c) else {
                return None;
            };
            let p = [t[0], t[1], t[2]]
                .map(|i| glam::DVec3::from(self.vertices[i as usize].position.map(f64::from)));
            if (p[1] - p[0]).cross(p[2] - p[0]).length_squared() == 0.0 {
                continue;
            }
            if a == b || b == c || c == a {
                return None;
            }
            triangles.push([a, b, c]);
        }
        Some(triangles)
    }
}

/// Whether every edge of `triangles`, between welded ids `0..ids`, is there
/// exactly twice: once each way.
fn every_edge_once_each_way(triangles: &[[u32; 3]], ids: usize) -> bool {
    // An edge `a → b` of a triangle, kept at its lower id `lo` as
    // `hi << 1 | forward`, `forward` when it runs `lo → hi`.
    let edges = || {
        triangles.iter().flat_map(|&[a, b, c]| {
            [(a, b), (b, c), (c, a)]
                .map(|(a, b)| (a.min(b), u64::from(a.max(b)) << 1 | u64::from(a < b)))
        })
    };
    // Bucketed by lo (a counting sort): then each bucket is a vertex's few
    // edges.
    let mut start = vec![0u32; ids + 1];
    for (lo, _) in edges() {
        start[lo as usize + 1] += 1;
    }
    for v in 1..start.len() {
        start[v] += start[v - 1];
    }
    let mut fill = start.clone();
    let mut bucketed = vec![0u64; 3 * triangles.len()];
    for (lo, key) in edges() {
        bucketed[fill[lo as usize] as usize] = key;
        fill[lo as usize] += 1;
    }
    // Sorted, a bucket of a closed mesh is pairs `hi << 1`, `hi << 1 | 1`
    // of distinct `hi`: each edge once backward, once forward. A bucket is
    // about six edges on a triangle mesh (an insertion sort), but a pole a
    // UV sphere welds shut has one per segment: sorting keeps that bucket
    // n log n where counting in place would be quadratic.
    start.windows(2).all(|range| {
        let bucket = &mut bucketed[range[0] as usize..range[1] as usize];
        bucket.sort_unstable();
        bucket.len() % 2 == 0
            && bucket.chunks_exact(2).enumerate().all(|(j, pair)| {
                pair[0] & 1 == 0
                    && pair[1] == pair[0] | 1
                    && (j == 0 || bucket[2 * j - 1] >> 1 != pair[0] >> 1)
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
        // Each pole welds 1024 vertices into one, with 1024 edges in its
        // bucket: sorted, not counted pairwise.
        assert!(Mesh::uv_sphere(4, 1024).unwrap().is_closed());
        // Points a radius apart in x, alike in y and z: once a weld key too
        // narrow for its three coordinates made them one vertex.
        assert!(Mesh::uv_sphere(4, 64).unwrap().is_closed());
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
