//! The meshes built here rather than read: the UV sphere, the grid and the
//! cube, in the conventions of the [module docs](super).

use glam::DVec3;

use super::{Mesh, MeshError, Vertex, MAX_VERTICES};

impl Mesh {
    /// UV sphere, radius 1, centred at origin, poles on ±Y, `stacks` rings from
    /// pole to pole (>= 2), `slices` around (>= 3), smooth analytic normals
    /// (normal = position), tex_coord u = slice/slices, v = stack/stacks.
    ///
    /// The vertices form a grid of `(stacks + 1) × (slices + 1)`, row by row
    /// from +Y (`v = 0`, the top of the texture) to −Y; `u` grows eastward, so
    /// the texture is not mirrored seen from outside, and the seam (`u = 0` and
    /// `u = 1`, duplicated) lies at −Z, away from a camera on +Z. Each pole is a
    /// triangle fan of one triangle per slice, so no degenerate triangle is
    /// emitted; the fans use the pole copies `0..slices`, leaving the last copy
    /// of each pole row unindexed so that every row keeps the same layout.
    ///
    /// That makes `(stacks + 1) * (slices + 1)` vertices and
    /// `6 * slices * (stacks - 1)` indices.
    ///
    /// # Errors
    ///
    /// [`MeshError::InvalidSphere`] if `stacks < 2`, `slices < 3`, or the vertex
    /// count exceeds [`MAX_VERTICES`].
    pub fn uv_sphere(stacks: u32, slices: u32) -> Result<Mesh, MeshError> {
        let invalid = |reason: String| MeshError::InvalidSphere {
            stacks,
            slices,
            reason,
        };
        if stacks < 2 {
            return Err(invalid(
                "stacks must be at least 2 (two pole caps meeting at one ring)".to_owned(),
            ));
        }
        if slices < 3 {
            return Err(invalid(
                "slices must be at least 3 (a ring needs three corners to enclose area)".to_owned(),
            ));
        }
        // In u64 so that the check itself cannot overflow, whatever is asked.
        let vertex_count = (u64::from(stacks) + 1).checked_mul(u64::from(slices) + 1);
        let vertex_count = match vertex_count {
            Some(count) if count <= u64::from(MAX_VERTICES) => count,
            Some(count) => {
                return Err(invalid(format!(
                    "that needs {count} vertices, more than the cap of {MAX_VERTICES} vertices"
                )))
            }
            None => {
                return Err(invalid(format!(
                    "that needs more vertices than u32 can count, let alone the cap of \
                     {MAX_VERTICES} vertices"
                )))
            }
        };

        // Within the cap, so neither this nor any index below can overflow.
        let row = slices + 1;
        let mut vertices = Vec::with_capacity(usize::try_from(vertex_count).unwrap_or(0));
        for stack in 0..=stacks {
            let v = f64::from(stack) / f64::from(stacks);
            let polar = v * std::f64::consts::PI;
            // sin(π) is 1.2e-16, not 0: pinning the poles makes all copies of a
            // pole the same point, so the fan has no hairline gaps.
            let ring_radius = if stack == 0 || stack == stacks {
                0.0
            } else {
                polar.sin()
            };
            let height = polar.cos();
            for slice in 0..=slices {
                let u = f64::from(slice) / f64::from(slices);
                // The seam copy takes its angle from slice 0, so both sides of
                // the seam are bit-identical and the sphere stays watertight.
                let azimuth = f64::from(slice % slices) / f64::from(slices) * std::f64::consts::TAU;
                let (sin_a, cos_a) = azimuth.sin_cos();
                let position = DVec3::new(-ring_radius * sin_a, height, -ring_radius * cos_a);
                let position = position.as_vec3().to_array();
                vertices.push(Vertex {
                    position,
                    tex_coord: [u as f32, v as f32],
                    normal: position,
                });
            }
        }

        let mut indices = Vec::with_capacity(6 * slices as usize * (stacks as usize - 1));
        for stack in 0..stacks {
            for slice in 0..slices {
                // Seen from outside, `slice` runs left to right and `stack` top
                // to bottom, so each corner order below is counter-clockwise.
                let top_left = stack * row + slice;
                let (top_right, bottom_left) = (top_left + 1, top_left + row);
                let bottom_right = bottom_left + 1;
                if stack == 0 {
                    indices.extend([top_left, bottom_left, bottom_right]);
                } else if stack == stacks - 1 {
                    indices.extend([top_left, bottom_left, top_right]);
                } else {
                    indices.extend([top_left, bottom_left, bottom_right]);
                    indices.extend([top_left, bottom_right, top_right]);
                }
            }
        }
        Ok(Mesh { vertices, indices })
    }

