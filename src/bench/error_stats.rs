//! How far an image is from the ground truth, in 8-bit codes, over the
//! interior pixels: those whose ray hits the exact surface and whose eight
//! neighbours are covered in the image too, so that the silhouette's
//! coverage (which no shading model decides) is not counted.

use glam::DVec3;
use serde::Serialize;

/// Error against the ground truth, in 8-bit codes, over interior pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ErrorStats {
    /// Interior pixels compared.
    pub pixels: usize,
    /// The largest |code − exact·255| over the three channels.
    pub max: f64,
    /// Its 99th percentile.
    pub p99: f64,
    /// The share of pixels more than 1 code off.
    pub over_one: f64,
    /// Root mean square.
    pub rmse: f64,
}

/// The error of `codes` (RGBA8) against `truth` over the interior pixels.
#[must_use]
pub fn error_stats(
    truth: &[Option<DVec3>],
    codes: &[u8],
    width: u32,
    background: [u8; 3],
) -> ErrorStats {
    let height = (truth.len() / width as usize) as u32;
    let covered = |x: i64, y: i64| {
        if x < 0 || y < 0 || x >= i64::from(width) || y >= i64::from(height) {
            return false;
        }
        let i = (y as usize) * width as usize + x as usize;
        codes[4 * i..4 * i + 3] != background
    };
    let mut errors: Vec<f64> = Vec::new();
    for y in 0..i64::from(height) {
        for x in 0..i64::from(width) {
            let i = (y as usize) * width as usize + x as usize;
            let Some(exact) = truth[i] else { continue };
            let interior = (-1..=1).all(|dy| (-1..=1).all(|dx| covered(x + dx, y + dy)));
            if !interior {
                continue;
            }
            let e = (0..3)
                .map(|k| (f64::from(codes[4 * i + k]) - exact[k].clamp(0.0, 1.0) * 255.0).abs())
                .fold(0.0, f64::max);
            errors.push(e);
        }
    }
    if errors.is_empty() {
        return ErrorStats::default();
    }
    let n = errors.len();
    let rmse = (errors.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
    let over_one = errors.iter().filter(|e| **e > 1.0).count() as f64 / n as f64;
    errors.sort_by(f64::total_cmp);
    ErrorStats {
        pixels: n,
        max: errors[n - 1],
        p99: errors[((n - 1) as f64 * 0.99) as usize],
        over_one,
        rmse,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_stats_count_only_interior_pixels() {
        // A 5×5 image, all covered; truth everywhere 0.5 (127.5 codes).
        let truth = vec![Some(DVec3::splat(0.5)); 25];
        let mut codes = vec![127u8; 100];
        for px in codes.chunks_exact_mut(4) {
            px[3] = 255;
        }
        // Only the 3×3 centre is interior; one of them 3 codes off.
        codes[4 * 12] = 130;
        let s = error_stats(&truth, &codes, 5, [0, 0, 0]);
        assert_eq!(s.pixels, 9);
        assert!((s.max - 2.5).abs() < 1e-9);
        assert!((s.over_one - 1.0 / 9.0).abs() < 1e-9);
    }
}
