//! Real models, as users find them: small reproductions, written here, of
//! the OBJ/MTL files of Debian's `assimp-testmodels` (Blender, LightWave,
//! 3ds Max, Windows, Latin-1, UTF-16) and what each pins down. The reader
//! reads what the widely used loaders read, and says what it repaired; the
//! render binary draws a model as authored, frames it, and never writes a
//! silent blank image.

mod common;

use common::{phongvk, text};

use std::path::Path;

use phongvk::mesh::{read_obj, Materials, ObjFile};

fn read(path: &Path) -> ObjFile {
    read_obj(path, Materials::Read).unwrap_or_else(|e| panic!("{e}"))
}

fn warnings(file: &ObjFile) -> Vec<String> {
    file.warnings
        .as_slice()
        .iter()
        .map(ToString::to_string)
        .collect()
}

/// A 2×2 PNG of one colour.
fn png(path: &Path, rgb: [u8; 3]) {
    let img = image::RgbImage::from_pixel(2, 2, image::Rgb(rgb));
    img.save(path).expect("write a PNG");
}

/// A unit quad in z = 0 facing +Z, with texture coordinates.
const QUAD: &str = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";

/// spider.obj: every material `Ns 0.000000` (the guards define x⁰ = 1) and
/// `map_Kd .\wal67ar_small.jpg` (a Windows separator); a texture named in
/// another case than the file's is found too, with a warning.
#[test]
fn spider_ns_0_and_windows_texture_paths_are_read() {
    let dir = common::scratch("real-spider");
    png(&dir.join("wal67ar_small.png"), [200, 100, 50]);
    png(&dir.join("SpiderTex.png"), [10, 200, 10]);
    std::fs::write(
        dir.join("spider.mtl"),
        "newmtl Skin\nKd 0.8 0.8 0.8\nKs 0 0 0\nNs 0.000000\nmap_Kd .\\wal67ar_small.png\n\n\
         newmtl Leib\nNs 0\nmap_Kd spidertex.PNG\n",
    )
    .expect("write");
    std::fs::write(
        dir.join("spider.obj"),
        format!("mtllib spider.mtl\n{QUAD}g body\nusemtl Skin\nf 1/1 2/2 3/3\nusemtl Leib\nf 1/1 3/3 4/4\n"),
    )
    .expect("write");
    let file = read(&dir.join("spider.obj"));
    assert_eq!(file.parts.len(), 2);
    // The fit of every part is the whole model's sphere, found without a copy.
    assert_eq!(file.bounding_sphere(), file.merged().bounding_sphere());
    for part in &file.parts {
        let m = part.material.as_ref().expect("a material");
        assert_eq!(m.shininess.map(|s| s.value), Some(0.0));
        assert!(m.diffuse_texture.is_some(), "{} has its texture", m.name);
    }
    let w = warnings(&file);
    assert_eq!(w.len(), 1, "only the case guess warns: {w:?}");
    assert!(
        w[0].contains("spider.mtl:9: map_Kd: matched") && w[0].contains("without regard to case")
    );
    // Through a scene: both parts textured, Ns 0 accepted.
    let scene = phongvk::model::scene_file::parse_with_warnings(
        "[[object]]\nmesh = \"spider.obj\"\n",
        &dir.join("s.toml"),
    )
    .unwrap_or_else(|e| panic!("{e}"))
    .0;
    assert_eq!(scene.textures.len(), 2);
    assert!(scene
        .objects
        .iter()
        .all(|o| o.material.shininess == 0.0 && o.material.texture.is_some()));
}

/// regr01.obj: `usemtl Terraind\xe6k`, a Latin-1 `æ`, in the OBJ and its
/// MTL. Read as Windows-1252 in both, the names still match.
#[test]
fn regr01_latin1_names_match_between_obj_and_mtl() {
    let dir = common::scratch("real-regr01");
    std::fs::write(dir.join("r.mtl"), b"newmtl Terraind\xe6k\nKd 0.1 0.6 0.1\n").expect("write");
    let obj = [
        b"mtllib r.mtl\n".as_slice(),
        QUAD.as_bytes(),
        b"g Terraindek-01\nusemtl Terraind\xe6k\nf 1 2 3 4\n",
    ]
    .concat();
    std::fs::write(dir.join("r.obj"), obj).expect("write");
    let file = read(&dir.join("r.obj"));
    let m = file.parts[0].material.as_ref().expect("matched");
    assert_eq!(m.name, "Terraindæk");
    let w = warnings(&file);
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        w[0].contains("r.obj:11: not UTF-8; read as Windows-1252"),
        "{w:?}"
    );
    assert!(w[1].contains("r.mtl:1: not UTF-8"), "{w:?}");
}

