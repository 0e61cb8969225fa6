//! Why an image came out empty, decided on the CPU: what became of each
//! triangle on its way to the pixels ([`fates`]), and the usual cause and
//! fix in one clause ([`likely_cause`]). Used after the GPU returns a uniform
//! image ([`is_uniform`]), so the answer follows the GPU's rules: Vulkan clip
//! space (−w ≤ x, y ≤ w, 0 ≤ z ≤ w, `crate::transform`), its front-face rule,
//! and pixel centres at (i + 0.5, j + 0.5).
//!
//! Every doubt is settled towards "visible": a triangle is only said to miss
//! the pixels when it surely does, so an empty image is never blamed on the
//! geometry when something may show.

use glam::{DMat3, DVec2, DVec3, DVec4};

use crate::model::scene::ModelScene;

/// How many triangles met each fate; `triangles` is their sum.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Fates {
    /// The triangles looked at (index triples naming existing vertices).
    pub triangles: u64,
    /// Wholly behind the eye or nearer than the near plane.
    pub behind_camera: u64,
    /// Wholly outside one side, or beyond the far plane, of the view frustum.
    pub outside_frustum: u64,
    /// Zero area on screen: the eye lies in the triangle's plane.
    pub edge_on: u64,
    /// Back faces of an object with `cull_back_faces`.
    pub culled: u64,
    /// In view, but covering no pixel centre.
    pub too_small: u64,
    /// May cover a pixel centre.
    pub visible: u64,
}

/// One triangle's fate, in the order they are decided.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Fate {
    BehindCamera,
    OutsideFrustum,
    EdgeOn,
    Culled,
    TooSmall,
    Visible,
}

impl Fates {
    fn count(&mut self, fate: Fate) {
        self.triangles += 1;
        *match fate {
            Fate::BehindCamera => &mut self.behind_camera,
            Fate::OutsideFrustum => &mut self.outside_frustum,
            Fate::EdgeOn => &mut self.edge_on,
            Fate::Culled => &mut self.culled,
            Fate::TooSmall => &mut self.too_small,
            Fate::Visible => &mut self.visible,
        } += 1;
    }
}

/// A screen-space bounding box with more pixel centres than this is counted
/// visible without testing them (64 × 64): a triangle that large which
/// covers no centre is a sliver, and the cap bounds the work at 4096 edge
/// tests per triangle.
const MAX_CENTRES_TESTED: f64 = 4096.0;

/// A triangle whose twice-signed screen area is at most this times the
/// square of its bounding box's larger side is edge-on: for exact zero-area
/// triangles, f64 rounding of the projection leaves about 10⁻¹⁶ of that.
const EDGE_ON: f64 = 1e-9;

