//! How a rasterizer puts a vertex on its subpixel grid, and what that leaves
//! open about where the GPU's corner is.
//!
//! The spec fixes the grid and nothing else: "x_f and y_f have limited
//! precision, where the number of fractional bits retained is specified by
//! `subPixelPrecisionBits`" (`chapters/vertexpostproc.adoc`, Controlling the
//! Viewport). It does not say how the f32 window coordinate reaches the
//! grid, so the spec alone allows either grid point beside it
//! ([`Snapping::EitherWay`]): each corner may move up to one whole step.
//! That is the verdicts' fallback for an implementation whose arithmetic the
//! suite does not know.
//!
//! Both implementations the suite knows round to the nearest grid point
//! ([`Snapping::Nearest`]): llvmpipe's `subpixel_snap` is
//! `util_iround(FIXED_ONE * a)` (`src/gallium/drivers/llvmpipe/lp_setup_tri.c`),
//! and SwiftShader's vertex routine stores `RoundInt(X0xF + x·rhw·WxF)` in
//! units of the grid (`src/Pipeline/VertexRoutine.cpp`; `X0xF` holds the
//! half-pixel shift, a whole number of steps). Then a corner moves at most
//! half a step, and the grid points it may take are those nearest the f32
//! interval of its window coordinate — most often one.
//!
//! Either way the GPU may interpolate from the unsnapped f32 position
//! instead (llvmpipe's plane equations are set up from the float vertices,
//! `lp_state_setup.c`), so a corner's range always holds the f32 interval
//! too.

use crate::reference::interval::{ulp, Iv};

/// How the implementation snaps a window coordinate to its grid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Snapping {
    /// To either grid point beside it: all the spec says (the fallback).
    #[default]
    EitherWay,
    /// To the nearest grid point (llvmpipe, SwiftShader).
    Nearest,
}

impl Snapping {
    /// How far, per coordinate, a snapped corner may be from the f32 one,
    /// in pixels, on a grid of `grid` pixels.
    #[must_use]
    pub fn max_move(self, grid: f64) -> f64 {
        match self {
            Snapping::EitherWay => grid,
            Snapping::Nearest => 0.5 * grid,
        }
    }

    /// The range of positions the GPU may use for a corner coordinate whose
    /// f32 value lies in `c`: every grid point it may snap to, and `c`
    /// itself (the unsnapped position).
    #[must_use]
    pub fn corner_range(self, c: Iv, grid: f64) -> (f64, f64) {
        match self {
            Snapping::EitherWay => ((c.lo / grid).floor() * grid, (c.hi / grid).ceil() * grid),
            Snapping::Nearest => {
                // Two ULPs either side for the order of an implementation's
                // viewport arithmetic (SwiftShader's is in grid units, with
                // the half-pixel shift added before rounding), so that a
                // coordinate next to a half step keeps both grid points.
                let (lo, hi) = (c.lo - 2.0 * ulp(c.lo), c.hi + 2.0 * ulp(c.hi));
                let (a, b) = ((lo / grid).round() * grid, (hi / grid).round() * grid);
                (a.min(c.lo), b.max(c.hi))
            }
        }
    }

    /// The snapping in words, for the reports.
    #[must_use]
    pub fn describe(self) -> &'static str {
        match self {
            Snapping::EitherWay => "either grid point beside the f32 coordinate (the spec alone)",
            Snapping::Nearest => "to the nearest grid point",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 1.0 / 16.0;

    #[test]
    fn nearest_keeps_one_grid_point_away_from_a_half_step_and_both_beside_it() {
        // 10.01 is nearest 10.0 on a 1/16 grid: the range is 10.0..=10.01.
        let c = Iv {
            lo: 10.01,
            hi: 10.0100001,
        };
        assert_eq!(Snapping::Nearest.corner_range(c, G), (10.0, 10.0100001));
        // Either way: 10.0 and 10.0625.
        assert_eq!(Snapping::EitherWay.corner_range(c, G), (10.0, 10.0625));
        // Next to the half step 10.03125 both neighbours stay.
        let c = Iv::point(10.03125 - 1e-7);
        assert_eq!(Snapping::Nearest.corner_range(c, G), (10.0, 10.0625));
    }

    #[test]
    fn a_snapped_corner_moves_at_most_what_max_move_says() {
        for i in 0..2000 {
            let x = 3.0 + f64::from(i) * 0.000_731;
            for s in [Snapping::Nearest, Snapping::EitherWay] {
                let (lo, hi) = s.corner_range(Iv::point(x), G);
                assert!(x - lo <= s.max_move(G) + 1e-12 && hi - x <= s.max_move(G) + 1e-12);
                assert!(lo <= x && x <= hi, "{s:?} {x}");
            }
            let nearest = (x / G).round() * G;
            let (lo, hi) = Snapping::Nearest.corner_range(Iv::point(x), G);
            assert!(lo <= nearest && nearest <= hi);
        }
    }
}