    /// The square [−1, 1]² in the z = 0 plane, facing +Z, cut into `n × n`
    /// cells of two triangles (counter-clockwise seen from +Z), texture
    /// coordinates 0..1 with `v = 0` at the top (y = 1).
    pub fn grid(n: u32) -> Result<Mesh, MeshError> {
        let side = u64::from(n) + 1;
        if n == 0 || side * side > u64::from(MAX_VERTICES) {
            return Err(MeshError::InvalidGrid {
                cells: n,
                reason: format!("at least 1 cell per side and at most {MAX_VERTICES} vertices"),
            });
        }
        let mut vertices = Vec::with_capacity((side * side) as usize);
        for j in 0..=n {
            for i in 0..=n {
                let (u, v) = (f64::from(i) / f64::from(n), f64::from(j) / f64::from(n));
                vertices.push(Vertex {
                    position: [(2.0 * u - 1.0) as f32, (1.0 - 2.0 * v) as f32, 0.0],
                    tex_coord: [u as f32, v as f32],
                    normal: [0.0, 0.0, 1.0],
                });
            }
        }
        let mut indices = Vec::with_capacity(6 * (n * n) as usize);
        let at = |i: u32, j: u32| j * (n + 1) + i;
        for j in 0..n {
            for i in 0..n {
                // Row j is above row j + 1 (y decreases with j).
                let (a, b, c, d) = (at(i, j + 1), at(i + 1, j + 1), at(i + 1, j), at(i, j));
                indices.extend_from_slice(&[a, b, c, a, c, d]);
            }
        }
        Ok(Mesh { vertices, indices })
    }

    /// Cube [-1,1]^3, 24 vertices (4 per face), flat face normals, 36 indices,
    /// tex coords 0..1 per face.
    ///
    /// Each face shows its texture upright and unmirrored from outside; the
    /// four side faces have +Y as their up.
    #[must_use]
    pub fn cube() -> Mesh {
        // (outward normal, right, up) as seen from outside; right × up = normal
        // is what makes the corner order below counter-clockwise.
        const FACES: [[[f32; 3]; 3]; 6] = [
            [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]],
            [[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
            [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]],
            [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
            [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            [[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        ];
        // Bottom-left, bottom-right, top-right, top-left; v = 0 is the top.
        const CORNERS: [([f32; 2], [f32; 2]); 4] = [
            ([-1.0, -1.0], [0.0, 1.0]),
            ([1.0, -1.0], [1.0, 1.0]),
            ([1.0, 1.0], [1.0, 0.0]),
            ([-1.0, 1.0], [0.0, 0.0]),
        ];
        let mut vertices = Vec::with_capacity(24);
        let mut indices = Vec::with_capacity(36);
        for (face, [normal, right, up]) in (0u32..).zip(FACES) {
            let (n, r, u) = (
                glam::Vec3::from(normal),
                glam::Vec3::from(right),
                glam::Vec3::from(up),
            );
            for ([x, y], tex_coord) in CORNERS {
                vertices.push(Vertex {
                    position: (n + x * r + y * u).to_array(),
                    tex_coord,
                    normal,
                });
            }
            let first = face * 4;
            indices.extend([first, first + 1, first + 2, first, first + 2, first + 3]);
        }
        Mesh { vertices, indices }
    }
}