/// What became of every triangle of `scene` (each object's mesh through its
/// transform, the camera, and a `width` × `height` viewport). With
/// `stop_at_first_visible`, returns at the first visible triangle: enough to
/// know the geometry is not the cause, and cheap.
///
/// Each triangle is decided in this order:
///
/// 1. **behind the camera**: every vertex has z < 0 or w ≤ 0 in clip space
///    (nearer than the near plane, which includes behind the eye; for an
///    orthographic camera w = 1 and z < 0 alone);
/// 2. **outside the frustum**: every vertex outside the same one of
///    x ≤ w, −w ≤ x, y ≤ w, −w ≤ y, z ≤ w. Clipping is linear in clip
///    space, so nothing of it is left;
/// 3. **visible** if some vertex has w ≤ 0 (or is not finite): it straddles
///    the eye's plane and its screen shape is not the triangle of its
///    projected vertices; said visible, to be safe;
/// 4. otherwise in framebuffer pixels, x = (x/w·½ + ½)·width and the same
///    for y (down, as Vulkan's is): **edge-on** if twice its signed area is
///    0 or at most 10⁻⁹ (`EDGE_ON`) times its bounding box's larger side squared;
/// 5. **culled** if the object culls back faces and this one faces away
///    (Vulkan's rule below);
/// 6. **too small** if no pixel centre inside the viewport lies inside or on
///    it (edge functions over its bounding box, clamped to the viewport;
///    a box of more than 4096 centres counts as visible untested);
/// 7. else **visible**.
///
/// Where some vertex is nearer than the near plane but all have w > 0, the
/// projected triangle holds its clipped part (projection keeps convexity
/// in front of the eye), so steps 4–6 judge the whole conservatively.
///
/// **Front faces.** Vulkan's area of a triangle in framebuffer coordinates
/// is a = −½ Σ (x_i·y_{i+1} − x_{i+1}·y_i) = −½ (p1 − p0) × (p2 − p0), and
/// with `FrontFace::COUNTER_CLOCKWISE` a triangle with a > 0 is front-facing;
/// [`crate::transform::visibility::culling`] switches to `CLOCKWISE` where the
/// modelview's determinant is negative (a mirror). So a triangle faces the
/// camera when (p1 − p0) × (p2 − p0) is negative in framebuffer pixels
/// (y down), or positive under a mirror. That is the counter-clockwise
/// winding of `crate::mesh` seen from outside: the projection's Y flip and
/// the framebuffer's Y-down cancel, so a triangle counter-clockwise in view
/// space (y up) is counter-clockwise on screen too.
///
/// Objects whose mesh index is out of range, and index triples naming
/// missing vertices, are skipped. In a viewport with no pixels, every
/// triangle not behind the camera or outside the frustum is too small.
#[must_use]
pub fn fates(scene: &ModelScene, stop_at_first_visible: bool) -> Fates {
    let mut fates = Fates::default();
    let (width, height) = (f64::from(scene.width), f64::from(scene.height));
    let aspect = if scene.width > 0 && scene.height > 0 {
        width / height
    } else {
        1.0
    };
    let view = scene.camera.view();
    let projection = scene.camera.projection(aspect);
    for object in &scene.objects {
        let Some(mesh) = scene.meshes.get(object.mesh) else {
            continue;
        };
        // Camera-relative, as the renderer multiplies it: V · M first.
        let modelview = view * object.transform.matrix();
        let clip_of = projection * modelview;
        let mirrored = DMat3::from_mat4(modelview).determinant() < 0.0;
        let cull = object.cull_back_faces.then_some(mirrored);
        let clip = |index: u32| {
            let v = mesh.vertices.get(index as usize)?;
            Some(clip_of * DVec3::from(v.position.map(f64::from)).extend(1.0))
        };
        for triple in mesh.indices.chunks_exact(3) {
            let (Some(a), Some(b), Some(c)) = (clip(triple[0]), clip(triple[1]), clip(triple[2]))
            else {
                continue;
            };
            let fate = fate([a, b, c], (width, height), cull);
            fates.count(fate);
            if stop_at_first_visible && fate == Fate::Visible {
                return fates;
            }
        }
    }
    fates
}

