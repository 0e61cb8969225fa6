//! The OBJ reader, on top of tobj: [`read_obj`] reads a file as users have
//! them (any of the encodings of [`super::text`], the statements of
//! [`super::obj_statements`], the MTL files of [`super::mtl`], names found as
//! [`super::file_lookup`] finds them) and says in [`Warnings`] what it had to
//! guess or drop; [`Mesh::load_obj`] is the strict form, for files the
//! project writes itself.
//!
//! tobj parses the statements; this file runs it (with a panic caught, see
//! `run_tobj`), then checks what it returns against everything the
//! renderer relies on (finite numbers, indices in range, at most
//! [`MAX_VERTICES`] vertices, at least one triangle) and fills in the normals
//! a file leaves out. Where tobj refuses a file, its error has no line;
//! [`super::obj_fault`] finds it.

use std::path::{Path, PathBuf};

use glam::DVec3;

use super::mtl::{parse_mtl, MtlMaterial};
use super::obj_fault::{first_fault, locate_tobj_error, tobj_reason};
use super::obj_merge::merge_models;
use super::obj_statements::{read_statements, Counts, Statements};
use super::{Mesh, MeshError, MAX_VERTICES};
use crate::warning::Warnings;

impl Mesh {
    /// Loads an OBJ strictly, for files the project writes itself: every
    /// model merged into one mesh, `mtllib` and `usemtl` not opened, and any
    /// warning [`read_obj`] would give an error. See [`read_obj`] for what
    /// the mesh holds.
    ///
    /// # Errors
    ///
    /// As [`read_obj`], and [`MeshError::Obj`] with the first warning.
    pub fn load_obj(path: &Path) -> Result<Mesh, MeshError> {
        let file = read_obj(path, Materials::Ignore)?;
        strict(&file.warnings)?;
        Ok(file.merged())
    }
}

/// A warning as an error (`--strict`, and [`Mesh::load_obj`]).
///
/// # Errors
///
/// [`MeshError::Obj`] naming the first warning's file and line.
pub fn strict(warnings: &Warnings) -> Result<(), MeshError> {
    match warnings.as_slice().first() {
        None => Ok(()),
        Some(w) => Err(MeshError::Obj {
            path: w.file.clone(),
            line: w.line,
            reason: format!("{} (a warning, refused as strict)", w.message),
        }),
    }
}

/// Whether [`read_obj`] opens the file's MTL libraries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Materials {
    /// Read them, and split the mesh into one [`ObjPart`] per material.
    Read,
    /// Leave them closed (the caller draws its own material): one part.
    Ignore,
}

/// One part of an OBJ: the faces that use one material (or none).
#[derive(Clone, Debug, PartialEq)]
pub struct ObjPart {
    /// The faces, with normals computed as [`read_obj`] says.
    pub mesh: Mesh,
    /// Their `usemtl` material, if an MTL file defines it.
    pub material: Option<MtlMaterial>,
    /// The `o`/`g` names of its faces, in file order, each once.
    pub groups: Vec<String>,
}

/// Everything read from an OBJ file, and what was odd about it.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjFile {
    /// The file.
    pub path: PathBuf,
    /// How its bytes were decoded (`UTF-8`, `UTF-16BE`, `UTF-16LE`).
    pub encoding: &'static str,
    /// The statements kept, by kind.
    pub counts: Counts,
    /// The MTL files read, in order.
    pub mtl_files: Vec<PathBuf>,
    /// Every material they define, in order.
    pub materials: Vec<MtlMaterial>,
    /// The parts: faces without a material first, then by material.
    pub parts: Vec<ObjPart>,
    /// What had to be guessed or dropped.
    pub warnings: Warnings,
}

