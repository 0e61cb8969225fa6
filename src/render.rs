//! A scene in, a frame out: uploads the scene's meshes and renders its draws
//! with an [`Offscreen`], reusing both for every further frame of the same size.

use std::sync::Arc;
use std::time::Instant;

use crate::error::{Error, Result};
use crate::scene::Scene;
use crate::trace;
use crate::vulkan::device::Device;
use crate::vulkan::mesh_buffers::MeshBuffers;
use crate::vulkan::offscreen::{Draw, Frame, Offscreen};
use crate::vulkan::pipeline::Outputs;

/// A scene's meshes on the device, and the offscreen frame it renders into.
/// Drops the meshes before the offscreen objects, then the device.
pub struct Renderer {
    meshes: Vec<MeshBuffers>,
    offscreen: Offscreen,
}

impl Renderer {
    /// Validates `scene`, creates the attachments and pipeline for `outputs`,
    /// and uploads the meshes.
    pub fn new(device: &Arc<Device>, scene: &Scene, outputs: Outputs) -> Result<Self> {
        scene.validate()?;
        let draws = scene.panels.iter().map(|p| p.objects.len()).sum::<usize>();
        let offscreen = Offscreen::new(
            device,
            scene.width,
            scene.height,
            outputs,
            draws.max(1) as u32,
        )?;
        let started = Instant::now();
        let meshes = scene
            .meshes
            .iter()
            .map(|m| MeshBuffers::new(device, m))
            .collect::<Result<Vec<_>>>()?;
        let triangles: usize = scene.meshes.iter().map(|m| m.triangle_count()).sum();
        trace::step(
            started,
            "upload meshes",
            format_args!("{} meshes, {triangles} triangles", meshes.len()),
        );
        Ok(Renderer { meshes, offscreen })
    }

    /// Renders `scene`, which must have the meshes and size this renderer
    /// was made for (its transforms, cameras and lighting may change).
    pub fn render(&mut self, scene: &Scene) -> Result<Frame> {
        let mut draws = Vec::new();
        for (mesh, block, viewport) in scene.draws() {
            let mesh = self.meshes.get(mesh).ok_or_else(|| {
                Error::InvalidParameter(format!(
                    "mesh {mesh} was not uploaded ({} meshes)",
                    self.meshes.len()
                ))
            })?;
            draws.push(Draw {
                mesh,
                block,
                viewport,
            });
        }
        let b = scene.background.as_vec3().to_array();
        self.offscreen.render(&draws, b)
    }

    /// The device.
    #[must_use]
    pub fn device(&self) -> &Arc<Device> {
        self.offscreen.device()
    }
}
