//! Triangle meshes for the renderer: a UV sphere, a cube, and Wavefront OBJ files.
//!
//! Conventions, written down once:
//!
//! - **Right-handed**, +Y up, like the rest of the renderer.
//! - **Triangle lists** with `u32` indices. A front face winds
//!   **counter-clockwise when seen from outside**, that is from the side its
//!   normal points to.
//! - **Normals are unit length** and point outward. They are never NaN: a
//!   vertex for which no direction can be found gets [`FALLBACK_NORMAL`].
//! - **Texture coordinates** are `(u, v)` with `v = 0` the **top** row of the
//!   image, as Vulkan samples it. OBJ puts `v = 0` at the *bottom* of the image,
//!   so [`Mesh::load_obj`] stores `tex_coord = [u, 1 - v]`; the sphere and the
//!   cube are built in the Vulkan convention directly.
//! - A mesh has at most [`MAX_VERTICES`] vertices.
//!
//! Geometry is computed in f64 and rounded to f32 once, when a [`Vertex`] is
//! written, so that cross products of nearly parallel edges keep their digits.

mod bounds;
mod normals;
mod obj;
mod obj_fault;
mod shapes;
mod topology;

use std::fmt;
use std::io;
use std::path::PathBuf;

pub use obj::{load_obj_parts, MtlMaterial, ObjPart};

/// The most vertices a mesh may have: 2²⁴, i.e. 512 MiB of [`Vertex`] data.
///
/// Far beyond anything the lecture draws, so hitting it means a broken or
/// hostile input, and it keeps every index and offset well inside `u32`.
pub const MAX_VERTICES: u32 = 16_777_216;

/// The normal given to a vertex whose surrounding faces have no area (or that
/// belongs to no face), so that the shader never normalises a zero vector.
pub const FALLBACK_NORMAL: [f32; 3] = [0.0, 0.0, 1.0];

/// Vectors shorter than this count as zero. The vectors are f64 cross products
/// (twice a triangle's area) and file normals; a real model's are many orders
/// longer (this is a triangle with edges of 1e-15), so in practice it catches
/// exact zeros without judging what a small model is.
const TINY_LENGTH: f64 = 1e-30;

/// One vertex as the vertex shader reads it (binding 0, interleaved, 32 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    /// Object-space position; location 0 (`inputPosition`).
    pub position: [f32; 3],
    /// Texture coordinate, `v = 0` at the top of the image; location 1 (`inputTexCoord`).
    pub tex_coord: [f32; 2],
    /// Unit object-space normal; location 2 (`inputNormal`).
    pub normal: [f32; 3],
}

// The pipeline's vertex input description hard-codes this layout; a field
// added or reordered here must fail the build, not the picture.
const _: () = {
    assert!(std::mem::size_of::<Vertex>() == 32);
    assert!(std::mem::offset_of!(Vertex, position) == 0);
    assert!(std::mem::offset_of!(Vertex, tex_coord) == 12);
    assert!(std::mem::offset_of!(Vertex, normal) == 20);
};

/// Triangle list, counter-clockwise front faces seen from outside.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// The vertices, each used by one or more triangles.
    pub vertices: Vec<Vertex>,
    /// Three indices into `vertices` per triangle.
    pub indices: Vec<u32>,
}

/// Why a mesh could not be built.
#[derive(Debug)]
pub enum MeshError {
    /// [`Mesh::uv_sphere`] was asked for a sphere it cannot build.
    InvalidSphere {
        /// The requested number of stacks.
        stacks: u32,
        /// The requested number of slices.
        slices: u32,
        /// What is wrong with them.
        reason: String,
    },
    /// [`Mesh::grid`] was asked for a grid it cannot build.
    InvalidGrid {
        /// The requested cells per side.
        cells: u32,
        /// What is wrong with it.
        reason: String,
    },
    /// The OBJ file could not be read at all.
    Io {
        /// The file that was asked for.
        path: PathBuf,
        /// What the operating system said.
        source: io::Error,
    },
    /// The OBJ file was read but does not describe a usable mesh.
    Obj {
        /// The file that was read.
        path: PathBuf,
        /// The 1-based line at fault, where it could be found.
        line: Option<usize>,
        /// What is wrong, in words.
        reason: String,
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::InvalidSphere {
                stacks,
                slices,
                reason,
            } => write!(
                f,
                "cannot build a UV sphere with {stacks} stacks and {slices} slices: {reason}"
            ),
            MeshError::InvalidGrid { cells, reason } => {
                write!(f, "cannot build a grid of {cells}x{cells} cells: {reason}")
            }
            MeshError::Io { path, source } => {
                write!(f, "{}: cannot read the file: {source}", path.display())
            }
            MeshError::Obj {
                path,
                line: Some(line),
                reason,
            } => write!(f, "{}:{line}: {reason}", path.display()),
            MeshError::Obj {
                path,
                line: None,
                reason,
            } => write!(f, "{}: {reason}", path.display()),
        }
    }
}