impl ObjFile {
    /// The whole model's bounding sphere (as [`Mesh::bounding_sphere`] of
    /// [`ObjFile::merged`], without making that copy): the fit of every part.
    #[must_use]
    pub fn bounding_sphere(&self) -> (DVec3, f64) {
        let points = || {
            self.parts
                .iter()
                .flat_map(|p| &p.mesh.vertices)
                .map(|v| DVec3::from(v.position.map(f64::from)))
        };
        let Some(first) = points().next() else {
            return (DVec3::ZERO, 0.0);
        };
        let (lo, hi) = points().fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)));
        let centre = (lo + hi) * 0.5;
        let radius = points().map(|p| (p - centre).length()).fold(0.0, f64::max);
        (centre, radius)
    }

    /// All parts as one mesh, in part order, without a copy where the file
    /// has one part (the usual case), the file's parts given up.
    #[must_use]
    pub fn into_merged(mut self) -> Mesh {
        if self.parts.len() == 1 {
            return self.parts.remove(0).mesh;
        }
        self.merged()
    }

    /// All parts as one mesh, in part order.
    #[must_use]
    pub fn merged(&self) -> Mesh {
        let mut mesh = Mesh {
            vertices: Vec::new(),
            indices: Vec::new(),
        };
        for part in &self.parts {
            // Parts together hold at most MAX_VERTICES vertices (checked
            // when read), so every index fits in u32.
            let base = mesh.vertices.len() as u32;
            mesh.vertices.extend_from_slice(&part.mesh.vertices);
            mesh.indices
                .extend(part.mesh.indices.iter().map(|i| i + base));
        }
        mesh
    }
}

/// Reads an OBJ (and, with [`Materials::Read`], its MTL files).
///
/// - Polygons are split into triangle fans, so they must be convex.
/// - Texture coordinates are flipped to `[u, 1 - v]` (see the [module docs](super)).
///   A model whose face corners do not all name a `vt` gets `[0, 0]`
///   everywhere, with a warning, since tobj then no longer says which corner
///   had which.
/// - Normals from the file are normalised. Where a model has none (or not
///   on every corner), and for a file normal of zero length, the vertex
///   normal is computed from the faces: the sum of the un-normalised cross
///   products `e1 × e2` of the triangles around it (so each face weighs by
///   its area, and zero-area faces add nothing), normalised; a vertex whose
///   sum is zero gets [`FALLBACK_NORMAL`](super::FALLBACK_NORMAL).
/// - A missing MTL file or texture, an unknown statement, a `usemtl` no MTL
///   file defines: a warning, and the file is read on without it.
///
/// # Errors
///
/// [`MeshError::Io`] if the file cannot be read, and [`MeshError::Obj`] if
/// it does not parse, holds no triangle, refers to a missing index (naming
/// `v`, `vt` or `vn`), has a non-finite number in a position, normal or
/// texture coordinate, or has more than [`MAX_VERTICES`] vertices; or if an
/// MTL file it opens has a malformed statement. Where the fault is on one
/// line, the message says `path:LINE: reason`. Vertex numbers in messages
/// count the merged mesh's vertices, not the file's `v` lines, because tobj
/// renumbers them.
pub fn read_obj(path: &Path, materials: Materials) -> Result<ObjFile, MeshError> {
    let started = std::time::Instant::now();
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    crate::trace::step(
        started,
        "read the OBJ file",
        format_args!("{} bytes", bytes.len()),
    );
    parse_obj_file(path, &bytes, materials)
}

/// [`read_obj`] after the file has been read.
pub(super) fn parse_obj_file(
    path: &Path,
    bytes: &[u8],
    materials: Materials,
) -> Result<ObjFile, MeshError> {
    let started = std::time::Instant::now();
    let mut warnings = Warnings::new();
    let decoded = super::text::decode(bytes);
    if let Some((line, message)) = decoded.warning() {
        warnings.push(path, line, message);
    }
    let statements = read_statements(path, &decoded.text, &mut warnings)
        .map_err(|(line, reason)| MeshError::obj(path, Some(line), reason))?;
    crate::trace::step(
        started,
        "decode + statements",
        format_args!(
            "{}, {} lines changed for tobj",
            decoded.encoding,
            statements.changed_lines()
        ),
    );
    let (mtl_files, library) = match materials {
        Materials::Read => read_libraries(path, &statements, &mut warnings)?,
        Materials::Ignore => (Vec::new(), Vec::new()),
    };
    let chosen = match materials {
        Materials::Read => choose_materials(path, &statements, &library, &mtl_files, &mut warnings),
        Materials::Ignore => vec![None; statements.usemtls.len()],
    };
    let tobj_started = std::time::Instant::now();
    let models = run_and_locate(path, &statements)?;
    crate::trace::step(
        tobj_started,
        "tobj::load_obj_buf",
        format_args!("{} bytes of statements parsed", decoded.text.len()),
    );
    if models.iter().any(|m| !m.mesh.vertex_color.is_empty()) {
        for line in statements.coloured_vertex_lines() {
            warnings.push(
                path,
                Some(line),
                "vertex colours (`v x y z r g b`) are not drawn; ignored",
            );
        }
    }
    let checked = std::time::Instant::now();
    let parts = split_by_material(path, &models, &statements, &chosen, &library, &mut warnings)?;
    crate::trace::step(
        checked,
        "check the OBJ's numbers",
        "finite, indices in range; missing normals from the faces",
    );
    Ok(ObjFile {
        path: path.to_path_buf(),
        encoding: decoded.encoding,
        counts: statements.counts,
        mtl_files,
        materials: library,
        parts,
        warnings,
    })
}

