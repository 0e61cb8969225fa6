//! The diagnosis: where the tap verdict failed, a render of the DIAG variant
//! of the shaders (light 0's intermediates) names the first operation whose
//! value left its interval, or the vertex shader where the inputs already
//! had.

use std::sync::Arc;

use crate::error::Result;
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::ModelScene;
use crate::suite::tap_verdict::{self, ModelReport};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::Frame;

/// Renders `scene` again with the DIAG variant (or `shaders`' one) and names
/// the failing operation at up to five of the report's failing pixels.
pub fn name_failing_operations(
    device: &Arc<Device>,
    scene: &ModelScene,
    shaders: Option<(&[u8], &[u8])>,
    taps_renderer: &ModelRenderer,
    taps: &Frame,
    report: &ModelReport,
) -> Result<Vec<String>> {
    let mut pixels: Vec<(u32, u32)> = report.failures.iter().map(|f| (f.x, f.y)).collect();
    pixels.dedup();
    pixels.truncate(5);
    let mut renderer = ModelRenderer::with_shaders(device, scene, Target::Diagnostics, shaders)?;
    let diag = renderer.render()?;
    drop(renderer);
    // A pixel whose inputs already failed points before the fragment shader.
    let failed_inputs = |&&(x, y): &&(u32, u32)| {
        report
            .failures
            .iter()
            .any(|f| f.x == x && f.y == y && f.reason.contains(" inputs: "))
    };
    let before: Vec<(u32, u32)> = pixels.iter().filter(failed_inputs).copied().collect();
    let after: Vec<(u32, u32)> = pixels
        .iter()
        .filter(|p| !failed_inputs(p))
        .copied()
        .collect();
    let mut named: Vec<String> = before
        .iter()
        .filter_map(|&(x, y)| {
            report
                .failures
                .iter()
                .find(|f| f.x == x && f.y == y && f.reason.contains(" inputs: "))
        })
        .map(|f| format!("`vertex shader outputs` at {f}"))
        .collect();
    named.extend(tap_verdict::diagnose(
        taps_renderer.prepared(),
        &taps_renderer.draw_textures()?,
        taps_renderer.precision(),
        taps,
        &diag,
        &after,
    ));
    Ok(named)
}
