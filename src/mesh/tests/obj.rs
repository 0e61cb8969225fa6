//! The OBJ reader: what a good file gives, and that a bad one is refused
//! with its path and, where it can be found, its line.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::DVec3;

use super::{close, triangles, v3};
use crate::mesh::normals::face_cross;
use crate::mesh::{Mesh, MeshError, FALLBACK_NORMAL};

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
    let mesh = load("v 0 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 0\nvn 0 2 0\nf 1//1 2//2 3//1\n").unwrap();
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
fn obj_polygons_become_fans_and_points_lines_are_dropped_with_warnings() {
    let file = TempObj::new(
        b"v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\n\
          f 1 2 3 4 5\nf 1\nf 1 2\nl 1 2\np 1\nl 2 3 4\n",
    );
    let read = crate::mesh::read_obj(&file.0, crate::mesh::Materials::Ignore).unwrap();
    let mesh = read.merged();
    assert_eq!(mesh.triangle_count(), 3);
    assert_eq!(mesh.vertices.len(), 5);
    assert!(mesh.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
    // tobj reads `l` as a face: `l 2 3 4` would be a triangle. Dropped here.
    let lines: Vec<(Option<usize>, usize)> = read
        .warnings
        .as_slice()
        .iter()
        .map(|w| (w.line, w.more))
        .collect();
    assert_eq!(
        lines,
        [(Some(7), 0), (Some(8), 0), (Some(9), 1), (Some(10), 0)]
    );
    assert!(read.warnings.as_slice()[2].message.contains("polyline"));
    // The strict loader refuses what needed a repair, naming the first.
    let error = Mesh::load_obj(&file.0).unwrap_err().to_string();
    assert!(error.contains(":7: a face with 1 corner"), "{error}");
}

#[test]
fn obj_vertex_colours_are_warned_of_at_their_first_line_in_clean_and_other_files() {
    // The second file has a comment, so its lines take the full path; the
    // first is clean, so its `v` lines pass on their keyword alone and the
    // colours are found after tobj read them. Both say the same.
    for text in [
        "s 1\nv 0 0 0 1 1 1\nv 1 0 0 1 0 0\nv 0 1 0 0 1 0\nf 1 2 3\n",
        "s 1\nv 0 0 0 1 1 1\nv 1 0 0 1 0 0\nv 0 1 0 0 1 0 # green\nf 1 2 3\n",
    ] {
        let file = TempObj::new(text.as_bytes());
        let read = crate::mesh::read_obj(&file.0, crate::mesh::Materials::Ignore).unwrap();
        let warnings = read.warnings.as_slice();
        assert_eq!(warnings.len(), 1, "{text:?}: {warnings:?}");
        assert_eq!(
            (warnings[0].line, warnings[0].more),
            (Some(2), 2),
            "{text:?}"
        );
        assert!(warnings[0].message.contains("vertex colours"));
        assert_eq!(read.merged().triangle_count(), 1);
    }
}

#[test]
fn obj_comments_after_numbers_are_cut_and_names_keep_theirs() {
    let mesh = load("v 0 0 0 # origin\nv 1 0 0#x\nv 0 1 0\ng part#1\nf 1 2 3 # one\n").unwrap();
    assert_eq!(mesh.triangle_count(), 1);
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
        ("vn 0 0\n".to_owned(), 1, "`vn`"),
        ("vt 0\n".to_owned(), 1, "`vt`"),
        (format!("{tri}f 1/a 2 3\n"), 4, "face corner"),
        (format!("{tri}f 1/1/1/1 2 3\n"), 4, "face corner"),
        (format!("{tri}f 1.5 2 3\n"), 4, "face corner"),
        (format!("{tri}f 1 2 9\n"), 4, "`v` that does not exist"),
        (format!("{tri}f 0 1 2\n"), 4, "`v` index 0 does not exist"),
        (format!("{tri}f -1 -2 -4\n"), 4, "`v` that does not exist"),
        (
            format!("{tri}f 1 2 3\nf 1 2 4\n"),
            5,
            "`v` that does not exist",
        ),
        (format!("{tri}vn 0 0 1\nf 1//1 2//1 3//7\n"), 5, "`vn`"),
        (format!("{tri}vt 0 0\nf 1/1 2/1 3/2\n"), 5, "`vt`"),
        (format!("{tri}f 1 2 3\nf\n"), 5, "a face with 0 corner(s)"),
        (format!("{tri}f 1/0 2/1 3/1\nvt 0 0\n"), 4, "`vt` index 0"),
        (format!("{tri}f 1 2 3\ncurv 0 1 1 2\n"), 5, "free-form"),
        (
            format!("{tri}f 1 2 3\nfrobnicate\n"),
            5,
            "unknown statement `frobnicate`",
        ),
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
fn obj_binary_garbage_is_read_as_windows_1252_and_refused_for_what_it_lacks() {
    // Bytes that are not UTF-8 are read as Windows-1252 (a warning, so the
    // strict loader refuses the file at that line)...
    let mut bytes = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n# caf\xe9\n".to_vec();
    bytes.extend([0xff, 0xfe, 0x00, 0x9f, 0x92, 0x96, b'\n', 0xc3, 0x28]);
    let message = rejected(&bytes, Some(5));
    assert!(message.contains("not UTF-8"), "{message:?}");
    // ...and a binary file is then refused for having no face.
    let message = rejected(
        &[0x7f, b'E', b'L', b'F', 2, 1, 1, 0, 0xff, 0xff, 0x80],
        None,
    );
    assert!(message.contains("no triangles"), "{message:?}");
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