/// The MTL files the `mtllib` lines name, read in order: the files found
/// and every material they define. One that cannot be found or read is a
/// warning; one that has a malformed statement is an error naming its line.
fn read_libraries(
    path: &Path,
    statements: &Statements,
    warnings: &mut Warnings,
) -> Result<(Vec<PathBuf>, Vec<MtlMaterial>), MeshError> {
    let folder = path.parent().unwrap_or(Path::new(""));
    let mut files: Vec<PathBuf> = Vec::new();
    let mut materials = Vec::new();
    for mtllib in &statements.mtllibs {
        let written = mtllib.value.as_str();
        // A name may hold spaces, or a line may list several files: the
        // whole rest first, then each word.
        let found = match super::file_lookup::find(folder, written) {
            Ok(found) => vec![Ok(found)],
            Err(why) if written.split_whitespace().count() > 1 => {
                let each: Vec<_> = written
                    .split_whitespace()
                    .map(|w| super::file_lookup::find(folder, w).map_err(|e| (w.to_owned(), e)))
                    .collect();
                if each.iter().all(Result::is_err) {
                    vec![Err((written.to_owned(), why))]
                } else {
                    each
                }
            }
            Err(why) => vec![Err((written.to_owned(), why))],
        };
        for result in found {
            let found = match result {
                Ok(found) => found,
                Err((name, why)) => {
                    warnings.push(
                        path,
                        Some(mtllib.line),
                        format!("mtllib {name:?}: {why}; its materials are drawn with the default material"),
                    );
                    continue;
                }
            };
            if let Some(guess) = &found.guess {
                warnings.push(path, Some(mtllib.line), format!("mtllib: {guess}"));
            }
            if files.contains(&found.path) {
                continue;
            }
            let bytes = match std::fs::read(&found.path) {
                Ok(bytes) => bytes,
                Err(e) => {
                    warnings.push(
                        path,
                        Some(mtllib.line),
                        format!("mtllib {}: cannot read it ({e}); its materials are drawn with the default material", found.path.display()),
                    );
                    continue;
                }
            };
            let decoded = super::text::decode(&bytes);
            if let Some((line, message)) = decoded.warning() {
                warnings.push(&found.path, line, message);
            }
            let read = parse_mtl(&found.path, &decoded.text, warnings)
                .map_err(|(line, reason)| MeshError::obj(&found.path, Some(line), reason))?;
            materials.extend(read);
            files.push(found.path);
        }
    }
    Ok((files, materials))
}

