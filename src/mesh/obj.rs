//! The OBJ reader, on top of tobj: [`Mesh::load_obj`] merges a file's models
//! into one mesh, [`load_obj_parts`] splits it by material and reads the MTL
//! files it names.
//!
//! tobj parses; this file runs it (with a panic caught, see
//! `run_tobj_with`), then checks what it returns against everything the
//! renderer relies on (finite numbers, indices in range, at most
//! [`MAX_VERTICES`] vertices, at least one triangle) and fills in the normals
//! a file leaves out. Where tobj refuses a file, its error has no line;
//! [`super::obj_fault`] finds it.

use std::path::{Path, PathBuf};

use glam::DVec3;

use super::obj_fault::{
    first_fault, locate_tobj_error, non_finite_line, short_colour_line, tobj_reason,
};
use super::{Mesh, MeshError, Vertex, FALLBACK_NORMAL, MAX_VERTICES, TINY_LENGTH};

impl Mesh {
    /// Loads an OBJ with tobj (triangulate = true, single_index = true, ignore
    /// points and lines), merging all models into one mesh.
    ///
    /// - Polygons are split into triangle fans, so they must be convex.
    /// - Texture coordinates are flipped to `[u, 1 - v]` (see the [module docs](super)).
    ///   A model whose face corners do not all name a `vt` gets `[0, 0]`
    ///   everywhere, since tobj then no longer says which corner had which.
    /// - Normals from the file are normalised. Where a model has none (or not
    ///   on every corner), and for a file normal of zero length, the vertex
    ///   normal is computed from the faces: the sum of the un-normalised cross
    ///   products `e1 × e2` of the triangles around it (so each face weighs by
    ///   its area, and zero-area faces add nothing), normalised; a vertex whose
    ///   sum is zero gets [`FALLBACK_NORMAL`].
    /// - `mtllib` and `usemtl` are ignored (though tobj still rejects a
    ///   `usemtl` without a name): the renderer sets its own material, and a
    ///   file must not make us open other files.
    ///
    /// # Errors
    ///
    /// [`MeshError::Io`] if the file cannot be read, and [`MeshError::Obj`] if
    /// it does not parse, holds no triangle, refers to a missing index, has a
    /// non-finite number in a position, normal or texture coordinate, or has
    /// more than [`MAX_VERTICES`] vertices. Where the fault is on one line,
    /// the message says `path:LINE: reason`. Vertex numbers in messages count
    /// the merged mesh's vertices, not the file's `v` lines, because tobj
    /// renumbers them.
    pub fn load_obj(path: &Path) -> Result<Mesh, MeshError> {
        let bytes = read_obj(path)?;
        parse_obj(path, &bytes)
    }
}

