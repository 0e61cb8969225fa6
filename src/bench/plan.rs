//! How much one `phongvk bench` run measures: the [`Plan`], and the
//! configurations it sweeps, in the order the table lists them.

use crate::lecture::lighting::Mode;
use crate::model::params::{Shading, Transfer};

use super::config::{Config, Program, Shape};

/// How much to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plan {
    /// Under a minute on 2 cores: a few tessellations, fewer frames.
    Quick,
    /// The whole sweep (under 10 minutes on 2 cores).
    Full,
}

impl Plan {
    /// The main grid's sphere tessellations (stacks × slices).
    #[must_use]
    pub fn tessellations(self) -> &'static [(u32, u32)] {
        match self {
            Plan::Quick => &[(8, 16), (32, 64), (128, 256)],
            Plan::Full => &[
                (4, 8),
                (8, 16),
                (16, 32),
                (32, 64),
                (64, 128),
                (128, 256),
                (256, 512),
            ],
        }
    }

    /// Steady frames timed per configuration (after the warm-up frame).
    #[must_use]
    pub fn runs(self) -> usize {
        match self {
            Plan::Quick => 5,
            Plan::Full => 11,
        }
    }

    /// Frames of each timed batch.
    #[must_use]
    pub fn batch_frames(self) -> u32 {
        match self {
            Plan::Quick => 20,
            Plan::Full => 100,
        }
    }

    /// How often each batch is timed (its median is reported).
    #[must_use]
    pub fn batch_repeats(self) -> usize {
        match self {
            Plan::Quick => 1,
            Plan::Full => 3,
        }
    }
}

/// The lecture target's sphere: 128 stacks × 256 slices (65 280 triangles).
pub const LECTURE_TESSELLATION: (u32, u32) = (128, 256);
/// The lecture target's image side.
pub const LECTURE_SIZE: u32 = 1024;
/// The lecture target's coarse sphere: 8 stacks × 16 slices (224
/// triangles), the same pixels with hardly any rasterizer work.
pub const LECTURE_COARSE_TESSELLATION: (u32, u32) = (8, 16);

/// The configurations of `plan`: the main grid (shading × tessellation ×
/// MSAA on the sphere at 512²), then one knob at a time around a base
/// configuration (mode, transfer, culling, resolution, the plane), and the
/// lecture program at 1024² on a 256×128 sphere.
#[must_use]
pub fn configurations(plan: Plan) -> Vec<Config> {
    let mut out = main_grid(plan);
    out.extend(pipeline_knobs());
    out.extend(light_knobs());
    out.extend(resolutions(plan));
    out.extend(planes());
    out.extend(lecture_target());
    out
}

/// Shading × tessellation × MSAA on the sphere, everything else at
/// [`Config::BASE`].
fn main_grid(plan: Plan) -> Vec<Config> {
    let mut out = Vec::new();
    for &shading in &[Shading::Flat, Shading::Gouraud, Shading::Phong] {
        for &tessellation in plan.tessellations() {
            for msaa in [1, 4] {
                out.push(Config {
                    shading,
                    tessellation,
                    msaa,
                    ..Config::BASE
                });
            }
        }
    }
    out
}

/// One knob of the pipeline at a time: Phong mode, the sRGB curve, an
/// `_SRGB` target, culling, the generic pipeline.
fn pipeline_knobs() -> Vec<Config> {
    let base = Config::BASE;
    vec![
        Config {
            mode: Mode::Phong,
            ..base
        },
        Config {
            transfer: Transfer::Srgb,
            ..base
        },
        Config {
            transfer: Transfer::SrgbTarget,
            ..base
        },
        Config { cull: true, ..base },
        Config {
            generic: true,
            ..base
        },
    ]
}

/// The lights: culling, and the viewer.
fn light_knobs() -> Vec<Config> {
    let base = Config::BASE;
    let mut out = Vec::new();
    // Light culling: sixteen lights of which fourteen cannot move a code,
    // against the two that matter, and against all sixteen evaluated.
    for (lights, generic) in [(2, false), (16, false), (16, true)] {
        out.push(Config {
            lights,
            generic,
            ..base
        });
    }
    // The infinite viewer against the local one, a directional light.
    for infinite_viewer in [false, true] {
        out.push(Config {
            lights: 0,
            infinite_viewer,
            ..base
        });
    }
    out
}

/// Other image sides than the base's 512²: 256², and 1024² in the full plan.
fn resolutions(plan: Plan) -> Vec<Config> {
    let base = Config::BASE;
    let mut out = vec![Config { size: 256, ..base }];
    if plan == Plan::Full {
        out.push(Config { size: 1024, ..base });
    }
    out
}

/// The second shape, the tilted square: Gouraud and Phong shading, coarse
/// and fine.
fn planes() -> Vec<Config> {
    let mut out = Vec::new();
    for &shading in &[Shading::Gouraud, Shading::Phong] {
        for cells in [2, 16] {
            out.push(Config {
                shape: Shape::Plane,
                shading,
                tessellation: (cells, cells),
                ..Config::BASE
            });
        }
    }
    out
}

/// The lecture target: the lecture program at [`LECTURE_SIZE`]² on a
/// [`LECTURE_TESSELLATION`] sphere, beside the same pixels from a coarse
/// sphere, and the model program (specialized and generic) on the fine one.
fn lecture_target() -> Vec<Config> {
    let lecture = Config {
        program: Program::Lecture,
        tessellation: LECTURE_TESSELLATION,
        size: LECTURE_SIZE,
        ..Config::BASE
    };
    vec![
        lecture,
        // The same pixels from 224 large triangles: the lecture shader's own
        // cost, with hardly any rasterizer work beside it.
        Config {
            tessellation: LECTURE_COARSE_TESSELLATION,
            ..lecture
        },
        Config {
            program: Program::Model,
            ..lecture
        },
        Config {
            program: Program::Model,
            generic: true,
            ..lecture
        },
    ]
}
