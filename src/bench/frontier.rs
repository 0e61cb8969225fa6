//! The Pareto frontier of the main grid: the configurations that no other
//! one there beats on both time and error at once — the choices worth
//! making.

use crate::lecture::lighting::Mode;
use crate::model::params::Transfer;

use super::config::{Config, Program, Shape};
use super::measurement::Measurement;

/// Whether `c` is a point of the main grid: the sphere, the model with the
/// lecture's light, Blinn–Phong, gamma 2.2, no culling, 512², specialized,
/// any shading, tessellation and MSAA.
#[must_use]
pub fn in_main_grid(c: &Config) -> bool {
    c.shape == Shape::Sphere
        && c.program == Program::Model
        && c.mode == Mode::BlinnPhong
        && c.transfer == Transfer::Gamma(2.2)
        && !c.cull
        && c.size == 512
        && !c.generic
        && c.lights == 1
        && !c.infinite_viewer
}

/// Marks the Pareto frontier of the main grid (sphere, model, Blinn–Phong,
/// gamma 2.2, no culling, 512²): no other point there is faster and at most
/// as wrong.
pub(super) fn mark_frontier(measurements: &mut [Measurement]) {
    let points: Vec<(usize, f64, f64)> = measurements
        .iter()
        .enumerate()
        .filter(|(_, m)| in_main_grid(&m.config))
        .map(|(i, m)| (i, m.median_ms, m.error.max))
        .collect();
    for &(i, t, e) in &points {
        let dominated = points
            .iter()
            .any(|&(j, t2, e2)| j != i && t2 <= t && e2 <= e && (t2 < t || e2 < e));
        measurements[i].frontier = !dominated;
    }
}
