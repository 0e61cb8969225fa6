//! Framing a camera on objects: each object's bounding sphere in world space,
//! one sphere holding them all, and the camera that shows that sphere whole
//! with a margin of a few percent ([`auto_frame`]), looking the same way as
//! before. Also which objects hold the eye ([`camera_inside`]): a camera
//! inside a closed mesh sees only its back faces, or nothing if they are culled.

use glam::{DMat3, DVec3};

use crate::mesh::Mesh;
use crate::model::scene::ModelScene;
use crate::transform::{Camera, ModelTransform};

/// A sphere in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Its centre.
    pub centre: DVec3,
    /// Its radius (≥ 0 for a usable sphere).
    pub radius: f64,
}

impl Sphere {
    /// Whether it can be framed: a finite centre and a finite radius ≥ 0.
    /// Anything else (NaN from a broken transform, an object whose mesh does
    /// not exist) is left out of [`enclosing`].
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.centre.is_finite() && self.radius.is_finite() && self.radius >= 0.0
    }
}

/// The fraction of the view's half-extent, along its narrower axis, that the
/// framed sphere leaves free: its silhouette reaches 1 / (1 + MARGIN) ≈ 0.952
/// of the way from the centre of the picture to the nearer edge.
pub const MARGIN: f64 = 0.05;

/// The smallest radius framed, relative to the centre's largest coordinate
/// (and at least this much absolute): a single point, or a sphere too small
/// for f64 to place the eye apart from its centre, is framed as a sphere of
/// this size. f64 carries about 16 digits, so at 10⁻⁶ of the coordinates the
/// eye–target distance keeps about 10 of them; no real object is that small
/// next to its distance from the origin.
const SMALLEST_RADIUS: f64 = 1e-6;

/// An upper bound of the largest singular value of `m` (how much it can
/// stretch a length), exact for the `R · S` of a [`ModelTransform`].
///
/// σ_max² is the largest eigenvalue of the Gram matrix G = mᵀm, whose entries
/// are the dot products of the columns, G_ij = c_i·c_j; by Gershgorin's theorem
/// every eigenvalue of G is at most max_i Σ_j |G_ij|. For `R · S` the columns
/// are s_i·r_i with the r_i orthonormal, so G is diag(s_i²) up to rounding and
/// the bound is max |s_i|, σ_max itself. The Frobenius norm √(Σ s_i²) would be
/// √3 times too large for a uniform scale; the largest column length alone is
/// exact here but, for a general (sheared) matrix, below σ_max.
#[must_use]
fn largest_stretch(m: DMat3) -> f64 {
    if !m.is_finite() {
        return f64::NAN;
    }
    let columns = [m.x_axis, m.y_axis, m.z_axis];
    let row = |c: DVec3| columns.iter().map(|d| c.dot(*d).abs()).sum::<f64>();
    row(columns[0])
        .max(row(columns[1]))
        .max(row(columns[2]))
        .sqrt()
}

/// A mesh's bounding sphere ([`Mesh::bounding_sphere`]) carried into world
/// space by `transform`: the centre transformed, the radius times the
/// largest stretch of the linear part (max |scale|, see `largest_stretch`).
/// An empty mesh gives radius 0 at its model origin, as `bounding_sphere` does.
#[must_use]
pub fn world_sphere(mesh: &Mesh, transform: &ModelTransform) -> Sphere {
    let (centre, radius) = mesh.bounding_sphere();
    let m = transform.matrix();
    Sphere {
        centre: m.transform_point3(centre),
        radius: radius * largest_stretch(DMat3::from_mat4(m)),
    }
}

/// One world-space sphere per object, in order. An object whose mesh index
/// is out of range (the scene would fail validation) gets a NaN radius, so
/// [`enclosing`] leaves it out and [`camera_inside`] never names it.
#[must_use]
pub fn scene_spheres(scene: &ModelScene) -> Vec<Sphere> {
    scene
        .objects
        .iter()
        .map(|object| match scene.meshes.get(object.mesh) {
            Some(mesh) => world_sphere(mesh, &object.transform),
            None => Sphere {
                centre: object.transform.translate,
                radius: f64::NAN,
            },
        })
        .collect()
}