/// One triangle's fate from its clip-space vertices; `cull` is `Some(mirrored)`
/// when the object culls back faces ([`fates`] gives the rules).
#[must_use]
fn fate(clip: [DVec4; 3], (width, height): (f64, f64), cull: Option<bool>) -> Fate {
    if clip.iter().all(|c| c.z < 0.0 || c.w <= 0.0) {
        return Fate::BehindCamera;
    }
    let outside: [fn(&DVec4) -> bool; 5] = [
        |c| c.x > c.w,
        |c| c.x < -c.w,
        |c| c.y > c.w,
        |c| c.y < -c.w,
        |c| c.z > c.w,
    ];
    if outside.iter().any(|out| clip.iter().all(out)) {
        return Fate::OutsideFrustum;
    }
    // A viewport without pixels has no centre to cover.
    if !(width >= 1.0 && height >= 1.0) {
        return Fate::TooSmall;
    }
    // `!(w > 0)` also catches NaN.
    if !clip.iter().all(|c| c.w > 0.0) {
        return Fate::Visible;
    }
    let screen = clip.map(|c| {
        DVec2::new(
            (c.x / c.w * 0.5 + 0.5) * width,
            (c.y / c.w * 0.5 + 0.5) * height,
        )
    });
    if !screen.iter().all(|p| p.is_finite()) {
        return Fate::Visible;
    }
    let [p0, p1, p2] = screen;
    let area2 = (p1 - p0).perp_dot(p2 - p0);
    let extent = (p0.max(p1).max(p2) - p0.min(p1).min(p2)).max_element();
    if area2.abs() <= EDGE_ON * extent * extent {
        return Fate::EdgeOn;
    }
    if let Some(mirrored) = cull {
        let front = if mirrored { area2 > 0.0 } else { area2 < 0.0 };
        if !front {
            return Fate::Culled;
        }
    }
    if covers_pixel_centre(screen, area2, (width, height)) {
        Fate::Visible
    } else {
        Fate::TooSmall
    }
}

/// Whether a pixel centre (i + 0.5, j + 0.5) of the viewport lies inside or
/// on the screen triangle of twice-signed area `area2` (non-zero), or its
/// clamped bounding box has more than [`MAX_CENTRES_TESTED`] centres.
#[must_use]
fn covers_pixel_centre(screen: [DVec2; 3], area2: f64, (width, height): (f64, f64)) -> bool {
    let [p0, p1, p2] = screen;
    let (lo, hi) = (p0.min(p1).min(p2), p0.max(p1).max(p2));
    // The centres k + 0.5 in [lo, hi] are k = ceil(lo − 0.5) ..= floor(hi − 0.5),
    // clamped to the pixels 0 ..= n − 1.
    let first = |v: f64| (v - 0.5).ceil().max(0.0);
    let last = |v: f64, n: f64| (v - 0.5).floor().min(n - 1.0);
    let (i0, i1) = (first(lo.x), last(hi.x, width));
    let (j0, j1) = (first(lo.y), last(hi.y, height));
    if i0 > i1 || j0 > j1 {
        return false;
    }
    if (i1 - i0 + 1.0) * (j1 - j0 + 1.0) > MAX_CENTRES_TESTED {
        return true;
    }
    // Each edge function has the sign of the area on the inside.
    let sign = area2.signum();
    let inside = |q: DVec2| {
        [(p0, p1), (p1, p2), (p2, p0)]
            .iter()
            .all(|&(a, b)| (b - a).perp_dot(q - a) * sign >= 0.0)
    };
    // Both ranges are integers within 0 ..= n − 1 < 2³², so the casts are exact.
    (j0 as u32..=j1 as u32).any(|j| {
        (i0 as u32..=i1 as u32).any(|i| inside(DVec2::new(f64::from(i) + 0.5, f64::from(j) + 0.5)))
    })
}

/// The fates in the order [`fates`] decides them, with what each is called
/// among others and the usual fix.
fn kinds(f: &Fates) -> [(u64, &'static str, &'static str); 5] {
    [
        (
            f.behind_camera,
            "behind the camera",
            "move the eye or the target",
        ),
        (
            f.outside_frustum,
            "outside the view frustum",
            "try [camera] frame = \"auto\"",
        ),
        (f.edge_on, "edge-on", "rotate the model or move the eye"),
        (
            f.culled,
            "culled as back faces",
            "cull = \"back\" on a mesh seen from inside or wound clockwise",
        ),
        (
            f.too_small,
            "smaller than a pixel",
            "move the camera closer or frame = \"auto\"",
        ),
    ]
}