/// The OBJ file's bytes. Reading them ourselves keeps the io error's text
/// (tobj's own `load_obj` only says "open file failed") and gives the line
/// finder the same text the parser saw.
fn read_obj(path: &Path) -> Result<Vec<u8>, MeshError> {
    std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// A material from an OBJ's MTL file (`Ka`, `Kd`, `Ks`, `Ke`, `Ns`, `map_Kd`);
/// what the file leaves out is `None`.
#[derive(Clone, Debug, PartialEq)]
pub struct MtlMaterial {
    /// `newmtl` name.
    pub name: String,
    /// The MTL file it came from.
    pub file: PathBuf,
    /// `Ka`.
    pub ambient: Option<[f32; 3]>,
    /// `Kd`.
    pub diffuse: Option<[f32; 3]>,
    /// `Ks`.
    pub specular: Option<[f32; 3]>,
    /// `Ke`.
    pub emission: Option<[f32; 3]>,
    /// `Ns`.
    pub shininess: Option<f32>,
    /// `map_Kd`, resolved against the MTL file's folder.
    pub diffuse_texture: Option<PathBuf>,
}

/// One part of an OBJ: the faces that use one material (or none).
#[derive(Clone, Debug, PartialEq)]
pub struct ObjPart {
    /// The faces, with normals computed as [`Mesh::load_obj`] does.
    pub mesh: Mesh,
    /// Their `usemtl` material, if the OBJ names one its MTL files define.
    pub material: Option<MtlMaterial>,
}

/// Loads an OBJ and the MTL files it names (`mtllib`, relative to the OBJ),
/// split into one [`ObjPart`] per material. A `mtllib` that cannot be read
/// or parsed is an error naming that file.
pub fn load_obj_parts(path: &Path) -> Result<Vec<ObjPart>, MeshError> {
    let bytes = read_obj(path)?;
    let folder = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let failure: std::cell::RefCell<Option<MeshError>> = std::cell::RefCell::new(None);
    let loaded_from: std::cell::RefCell<Vec<PathBuf>> = std::cell::RefCell::new(Vec::new());
    let loader = |name: &Path| {
        let file = folder.join(name);
        let result = match std::fs::read(&file) {
            Err(source) => Err((
                format!("cannot read the MTL file: {source}"),
                tobj::LoadError::OpenFileFailed,
            )),
            Ok(text) => match short_colour_line(&text) {
                // tobj 4.0.5 panics on these (an unwrap in parse_float3);
                // found by tests/fuzz_parsers.rs, so refused first, by line.
                Some((line, key)) => Err((
                    format!("line {line}: `{key}` needs three numbers (r g b)"),
                    tobj::LoadError::MaterialParseError,
                )),
                None => {
                    tobj::load_mtl_buf(&mut &text[..]).map_err(|e| (tobj_reason(e).to_owned(), e))
                }
            },
        };
        match result {
            Ok(materials) => {
                loaded_from
                    .borrow_mut()
                    .extend(std::iter::repeat_n(file, materials.0.len()));
                Ok(materials)
            }
            Err((reason, error)) => {
                failure
                    .borrow_mut()
                    .get_or_insert(obj_error(&file, None, reason));
                Err(error)
            }
        }
    };
    let (models, materials) = match run_tobj_with(&bytes, &loader) {
        Ok(Ok(loaded)) => loaded,
        Ok(Err(error)) => {
            return Err(obj_error(
                path,
                locate_tobj_error(&bytes, error),
                tobj_reason(error).to_owned(),
            ))
        }
        Err(message) => {
            return Err(obj_error(
                path,
                None,
                format!("the OBJ parser (tobj) panicked on this file ({message})"),
            ))
        }
    };
    if let Some(error) = failure.into_inner() {
        return Err(error);
    }
    split_by_material(path, &bytes, &models, &materials, &loaded_from.into_inner())
}

/// One [`ObjPart`] per material id the models use (`None` first), each with
/// its models merged; `sources[i]` is the MTL file that defined `materials[i]`.
fn split_by_material(
    path: &Path,
    bytes: &[u8],
    models: &[tobj::Model],
    materials: &[tobj::Material],
    sources: &[PathBuf],
) -> Result<Vec<ObjPart>, MeshError> {
    let mut ids: Vec<Option<usize>> = models.iter().map(|m| m.mesh.material_id).collect();
    ids.sort();
    ids.dedup();
    let mut parts = Vec::with_capacity(ids.len());
    for id in ids {
        let group: Vec<tobj::Model> = models
            .iter()
            .filter(|m| m.mesh.material_id == id)
            .cloned()
            .collect();
        let mesh = merge_models(path, bytes, &group)?;
        let material = id
            .and_then(|i| materials.get(i).map(|m| (i, m)))
            .map(|(i, m)| mtl_material(m, sources.get(i).cloned().unwrap_or_default()));
        parts.push(ObjPart { mesh, material });
    }
    Ok(parts)
}

/// tobj's material as the renderer takes it, read from MTL file `file`.
fn mtl_material(m: &tobj::Material, file: PathBuf) -> MtlMaterial {
    let three = |v: Option<[f32; 3]>| v.map(|c| c.map(to_f32));
    MtlMaterial {
        name: m.name.clone(),
        diffuse_texture: m
            .diffuse_texture
            .as_ref()
            .map(|t| file.parent().unwrap_or(Path::new("")).join(t)),
        file,
        ambient: three(m.ambient),
        diffuse: three(m.diffuse),
        specular: three(m.specular),
        emission: three(m.emissive),
        shininess: m.shininess.map(to_f32),
    }
}

/// What tobj made of a file: its models, its error, or its panic's message.
type TobjOutcome = Result<Result<Vec<tobj::Model>, tobj::LoadError>, String>;

/// Runs tobj on the file's bytes with the options [`Mesh::load_obj`] documents.
pub(super) fn run_tobj(bytes: &[u8]) -> TobjOutcome {
    run_tobj_with(bytes, &|_| Err(tobj::LoadError::OpenFileFailed))
        .map(|r| r.map(|(models, _)| models))
}

/// Models and materials, or tobj's error, or a panic message.
type TobjWithMaterials =
    Result<Result<(Vec<tobj::Model>, Vec<tobj::Material>), tobj::LoadError>, String>;

fn run_tobj_with(
    bytes: &[u8],
    material_loader: &dyn Fn(&Path) -> tobj::MTLLoadResult,
) -> TobjWithMaterials {
    // With tobj's default features every field is named here; the update
    // keeps this compiling when another crate switches on one that adds
    // fields (`merging`, `reordering`).
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    // tobj is a third-party parser fed with user input, and the renderer must
    // report a bad file, never crash on one. (It does panic: in a debug build
    // a far out-of-range negative `vt` or `vn` index overflows its index
    // arithmetic.) The default panic hook still prints the panic; replacing it
    // would change process-wide state behind the caller's back.
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        tobj::load_obj_buf(&mut &bytes[..], &options, material_loader)
            .map(|(models, materials)| (models, materials.unwrap_or_default()))
    }))
    .map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "no message".to_owned())
    })
}