/// A sphere holding every finite sphere of `spheres` (up to rounding), not
/// necessarily the smallest: centred on the bounding box of the spheres'
/// boxes, with the radius reaching the farthest sphere's far side — the
/// same rule as [`Mesh::bounding_sphere`], and like it independent of the
/// order. For two equal spheres, or any set symmetric about its box centre,
/// it is the smallest; at worst it is √3 times the smallest (a box's
/// half-diagonal against its half-side).
///
/// `None` if no sphere is finite, or the result overflows f64.
#[must_use]
pub fn enclosing(spheres: &[Sphere]) -> Option<Sphere> {
    let finite = || spheres.iter().filter(|s| s.is_finite());
    let (lo, hi) = finite().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), s| {
        (lo.min(s.centre - s.radius), hi.max(s.centre + s.radius))
    });
    if !lo.cmple(hi).all() {
        return None;
    }
    // Halved before adding, so that boxes near f64's largest value do not overflow.
    let centre = lo * 0.5 + hi * 0.5;
    let radius = finite()
        .map(|s| s.centre.distance(centre) + s.radius)
        .fold(0.0, f64::max);
    let sphere = Sphere { centre, radius };
    sphere.is_finite().then_some(sphere)
}

/// The unit direction the camera looks in, or −Z (the default camera's) if
/// eye and target coincide or are not finite.
#[must_use]
fn view_direction(camera: &Camera) -> DVec3 {
    // Halved before subtracting, so that far-apart points do not overflow.
    let d = camera.target * 0.5 - camera.eye * 0.5;
    // Scaled to a largest component of 1 first: normalising a vector of
    // 1e-200 or 1e200 directly would underflow or overflow its length.
    let d = d / d.abs().max_element();
    let n = d.normalize_or_zero();
    if n.is_finite() && n != DVec3::ZERO {
        n
    } else {
        -DVec3::Z
    }
}

/// The camera's up if it is usable with `forward` (a unit vector): finite,
/// and at least 10⁻⁹ radians away from the view direction (Camera::validate
/// asks for 10⁻¹²; the wider margin keeps it valid after the eye moves and
/// is rounded). Otherwise the world axis least parallel to the view
/// direction: among three orthonormal axes one has |cos| ≤ 1/√3.
#[must_use]
fn usable_up(up: DVec3, forward: DVec3) -> DVec3 {
    let usable =
        |u: DVec3| u.is_finite() && forward.cross(u).length_squared() > 1e-18 * u.length_squared();
    if usable(up) {
        return up;
    }
    // The same direction at a length whose square neither overflows nor underflows.
    let scaled = up / up.abs().max_element();
    if usable(scaled) {
        return scaled;
    }
    [DVec3::Y, DVec3::Z, DVec3::X]
        .into_iter()
        .min_by(|a, b| a.dot(forward).abs().total_cmp(&b.dot(forward).abs()))
        .unwrap_or(DVec3::Y)
}