/// For each `usemtl`, the index into `library` of its material (the last
/// definition of the name), or `None`, with a warning, for the default.
fn choose_materials(
    path: &Path,
    statements: &Statements,
    library: &[MtlMaterial],
    mtl_files: &[PathBuf],
    warnings: &mut Warnings,
) -> Vec<Option<usize>> {
    statements
        .usemtls
        .iter()
        .map(|usemtl| {
            let name = usemtl.value.as_str();
            let found = library.iter().rposition(|m| m.name == name);
            let line = Some(usemtl.line);
            match (name.is_empty(), found) {
                (false, Some(k)) => Some(k),
                (true, Some(k)) => {
                    warnings.push(
                        path,
                        line,
                        format!(
                            "`usemtl` without a name: the MTL's unnamed material ({}:{})",
                            library[k].file.display(),
                            library[k].line
                        ),
                    );
                    Some(k)
                }
                (true, None) => {
                    warnings.push(path, line, "`usemtl` without a name: the default material");
                    None
                }
                (false, None) => {
                    let place = if mtl_files.is_empty() {
                        "no MTL file was read".to_owned()
                    } else {
                        format!(
                            "no MTL file defines it ({})",
                            mtl_files
                                .iter()
                                .map(|f| f.display().to_string())
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    };
                    warnings.push(
                        path,
                        line,
                        format!("material {name:?}: {place}; drawn with the default material"),
                    );
                    None
                }
            }
        })
        .collect()
}

/// tobj's models for the prepared text, or its error at the line
/// [`super::obj_fault`] finds (in the text joined into one string, made only
/// now that it is needed).
fn run_and_locate(path: &Path, statements: &Statements) -> Result<Vec<tobj::Model>, MeshError> {
    let outcome = run_tobj(statements.reader());
    let text = || statements.joined().into_bytes();
    match outcome {
        Ok(Ok(models)) => Ok(models),
        Ok(Err(error)) => Err(MeshError::obj(
            path,
            locate_tobj_error(&text(), error),
            tobj_reason(error).to_owned(),
        )),
        // The panic does not say where; a fault by tobj's own rules, if one
        // can be found, is the likeliest place and is worth fixing anyway.
        Err(message) => {
            let panicked = format!("the OBJ parser (tobj) panicked on this file ({message})");
            Err(match first_fault(&text()) {
                Some((line, error)) => MeshError::obj(
                    path,
                    Some(line),
                    format!("{panicked}; this line has a fault: {}", tobj_reason(error)),
                ),
                None => MeshError::obj(path, None, panicked),
            })
        }
    }
}

/// One [`ObjPart`] per material the models use (`None` first, then in
/// library order), each with its models merged.
fn split_by_material(
    path: &Path,
    models: &[tobj::Model],
    statements: &Statements,
    chosen: &[Option<usize>],
    library: &[MtlMaterial],
    warnings: &mut Warnings,
) -> Result<Vec<ObjPart>, MeshError> {
    let total: usize = models.iter().map(|m| m.mesh.positions.len() / 3).sum();
    if total > MAX_VERTICES as usize {
        return Err(MeshError::obj(
            path,
            None,
            format!("{total} vertices, more than the cap of {MAX_VERTICES} vertices"),
        ));
    }
    let material_of = |model: &tobj::Model| {
        statements
            .group_of(&model.name)
            .and_then(|g| g.usemtl)
            .and_then(|u| chosen.get(u).copied().flatten())
    };
    let group_of = |model: &tobj::Model| {
        statements
            .group_of(&model.name)
            .map(|g| g.name.clone())
            .unwrap_or_default()
    };
    let mut ids: Vec<Option<usize>> = models.iter().map(material_of).collect();
    ids.sort();
    ids.dedup();
    let mut parts = Vec::with_capacity(ids.len());
    for id in ids {
        let group: Vec<&tobj::Model> = models.iter().filter(|m| material_of(m) == id).collect();
        let material = id.and_then(|i| library.get(i)).cloned();
        let label = material
            .as_ref()
            .map_or("the faces without a material".to_owned(), |m| {
                format!("the faces of material {:?}", m.name)
            });
        let mut groups: Vec<String> = Vec::new();
        for name in group.iter().map(|m| group_of(m)) {
            if !groups.contains(&name) {
                groups.push(name);
            }
        }
        let mesh = merge_models(path, statements, &group, &label, warnings)?;
        parts.push(ObjPart {
            mesh,
            material,
            groups,
        });
    }
    if parts.iter().all(|p| p.mesh.indices.is_empty()) {
        let c = statements.counts;
        let dropped = if c.polylines + c.points > 0 {
            format!(
                " ({} `l` polylines and {} `p` points are not drawn)",
                c.polylines, c.points
            )
        } else {
            String::new()
        };
        return Err(MeshError::obj(
            path,
            None,
            format!("no triangles: the file has no face (`f` line) with three or more vertices{dropped}"),
        ));
    }
    parts.retain(|p| !p.mesh.indices.is_empty());
    Ok(parts)
}

/// What tobj made of a file: its models, its error, or its panic's message.
type TobjOutcome = Result<Result<Vec<tobj::Model>, tobj::LoadError>, String>;

/// Runs tobj on the prepared text with the options [`read_obj`] documents.
/// No material library is loaded: the statements pass has turned every
/// `mtllib` and `usemtl` into something else ([`super::obj_statements`]).
pub(super) fn run_tobj(mut text: impl std::io::BufRead) -> TobjOutcome {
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
        tobj::load_obj_buf(&mut text, &options, |_| {
            Err(tobj::LoadError::OpenFileFailed)
        })
        .map(|(models, _)| models)
    }))
    .map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "no message".to_owned())
    })
}

/// [`Mesh::load_obj`] after the file has been read (for the fuzzing tests).
#[cfg(test)]
pub(super) fn parse_obj(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshError> {
    let file = parse_obj_file(path, bytes, Materials::Ignore)?;
    strict(&file.warnings)?;
    Ok(file.merged())
}