/// empty_mat.obj (Blender 2.61): `newmtl ` and `usemtl ` with no name. The
/// empty `usemtl` takes the MTL's unnamed material where there is one, the
/// default material where there is none; a warning either way.
#[test]
fn empty_mat_usemtl_without_a_name_is_the_unnamed_or_default_material() {
    let dir = common::scratch("real-empty-mat");
    std::fs::write(
        dir.join("e.mtl"),
        "# Blender MTL File: ''\nnewmtl \nNs 0\nKd 0.8 0.8 0.8\nKs 0\n",
    )
    .expect("write");
    let obj = format!("mtllib e.mtl\n{QUAD}usemtl \nf 1 2 3\n");
    std::fs::write(dir.join("e.obj"), &obj).expect("write");
    let file = read(&dir.join("e.obj"));
    let m = file.parts[0]
        .material
        .as_ref()
        .expect("the unnamed material");
    assert_eq!(
        (m.name.as_str(), m.specular.map(|k| k.value)),
        ("", Some([0.0; 3]))
    );
    assert!(warnings(&file)[0]
        .contains("e.obj:10: `usemtl` without a name: the MTL's unnamed material"));
    std::fs::write(dir.join("e.mtl"), "newmtl other\n").expect("write");
    let file = read(&dir.join("e.obj"));
    assert!(file.parts[0].material.is_none());
    assert!(warnings(&file)[0].contains("without a name: the default material"));
}

/// box_UTF16BE.obj: UTF-16, big-endian, with its byte-order mark and CRLF.
/// Little-endian reads the same.
#[test]
fn utf16_files_with_a_byte_order_mark_are_read() {
    let dir = common::scratch("real-utf16");
    let obj = "# Vertices: 4\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\nfrobnicate\r\n";
    for (name, bytes) in [
        (
            "be.obj",
            [0xFE, 0xFF]
                .into_iter()
                .chain(obj.encode_utf16().flat_map(u16::to_be_bytes))
                .collect::<Vec<u8>>(),
        ),
        (
            "le.obj",
            [0xFF, 0xFE]
                .into_iter()
                .chain(obj.encode_utf16().flat_map(u16::to_le_bytes))
                .collect(),
        ),
    ] {
        std::fs::write(dir.join(name), bytes).expect("write");
        let file = read(&dir.join(name));
        assert_eq!(file.merged().triangle_count(), 1);
        let w = warnings(&file);
        assert!(w[0].contains("read as UTF-16"), "{w:?}");
        // Line numbers are the file's own, in any encoding.
        assert!(
            w[1].contains(&format!("{name}:6: unknown statement `frobnicate`")),
            "{w:?}"
        );
    }
}

/// The index errors name the attribute at fault: `v`, `vt` or `vn`.
#[test]
fn index_errors_name_the_right_attribute() {
    let dir = common::scratch("real-index");
    for (face, attribute) in [
        ("f 1/9 2/1 3/1", "`vt`"),
        ("f 1/1/9 2/1/1 3/1/1", "`vn`"),
        ("f 1/1 2/1 9/1", "`v`"),
        ("f 1/-9 2/1 3/1", "`vt`"),
    ] {
        let path = dir.join("i.obj");
        std::fs::write(
            &path,
            format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n{face}\n"),
        )
        .expect("write");
        let error = read_obj(&path, Materials::Read)
            .expect_err(face)
            .to_string();
        assert!(
            error.contains("i.obj:6: ")
                && error.contains(&format!(
                    "a face refers to a {attribute} that does not exist"
                )),
            "{face}: {error}"
        );
    }
}

/// testline.obj and testpoints.obj: only `l` and `p`, which tobj would
/// read as faces (a filled box). Not drawn, so there is nothing to render,
/// and the error says why.
#[test]
fn polylines_and_points_are_not_drawn_and_alone_give_a_clear_error() {
    let dir = common::scratch("real-lines");
    std::fs::write(
        dir.join("l.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\np 1 2\n",
    )
    .expect("write");
    let error = read_obj(&dir.join("l.obj"), Materials::Read)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("no triangles") && error.contains("1 `l` polylines and 1 `p` points"),
        "{error}"
    );
}

