//! The exact sRGB curves (IEC 61966-2-1): the OETF that `encode()` in
//! `glsl/model_lighting.glsl` writes, and its inverse, the EOTF that decodes
//! an sRGB texture's codes and the scene's background. The reference's
//! `encode()` twin ([`crate::reference::model::encode`]) and the texture
//! upload ([`super::texel_rows`]) both use them, so they live below both.

/// The exact sRGB OETF (IEC 61966-2-1), as `encode()` writes it.
#[must_use]
pub fn srgb_encode(c: f64) -> f64 {
    if c >= 0.0031308 {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    } else {
        12.92 * c
    }
}

/// The exact sRGB EOTF, the inverse of [`srgb_encode`].
#[must_use]
pub fn srgb_decode(v: f64) -> f64 {
    if v >= 0.04045 {
        ((v + 0.055) / 1.055).powf(2.4)
    } else {
        v / 12.92
    }
}