/// [`Mesh::load_obj`] after the file has been read.
pub(super) fn parse_obj(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshError> {
    match run_tobj(bytes) {
        Ok(Ok(models)) => merge_models(path, bytes, &models),
        Ok(Err(error)) => Err(obj_error(
            path,
            locate_tobj_error(bytes, error),
            tobj_reason(error).to_owned(),
        )),
        // The panic does not say where; a fault by tobj's own rules, if one
        // can be found, is the likeliest place and is worth fixing anyway.
        Err(message) => {
            let panicked = format!("the OBJ parser (tobj) panicked on this file ({message})");
            Err(match first_fault(bytes) {
                Some((line, error)) => obj_error(
                    path,
                    Some(line),
                    format!("{panicked}; this line has a fault: {}", tobj_reason(error)),
                ),
                None => obj_error(path, None, panicked),
            })
        }
    }
}

fn obj_error(path: &Path, line: Option<usize>, reason: String) -> MeshError {
    MeshError::Obj {
        path: path.to_path_buf(),
        line,
        reason,
    }
}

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

/// Joins tobj's models into one mesh, checking everything the renderer relies on.
fn merge_models(path: &Path, bytes: &[u8], models: &[tobj::Model]) -> Result<Mesh, MeshError> {
    let total: usize = models.iter().map(|m| m.mesh.positions.len() / 3).sum();
    if total > MAX_VERTICES as usize {
        return Err(obj_error(
            path,
            None,
            format!("{total} vertices, more than the cap of {MAX_VERTICES} vertices"),
        ));
    }
    let mut vertices = Vec::with_capacity(total);
    let mut indices = Vec::new();
    let mut needs_normal = Vec::with_capacity(total);
    for model in models {
        let base = vertices.len();
        append_vertices(path, bytes, &model.mesh, &mut vertices, &mut needs_normal)?;
        append_indices(path, model, base, &mut indices)?;
    }

    if indices.is_empty() {
        return Err(obj_error(
            path,
            None,
            "no triangles: the file has no face (`f` line) with three or more vertices".to_owned(),
        ));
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
fn append_vertices(
    path: &Path,
    bytes: &[u8],
    mesh: &tobj::Mesh,
    vertices: &mut Vec<Vertex>,
    needs_normal: &mut Vec<bool>,
) -> Result<(), MeshError> {
    let base = vertices.len();
    let count = mesh.positions.len() / 3;
    // In single-index mode tobj appends a normal or texture coordinate only
    // for corners that name one, so a partial list cannot be matched to
    // vertices and is treated as absent.
    let has_normals = mesh.normals.len() == 3 * count;
    let has_tex_coords = mesh.texcoords.len() == 2 * count;
    let non_finite = |what: &str, keyword: &str, vertex: usize| {
        non_finite_error(path, bytes, what, keyword, vertex)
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
    Ok(())
}

/// Vertex `vertex` (of the merged mesh) has a non-finite `what`; the message
/// names the first `keyword` line with one, since tobj renumbers vertices.
fn non_finite_error(
    path: &Path,
    bytes: &[u8],
    what: &str,
    keyword: &str,
    vertex: usize,
) -> MeshError {
    let hint = match non_finite_line(bytes, keyword) {
        Some(line) => format!(" (the first `{keyword}` line with one is line {line})"),
        None => String::new(),
    };
    obj_error(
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
        return Err(obj_error(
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
            return Err(obj_error(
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