/// One short clause naming what became of the triangles and the usual fix,
/// for a report on an empty image: the one fate they all met, or the
/// counts of each and the fix for the most common.
#[must_use]
pub fn likely_cause(f: &Fates) -> String {
    let t = f.triangles;
    if t == 0 {
        return "the scene has no triangles (no object has a mesh with faces)".into();
    }
    if f.visible > 0 {
        return format!(
            "{} of {t} triangles cover pixel centres, so the image is uniform because of \
             their colours (lights, materials, background), not where they are",
            f.visible
        );
    }
    let all = if t == 1 {
        "the one triangle is".to_string()
    } else {
        format!("all {t} triangles are")
    };
    if f.behind_camera == t {
        return format!(
            "{all} behind the camera or nearer than the near plane (move the eye or the target)"
        );
    }
    if f.outside_frustum == t {
        return format!("{all} outside the view frustum (try [camera] frame = \"auto\")");
    }
    if f.edge_on == t {
        return format!(
            "{all} edge-on: seen exactly side-on (zero area on screen); rotate the model or move the eye"
        );
    }
    if f.culled == t {
        return format!(
            "{all} culled as back faces (cull = \"back\" on a mesh seen from inside or wound clockwise)"
        );
    }
    if f.too_small == t {
        return format!(
            "{all} smaller than a pixel: none covers a pixel centre (move the camera closer or frame = \"auto\")"
        );
    }
    let kinds = kinds(f);
    let counts: Vec<String> = kinds
        .iter()
        .filter(|k| k.0 > 0)
        .map(|(n, name, _)| format!("{n} {name}"))
        .collect();
    // The first of the largest counts, so ties go to the earlier fate.
    let (_, name, fix) = kinds
        .iter()
        .fold(kinds[0], |best, k| if k.0 > best.0 { *k } else { best });
    format!(
        "none of the {t} triangles covers a pixel centre: {}; most are {name} ({fix})",
        counts.join(", ")
    )
}