/// MTL statements the model cannot draw are named, each once per file with
/// the count of the lines like it.
#[test]
fn mtl_statements_not_drawn_are_named_once_per_kind() {
    let dir = common::scratch("real-mtl-kinds");
    png(&dir.join("t.png"), [1, 2, 3]);
    std::fs::write(
        dir.join("k.mtl"),
        "Kd 1 1 1\nnewmtl a\nKd 1 1 1\nd 0.5\nillum 7\nmap_Bump b.png\nKm 0.05\nKm 0.1\n\
         map_Kd -s 2 2 1 -clamp on t.png\nnewmtl a\n",
    )
    .expect("write");
    std::fs::write(
        dir.join("k.obj"),
        format!("mtllib k.mtl\n{QUAD}usemtl a\nf 1 2 3\n"),
    )
    .expect("write");
    let file = read(&dir.join("k.obj"));
    let w = warnings(&file);
    let want = [
        "k.mtl:1: `Kd` before any `newmtl`",
        "k.mtl:4: `d 0.5`: transparency is not drawn",
        "k.mtl:5: illum 7",
        "k.mtl:6: `map_Bump` maps are not drawn",
        "k.mtl:7: unknown statement `Km`; ignored (and on 1 more line)",
        "k.mtl:9: `map_Kd -s` is not supported",
        "k.mtl:10: material \"a\" is defined again",
    ];
    assert_eq!(w.len(), want.len(), "{w:?}");
    for (got, want) in w.iter().zip(want) {
        assert!(got.contains(want), "{got:?} lacks {want:?}");
    }
    // The later definition of `a` is the one used; it has no texture.
    assert!(file.parts[0]
        .material
        .as_ref()
        .is_some_and(|m| m.diffuse_texture.is_none()));
}

/// The render binary draws an OBJ with its own materials (the full model);
/// `--material lecture` forces the lecture's red. A green Kd comes out green.
#[test]
fn render_obj_draws_its_own_materials_unless_asked_for_the_lecture() {
    let dir = common::scratch("real-render-mtl");
    std::fs::write(
        dir.join("g.mtl"),
        "newmtl green\nKa 0 0 0\nKd 0 0.5 0\nKs 0 0 0\nNs 8\n",
    )
    .expect("write");
    std::fs::write(
        dir.join("g.obj"),
        format!("mtllib g.mtl\n{QUAD}usemtl green\nf 1 2 3 4\n"),
    )
    .expect("write");
    let centre = |file: &str| {
        let img = image::open(dir.join(file)).expect("read the PNG").to_rgb8();
        *img.get_pixel(32, 32)
    };
    for (args, file, green) in [
        (vec![], "own.png", true),
        (vec!["--material", "lecture"], "lecture.png", false),
    ] {
        let mut all = vec![
            "render", "--obj", "g.obj", "--width", "64", "--height", "64", "--output", file,
        ];
        all.extend(args);
        let out = phongvk(&dir, &all);
        assert!(out.status.success(), "{}", text(&out));
        let p = centre(file);
        assert_eq!(p[1] > p[0], green, "{file}: {p:?}");
    }
    let out = phongvk(&dir, &["render", "--obj", "g.obj", "--list"]);
    let listed = text(&out);
    assert!(
        out.status.success()
            && listed.contains("\"green\": 2 triangles")
            && listed.contains("warnings: none"),
        "{listed}"
    );
    let out = phongvk(&dir, &["info", "g.obj"]);
    assert_eq!(text(&out), listed, "info and --list print the same");
}

