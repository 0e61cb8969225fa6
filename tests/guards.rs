//! Each guard of `glsl/model_lighting.glsl` (and of the CPU side that feeds
//! it) against its hazard: the unguarded textbook formula, evaluated in f32
//! the way the Vulkan spec's inherited definitions allow (Rust's f32 is IEEE
//! with correct rounding, one conforming implementation), fails on the
//! hazard — NaN, ∞, an impossible value, or a result that jumps — and the
//! guarded formula does not. The f32 ports of the guards below follow the
//! GLSL line by line; the device itself renders every hazard in
//! `tests/stress.rs`.

use glam::{DMat3, DMat4, DVec3, Mat3, Vec3};
use phongvk::model::params::{Light, Material, INTENSITY_MAX};
use phongvk::reference::interval::{self, Iv};
use phongvk::reference::model::{
    safe_normalize, safe_pow, ATTENUATION_DIVISOR_MIN, NORMALIZE_HUGE, NORMALIZE_TINY,
    TERMINATOR_RAMP,
};
use phongvk::transform::{normal_matrix, Camera, ModelTransform};

/// The spec's `normalize`: `v · inversesqrt(dot(v, v))`, in f32.
fn normalize_unguarded(v: Vec3) -> Vec3 {
    v * (1.0 / v.dot(v).sqrt())
}

/// `safeNormalize` of model_lighting.glsl, in f32.
fn normalize_guarded(v: Vec3) -> Vec3 {
    let m = v.abs().max_element();
    // The GLSL's !(m > 0.0): NaN lands here too.
    if m.is_nan() || m <= 0.0 {
        return Vec3::ZERO;
    }
    let scale = if m < NORMALIZE_TINY {
        18_446_744_073_709_551_616.0 // 2⁶⁴
    } else if m > NORMALIZE_HUGE {
        1.0 / 18_446_744_073_709_551_616.0
    } else {
        1.0
    };
    normalize_unguarded(v * scale)
}

#[test]
fn the_guard_thresholds_are_the_powers_of_two_the_shader_names() {
    assert_eq!(NORMALIZE_TINY, 2f32.powi(-60));
    assert_eq!(NORMALIZE_HUGE, 2f32.powi(60));
    // The GLSL literals of 2⁶⁴ and 2⁻⁶⁴ round to exactly those in f32.
    assert_eq!(1.844_674_4e19_f32, 2f32.powi(64));
    assert_eq!(5.421_011e-20_f32, 2f32.powi(-64));
    assert_eq!(TERMINATOR_RAMP, 65536.0);
}

#[test]
fn pow_with_a_zero_base_is_undefined_unguarded_and_defined_guarded() {
    // Unguarded: three implementations of pow(0, 0), three answers.
    // Rust (and C): 1.
    assert_eq!(0f32.powf(0.0), 1.0);
    // The spec's inherited exp2(y · log2 x): exp2(0 · −∞) = exp2(NaN).
    assert!((0.0 * 0f32.log2()).exp2().is_nan());
    // lavapipe's select(x == 0, 0, …) gives 0 (measured, see the brief):
    // a twin using powf would disagree with the device on every pixel where
    // shininess 0 meets a zero base.
    // Guarded: x⁰ = 1 everywhere, 0^y = 0 for y > 0, pow never sees 0.
    assert_eq!(safe_pow(0.0, 0.0), 1.0);
    assert_eq!(safe_pow(0.25, 0.0), 1.0);
    assert_eq!(safe_pow(0.0, 16.0), 0.0);
    assert_eq!(safe_pow(0.5, 2.0), 0.25);
    // The interval twin holds the twin's values.
    let base = Iv { lo: 0.0, hi: 0.5 };
    let at_zero = base.safe_pow(Iv::point(0.0));
    assert_eq!((at_zero.lo, at_zero.hi), (1.0, 1.0));
    let at_16 = base.safe_pow(Iv::point(16.0));
    assert!(at_16.contains(0.0) && at_16.contains(0.5f64.powi(16)));
}