// `source` stays `None` even for `Io`: the message already carries the io
// error's text, and a reporter that walks the chain would print it twice.
impl std::error::Error for MeshError {}

impl Mesh {
    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The three vertices of one triangle, or `None` if an index is out of range.
    fn corners(&self, triangle: &[u32]) -> Option<[Vertex; 3]> {
        let vertex = |i: usize| {
            triangle
                .get(i)
                .and_then(|&index| self.vertices.get(index as usize))
                .copied()
        };
        Some([vertex(0)?, vertex(1)?, vertex(2)?])
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use glam::DVec3;

    use super::obj::{parse_obj, run_tobj};
    use super::normals::{face_cross, face_normal};
    use super::obj_fault::first_fault;
    use super::*;

    /// The largest angle, in degrees, between two different normals at one
    /// position (0 where every position has a single normal).
    fn max_normal_split(mesh: &Mesh) -> f64 {
        let mut by_position: std::collections::HashMap<[u32; 3], Vec<DVec3>> =
            std::collections::HashMap::new();
        for v in &mesh.vertices {
            let n = DVec3::from(v.normal.map(f64::from));
            let list = by_position.entry(v.position.map(f32::to_bits)).or_default();
            if !list.contains(&n) {
                list.push(n);
            }
        }
        by_position
            .values()
            .flat_map(|ns| {
                ns.iter().enumerate().flat_map(move |(i, a)| {
                    ns[i + 1..]
                        .iter()
                        .map(move |b| a.dot(*b).clamp(-1.0, 1.0).acos())
                })
            })
            .fold(0.0, f64::max)
            .to_degrees()
    }

    #[test]
    fn crease_angle_keeps_cube_edges_sharp_and_a_sphere_smooth() {
        // Measured as the largest angle between the normals that meet at one
        // position: 90° at a sharp cube corner, 0° where the surface is smooth.
        let cube = Mesh::cube();
        let creased = cube.with_crease_normals(30.0);
        assert!(
            (max_normal_split(&creased) - 90.0).abs() < 1e-4,
            "{}",
            max_normal_split(&creased)
        );
        assert!(creased.vertices.iter().all(|v| v
            .normal
            .iter()
            .filter(|c| c.abs() == 1.0)
            .count()
            == 1));
        let smoothed = cube.with_crease_normals(180.0);
        assert!(
            max_normal_split(&smoothed) < 1e-4,
            "a smoothed cube has one normal per corner"
        );
        let corners: std::collections::HashSet<[u32; 6]> = smoothed
            .vertices
            .iter()
            .map(|v| {
                let [a, b, c] = v.position.map(f32::to_bits);
                let [d, e, f] = v.normal.map(f32::to_bits);
                [a, b, c, d, e, f]
            })
            .collect();
        assert_eq!(
            corners.len(),
            8,
            "8 corners, each with one normal (texture coordinates still differ)"
        );
        let sphere = Mesh::uv_sphere(16, 32).expect("sphere");
        let sphere_creased = sphere.with_crease_normals(30.0);
        assert!(
            max_normal_split(&sphere_creased) < 1e-4,
            "the sphere stays smooth"
        );
        // And the recomputed sphere normals are close to the analytic ones.
        for v in &sphere_creased.vertices {
            let p = DVec3::from(v.position.map(f64::from));
            let n = DVec3::from(v.normal.map(f64::from));
            assert!(p.normalize().dot(n) > 0.99, "{p} {n}");
        }
    }

    #[test]
    fn crease_normals_survive_degenerate_faces() {
        let mut mesh = Mesh::cube();
        // A zero-area triangle (all three corners at one point) in the middle.
        mesh.indices.extend([0, 0, 0]);
        let creased = mesh.with_crease_normals(30.0);
        assert!(creased
            .vertices
            .iter()
            .all(|v| v.normal.iter().all(|c| c.is_finite())));
        assert_eq!(creased.triangle_count(), 13);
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
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A file in the temp dir that is removed when the test ends, pass or fail.
    struct TempObj(PathBuf);

    impl TempObj {
        fn new(contents: &[u8]) -> TempObj {
            // Tests run in parallel threads and maybe several `cargo test`s at
            // once, so the name holds both the process id and a counter.
            static NEXT: AtomicUsize = AtomicUsize::new(0);
            let name = format!(
                "phongvk-mesh-test-{}-{}.obj",
                std::process::id(),
                NEXT.fetch_add(1, Ordering::Relaxed)
            );
            let path = std::env::temp_dir().join(name);
            std::fs::write(&path, contents).expect("write temp OBJ");
            TempObj(path)
        }
    }

    impl Drop for TempObj {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    fn load(contents: &str) -> Result<Mesh, MeshError> {
        Mesh::load_obj(&TempObj::new(contents.as_bytes()).0)
    }

    /// Loads a file that must be rejected; returns the message after checking
    /// that it names the file, and the line where one is expected.
    fn rejected(contents: &[u8], line: Option<usize>) -> String {
        let file = TempObj::new(contents);
        let error = Mesh::load_obj(&file.0).expect_err("a malformed file must be rejected");
        let message = error.to_string();
        let path = file.0.display().to_string();
        assert!(message.contains(&path), "no path in {message:?}");
        match line {
            Some(line) => assert!(
                message.starts_with(&format!("{path}:{line}: ")),
                "expected line {line} in {message:?}"
            ),
            None => assert!(
                message.starts_with(&format!("{path}: ")),
                "expected no line in {message:?}"
            ),
        }
        message
    }

    fn v3(a: [f32; 3]) -> DVec3 {
        DVec3::from(glam::Vec3::from(a))
    }

    fn close(a: [f32; 3], b: [f32; 3]) -> bool {
        (v3(a) - v3(b)).length() < 1e-6
    }

    /// The positions of each triangle, checking that every index is in range.
    fn triangles(mesh: &Mesh) -> Vec<[[f32; 3]; 3]> {
        assert_eq!(mesh.indices.len() % 3, 0);
        mesh.indices
            .chunks_exact(3)
            .map(|t| [0, 1, 2].map(|k| mesh.vertices[t[k] as usize].position))
            .collect()
    }

    /// For a mesh that surrounds the origin: each triangle's `e1 × e2` must
    /// point away from the origin, i.e. the corners run counter-clockwise
    /// seen from outside.
    fn assert_counter_clockwise_from_outside(mesh: &Mesh) {
        for (i, t) in triangles(mesh).into_iter().enumerate() {
            let centroid = (v3(t[0]) + v3(t[1]) + v3(t[2])) / 3.0;
            assert!(
                face_cross(t).dot(centroid) > 0.0,
                "triangle {i} {t:?} is clockwise seen from outside"
            );
        }
    }

    #[test]
    fn sphere_vertex_and_index_counts() {
        for (stacks, slices) in [(2, 3), (3, 4), (8, 16), (17, 5), (64, 128)] {
            let mesh = Mesh::uv_sphere(stacks, slices).unwrap();
            let (st, sl) = (stacks as usize, slices as usize);
            assert_eq!(mesh.vertices.len(), (st + 1) * (sl + 1));
            assert_eq!(mesh.indices.len(), 6 * sl * (st - 1));
            assert_eq!(mesh.triangle_count(), 2 * sl * (st - 1));
        }
    }

    #[test]
    fn sphere_normals_are_unit_and_equal_to_positions() {
        let mesh = Mesh::uv_sphere(9, 14).unwrap();
        for v in &mesh.vertices {
            assert_eq!(v.normal, v.position);
            assert!((v3(v.normal).length() - 1.0).abs() < 1e-6, "{v:?}");
        }
    }

    #[test]
    fn sphere_triangles_are_counter_clockwise_from_outside() {
        for (stacks, slices) in [(2, 3), (5, 7), (16, 32)] {
            assert_counter_clockwise_from_outside(&Mesh::uv_sphere(stacks, slices).unwrap());
        }
    }

    #[test]
    fn sphere_has_no_zero_area_triangle() {
        for (stacks, slices) in [(2, 3), (16, 32), (90, 180)] {
            let mesh = Mesh::uv_sphere(stacks, slices).unwrap();
            for t in triangles(&mesh) {
                assert!(face_cross(t).length() > 1e-7, "degenerate {t:?}");
            }
        }
    }

    #[test]
    fn sphere_tex_coords_and_seam() {
        let (stacks, slices) = (6u32, 8u32);
        let mesh = Mesh::uv_sphere(stacks, slices).unwrap();
        let row = slices as usize + 1;
        for (k, v) in mesh.vertices.iter().enumerate() {
            let (stack, slice) = (k / row, k % row);
            let expected = [slice as f32 / slices as f32, stack as f32 / stacks as f32];
            assert!((v.tex_coord[0] - expected[0]).abs() < 1e-6, "{k}: {v:?}");
            assert!((v.tex_coord[1] - expected[1]).abs() < 1e-6, "{k}: {v:?}");
        }
        // v = 0 is the top of the image, which is the +Y pole.
        assert_eq!(mesh.vertices[0].position, [0.0, 1.0, 0.0]);
        assert!((mesh.vertices[mesh.vertices.len() - 1].position[1] + 1.0).abs() < 1e-7);
        // Both copies of a seam vertex are the same point.
        for stack in 0..=stacks as usize {
            let (first, last) = (
                &mesh.vertices[stack * row],
                &mesh.vertices[stack * row + row - 1],
            );
            assert_eq!(first.position, last.position);
            assert_eq!((first.tex_coord[0], last.tex_coord[0]), (0.0, 1.0));
        }
    }

    #[test]
    fn sphere_texture_is_not_mirrored_from_outside() {
        // Where the sphere faces +Z, u must grow towards +X (to the right of a
        // camera on +Z looking back), and v towards −Y.
        let mesh = Mesh::uv_sphere(4, 4).unwrap();
        let front = mesh
            .vertices
            .iter()
            .find(|v| close(v.position, [0.0, 0.0, 1.0]))
            .unwrap();
        assert_eq!(front.tex_coord, [0.5, 0.5]);
        let right = mesh
            .vertices
            .iter()
            .find(|v| close(v.position, [1.0, 0.0, 0.0]))
            .unwrap();
        assert_eq!(right.tex_coord, [0.75, 0.5]);
    }

    #[test]
    fn sphere_rejects_bad_parameters() {
        for (stacks, slices, needle) in [
            (1, 8, "stacks must be at least 2"),
            (0, 8, "stacks must be at least 2"),
            (8, 2, "slices must be at least 3"),
            (4096, 4096, "16777216"),
            (u32::MAX, 3, "16777216"),
            (u32::MAX, u32::MAX, "u32"),
        ] {
            let error = Mesh::uv_sphere(stacks, slices).unwrap_err();
            assert!(
                matches!(error, MeshError::InvalidSphere { .. }),
                "{error:?}"
            );
            let message = error.to_string();
            assert!(message.contains(needle), "{message:?} lacks {needle:?}");
        }
        // 3 × 5_592_406 is two past the cap; the check must come before any
        // allocation, or this test would take half a gigabyte.
        assert!(Mesh::uv_sphere(2, MAX_VERTICES / 3).is_err());
    }

    #[test]
    fn cube_counts_normals_and_winding() {
        let cube = Mesh::cube();
        assert_eq!(cube.vertices.len(), 24);
        assert_eq!(cube.indices.len(), 36);
        assert_eq!(cube.triangle_count(), 12);
        assert_counter_clockwise_from_outside(&cube);
        let mut seen = Vec::new();
        for triangle in cube.indices.chunks_exact(3) {
            let corners = cube.corners(triangle).unwrap();
            let normal = corners[0].normal;
            // One axis is ±1, the others 0, and it points outward.
            let mut sorted = normal.map(f32::abs);
            sorted.sort_by(f32::total_cmp);
            assert_eq!(sorted, [0.0, 0.0, 1.0], "{normal:?} not axis aligned");
            for corner in corners {
                assert_eq!(corner.normal, normal, "face normal not flat");
                assert_eq!(v3(corner.position).dot(v3(normal)), 1.0, "not outward");
            }
            let true_normal = face_normal(corners.map(|c| c.position)).unwrap();
            assert!(close(true_normal.as_vec3().to_array(), normal));
            if !seen.contains(&normal) {
                seen.push(normal);
            }
        }
        assert_eq!(seen.len(), 6);
        for v in &cube.vertices {
            assert!(v.position.iter().all(|x| x.abs() == 1.0));
            assert!(v.tex_coord.iter().all(|t| *t == 0.0 || *t == 1.0));
        }
    }

    #[test]
    fn cube_faces_use_the_whole_texture_unmirrored() {
        let cube = Mesh::cube();
        for face in cube.vertices.chunks_exact(4) {
            let n = v3(face[0].normal);
            let mut tex: Vec<[f32; 2]> = face.iter().map(|v| v.tex_coord).collect();
            tex.sort_by(|a, b| a.partial_cmp(b).unwrap());
            assert_eq!(tex, [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1.0]]);
            // Texture right (du) × texture up (−dv) must be the outward normal.
            let at = |uv: [f32; 2]| v3(face.iter().find(|v| v.tex_coord == uv).unwrap().position);
            let du = at([1.0, 1.0]) - at([0.0, 1.0]);
            let up = at([0.0, 0.0]) - at([0.0, 1.0]);
            assert!(du.cross(up).dot(n) > 0.0, "mirrored face {n}");
        }
    }

    #[test]
    fn flat_normals_unshare_vertices_and_use_face_normals() {
        let sphere = Mesh::uv_sphere(6, 9).unwrap();
        let flat = sphere.with_flat_normals();
        assert_eq!(flat.triangle_count(), sphere.triangle_count());
        assert_eq!(flat.vertices.len(), 3 * flat.triangle_count());
        assert_eq!(
            flat.indices,
            (0..flat.vertices.len() as u32).collect::<Vec<_>>()
        );
        assert_counter_clockwise_from_outside(&flat);
        for corners in flat.vertices.chunks_exact(3) {
            let expected = face_normal([0, 1, 2].map(|i| corners[i].position)).unwrap();
            for corner in corners {
                assert!(close(corner.normal, expected.as_vec3().to_array()));
                assert!((v3(corner.normal).length() - 1.0).abs() < 1e-6);
            }
        }
        // The cube's normals were flat already.
        let cube = Mesh::cube().with_flat_normals();
        assert_eq!(cube.vertices.len(), 36);
        assert!(cube
            .vertices
            .iter()
            .all(|v| v.normal.iter().all(|x| x.abs() == 0.0 || x.abs() == 1.0)));
    }

    #[test]
    fn flat_normals_drop_zero_area_and_broken_triangles() {
        let vertex = |position| Vertex {
            position,
            tex_coord: [0.0, 0.0],
            normal: FALLBACK_NORMAL,
        };
        let mesh = Mesh {
            vertices: vec![
                vertex([0.0, 0.0, 0.0]),
                vertex([1.0, 0.0, 0.0]),
                vertex([0.0, 1.0, 0.0]),
                vertex([2.0, 0.0, 0.0]),
                vertex([f32::NAN, 0.0, 0.0]),
            ],
            // Good, collinear, repeated corner, NaN corner, out of range, and
            // a dangling index that is not a whole triangle.
            indices: vec![0, 1, 2, 0, 1, 3, 1, 1, 2, 4, 1, 2, 0, 1, 99, 0],
        };
        let flat = mesh.with_flat_normals();
        assert_eq!(flat.triangle_count(), 1);
        assert!(flat.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
    }

    #[test]
    fn obj_quad_with_normals_and_tex_coords() {
        let mesh = load(
            "# a unit quad facing +Z\n\
             v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
             vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
             vn 0 0 2\n\
             f 1/1/1 2/2/1 3/3/1 4/4/1\n",
        )
        .unwrap();
        assert_eq!(mesh.vertices.len(), 4);
        assert_eq!(mesh.triangle_count(), 2);
        // Counter-clockwise seen from +Z, the side the file's normal is on.
        assert!(triangles(&mesh).into_iter().all(|t| face_cross(t).z > 0.0));
        for v in &mesh.vertices {
            // The file's (0, 0, 2) comes out normalised.
            assert_eq!(v.normal, [0.0, 0.0, 1.0]);
            // OBJ's bottom-left (0, 0) is Vulkan's (0, 1).
            assert_eq!(v.tex_coord, [v.position[0], 1.0 - v.position[1]]);
        }
    }

    #[test]
    fn obj_tex_coords_are_v_flipped() {
        let mesh =
            load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.25 0.1\nvt 0.5 0.75 0\nvt 1 1\nf 1/1 2/2 3/3\n")
                .unwrap();
        let tex: Vec<[f32; 2]> = mesh.vertices.iter().map(|v| v.tex_coord).collect();
        assert_eq!(tex, [[0.25, 0.9], [0.5, 0.25], [1.0, 0.0]]);
    }

    #[test]
    fn obj_triangle_without_normals_gets_the_face_normal() {
        let mesh = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        assert!(mesh.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
        assert!(mesh.vertices.iter().all(|v| v.tex_coord == [0.0, 0.0]));
        // The opposite winding faces the other way.
        let mesh = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 3 2\n").unwrap();
        assert!(mesh.vertices.iter().all(|v| v.normal == [0.0, 0.0, -1.0]));
    }

    #[test]
    fn obj_smooth_normals_are_area_weighted() {
        // A big triangle in z = 0 and a small one in x = 0 share vertices 1
        // and 2; their normals lean towards the big face's +Z.
        let mesh = load("v 0 0 0\nv 0 1 0\nv 4 0 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\n").unwrap();
        let big = DVec3::new(0.0, 0.0, 4.0);
        let small = DVec3::new(1.0, 0.0, 0.0);
        let shared = (big + small).normalize().as_vec3().to_array();
        let at = |p: [f32; 3]| {
            mesh.vertices
                .iter()
                .find(|v| v.position == p)
                .unwrap()
                .normal
        };
        assert!(close(at([0.0, 0.0, 0.0]), shared));
        assert!(close(at([0.0, 1.0, 0.0]), shared));
        assert!(close(at([4.0, 0.0, 0.0]), [0.0, 0.0, 1.0]));
        assert!(close(at([0.0, 0.0, 1.0]), [1.0, 0.0, 0.0]));
    }

    #[test]
    fn obj_degenerate_face_gives_no_nan() {
        // Faces 2 and 3 have no area; vertices 5 and 6 touch only those.
        let mesh = load(
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\n\
             f 1 2 3 4\nf 1 5 6\nf 5 5 6\n",
        )
        .unwrap();
        assert_eq!(mesh.triangle_count(), 4);
        for v in &mesh.vertices {
            assert!(v.normal.iter().all(|x| x.is_finite()), "{v:?}");
            assert!((v3(v.normal).length() - 1.0).abs() < 1e-6, "{v:?}");
            let expected = if v.position[0] >= 2.0 {
                FALLBACK_NORMAL
            } else {
                [0.0, 0.0, 1.0]
            };
            assert_eq!(v.normal, expected, "{v:?}");
        }
    }

    #[test]
    fn obj_zero_length_normal_is_recomputed() {
        // The face lies in x = 0 and faces +X, away from the fallback's +Z,
        // so a kept zero or a fallback would both show.
        let mesh =
            load("v 0 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 0\nvn 0 2 0\nf 1//1 2//2 3//1\n").unwrap();
        let at = |p: [f32; 3]| {
            mesh.vertices
                .iter()
                .find(|v| v.position == p)
                .unwrap()
                .normal
        };
        assert_eq!(at([0.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
        assert_eq!(at([0.0, 0.0, 1.0]), [1.0, 0.0, 0.0]);
        // The good file normal is kept, normalised.
        assert_eq!(at([0.0, 1.0, 0.0]), [0.0, 1.0, 0.0]);
    }

    #[test]
    fn obj_models_merge_with_offset_indices() {
        // Model "a" has normals and texture coordinates, "b" has neither.
        let mesh = load(
            "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\n\
             o b\nv 0 0 5\nv 0 1 5\nv 1 0 5\nf 4 5 6\n",
        )
        .unwrap();
        assert_eq!(mesh.vertices.len(), 6);
        assert_eq!(mesh.indices, [0, 1, 2, 3, 4, 5]);
        let b = &mesh.vertices[3..];
        assert!(b
            .iter()
            .all(|v| v.position[2] == 5.0 && v.normal == [0.0, 0.0, -1.0]));
        assert!(b.iter().all(|v| v.tex_coord == [0.0, 0.0]));
        assert!(mesh.vertices[..3].iter().all(|v| v.tex_coord == [0.0, 1.0]));
    }

    #[test]
    fn obj_polygons_become_fans_and_points_lines_are_ignored() {
        let mesh = load(
            "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\n\
             f 1 2 3 4 5\nf 1\nf 1 2\nl 1 2\np 1\n",
        )
        .unwrap();
        assert_eq!(mesh.triangle_count(), 3);
        assert_eq!(mesh.vertices.len(), 5);
        assert!(mesh.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
    }

    #[test]
    fn obj_crlf_line_endings() {
        let mesh = load("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n").unwrap();
        assert_eq!(mesh.triangle_count(), 1);
        rejected(b"v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 4\r\n", Some(4));
    }

    #[test]
    fn obj_missing_file_names_the_path() {
        let path = std::env::temp_dir().join("phongvk-mesh-test-there-is-no-such-file.obj");
        let error = Mesh::load_obj(&path).unwrap_err();
        assert!(matches!(error, MeshError::Io { .. }), "{error:?}");
        let message = error.to_string();
        assert!(message.contains(&path.display().to_string()), "{message:?}");
        assert!(message.contains("cannot read"), "{message:?}");
    }

    #[test]
    fn obj_without_triangles_is_rejected() {
        for contents in [
            &b""[..],
            b"\n\n   \n",
            b"hello world\nthis is not an OBJ file at all\n",
            b"# only vertices\nv 0 0 0\nv 1 0 0\nv 0 1 0\n",
            b"v 0 0 0\nv 1 0 0\nf 1 2\nl 1 2\n",
        ] {
            let message = rejected(contents, None);
            assert!(message.contains("no triangles"), "{message:?}");
        }
    }

    #[test]
    fn obj_parse_errors_report_the_line() {
        let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        for (contents, line, needle) in [
            ("v 1 2\n".to_owned(), 1, "`v` line"),
            ("# x\nv 0 0 0\nv 1 2\nf 1 2 3\n".to_owned(), 3, "`v` line"),
            ("v 0 0 0\nv x 0 0\n".to_owned(), 2, "`v` line"),
            ("v 1 2 3 0\n".to_owned(), 1, "w = 0"),
            ("v 1 2 3 4 5\n".to_owned(), 1, "r g b"),
            // tobj takes the words after x y z as w or r g b, a comment's too.
            ("v 1 2 3 # comment\n".to_owned(), 1, "r g b"),
            ("vn 0 0\n".to_owned(), 1, "`vn`"),
            ("vt 0\n".to_owned(), 1, "`vt`"),
            (format!("{tri}f 1/a 2 3\n"), 4, "face corner"),
            (format!("{tri}f 1/1/1/1 2 3\n"), 4, "face corner"),
            (format!("{tri}f 1.5 2 3\n"), 4, "face corner"),
            (format!("{tri}f 1 2 9\n"), 4, "`v` that does not exist"),
            (format!("{tri}f 0 1 2\n"), 4, "`v` that does not exist"),
            (format!("{tri}f -1 -2 -4\n"), 4, "`v` that does not exist"),
            (
                format!("{tri}f 1 2 3\nf 1 2 4\n"),
                5,
                "`v` that does not exist",
            ),
            (format!("{tri}vn 0 0 1\nf 1//1 2//1 3//7\n"), 5, "`vn`"),
            (format!("{tri}vt 0 0\nf 1/1 2/1 3/2\n"), 5, "`vt`"),
            (format!("{tri}f\n"), 4, "no vertices"),
            ("usemtl\n".to_owned(), 1, "`usemtl`"),
            (
                "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_owned(),
                4,
                "colour",
            ),
            // The first block ends at `o b` with two `v`s, so its face fails
            // there, although a later block adds the missing vertex.
            (
                "o a\nv 0 0 0\nv 1 0 0\nf 1 2 3\no b\nv 0 1 0\nf 1 2 3\n".to_owned(),
                4,
                "`v`",
            ),
        ] {
            let message = rejected(contents.as_bytes(), Some(line));
            assert!(message.contains(needle), "{message:?} lacks {needle:?}");
        }
    }

    #[test]
    fn obj_binary_garbage_is_rejected_with_its_line() {
        let mut bytes = b"# looks fine\nv 0 0 0\n".to_vec();
        bytes.extend([0xff, 0xfe, 0x00, 0x9f, 0x92, 0x96, b'\n', 0xc3, 0x28]);
        let message = rejected(&bytes, Some(3));
        assert!(message.contains("UTF-8"), "{message:?}");
        rejected(
            &[0x7f, b'E', b'L', b'F', 2, 1, 1, 0, 0xff, 0xff, 0x80],
            Some(1),
        );
    }

    #[test]
    fn obj_non_finite_values_are_rejected() {
        for (contents, needle) in [
            (
                "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
                "vertex 0 has a non-finite position",
            ),
            (
                "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n",
                "vertex 1 has a non-finite position",
            ),
            (
                "v 0 0 0\nv 1 0 0\nv 0 1e39 0\nf 1 2 3\n",
                "vertex 2 has a non-finite position",
            ),
            (
                "v 0 0 0\nv 1 0 0\nv 0 1 0 1e-40\nf 1 2 3\n",
                "vertex 2 has a non-finite position",
            ),
            (
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 NaN 1\nf 1//1 2//1 3//1\n",
                "non-finite normal",
            ),
            (
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 -inf\nf 1/1 2/1 3/1\n",
                "non-finite texture",
            ),
        ] {
            let message = rejected(contents.as_bytes(), None);
            assert!(message.contains(needle), "{message:?} lacks {needle:?}");
        }
        let message = rejected(
            b"# c\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nf 1 2 4\n",
            None,
        );
        assert!(
            message.contains("vertex 2") && message.contains("line 5"),
            "{message:?}"
        );
    }

    #[test]
    fn obj_far_negative_index_never_panics() {
        // tobj's own index arithmetic overflows on these (a panic in debug
        // builds, an error in release); either way the answer is an error
        // naming the line.
        let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
        for (face, needle) in [
            ("f 1/-5 2/-5 3/-5", "`vt`"),
            ("f 1//-9 2//-9 3//-9", "`vn`"),
        ] {
            let message = rejected(format!("{tri}{face}\n").as_bytes(), Some(6));
            assert!(message.contains(needle), "{message:?}");
        }
    }

    /// A tiny deterministic generator, so the agreement test below needs no crate.
    struct Lcg(u64);

    impl Lcg {
        fn below(&mut self, n: usize) -> usize {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 33) as usize % n
        }
    }

    #[test]
    fn line_finder_agrees_with_tobj_on_random_files() {
        // The line finder claims to re-run tobj's rules. So on files tobj
        // accepts it must find nothing, and where tobj rejects a file for a
        // reason it models, it must find a fault of that same kind.
        use tobj::LoadError as E;
        const KEYWORDS: [&str; 13] = [
            "v", "v", "v", "vt", "vn", "f", "f", "l", "o", "g", "usemtl", "#", "s",
        ];
        const WORDS: [&str; 24] = [
            "1", "2", "3", "-1", "-2", "0", "0.5", "1e-50", "1/1", "1//1", "1/1/1", "-1/-1/-1",
            "2/0/1", "x", "nan", "#", "/", "//", "1/1/1/1", "+2", "4", "mat", "-9", "1/-9/-9",
        ];
        let modelled = [
            E::ReadError,
            E::PositionParseError,
            E::ScalingByZeroError,
            E::ColorParseError,
            E::NormalParseError,
            E::TexcoordParseError,
            E::FaceParseError,
            E::MaterialParseError,
            E::InvalidPolygon,
            E::FaceVertexOutOfBounds,
            E::FaceTexCoordOutOfBounds,
            E::FaceNormalOutOfBounds,
            E::FaceColorOutOfBounds,
        ];
        let mut random = Lcg(0x5eed);
        let (mut accepted, mut located) = (0, 0);
        for _ in 0..4000 {
            // Half the files start well, so that faces often get as far as
            // tobj's index checks.
            let mut text = match random.below(2) {
                0 => String::new(),
                _ => "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n".to_owned(),
            };
            for _ in 0..random.below(10) + 1 {
                text.push_str(KEYWORDS[random.below(KEYWORDS.len())]);
                for _ in 0..random.below(6) {
                    text.push(' ');
                    text.push_str(WORDS[random.below(WORDS.len())]);
                }
                text.push('\n');
            }
            let found = first_fault(text.as_bytes());
            match run_tobj(text.as_bytes()) {
                Ok(Ok(_)) => {
                    accepted += 1;
                    assert_eq!(found, None, "tobj accepts {text:?}");
                }
                Ok(Err(error)) if modelled.contains(&error) => {
                    located += 1;
                    assert_eq!(found.map(|f| f.1), Some(error), "{text:?}");
                }
                Ok(Err(error)) => panic!("unmodelled tobj error {error:?} on {text:?}"),
                // A panic is what the catch is for; nothing to compare.
                Err(_) => {}
            }
            // And whatever the file, loading answers instead of panicking.
            let _ = parse_obj(Path::new("random.obj"), text.as_bytes());
        }
        // The generator must reach both sides for the test to mean anything.
        assert!(
            accepted > 100 && located > 100,
            "{accepted} accepted, {located} located"
        );
    }

    #[test]
    fn errors_are_std_errors() {
        let error: Box<dyn std::error::Error> = Box::new(Mesh::uv_sphere(1, 1).unwrap_err());
        assert!(error.to_string().contains("stacks"));
    }
}

#[cfg(test)]
mod closed_tests {
    use super::*;

    #[test]
    fn spheres_and_cubes_are_closed_grids_are_not() {
        assert!(Mesh::uv_sphere(8, 16).unwrap().is_closed());
        assert!(Mesh::uv_sphere(2, 3).unwrap().is_closed());
        assert!(Mesh::cube().is_closed());
        assert!(!Mesh::grid(4).unwrap().is_closed());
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