/// concave_polygon.obj: a flat polygon seen exactly edge-on by the default
/// camera. The image is empty, and the render says so (edge-on); `--strict`
/// makes it an error and writes no file. A batch says it once, with the
/// frame numbers.
#[test]
fn an_edge_on_polygon_warns_that_nothing_is_covered() {
    let dir = common::scratch("real-edge-on");
    // In the plane y = 0 at the camera's height: edge-on from every turn.
    std::fs::write(
        dir.join("c.obj"),
        "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv 0 0 0.2\nv -1 0 1\nf 1 2 3 4 5\n",
    )
    .expect("write");
    let args = [
        "render", "--obj", "c.obj", "--width", "64", "--height", "64", "--output", "c.png",
    ];
    let out = phongvk(&dir, &args);
    let said = text(&out);
    assert!(out.status.success(), "{said}");
    assert!(
        said.contains("warning: c.obj: the image is one colour: no pixel is covered")
            && said.contains("edge-on"),
        "{said}"
    );
    assert!(dir.join("c.png").exists());
    std::fs::remove_file(dir.join("c.png")).expect("remove");
    let mut strict = args.to_vec();
    strict.push("--strict");
    let out = phongvk(&dir, &strict);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("refused as strict") && !dir.join("c.png").exists());
    let out = phongvk(
        &dir,
        &[
            "render", "--obj", "c.obj", "--width", "32", "--height", "32", "--frames", "3",
            "--output", "t.png",
        ],
    );
    let said = text(&out);
    assert!(out.status.success(), "{said}");
    assert_eq!(said.matches("warning:").count(), 1, "{said}");
    assert!(
        said.contains("3 of 3 frames are one colour (frames 0, 1, 2)"),
        "{said}"
    );
}

/// A model in file units (about 200 across, centred far from the origin,
/// like spider.obj) put the default camera inside it: a grey wash. With
/// `fit = true`, or with `[camera] frame = "auto"`, the whole model shows:
/// covered pixels reach near the frame's narrower side, and none touches
/// the border. Without either, the render warns that the camera is inside.
#[test]
fn a_model_in_file_units_is_shown_whole_with_fit_or_auto_frame() {
    let dir = common::scratch("real-framing");
    // A box 200 units across centred at (30, 0, -20): the default eye at
    // (0, 0, 3) is inside it.
    let mut obj = String::new();
    for i in 0..8 {
        let [x, y, z] =
            [i & 1, (i >> 1) & 1, (i >> 2) & 1].map(|b| if b == 1 { 100.0 } else { -100.0 });
        obj += &format!("v {} {y} {}\n", x + 30.0, z - 20.0);
    }
    obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    std::fs::write(dir.join("box.obj"), obj).expect("write");
    let light = "[[light]]\nposition = [0, 0, 1, 0]\nambient = [0.3, 0.3, 0.3]\n";
    for (name, extra_camera, extra_object) in [
        ("fit", "", "fit = true\nmaterial = \"m\"\n"),
        (
            "frame",
            "frame = \"auto\"\neye = [0, 0, 5]\n",
            "material = \"m\"\n",
        ),
        (
            "frame-ortho",
            "frame = \"auto\"\northo_height = 1\n",
            "material = \"m\"\n",
        ),
        ("none", "", "material = \"m\"\n"),
    ] {
        let scene = format!(
            "[output]\nwidth = 96\nheight = 64\n[camera]\n{extra_camera}{light}\
             [material.m]\nambient = [1, 1, 1]\n[[object]]\nmesh = \"box.obj\"\nrotate = [20, 30, 0]\n{extra_object}"
        );
        std::fs::write(dir.join(format!("{name}.toml")), scene).expect("write");
        let out = phongvk(&dir, &["render", &format!("{name}.toml")]);
        let said = text(&out);
        assert!(out.status.success(), "{name}: {said}");
        if name == "none" {
            assert!(
                said.contains("is inside the bounding sphere"),
                "{name}: {said}"
            );
            continue;
        }
        assert!(!said.contains("warning"), "{name}: {said}");
        let img = image::open(dir.join(format!("{name}.png")))
            .expect("png")
            .to_rgb8();
        let covered: Vec<(u32, u32)> = img
            .enumerate_pixels()
            .filter(|(_, _, p)| p.0 != [0, 0, 0])
            .map(|(x, y, _)| (x, y))
            .collect();
        let (y0, y1) = covered
            .iter()
            .fold((u32::MAX, 0), |(a, b), &(_, y)| (a.min(y), b.max(y)));
        let (x0, x1) = covered
            .iter()
            .fold((u32::MAX, 0), |(a, b), &(x, _)| (a.min(x), b.max(x)));
        assert!(
            x0 > 0 && y0 > 0 && x1 < 95 && y1 < 63,
            "{name}: touches the border: {x0}..{x1} {y0}..{y1}"
        );
        // Framed, the box's silhouette spans well over half of the narrower
        // side (its bounding sphere fills 95 % of it); fitted, it lies in
        // the unit sphere the default camera shows whole, about a third.
        let least = if name == "fit" { 16 } else { 32 };
        assert!(y1 - y0 > least, "{name}: too small: rows {y0}..{y1}");
    }
}
