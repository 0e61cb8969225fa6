//! The `msaa` expectation: the case's multisampled resolve under the raster
//! verdict (the standard sample positions), and its interior pixels — whose
//! samples all lie inside one triangle — equal to the 1× render's, bit for
//! bit.

use std::sync::Arc;

use crate::error::Result;
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::ModelScene;
use crate::pixels::codes::color_codes;
use crate::suite::raster_verdict::{check_raster, RasterReport};
use crate::suite::relaxed_precision::Stages;
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::{Frame, Pixels};

use super::{CaseOutcome, Options};

/// Renders `scene` at its own sample count with `shaders` (`None`:
/// phongvk's) on `options.pipelines`, judges the resolve with the raster verdict, and, given the
/// 1× `taps` frame (phongvk's own shaders), compares the interior pixels.
/// Adds the findings to `outcome`; returns the resolve and its verdict.
pub fn check(
    device: &Arc<Device>,
    scene: &ModelScene,
    shaders: Option<(&[u8], &[u8])>,
    options: &Options,
    relaxed: Stages,
    taps: Option<&Frame>,
    outcome: &mut CaseOutcome,
) -> Result<(Frame, RasterReport)> {
    let samples = scene.msaa;
    let mut renderer =
        ModelRenderer::with_pipelines(device, scene, Target::Codes, shaders, options.pipelines)?;
    let resolved = renderer.render()?;
    let codes = color_codes(&resolved)?;
    let raster = check_raster(
        scene,
        renderer.prepared(),
        &renderer.draw_textures()?,
        renderer.raster_setup(samples),
        codes,
        relaxed,
        renderer.precision(),
        options.widths,
    );
    drop(renderer);
    outcome.add_raster(&raster, samples);
    if let Some(taps) = taps {
        let (interior, mismatches) = interior(taps, &resolved);
        if interior == 0 {
            outcome
                .details
                .push("msaa: no interior pixel to compare".into());
        }
        outcome.details.extend(mismatches.iter().take(20).map(|(x, y)| {
            format!("({x}, {y}): an interior pixel of the {samples}x resolve differs from the 1x render")
        }));
        outcome.failures += mismatches.len();
    }
    Ok((resolved, raster))
}

/// Interior pixels of a 1× taps frame (3×3 neighbourhood one draw and one
/// triangle, or all background) and those whose resolved codes differ.
#[must_use]
pub fn interior(taps: &Frame, resolved: &Frame) -> (usize, Vec<(u32, u32)>) {
    let (
        Some(Pixels::Unorm8(one)),
        Some(Pixels::Float(color)),
        Some(Pixels::Float(pos)),
        Some(Pixels::Unorm8(four)),
    ) = (
        taps.attachments.first(),
        taps.attachments.get(1),
        taps.attachments.get(2),
        resolved.attachments.first(),
    )
    else {
        return (0, Vec::new());
    };
    let (w, h) = (i64::from(taps.width), i64::from(taps.height));
    let id = |x: i64, y: i64| {
        let i = 4 * (y * w + x) as usize;
        if pos[i + 3] == 0.0 {
            (-1.0, -1.0)
        } else {
            (color[i + 3], pos[i + 3])
        }
    };
    let (mut interior, mut mismatches) = (0, Vec::new());
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let centre = id(x, y);
            if (-1..=1).all(|dy| (-1..=1).all(|dx| id(x + dx, y + dy) == centre)) {
                interior += 1;
                let i = 4 * (y * w + x) as usize;
                if one[i..i + 4] != four[i..i + 4] {
                    mismatches.push((x as u32, y as u32));
                }
            }
        }
    }
    (interior, mismatches)
}