/// `camera` moved so that the sphere holding `spheres` ([`enclosing`]) fills
/// the view of a viewport of `aspect` = width / height, with [`MARGIN`] left
/// free along the view's narrower axis. It keeps the view direction (target −
/// eye, or −Z where that is zero or not finite), up (or a world axis where up
/// is unusable), the field of view and the projection kind; the target becomes
/// the sphere's centre.
///
/// - **Perspective.** Along the narrower axis the view's half-angle `a` has
///   tan a = tan(fov_y/2)·min(1, aspect) (at unit distance the half-width is
///   tan(fov_y/2)·aspect). Seen from distance D, a sphere of radius R fills a
///   cone of half-angle b with sin b = R/D, whose edge lands at tan b / tan a
///   in normalised device coordinates. Asking for 1/(1 + MARGIN) gives
///   tan b = tan a / (1 + MARGIN) and D = R / sin b = R·√(1 + tan²b) / tan b.
///   (Placing the sphere of radius R·(1 + MARGIN) tangent to the frustum,
///   D = R(1 + MARGIN)/sin a, would leave cos a / √((1 + MARGIN)² − sin²a)
///   instead: 0.945 at 45°, not 0.952.)
/// - **Orthographic.** ortho_height = 2R(1 + MARGIN) / min(1, aspect): the
///   narrower half-extent is R(1 + MARGIN). The eye is 2R(1 + MARGIN) from
///   the centre, outside the sphere with room for the near plane.
/// - **Depth.** near = (D − R)/2 and far = D + 2R: the sphere spans [D − R,
///   D + R] in depth, so half its gap to the eye and one radius beyond it are
///   left as slack, and far/near stays small (≈ 5.5 at a 45° field of view)
///   so depth keeps its precision. D − R > 0 because sin b < 1.
///
/// A sphere of zero radius (a single point) is framed as one of
/// 10⁻⁶·max(1, largest |centre coordinate|), so the eye stays apart from the
/// target. An invalid field of view becomes the default 45°, an invalid
/// aspect 1. The result passes [`Camera::validate`]; `None` only when no
/// sphere is finite, or when the framed distances overflow f64 (a scene
/// reaching beyond about 10³⁰⁰).
#[must_use]
pub fn auto_frame(camera: &Camera, spheres: &[Sphere], aspect: f64) -> Option<Camera> {
    let bounds = enclosing(spheres)?;
    let forward = view_direction(camera);
    let up = usable_up(camera.up, forward);
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    };
    let fov_y_degrees = if camera.fov_y_degrees > 0.0 && camera.fov_y_degrees < 180.0 {
        camera.fov_y_degrees
    } else {
        Camera::default().fov_y_degrees
    };
    let radius = bounds
        .radius
        .max(SMALLEST_RADIUS * bounds.centre.abs().max_element().max(1.0));
    let narrower = aspect.min(1.0);
    let (distance, ortho_height) = match camera.ortho_height {
        Some(_) => {
            let half = radius * (1.0 + MARGIN);
            (2.0 * half, Some(2.0 * half / narrower))
        }
        None => {
            let tan_a = (fov_y_degrees.to_radians() * 0.5).tan() * narrower;
            let tan_b = tan_a / (1.0 + MARGIN);
            (radius * 1.0f64.hypot(tan_b) / tan_b, None)
        }
    };
    // A floor of 10⁻⁹ of the distance keeps near > 0 if D − R rounds to 0
    // (a field of view within rounding of 180°).
    let near = ((distance - radius) * 0.5).max(distance * 1e-9);
    let framed = Camera {
        eye: bounds.centre - forward * distance,
        target: bounds.centre,
        up,
        fov_y_degrees,
        ortho_height,
        near,
        far: distance + 2.0 * radius,
        infinite_viewer: camera.infinite_viewer,
    };
    framed.validate().ok().map(|()| framed)
}

