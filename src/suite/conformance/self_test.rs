//! The suite's self-test: the catalog run against every deliberately wrong
//! variant of the shaders ([`crate::suite::planted::MUTANTS`]). A suite
//! that lets a mutant through has no teeth for that bug; a diagnosis that
//! names another operation than the mutant's points the reader the wrong way.
//! The cases the run's baseline expects to fail are left out.

use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene_file;
use crate::pixels::codes::color_codes;
use crate::suite::planted::{Mutant, MUTANTS};
use crate::suite::raster_verdict::{check_raster, Widths};
use crate::suite::relaxed_precision::Stages;
use crate::suite::tap_verdict::check_model;
use crate::vulkan::device::Device;

use super::diagnosis;
use super::pool;
use super::{expected_to_pass, Options};

/// What the self-test found for one deliberately wrong shader variant.
#[derive(Clone, Debug, Serialize)]
pub struct MutantOutcome {
    /// The macro, e.g. `MUTANT_EXPONENT`.
    pub name: String,
    /// The bug it plants.
    pub bug: String,
    /// Whether the first diagnosis names the operation the mutant breaks.
    pub named_right: bool,
    /// The cases that failed on it.
    pub caught_by: Vec<String>,
    /// The cases whose raster verdict alone (no taps, as `--shaders` runs)
    /// failed on it.
    pub raster_caught_by: Vec<String>,
    /// The first failing pixel's reason, from the first case that caught it.
    pub first_failure: String,
}

/// Runs the catalog (shading cases) against every mutant of
/// [`crate::suite::planted::MUTANTS`] and reports which cases catch each.
pub fn self_test(options: &Options) -> Result<Vec<MutantOutcome>> {
    // A case the baseline expects to fail would catch every mutant for
    // nothing: left out, as a mutation run leaves it out.
    let (files, _) = expected_to_pass(options)?;
    let per_case = pool::in_parallel(
        &files,
        options.jobs,
        |path| catches(path, options),
        |_, _| {},
    );
    let mut found: Vec<(String, Catches)> = Vec::with_capacity(files.len());
    let mut errors = Vec::new();
    for (path, catches) in files.iter().zip(per_case) {
        match catches {
            Ok(per_mutant) => found.push((name_of(path), per_mutant)),
            Err(e) => errors.push(format!("{}: {e}", path.display())),
        }
    }
    if !errors.is_empty() {
        return Err(Error::InvalidParameter(format!(
            "the self-test could not run: {}",
            errors.join("; ")
        )));
    }
    Ok(MUTANTS
        .iter()
        .enumerate()
        .map(|(m, mutant)| tally(mutant, m, &found))
        .collect())
}

/// A case's name: its file stem.
fn name_of(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// What every case found of `mutant`, the `m`th of [`MUTANTS`]; `found` is
/// per case, in catalog order.
fn tally(mutant: &Mutant, m: usize, found: &[(String, Catches)]) -> MutantOutcome {
    let caught: Vec<(String, String)> = found
        .iter()
        .filter_map(|(case, per)| per[m].0.as_ref().map(|why| (case.clone(), why.clone())))
        .collect();
    let raster_caught_by: Vec<String> = found
        .iter()
        .filter(|(_, per)| per[m].1)
        .map(|(case, _)| case.clone())
        .collect();
    MutantOutcome {
        name: mutant.name.into(),
        bug: mutant.bug.into(),
        named_right: caught
            .first()
            .is_some_and(|(_, why)| why.contains(mutant.operation)),
        first_failure: caught
            .first()
            .map(|(case, why)| format!("{case}: {why}"))
            .unwrap_or_default(),
        caught_by: caught.into_iter().map(|(case, _)| case).collect(),
        raster_caught_by,
    }
}

/// Per mutant: the full suite's first failure, and whether the raster verdict alone failed.
type Catches = Vec<(Option<String>, bool)>;

/// Renders one case with every mutant: per mutant, Some(first failure)
/// where the full suite caught it, and whether the raster verdict alone did.
fn catches(path: &Path, options: &Options) -> Result<Catches> {
    let (_, mut scene) = scene_file::load_case(path)?;
    scene.msaa = 1;
    let device = Device::new(&options.device, options.validate)?;
    let messages = device.instance.messages();
    let mut out = Vec::with_capacity(MUTANTS.len());
    for mutant in MUTANTS {
        let mut renderer = ModelRenderer::with_shaders(
            &device,
            &scene,
            Target::Taps,
            Some((mutant.vertex, mutant.fragment_taps)),
        )?;
        let frame = renderer.render()?;
        let report = check_model(
            &scene,
            renderer.prepared(),
            &renderer.draw_textures()?,
            renderer.precision(),
            &frame,
        );
        let named = if report.failures.is_empty() {
            Vec::new()
        } else {
            diagnosis::name_failing_operations(
                &device,
                &scene,
                Some((mutant.vertex, mutant.fragment_diag)),
                &renderer,
                &frame,
                &report,
            )?
        };
        // The raster verdict alone, as `--shaders` runs it: no taps.
        let raster = check_raster(
            &scene,
            renderer.prepared(),
            &renderer.draw_textures()?,
            renderer.raster_setup(1),
            color_codes(&frame)?,
            Stages::default(),
            renderer.precision(),
            Widths::Verdict,
        );
        out.push((
            report.failures.first().map(|f| match named.first() {
                Some(op) => op.clone(),
                None => f.to_string(),
            }),
            !raster.passed(),
        ));
    }
    drop(device);
    let validation = messages.all();
    if !validation.is_empty() {
        return Err(Error::Unsupported(format!(
            "validation: {}",
            validation.join(" | ")
        )));
    }
    Ok(out)
}