/// Whether every RGBA8 pixel of `codes` equals the first (returning at the
/// first that differs). No pixels is uniform; a trailing partial pixel is ignored.
#[must_use]
pub fn is_uniform(codes: &[u8]) -> bool {
    let mut pixels = codes.chunks_exact(4);
    let Some(first) = pixels.next() else {
        return true;
    };
    pixels.all(|p| p == first)
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::lecture::lighting::Mode;
    use crate::mesh::{Mesh, Vertex};
    use crate::model::params::{Light, Material, Shading, Transfer};
    use crate::model::scene::ModelObject;
    use crate::transform::{Camera, ModelTransform};

    fn triangle(points: [[f32; 3]; 3]) -> Mesh {
        Mesh {
            vertices: points
                .iter()
                .map(|&position| Vertex {
                    position,
                    tex_coord: [0.0, 0.0],
                    normal: [0.0, 0.0, 1.0],
                })
                .collect(),
            indices: vec![0, 1, 2],
        }
    }

    /// Counter-clockwise seen from +Z, where the default camera is: a front face.
    const FACING: [[f32; 3]; 3] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]];

    /// A 64 × 64 image of one object, seen by the default camera from (0, 0, 3).
    fn scene(mesh: Mesh, transform: ModelTransform, cull_back_faces: bool) -> ModelScene {
        ModelScene {
            width: 64,
            height: 64,
            background: DVec3::ZERO,
            camera: Camera::default(),
            lights: vec![Light::lecture()],
            meshes: vec![mesh],
            objects: vec![ModelObject {
                name: "it".into(),
                mesh: 0,
                transform,
                material: Material::lecture(),
                shading: Shading::Phong,
                mode: Mode::BlinnPhong,
                two_sided: false,
                cull_back_faces,
            }],
            transfer: Transfer::Gamma(2.2),
            textures: Vec::new(),
            msaa: 1,
            alpha: crate::model::alpha::Alpha::Opaque,
        }
    }

    fn one(points: [[f32; 3]; 3], cull_back_faces: bool) -> Fates {
        fates(
            &scene(triangle(points), ModelTransform::default(), cull_back_faces),
            false,
        )
    }

    fn only(f: &Fates) -> &'static str {
        assert_eq!(f.triangles, 1, "{f:?}");
        let fields = [
            (f.behind_camera, "behind"),
            (f.outside_frustum, "outside"),
            (f.edge_on, "edge-on"),
            (f.culled, "culled"),
            (f.too_small, "too small"),
            (f.visible, "visible"),
        ];
        fields.iter().find(|k| k.0 == 1).unwrap().1
    }

    #[test]
    fn each_fate_is_found() {
        // In the plane y = 0, which holds the eye (0, 0, 3).
        let edge_on = [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
        assert_eq!(only(&one(edge_on, false)), "edge-on");
        // At z = 5, behind the eye looking down −Z.
        let behind = FACING.map(|[x, y, _]| [x, y, 5.0]);
        assert_eq!(only(&one(behind, false)), "behind");
        // Between the eye and the near plane (0.1): also behind.
        let too_near = FACING.map(|[x, y, _]| [x * 0.01, y * 0.01, 2.95]);
        assert_eq!(only(&one(too_near, false)), "behind");
        // 100 to the right, and beyond the far plane (100).
        let aside = FACING.map(|[x, y, z]| [x + 100.0, y, z]);
        assert_eq!(only(&one(aside, false)), "outside");
        let far = FACING.map(|[x, y, _]| [x, y, -200.0]);
        assert_eq!(only(&one(far, false)), "outside");
        // 10⁻³ across at the centre of the picture, which is the corner of
        // four pixels (32, 32): about 0.03 pixels, between the centres.
        let tiny = FACING.map(|[x, y, z]| [x * 1e-3, y * 1e-3, z]);
        assert_eq!(only(&one(tiny, false)), "too small");
        assert_eq!(only(&one(FACING, false)), "visible");
        assert_eq!(only(&one(FACING, true)), "visible");
    }

    #[test]
    fn back_faces_are_culled_as_vulkan_does() {
        let [a, b, c] = FACING;
        let away = [a, c, b];
        assert_eq!(only(&one(away, true)), "culled");
        assert_eq!(only(&one(away, false)), "visible");
        // A mirror turns the facing triangle clockwise on screen, and the
        // renderer's front face with it: still a front face.
        let mirror = ModelTransform {
            scale: DVec3::new(-1.0, 1.0, 1.0),
            ..ModelTransform::default()
        };
        let mirrored = |points| fates(&scene(triangle(points), mirror, true), false);
        assert_eq!(only(&mirrored(FACING)), "visible");
        assert_eq!(only(&mirrored(away)), "culled");
        // The cube winds counter-clockwise seen from outside: from (0, 0, 3)
        // in perspective its +Z face (2 triangles) faces the eye and the
        // other five face away.
        let f = fates(&scene(Mesh::cube(), ModelTransform::default(), true), false);
        assert_eq!((f.triangles, f.visible, f.culled), (12, 2, 10), "{f:?}");
        // Orthographic, the four sides are seen exactly side-on.
        let mut ortho = scene(Mesh::cube(), ModelTransform::default(), true);
        ortho.camera.ortho_height = Some(4.0);
        let f = fates(&ortho, false);
        assert_eq!((f.visible, f.edge_on, f.culled), (2, 8, 2), "{f:?}");
    }

    #[test]
    fn straddling_the_eye_counts_visible() {
        // One vertex behind the eye (z = 10 > 3), two in front.
        let straddle = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 0.0, 10.0]];
        assert_eq!(only(&one(straddle, true)), "visible");
        // Through the near plane, in front of the eye: judged by its projection.
        let through_near = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 0.3, 2.95]];
        assert_eq!(only(&one(through_near, false)), "visible");
    }

    #[test]
    fn the_search_stops_at_the_first_visible_triangle() {
        let mut s = scene(Mesh::cube(), ModelTransform::default(), false);
        s.objects.push(s.objects[0].clone());
        let all = fates(&s, false);
        assert_eq!((all.triangles, all.visible), (24, 24 - all.edge_on));
        let first = fates(&s, true);
        assert_eq!(first.visible, 1);
        assert!(first.triangles < all.triangles);
    }

    #[test]
    fn degenerate_scenes_do_not_panic() {
        let sum = |f: &Fates| {
            f.behind_camera + f.outside_frustum + f.edge_on + f.culled + f.too_small + f.visible
        };
        let mut scenes = Vec::new();
        let base = scene(Mesh::cube(), ModelTransform::default(), true);
        // eye == target: a NaN view matrix.
        let mut s = base.clone();
        s.camera.eye = DVec3::ZERO;
        scenes.push(s);
        let mut s = base.clone();
        s.camera.up = DVec3::Z;
        s.camera.eye = DVec3::new(0.0, 0.0, f64::INFINITY);
        scenes.push(s);
        let mut s = base.clone();
        (s.width, s.height) = (0, 0);
        scenes.push(s);
        let mut s = base.clone();
        s.objects[0].transform.scale = DVec3::ZERO;
        scenes.push(s);
        let mut s = base.clone();
        s.objects[0].mesh = 7;
        scenes.push(s);
        let mut s = base.clone();
        s.meshes[0].vertices[0].position = [f32::NAN, 0.0, 0.0];
        s.meshes[0].indices.extend([0, 1, 99, 5]);
        scenes.push(s);
        let mut s = base.clone();
        s.meshes[0] = Mesh {
            vertices: Vec::new(),
            indices: vec![0, 1, 2],
        };
        scenes.push(s);
        let mut s = base;
        s.camera.near = 0.0;
        s.camera.far = 0.0;
        scenes.push(s);
        for s in &scenes {
            for stop in [false, true] {
                let f = fates(s, stop);
                assert_eq!(sum(&f), f.triangles, "{f:?}");
                assert!(!likely_cause(&f).is_empty());
            }
        }
        // A zero-size viewport has no pixel centre to cover.
        let f = fates(&scenes[2], false);
        assert_eq!((f.visible, f.too_small), (0, 12), "{f:?}");
        // A NaN vertex may still show: its triangles count visible.
        assert!(fates(&scenes[5], false).visible > 0);
        assert_eq!(fates(&scenes[4], false), Fates::default());
    }

    #[test]
    fn the_cause_names_the_fate_and_its_fix() {
        let behind = Fates {
            triangles: 12,
            behind_camera: 12,
            ..Fates::default()
        };
        assert_eq!(
            likely_cause(&behind),
            "all 12 triangles are behind the camera or nearer than the near plane (move the eye or the target)"
        );
        let edge_on = one([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], false);
        assert!(likely_cause(&edge_on).starts_with("the one triangle is edge-on"));
        let mixed = Fates {
            triangles: 12,
            behind_camera: 4,
            outside_frustum: 8,
            ..Fates::default()
        };
        assert_eq!(
            likely_cause(&mixed),
            "none of the 12 triangles covers a pixel centre: 4 behind the camera, \
             8 outside the view frustum; most are outside the view frustum (try [camera] frame = \"auto\")"
        );
        for (f, word) in [
            (one(FACING, false), "cover pixel centres"),
            (Fates::default(), "no triangles"),
        ] {
            assert!(likely_cause(&f).contains(word), "{}", likely_cause(&f));
        }
        let culled = Fates {
            triangles: 3,
            culled: 3,
            ..Fates::default()
        };
        assert!(likely_cause(&culled).contains("cull = \"back\""));
        let small = Fates {
            triangles: 3,
            too_small: 3,
            ..Fates::default()
        };
        assert!(likely_cause(&small).contains("smaller than a pixel"));
    }

    #[test]
    fn uniform_images_are_recognised() {
        assert!(is_uniform(&[]));
        assert!(is_uniform(&[1, 2, 3, 4, 1, 2, 3, 4, 9]));
        assert!(!is_uniform(&[1, 2, 3, 4, 1, 2, 3, 5]));
    }
}
