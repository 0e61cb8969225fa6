//! The interpolation margins: the tapped inputs (`texCoord`, and Phong's
//! `normalInterp`) against the reference vertex shader interpolated with the
//! barycentrics of the tapped `vertPos` ([`barycentrics`]), within the bound
//! of the rasterizer's arithmetic ([`attribute_bound`]).

use glam::DVec3;

use crate::reference::raster::PlaneRounding;

/// The unit roundoff of f32.
const U: f64 = 1.0 / 16_777_216.0;

/// An interpolated vertex attribute (here `texCoord`, as a vec3 with z = 0)
/// against the reference vertex values interpolated with the barycentrics
/// of the tapped `vertPos`, within [`attribute_bound`] per component.
pub(super) fn interpolation_margin(
    gpu: DVec3,
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    values: &[DVec3; 3],
    raster: &PlaneRounding,
) -> Result<(f64, DVec3), String> {
    let (lambda, dlambda) = barycentrics(vert_pos, corners, raster)?;
    let expected: DVec3 = (0..3).map(|i| lambda[i] * values[i]).sum();
    let bound = DVec3::from_array(std::array::from_fn(|k| {
        attribute_bound([values[0][k], values[1][k], values[2][k]], dlambda, raster) + 1e-30
    }));
    Ok((((gpu - expected).abs() / bound).max_element(), expected))
}

/// The barycentrics λ of `vert_pos` in the triangle `corners` (least
/// squares in its plane), and the bound |δλ| on how far the f32 rounding can
/// have moved them: the tapped `vertPos` is itself interpolated
/// ([`PlaneRounding::error`] per component) from f32 vertex-shader outputs (3u·R
/// each, R the largest |pᵢ|), and a position error ε moves λ by ε/h, h the
/// triangle's smallest altitude in view space.
pub(super) fn barycentrics(
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    raster: &PlaneRounding,
) -> Result<([f64; 3], f64), String> {
    let [p0, p1, p2] = *corners;
    let (e1, e2, w) = (p1 - p0, p2 - p0, vert_pos - p0);
    let (a, b, c) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let det = a * c - b * b;
    if det.is_nan() || det <= 0.0 {
        return Err("the reference triangle is degenerate".into());
    }
    let l1 = (c * w.dot(e1) - b * w.dot(e2)) / det;
    let l2 = (a * w.dot(e2) - b * w.dot(e1)) / det;
    let area2 = e1.cross(e2).length();
    let longest = [e1.length(), e2.length(), (p2 - p1).length()]
        .into_iter()
        .fold(0.0, f64::max);
    let radius = [p0.length(), p1.length(), p2.length()]
        .into_iter()
        .fold(0.0, f64::max);
    let interpolation: f64 = (0..3).map(|k| raster.error([p0[k], p1[k], p2[k]])).sum();
    let epsilon = interpolation + 6.0 * U * radius;
    Ok(([1.0 - l1 - l2, l1, l2], epsilon / (area2 / longest)))
}

/// The bound on one interpolated attribute component, `values` at the three
/// corners: the barycentric error moves it by |δλ|·Σ|aᵢ|, and its own
/// interpolation rounds by [`PlaneRounding::error`].
pub(super) fn attribute_bound(values: [f64; 3], dlambda: f64, raster: &PlaneRounding) -> f64 {
    dlambda * values.iter().map(|v| v.abs()).sum::<f64>() + raster.error(values)
}

/// Phong's inputs: the tapped `normalInterp` must be the reference vertex
/// normals (`normalMat · inputNormal`) interpolated with the barycentrics of
/// the tapped `vertPos`: within [`attribute_bound`] per component, plus the
/// f32 product with the normal matrix (3u·Σⱼ|Mₖⱼ nⱼ| per vertex).
pub(super) fn normal_interpolation_margin(
    gpu_normal: DVec3,
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    normals: &[DVec3; 3],
    normal_mat: glam::DMat4,
    object_normals: &[DVec3; 3],
    raster: &PlaneRounding,
) -> Result<(f64, DVec3), String> {
    let (lambda, dlambda) = barycentrics(vert_pos, corners, raster)?;
    let m = glam::DMat3::from_mat4(normal_mat);
    let m_abs = glam::DMat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
    let expected: DVec3 = (0..3).map(|i| lambda[i] * normals[i]).sum();
    let product: DVec3 = object_normals.iter().map(|n| m_abs * n.abs()).sum();
    let bound = DVec3::from_array(std::array::from_fn(|k| {
        attribute_bound(
            [normals[0][k], normals[1][k], normals[2][k]],
            dlambda,
            raster,
        ) + 3.0 * U * product[k]
            + 1e-30
    }));
    let margin = ((gpu_normal - expected).abs() / bound).max_element();
    Ok((margin, expected))
}
