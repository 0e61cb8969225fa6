//! tobj's models joined into one mesh, checked against everything the
//! renderer relies on: finite numbers (a non-finite value named at its
//! line), indices in range, at most [`MAX_VERTICES`] vertices, normals
//! filled in where the file leaves them out.

use std::path::Path;

use glam::DVec3;

use super::obj_fault::non_finite_line;
use super::obj_statements::Statements;
use super::{Mesh, MeshError, Vertex, FALLBACK_NORMAL, TINY_LENGTH};
use crate::warning::Warnings;

/// tobj's float type is f32 or f64 depending on its `use_f64` feature, which
/// another crate in the build may switch on; this reads either.
fn to_f32<F: Into<f64>>(value: F) -> f32 {
    value.into() as f32
}

/// `N` finite f32s from a slice of tobj's data, or `None` if any is not finite
/// once it is an f32 (or the slice is short, which tobj never produces).
fn finite_array<F: Into<f64> + Copy, const N: usize>(values: &[F]) -> Option<[f32; N]> {
    let mut out = [0.0; N];
    for (slot, &value) in out.iter_mut().zip(values) {
        *slot = to_f32(value);
    }
    (values.len() >= N && out.iter().all(|x| x.is_finite())).then_some(out)
}

/// Joins tobj's models into one mesh (`label` names it in warnings),
/// checking everything the renderer relies on.
pub(super) fn merge_models(
    path: &Path,
    statements: &Statements,
    models: &[&tobj::Model],
    label: &str,
    warnings: &mut Warnings,
) -> Result<Mesh, MeshError> {
    let total: usize = models.iter().map(|m| m.mesh.positions.len() / 3).sum();
    let mut vertices = Vec::with_capacity(total);
    let mut indices = Vec::new();
    let mut needs_normal = Vec::with_capacity(total);
    for model in models {
        let base = vertices.len();
        let dropped = append_vertices(
            path,
            statements,
            &model.mesh,
            &mut vertices,
            &mut needs_normal,
        )?;
        if dropped {
            warnings.push(
                path,
                None,
                format!(
                    "in {label}, some face corners name a `vt` and others do not; \
                     their texture coordinates are dropped (all 0, 0)"
                ),
            );
        }
        append_indices(path, model, base, &mut indices)?;
    }
    let mut mesh = Mesh { vertices, indices };
    if needs_normal.contains(&true) {
        mesh.fill_smooth_normals(&needs_normal);
    }
    Ok(mesh)
}

/// Appends one model's vertices, each with its texture coordinate flipped to
/// `v = 0` at the top and its file normal normalised, and says for each
/// whether it still needs a normal from the faces (none usable in the file).
/// Returns whether it had texture coordinates on some corners only (and so
/// dropped them).
fn append_vertices(
    path: &Path,
    statements: &Statements,
    mesh: &tobj::Mesh,
    vertices: &mut Vec<Vertex>,
    needs_normal: &mut Vec<bool>,
) -> Result<bool, MeshError> {
    let base = vertices.len();
    let count = mesh.positions.len() / 3;
    // In single-index mode tobj appends a normal or texture coordinate only
    // for corners that name one, so a partial list cannot be matched to
    // vertices and is treated as absent.
    let has_normals = mesh.normals.len() == 3 * count;
    let has_tex_coords = mesh.texcoords.len() == 2 * count;
    let non_finite = |what: &str, keyword: &str, vertex: usize| {
        non_finite_error(path, statements, what, keyword, vertex)
    };
    for (i, position) in mesh.positions.chunks_exact(3).enumerate() {
        let vertex = base + i;
        let position =
            finite_array::<_, 3>(position).ok_or_else(|| non_finite("position", "v", vertex))?;
        let tex_coord = if has_tex_coords {
            let [u, v] = mesh
                .texcoords
                .get(2 * i..2 * i + 2)
                .and_then(finite_array::<_, 2>)
                .ok_or_else(|| non_finite("texture coordinate", "vt", vertex))?;
            [u, 1.0 - v]
        } else {
            [0.0, 0.0]
        };
        let file_normal = if has_normals {
            let normal = mesh
                .normals
                .get(3 * i..3 * i + 3)
                .and_then(finite_array::<_, 3>)
                .ok_or_else(|| non_finite("normal", "vn", vertex))?;
            let normal = DVec3::from(glam::Vec3::from(normal));
            let length = normal.length();
            (length > TINY_LENGTH).then(|| (normal / length).as_vec3().to_array())
        } else {
            None
        };
        needs_normal.push(file_normal.is_none());
        vertices.push(Vertex {
            position,
            tex_coord,
            normal: file_normal.unwrap_or(FALLBACK_NORMAL),
        });
    }
    Ok(!has_tex_coords && !mesh.texcoords.is_empty())
}

/// Vertex `vertex` (of the merged mesh) has a non-finite `what`; the message
/// names the first `keyword` line with one, since tobj renumbers vertices.
fn non_finite_error(
    path: &Path,
    statements: &Statements,
    what: &str,
    keyword: &str,
    vertex: usize,
) -> MeshError {
    let hint = match non_finite_line(statements.joined().as_bytes(), keyword) {
        Some(line) => format!(" (the first `{keyword}` line with one is line {line})"),
        None => String::new(),
    };
    MeshError::obj(
        path,
        None,
        format!("vertex {vertex} has a non-finite {what} (NaN or infinite){hint}"),
    )
}

/// Appends one model's triangles, its indices moved past the `base` vertices
/// of the models before it.
fn append_indices(
    path: &Path,
    model: &tobj::Model,
    base: usize,
    indices: &mut Vec<u32>,
) -> Result<(), MeshError> {
    let mesh = &model.mesh;
    let count = mesh.positions.len() / 3;
    // tobj builds these indices itself, so a failure here is a tobj bug;
    // checked anyway because an index past the buffer is a GPU fault.
    if mesh.indices.len() % 3 != 0 {
        return Err(MeshError::obj(
            path,
            None,
            format!(
                "model \"{}\" has {} indices, not a whole number of triangles",
                model.name,
                mesh.indices.len()
            ),
        ));
    }
    for &index in &mesh.indices {
        if index as usize >= count {
            return Err(MeshError::obj(
                path,
                None,
                format!(
                    "model \"{}\" has index {index} but only {count} vertices",
                    model.name
                ),
            ));
        }
        // base + index < total <= MAX_VERTICES, so this fits.
        indices.push((base + index as usize) as u32);
    }
    Ok(())
}