/// The names of the spheres that hold the camera's eye strictly inside
/// (distance to the centre < radius): objects the camera may be inside of.
/// A sphere that is not finite holds nothing.
#[must_use]
pub fn camera_inside(camera: &Camera, spheres: &[(String, Sphere)]) -> Vec<String> {
    spheres
        .iter()
        .filter(|(_, s)| camera.eye.distance(s.centre) < s.radius)
        .map(|(name, _)| name.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use glam::{DMat3, DVec3};

    use super::*;

    fn unit_sphere() -> Sphere {
        Sphere {
            centre: DVec3::new(0.5, -2.0, 1.0),
            radius: 1.0,
        }
    }

    /// Normalised device coordinates (x, y) and depth z/w of a world point.
    fn ndc(camera: &Camera, aspect: f64, p: DVec3) -> DVec3 {
        let c = camera.projection(aspect) * camera.view() * p.extend(1.0);
        c.truncate() / c.w
    }

    /// The camera's orthonormal basis: forward, right, up.
    fn basis(camera: &Camera) -> (DVec3, DVec3, DVec3) {
        let f = (camera.target - camera.eye).normalize();
        let r = f.cross(camera.up).normalize();
        (f, r, r.cross(f))
    }

    /// The sphere's silhouette reaches 1/(1 + MARGIN) of the narrower half
    /// of the view, no more along the wider one, and lies between near and far.
    fn assert_framed(camera: &Camera, sphere: Sphere, aspect: f64) {
        camera.validate().unwrap();
        let (f, r, u) = basis(camera);
        let (c, radius) = (sphere.centre, sphere.radius);
        // The silhouette's extreme points to the right, left, top and bottom.
        let extreme = |v: DVec3| match camera.ortho_height {
            Some(_) => c + v * radius,
            None => {
                // The tangent from the eye at half-angle b, sin b = R/D,
                // touches the sphere D·cos b from the eye.
                let d = camera.eye.distance(c);
                let (sin_b, cos_b) = (radius / d, (1.0 - (radius / d).powi(2)).sqrt());
                let p = camera.eye + (f * cos_b + v * sin_b) * (d * cos_b);
                assert!(
                    ((p - c).length() - radius).abs() < 1e-9 * d,
                    "on the sphere"
                );
                assert!((p - camera.eye).dot(p - c).abs() < 1e-9 * d * d, "tangent");
                p
            }
        };
        let x = [r, -r].map(|v| ndc(camera, aspect, extreme(v)).x.abs());
        let y = [u, -u].map(|v| ndc(camera, aspect, extreme(v)).y.abs());
        let (narrow, wide) = if aspect >= 1.0 { (y, x) } else { (x, y) };
        let expected = 1.0 / (1.0 + MARGIN);
        for e in narrow {
            assert!((e - expected).abs() < 1e-9, "{e} {camera:?} {aspect}");
        }
        for e in wide {
            assert!(e <= expected + 1e-9, "{e} {camera:?} {aspect}");
        }
        let (front, back) = (
            ndc(camera, aspect, c - f * radius).z,
            ndc(camera, aspect, c + f * radius).z,
        );
        assert!(front > 0.0 && back < 1.0, "depth {front}..{back}");
        assert_eq!(camera.target, c);
    }

    #[test]
    fn a_sphere_fills_the_narrower_axis_from_any_direction() {
        let eyes = [
            DVec3::new(0.0, 0.0, 3.0),
            DVec3::new(5.0, 1.0, -2.0),
            DVec3::new(-0.3, -7.0, 0.2),
            DVec3::new(0.0, 10.0, 0.0), // straight down: up = Y is parallel
        ];
        for eye in eyes {
            for aspect in [0.5, 1.0, 2.0] {
                for fov_y_degrees in [10.0, 45.0, 90.0] {
                    for ortho_height in [None, Some(7.0)] {
                        let camera = Camera {
                            eye,
                            target: DVec3::ZERO,
                            fov_y_degrees,
                            ortho_height,
                            ..Camera::default()
                        };
                        let framed = auto_frame(&camera, &[unit_sphere()], aspect).unwrap();
                        assert_framed(&framed, unit_sphere(), aspect);
                        // The view direction is kept.
                        let before = (camera.target - camera.eye).normalize();
                        let after = (framed.target - framed.eye).normalize();
                        assert!(before.distance(after) < 1e-12);
                        if let Some(h) = framed.ortho_height {
                            let expected = 2.0 * (1.0 + MARGIN) / aspect.min(1.0);
                            assert!((h - expected).abs() < 1e-12);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_model_200_units_wide_is_framed_whole() {
        let spheres = [-100.0, 100.0].map(|x| Sphere {
            centre: DVec3::new(x, 0.0, -40.0),
            radius: 1.0,
        });
        let all = enclosing(&spheres).unwrap();
        assert!(all.centre.distance(DVec3::new(0.0, 0.0, -40.0)) < 1e-12);
        assert!((all.radius - 101.0).abs() < 1e-12);
        let aspect = 16.0 / 9.0;
        let framed = auto_frame(&Camera::default(), &spheres, aspect).unwrap();
        assert_framed(&framed, all, aspect);
        for x in [-101.0, 101.0] {
            let p = ndc(&framed, aspect, DVec3::new(x, 0.0, -40.0));
            assert!(p.x.abs() < 1.0 && p.z > 0.0 && p.z < 1.0, "{p}");
        }
    }

    #[test]
    fn world_spheres_follow_the_transform() {
        let cube = Mesh::cube(); // corners at ±1: radius √3
        let transform = ModelTransform {
            scale: DVec3::new(2.0, -3.0, 0.5),
            rotate_degrees: DVec3::new(10.0, 20.0, 30.0),
            translate: DVec3::new(5.0, 0.0, 0.0),
        };
        let s = world_sphere(&cube, &transform);
        assert!(s.centre.distance(DVec3::new(5.0, 0.0, 0.0)) < 1e-12);
        // max |scale| = 3, not the Frobenius norm √(4 + 9 + 0.25).
        assert!((s.radius - 3.0 * 3f64.sqrt()).abs() < 1e-12, "{}", s.radius);
        let m = transform.matrix();
        for v in &cube.vertices {
            let p = m.transform_point3(DVec3::from(v.position.map(f64::from)));
            assert!(p.distance(s.centre) <= s.radius * (1.0 + 1e-12));
        }
        // For a shear the largest column is shorter than σ_max (φ ≈ 1.618):
        // the bound still holds it (√3).
        let shear = DMat3::from_cols(DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Z);
        let sigma = (1.0 + 5f64.sqrt()) / 2.0;
        assert!(shear.y_axis.length() < sigma);
        assert!(largest_stretch(shear) >= sigma);
        assert!(largest_stretch(DMat3::from_diagonal(DVec3::splat(f64::NAN))).is_nan());
    }

    #[test]
    fn enclosing_holds_every_finite_sphere() {
        assert_eq!(enclosing(&[]), None);
        let nan = Sphere {
            centre: DVec3::NAN,
            radius: 1.0,
        };
        let negative = Sphere {
            radius: -1.0,
            ..unit_sphere()
        };
        assert_eq!(enclosing(&[nan, negative]), None);
        assert_eq!(enclosing(&[nan, unit_sphere()]), Some(unit_sphere()));
        let spheres: Vec<Sphere> = (0..20)
            .map(|i| {
                let t = f64::from(i);
                Sphere {
                    centre: DVec3::new((t * 1.3).sin() * 10.0, (t * 0.7).cos() * 3.0, t - 5.0),
                    radius: 0.1 + (t * 2.1).sin().abs(),
                }
            })
            .collect();
        let all = enclosing(&spheres).unwrap();
        for s in &spheres {
            assert!(s.centre.distance(all.centre) + s.radius <= all.radius * (1.0 + 1e-12));
        }
        // Beyond f64: no sphere rather than an infinite one.
        let huge = [-1.0, 1.0].map(|x| Sphere {
            centre: DVec3::new(x * f64::MAX, 0.0, 0.0),
            radius: f64::MAX,
        });
        assert_eq!(enclosing(&huge), None);
    }

    #[test]
    fn degenerate_inputs_give_a_valid_camera_or_none() {
        let nan = Sphere {
            centre: DVec3::new(f64::NAN, 0.0, 0.0),
            radius: 1.0,
        };
        assert_eq!(auto_frame(&Camera::default(), &[nan], 1.0), None);
        assert_eq!(auto_frame(&Camera::default(), &[], 1.0), None);
        let point = |centre| Sphere {
            centre,
            radius: 0.0,
        };
        let cameras = [
            Camera::default(),
            Camera {
                eye: DVec3::ZERO,
                target: DVec3::ZERO,
                ..Camera::default()
            },
            Camera {
                eye: DVec3::NAN,
                up: DVec3::ZERO,
                fov_y_degrees: f64::NAN,
                near: -1.0,
                far: f64::NAN,
                ..Camera::default()
            },
            Camera {
                up: DVec3::new(0.0, 0.0, 1e-300),
                ortho_height: Some(f64::NAN),
                ..Camera::default()
            },
            Camera {
                up: DVec3::new(0.0, 1e200, 0.0),
                fov_y_degrees: 179.9,
                ..Camera::default()
            },
        ];
        let sets = [
            vec![point(DVec3::ZERO)],
            vec![point(DVec3::new(1e10, -3e9, 7.0))],
            vec![nan, unit_sphere()],
            vec![Sphere {
                centre: DVec3::new(0.0, 0.0, 1e-300),
                radius: 1e-300,
            }],
        ];
        for camera in &cameras {
            for spheres in &sets {
                for aspect in [1.0, 0.0, f64::NAN, -2.0, f64::INFINITY, 1e-3] {
                    let framed = auto_frame(camera, spheres, aspect).unwrap_or_else(|| {
                        panic!("{camera:?} {spheres:?} {aspect}");
                    });
                    framed.validate().unwrap();
                    assert_ne!(framed.eye, framed.target);
                }
            }
        }
        // eye == target looks down −Z, as the default camera does.
        let framed = auto_frame(&cameras[1], &[unit_sphere()], 1.0).unwrap();
        let forward = (framed.target - framed.eye).normalize();
        assert!(forward.distance(-DVec3::Z) < 1e-12);
        // Too large for f64: None, not an infinite camera.
        // D ≈ 2.7·R overflows.
        let huge = Sphere {
            centre: DVec3::ZERO,
            radius: 1e308,
        };
        assert_eq!(auto_frame(&Camera::default(), &[huge], 1.0), None);
    }

    #[test]
    fn the_eye_inside_a_sphere_is_named() {
        let named = vec![
            ("ball".to_string(), unit_sphere()),
            (
                "room".to_string(),
                Sphere {
                    centre: DVec3::ZERO,
                    radius: 10.0,
                },
            ),
            (
                "broken".to_string(),
                Sphere {
                    centre: DVec3::ZERO,
                    radius: f64::NAN,
                },
            ),
            (
                "touching".to_string(),
                Sphere {
                    centre: DVec3::new(0.0, 0.0, 4.0),
                    radius: 1.0,
                },
            ),
        ];
        // The default eye (0, 0, 3) is inside the room, on the touching sphere.
        assert_eq!(camera_inside(&Camera::default(), &named), ["room"]);
    }
}
