//! Timing side by side: a configuration's renderer ([`Subject`]) draws
//! steady frames, one of every subject in turn, so that the shared machine's
//! load drifts alike over all of them and their ratio holds where the
//! absolute times do not.

use std::sync::Arc;
use std::time::Instant;

use glam::DVec3;

use crate::error::Result;
use crate::lecture::lighting::Lighting;
use crate::lecture::render::Renderer;
use crate::lecture::scene::Scene;
use crate::mesh::Mesh;
use crate::model::render::{ModelRenderer, Target};
use crate::transform::{Camera, ModelTransform};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::Frame;
use crate::vulkan::pipeline::{Outputs, COLOR_FORMAT};
use crate::vulkan::shaders;

use super::config::{scene, Config, Program};

/// A configuration's renderer, ready to draw steady frames.
pub(super) enum Subject {
    /// The lecture program renders a [`Scene`].
    Lecture(Box<(Scene, Renderer)>),
    /// The model program (or the floor) renders its own prepared scene.
    Model(Box<ModelRenderer>),
}

impl Subject {
    /// Builds `config`'s renderer and draws its first frame (lavapipe
    /// compiles the shaders at the first draw); returns it and that startup, ms.
    pub(super) fn new(device: &Arc<Device>, config: &Config) -> Result<(Self, f64)> {
        let started = Instant::now();
        let mut subject = match config.program {
            Program::Lecture => {
                let scene = Scene::single(
                    config.size,
                    config.size,
                    Mesh::uv_sphere(config.tessellation.0, config.tessellation.1)?,
                    ModelTransform::default(),
                    Camera::default(),
                    Lighting::default(),
                    DVec3::ZERO,
                );
                let renderer = Renderer::new(device, &scene, Outputs::Color(COLOR_FORMAT))?;
                Subject::Lecture(Box::new((scene, renderer)))
            }
            Program::Model | Program::Floor => {
                let scene = scene(config)?;
                let replacement = (config.program == Program::Floor)
                    .then_some((shaders::MODEL_VERT, shaders::CONSTANT_FRAG));
                Subject::Model(Box::new(if config.generic {
                    ModelRenderer::with_shaders_unspecialized(
                        device,
                        &scene,
                        Target::Codes,
                        replacement,
                    )?
                } else {
                    ModelRenderer::with_shaders(device, &scene, Target::Codes, replacement)?
                }))
            }
        };
        subject.frame()?;
        Ok((subject, started.elapsed().as_secs_f64() * 1e3))
    }

    /// Renders one frame and reads it back.
    pub(super) fn frame(&mut self) -> Result<Frame> {
        match self {
            Subject::Lecture(lecture) => {
                let (scene, renderer) = &mut **lecture;
                renderer.render(scene)
            }
            Subject::Model(renderer) => renderer.render(),
        }
    }
}

/// Times `subjects` side by side: `runs` rounds, each one frame of every
/// subject in turn, so a change of the machine's load falls on all of them
/// alike. Returns each subject's frame times (ms, sorted) and its last frame.
pub(super) fn side_by_side(
    subjects: &mut [Subject],
    runs: usize,
) -> Result<Vec<(Vec<f64>, Frame)>> {
    let mut times = vec![Vec::with_capacity(runs); subjects.len()];
    let mut frames = Vec::with_capacity(subjects.len());
    for run in 0..runs.max(1) {
        for (i, subject) in subjects.iter_mut().enumerate() {
            let t = Instant::now();
            let frame = subject.frame()?;
            times[i].push(t.elapsed().as_secs_f64() * 1e3);
            if run + 1 == runs.max(1) {
                frames.push(frame);
            }
        }
    }
    Ok(times.into_iter().map(sorted).zip(frames).collect())
}

/// `values` in increasing order.
#[must_use]
pub(super) fn sorted(mut values: Vec<f64>) -> Vec<f64> {
    values.sort_by(f64::total_cmp);
    values
}

/// The middle of `sorted` (the upper one of an even count).
#[must_use]
pub(super) fn median(sorted: &[f64]) -> f64 {
    sorted[sorted.len() / 2]
}