#[test]
fn normalize_of_zero_tiny_and_huge_vectors() {
    // Unguarded: interpolated normals that cancel, the light or the eye at
    // the fragment, L + V = 0: 0 · ∞ = NaN.
    assert!(normalize_unguarded(Vec3::ZERO).is_nan());
    // A tiny vector (|v| = 10⁻³⁰: dot(v, v) = 10⁻⁶⁰ underflows to 0; with
    // denormals flushed, as the spec allows, from |v| < 10⁻¹⁹ on) and a huge
    // one (dot(v, v) overflows to ∞) lose their direction.
    let tiny = Vec3::new(1e-30, 1e-30, 0.0);
    let huge = Vec3::new(3e19, 0.0, 4e19);
    let bad = |n: Vec3| !n.is_finite() || (n.length() - 1.0).abs() > 1e-3;
    assert!(
        bad(normalize_unguarded(tiny)),
        "{:?}",
        normalize_unguarded(tiny)
    );
    assert!(
        bad(normalize_unguarded(huge)),
        "{:?}",
        normalize_unguarded(huge)
    );
    // Guarded: zero stays zero (it lights nothing), the others are unit.
    assert_eq!(normalize_guarded(Vec3::ZERO), Vec3::ZERO);
    assert_eq!(normalize_guarded(Vec3::NAN), Vec3::ZERO);
    for v in [tiny, huge, Vec3::new(0.3, -0.4, 0.5)] {
        let n = normalize_guarded(v);
        assert!((n.length() - 1.0).abs() < 1e-6, "{v:?} → {n:?}");
        let exact = v.as_dvec3().normalize();
        assert!((n.as_dvec3() - exact).length() < 1e-6, "{n:?} vs {exact:?}");
    }
    // Ordinary vectors take normalize() unchanged, bit for bit.
    let v = Vec3::new(0.3, -0.4, 0.5);
    assert_eq!(normalize_guarded(v), normalize_unguarded(v));
    // The twin and the interval twin agree on the zero vector.
    assert_eq!(safe_normalize(DVec3::ZERO), DVec3::ZERO);
    let zero = interval::safe_normalize(&[Iv::point(0.0); 3]);
    assert!(zero.iter().all(|c| c.lo == 0.0 && c.hi == 0.0));
    let small = interval::safe_normalize(&[Iv::point(1e-30), Iv::point(0.0), Iv::point(0.0)]);
    assert!(small[0].contains(1.0) && small[0].lo > 0.99);
}

#[test]
fn a_light_at_the_surface_gives_nan_unguarded_and_a_finite_colour_guarded() {
    // The lecture's 40 / d² with the light exactly at the fragment: the
    // direction is 0, so lambertian = 0, and 0 · ∞ is NaN.
    let (k, power) = (Vec3::new(0.0, 0.0, 1.0), 40.0f32);
    let d = 0.0f32;
    let lambertian = normalize_guarded(Vec3::ZERO).dot(Vec3::Z).max(0.0);
    let unguarded = lambertian * (power / (k.x + k.y * d + k.z * d * d));
    assert!(unguarded.is_nan());
    let guarded = lambertian * (power / (k.x + k.y * d + k.z * d * d).max(ATTENUATION_DIVISOR_MIN));
    assert_eq!(guarded, 0.0);
    // Just above the surface the guarded attenuation is bounded: a point
    // light is a ball of radius 0.01.
    let near = 1e-7f32;
    assert!(power / (k.z * near * near) > 1e15);
    assert_eq!(
        power / (k.z * near * near).max(ATTENUATION_DIVISOR_MIN),
        power / ATTENUATION_DIVISOR_MIN
    );
}

/// f32's dot of two f32 vectors, in order (x, then y, then z).
fn dot32(a: Vec3, b: Vec3) -> f32 {
    a.x * b.x + a.y * b.y + a.z * b.z
}

#[test]
fn the_terminator_jumps_unguarded_and_ramps_guarded() {
    // Find unit normals N (f32) on which f32 and f64 disagree on the sign of
    // N·L, as they may at the terminator.
    let l = Vec3::new(1.0, 2.0, 3.0).normalize();
    let mut found = None;
    let mut state = 12345u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 40) as f32 / (1u64 << 24) as f32 - 0.5
    };
    for _ in 0..100_000 {
        let t = Vec3::new(next(), next(), next());
        // Perpendicular to L, plus a nudge of about one rounding.
        let n = (t - l * t.dot(l)).normalize() + l * (next() * 1e-7);
        let (f32_dot, f64_dot) = (dot32(n, l), n.as_dvec3().dot(l.as_dvec3()));
        if (f32_dot > 0.0) != (f64_dot > 0.0) && f64_dot.abs() > 1e-9 {
            found = Some((f32_dot, f64_dot));
            break;
        }
    }
    let (f32_dot, f64_dot) = found.expect("a normal on which f32 and f64 disagree");
    // With (N·H)^s = 0.5 there (a low shininess at the terminator):
    let specular = 0.5f64;
    let unguarded = |d: f64| if d > 0.0 { specular } else { 0.0 };
    let guarded = |d: f64| {
        if d > 0.0 {
            specular * (d * TERMINATOR_RAMP).min(1.0)
        } else {
            0.0
        }
    };
    let jump = (unguarded(f32_dot.into()) - unguarded(f64_dot)).abs();
    let ramp = (guarded(f32_dot.into()) - guarded(f64_dot)).abs();
    assert_eq!(jump, specular, "the hard edge moves the whole term");
    // The ramp moves it by at most 65536 · |δ| · specular, |δ| < 10⁻⁶:
    // under 0.07 of the term, where the edge moves all of it.
    assert!(ramp <= TERMINATOR_RAMP * (f64::from(f32_dot) - f64_dot).abs() * specular);
    assert!(ramp < 0.07 * specular, "{ramp}");
}

