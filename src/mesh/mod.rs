//! Triangle meshes for the renderer: a UV sphere, a grid, a cube, and Wavefront OBJ files.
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
//!
//! The files, one concept each (the `impl Mesh` blocks are spread over them):
//!
//! - `mod.rs`: [`Vertex`], [`Mesh`], [`MeshError`] and the constants;
//! - `shapes.rs`: [`Mesh::uv_sphere`], [`Mesh::grid`], [`Mesh::cube`];
//! - `normals.rs`: [`Mesh::with_flat_normals`], [`Mesh::with_crease_normals`],
//!   and the smooth normals an OBJ gets where its file has none;
//! - `topology.rs`: [`Mesh::is_closed`] (welding by position, then counting
//!   each edge's two directions);
//! - `unwelded.rs`: [`Mesh::unwelded`], the taps' vertex stream (no vertex
//!   shared, so a triangle is named by its first vertex);
//! - `bounds.rs`: [`Mesh::bounding_sphere`], [`Mesh::fitted_to_unit_sphere`];
//! - `obj.rs`: the OBJ reader on top of tobj, [`read_obj`] (as users have
//!   files, with [`crate::warning::Warnings`]) and [`Mesh::load_obj`] (strict);
//! - `text.rs`: bytes to text (UTF-8 with or without a mark, UTF-16 with
//!   one, Windows-1252 for lines that are not UTF-8);
//! - `obj_statements.rs`: the statements before tobj sees them (what is not
//!   drawn is dropped with a warning; `usemtl` becomes a group);
//! - `mtl.rs`: the MTL reader, every value with its line;
//! - `file_lookup.rs`: the files a model names, found as a Windows author
//!   meant them (`\`, case, a path from another disk);
//! - `obj_fault.rs`: the line of an OBJ error. tobj reports a fault without
//!   its line, so the reader re-runs tobj's rules line by line to find the
//!   first line tobj would refuse (its module doc says how, and why that
//!   agrees with tobj);
//! - `tests/`: the unit tests, one file per concept.

mod bounds;
mod file_lookup;
mod mtl;
mod normals;
mod obj;
mod obj_fault;
mod obj_merge;
mod obj_statements;
mod shapes;
mod text;
mod topology;
mod unwelded;

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

pub use mtl::{At, MtlMaterial, MtlTexture};
pub use obj::{read_obj, strict, Materials, ObjFile, ObjPart};
pub use obj_statements::Counts;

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
    /// A mesh whose fields (they are public) break its rules, e.g. an index
    /// outside its vertices.
    InvalidMesh {
        /// What is wrong, in words.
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
            MeshError::InvalidMesh { reason } => write!(f, "an invalid mesh: {reason}"),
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

impl MeshError {
    /// An OBJ file's fault: the file, its line where known, and why.
    pub(crate) fn obj(path: &Path, line: Option<usize>, reason: String) -> Self {
        MeshError::Obj {
            path: path.to_path_buf(),
            line,
            reason,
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
mod tests;