#[test]
fn a_huge_shininess_needs_the_clamp_of_the_base() {
    // A dot of f32 unit vectors may round above 1 …
    let mut above = None;
    for i in 1..10_000 {
        let v = Vec3::new(i as f32 * 0.37, 1.0, -(i as f32) * 0.11).normalize();
        let d = dot32(v, v);
        if d > 1.0 {
            above = Some(d);
            break;
        }
    }
    let d = above.expect("a unit vector whose f32 dot with itself exceeds 1");
    // … and with shininess 10⁶ (allowed) pow(d, s) is an impossible
    // reflectance above 1; with 10¹⁰ it is ∞.
    assert!(d.powf(1e6) > 1.05, "{}", d.powf(1e6));
    assert!(d.powf(1e10).is_infinite());
    // Guarded: clamp(dot, 0, 1) keeps x^s ≤ 1 for every s.
    assert_eq!(d.clamp(0.0, 1.0).powf(1e10), 1.0);
}

#[test]
fn the_normal_matrix_of_a_near_singular_modelview() {
    // Unguarded, in f32 (a shader's transpose(inverse(mat3(modelview)))):
    // at a uniform scale of 10⁻¹³ the determinant, 10⁻³⁹, is a denormal and
    // the inverse loses its digits or overflows.
    let m32 = Mat3::from_diagonal(Vec3::splat(1e-13)) * Mat3::from_rotation_y(0.3);
    let n32 = m32.inverse().transpose();
    let perpendicular_error = |n: Mat3| {
        let normal = (n * Vec3::new(0.0, 0.0, 1.0)).normalize();
        let tangent = (m32 * Vec3::new(1.0, 0.0, 0.0)).normalize();
        normal.dot(tangent).abs()
    };
    assert!(
        !n32.is_finite() || perpendicular_error(n32) > 1e-3,
        "{n32:?}"
    );
    // In f64, then rounded to f32 (the upload): a scale of 10⁻⁴⁰ gives
    // entries of 10⁴⁰, ∞ in f32.
    let tiny = DMat4::from_scale(DVec3::splat(1e-40));
    let inverse_transpose = DMat4::from_mat3(DMat3::from_mat4(tiny).inverse().transpose());
    assert!(!inverse_transpose.as_mat4().is_finite());
    // Guarded: the cofactor matrix, scaled by a power of two.
    for modelview in [
        tiny,
        DMat4::from_scale(DVec3::new(1e-200, 1.0, 1e-200)),
        DMat4::from_scale(DVec3::new(1.0, 1.0, 0.0)),
    ] {
        let n = normal_matrix(modelview).as_mat4();
        assert!(n.is_finite(), "{n:?}");
        let largest = n.to_cols_array().iter().fold(0.0f32, |a, x| a.max(x.abs()));
        assert!((0.5..=2.0).contains(&largest), "{largest}");
    }
    // A flattened (singular) scale still has a normal: (0, 0, 1) stays.
    let flat = normal_matrix(DMat4::from_scale(DVec3::new(1.0, 1.0, 0.0)));
    assert!(flat
        .transform_vector3(DVec3::Z)
        .normalize()
        .abs_diff_eq(DVec3::Z, 1e-12));
    // Ordinary modelviews: glam's inverse transpose, bit for bit.
    let model = ModelTransform {
        scale: DVec3::new(1.5, 3.0, -0.5),
        rotate_degrees: DVec3::new(10.0, 30.0, 50.0),
        translate: DVec3::new(1.0, 2.0, 3.0),
    };
    let modelview = Camera::default().view() * model.matrix();
    let expected = DMat4::from_mat3(DMat3::from_mat4(modelview).inverse().transpose());
    assert_eq!(normal_matrix(modelview), expected);
    // A mirror keeps the normal outward: at (1, 0, 0), mirrored in x to
    // (−1, 0, 0), the outward normal (1, 0, 0) must become (−1, 0, 0).
    let mirror = DMat4::from_scale(DVec3::new(-2.0, 1.0, 1.0) * 1e-90);
    let n = normal_matrix(mirror)
        .transform_vector3(DVec3::X)
        .normalize();
    assert!(n.abs_diff_eq(-DVec3::X, 1e-12), "{n}");
}

#[test]
fn geometry_far_from_the_origin_keeps_its_precision_camera_relative() {
    // An object and its camera 10⁷ from the origin, looking at it from a
    // diagonal.
    let offset = DVec3::new(1.234_567_8e7, -3.333_33e6, 2.718_281_8e6);
    let camera = Camera {
        eye: offset + DVec3::new(2.0, 1.0, 2.0),
        target: offset,
        ..Camera::default()
    };
    let model = ModelTransform {
        translate: offset,
        rotate_degrees: DVec3::new(0.0, 20.0, 0.0),
        ..ModelTransform::default()
    };
    let vertex = DVec3::new(0.6, 0.7, 0.3);
    let exact = (camera.view() * model.matrix()).transform_point3(vertex);
    // Unguarded: view and model rounded to f32 apart and multiplied there
    // (or on the GPU): f32 spacing at 10⁷ is 1, so the vertex moves by units.
    let naive = (camera.view().as_mat4() * model.matrix().as_mat4())
        .transform_point3(vertex.as_vec3())
        .as_dvec3();
    assert!((naive - exact).length() > 0.1, "{naive} vs {exact}");
    // Guarded: multiplied in f64, rounded once: the error follows the
    // distance to the camera (about 3), not to the origin.
    let guarded = (camera.view() * model.matrix())
        .as_mat4()
        .transform_point3(vertex.as_vec3())
        .as_dvec3();
    assert!((guarded - exact).length() < 1e-5, "{guarded} vs {exact}");
}

#[test]
fn intensities_beyond_the_limit_are_refused_and_those_within_stay_finite() {
    // Unguarded: a light of 10²⁵ attenuated by 1/10⁻¹⁶ overflows f32, and
    // ∞ times a zero channel of k_d is NaN.
    let term = 1e25f32 * (40.0 / 1e-16);
    assert!(term.is_infinite() && (term * 0.0).is_nan());
    // Guarded: each factor at most 10⁹, the divisor at least 10⁻⁴: one
    // light's term at most 10³¹, 32 of them finite.
    let max = INTENSITY_MAX as f32;
    let worst = max * max * (max / ATTENUATION_DIVISOR_MIN) * 32.0;
    assert!(worst.is_finite() && (worst * 0.0) == 0.0);
    let mut light = Light::lecture();
    light.diffuse = DVec3::splat(1e10);
    let e = light.validate("light 1").unwrap_err().to_string();
    assert!(e.contains("light 1") && e.contains("1e9"), "{e}");
    let mut material = Material::lecture();
    material.shininess = 0.0;
    assert!(material.validate("m").is_ok(), "shininess 0 is defined");
    material.shininess = 1e7;
    assert!(material
        .validate("m")
        .unwrap_err()
        .to_string()
        .contains("1e6"));
}

#[test]
fn an_interpolated_colour_below_zero_has_no_unguarded_gamma() {
    // Found by the stress suite: Gouraud's plane equations interpolating
    // vertex colours of 10⁻³⁷ gave −5.3·10⁻³⁸, and pow of a negative base is
    // NaN (lavapipe's min(NaN, 1) then made the channel 255).
    let undershoot = -5.333_741e-38f32;
    assert!(undershoot.powf(1.0 / 2.2).is_nan());
    // Guarded: max(colorLinear, 0) first, exact for every c ≥ 0.
    assert_eq!(undershoot.max(0.0).powf(1.0 / 2.2), 0.0);
    assert_eq!(0.25f32.max(0.0), 0.25);
}

#[test]
fn a_degenerate_triangle_has_no_unguarded_normal() {
    // Unguarded: the normal of a zero-area triangle is normalize(0) = NaN.
    let (a, b) = (DVec3::new(1.0, 0.0, 0.0), DVec3::new(2.0, 0.0, 0.0));
    assert!(a.cross(b).normalize().is_nan());
    // Guarded: the OBJ loader drops such faces from the normal sums and
    // gives a vertex that touches only them a fallback (src/mesh/normals.rs,
    // `obj_degenerate_face_gives_no_nan`); the shader's safeNormalize turns
    // a zero normal that still arrives into an unlit, finite pixel.
    assert_eq!(safe_normalize(a.cross(b)), DVec3::ZERO);
}
