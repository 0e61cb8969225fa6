//! One conformance case, from its file to its [`CaseOutcome`]: the scene
//! rendered twice at 1× (bit-identical), the raster verdict on its colour,
//! for phongvk's own shaders the tap verdict, the diagnosis and the
//! metamorphic relations, for an `msaa` case its resolve, and for a failing
//! case its artifacts.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use crate::error::{Error, Result};
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::ModelScene;
use crate::model::scene_file::{self, CaseDesc};
use crate::pixels::codes::color_codes;
use crate::reference::interval::with_relaxed;
use crate::reference::texture::SampledTexture;
use crate::suite::interface::Contract;
use crate::suite::raster_verdict::check_raster;
use crate::suite::relaxed_precision::Stages;
use crate::suite::tap_verdict::{check_model, ModelReport};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::Frame;
use crate::vulkan::shaders;

use super::artifacts::{self, Judged};
use super::baseline::Outcome;
use super::diagnosis;
use super::expectation::Expectation;
use super::hash;
use super::lecture_port;
use super::metamorphic;
use super::msaa;
use super::{CaseOutcome, Options};

/// Runs the case in `path`: its outcome, with the error that stopped it, if
/// any, as its last detail.
pub fn run(path: &Path, options: &Options) -> CaseOutcome {
    let started = Instant::now();
    let mut outcome = CaseOutcome {
        name: super::case_name(path),
        ..CaseOutcome::default()
    };
    // An error or a panic stops the case before its verdict: a crash, in
    // a baseline's words. The panic's message is kept; the worker goes on
    // to the next case.
    let checked = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        render_and_check(path, options, &mut outcome)
    }));
    // An error that says the device lacks a feature or limit is no
    // verdict on the device: NotSupported, not a crash.
    let not_supported = matches!(checked, Ok(Err(Error::Unsupported(_))));
    let stopped = match checked {
        Ok(Ok(())) => None,
        Ok(Err(e)) => Some(e.to_string()),
        Err(panic) => Some(format!("panicked: {}", panic_message(&*panic))),
    };
    outcome.passed = stopped.is_none()
        && outcome.details.is_empty()
        && outcome.failures == 0
        && outcome.deterministic
        && outcome.validation.is_empty()
        && outcome.pixels > 0;
    outcome.outcome = match (&stopped, outcome.passed) {
        (Some(_), _) if not_supported => Outcome::NotSupported,
        (Some(_), _) => Outcome::Crash,
        (None, true) => Outcome::Pass,
        (None, false) => Outcome::Fail,
    };
    outcome.details.extend(stopped);
    outcome.seconds = started.elapsed().as_secs_f64();
    outcome
}

/// The text a panic carried.
fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| (*s).to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// The shaders a case is judged on.
struct UnderTest<'a> {
    /// What the render writes: the taps, or the colour alone.
    target: Target,
    /// The user's vertex and fragment SPIR-V; `None` for phongvk's own.
    replacement: Option<(&'a [u8], &'a [u8])>,
    /// Whether they are a port of the lecture's two shaders, drawn by the
    /// lecture program ([`lecture_port`]), not the model's.
    lecture: bool,
    /// The precision column each kind of operation gets, from the SPIR-V's
    /// RelaxedPrecision decorations.
    relaxed: Stages,
}

impl<'a> UnderTest<'a> {
    /// The user's shaders write only the colour: the raster verdict alone
    /// judges them. phongvk's own run with taps, for both verdicts.
    fn of(options: &'a Options) -> Result<Self> {
        Ok(match &options.shaders {
            Some(user) => UnderTest {
                target: Target::Codes,
                replacement: Some((user.vertex.as_slice(), user.fragment.as_slice())),
                lecture: user.contract == Contract::Lecture,
                relaxed: user.relaxed,
            },
            None => UnderTest {
                target: Target::Taps,
                replacement: None,
                lecture: false,
                relaxed: Stages::of(shaders::MODEL_TAPS_VERT, shaders::MODEL_TAPS_FRAG)?,
            },
        })
    }
}

/// The case's steps, each adding its findings to `outcome`; `Err` is what
/// stopped it.
fn render_and_check(path: &Path, options: &Options, outcome: &mut CaseOutcome) -> Result<()> {
    let (case, mut scene): (CaseDesc, ModelScene) = scene_file::load_case(path)?;
    outcome.topic = case.topic.clone();
    outcome.description = case.description.clone();
    let expectation = Expectation::from_name(case.expect.as_deref()).unwrap_or_else(|unknown| {
        // Still rendered and judged as "shading", so the report has images.
        outcome.details.push(unknown);
        Expectation::Shading
    });
    // The case's own sample count is the resolve's; the verdicts judge 1× first.
    let samples = scene.msaa;
    scene.msaa = 1;
    let device = Device::new(&options.device, options.validate)?;
    let messages = device.instance.messages();
    let under_test = UnderTest::of(options)?;
    outcome.relaxed = under_test.relaxed.names();
    if under_test.lecture {
        // The guard of a run's catalog, again: only such a case reaches here.
        lecture_port::lecture_can_draw(&scene, expectation).map_err(|reason| {
            Error::InvalidParameter(format!(
                "the lecture program cannot draw this case: {reason}"
            ))
        })?;
    }
    // For a lecture port, the model's renderer with phongvk's shaders is
    // made but never drawn with: it prepares what the verdict reads (the
    // blocks, the meshes as drawn, the rasterization setup), and the port
    // draws from those same blocks.
    let mut renderer = ModelRenderer::with_pipelines(
        &device,
        &scene,
        under_test.target,
        under_test.replacement.filter(|_| !under_test.lecture),
        options.pipelines,
    )?;
    let first = match under_test.replacement {
        Some(shaders) if under_test.lecture => {
            let (a, b) = lecture_port::render_twice(&device, &scene, renderer.prepared(), shaders)?;
            compare_renders(a, &b, outcome)
        }
        _ => render_twice(&mut renderer, outcome)?,
    };
    outcome.codes = color_codes(&first)?.to_vec();
    let textures = renderer.draw_textures()?;
    let raster = check_raster(
        &scene,
        renderer.prepared(),
        &textures,
        renderer.raster_setup(1),
        color_codes(&first)?,
        under_test.relaxed,
        renderer.precision(),
        options.widths,
    );
    outcome.add_raster(&raster, 1);
    let own_shaders = options.shaders.is_none();
    let report = if own_shaders {
        tap_verdict(
            &device,
            &scene,
            &renderer,
            &textures,
            &first,
            under_test.relaxed,
            outcome,
        )?
    } else {
        ModelReport::default()
    };
    let resolved = match expectation {
        Expectation::Shading => None,
        Expectation::Msaa => {
            scene.msaa = samples;
            let taps = own_shaders.then_some(&first);
            let (frame, raster) = msaa::check(
                &device,
                &scene,
                under_test.replacement,
                options,
                under_test.relaxed,
                taps,
                outcome,
            )?;
            Some(Judged {
                frame,
                raster,
                samples,
            })
        }
    };
    drop(renderer);
    drop(device);
    outcome.validation = messages.all();
    if !outcome.passed_so_far() {
        let renders: Vec<Judged> = std::iter::once(Judged {
            frame: first,
            raster,
            samples: 1,
        })
        .chain(resolved)
        .collect();
        let shaders = options.shaders.as_ref().map(|u| u.dir.as_path());
        artifacts::write(&options.out, path, shaders, outcome, &report, &renders)?;
    }
    Ok(())
}

/// Renders the case twice: the first frame, its hash, and whether the
/// second is bit-identical to it.
fn render_twice(renderer: &mut ModelRenderer, outcome: &mut CaseOutcome) -> Result<Frame> {
    let first = renderer.render()?;
    let second = renderer.render()?;
    Ok(compare_renders(first, &second, outcome))
}

/// Records whether `second` is bit-identical to `first`, and `first`'s
/// hash: `first`.
fn compare_renders(first: Frame, second: &Frame, outcome: &mut CaseOutcome) -> Frame {
    outcome.deterministic = first == *second;
    outcome.frame_hash = hash::frame_hash(&first);
    if !outcome.deterministic {
        outcome
            .details
            .push("the two renders of the case differ".into());
    }
    first
}

/// The tap verdict on phongvk's own shaders (the only ones with taps): every
/// pixel of `taps` against the interval twin on the GPU's own inputs, the
/// failing operation named, and the metamorphic relations.
fn tap_verdict(
    device: &Arc<Device>,
    scene: &ModelScene,
    renderer: &ModelRenderer,
    textures: &[SampledTexture],
    taps: &Frame,
    relaxed: Stages,
    outcome: &mut CaseOutcome,
) -> Result<ModelReport> {
    outcome.tap_verdict = true;
    let report = with_relaxed(relaxed.fragment, || {
        check_model(
            scene,
            renderer.prepared(),
            textures,
            renderer.precision(),
            taps,
        )
    });
    if !report.failures.is_empty() {
        let named =
            diagnosis::name_failing_operations(device, scene, None, renderer, taps, &report)?;
        outcome
            .details
            .extend(named.into_iter().map(|d| format!("diagnosis: {d}")));
    }
    outcome.pixels += report.covered.iter().sum::<usize>() + report.background;
    outcome.failures += report.failures.len();
    outcome.worst_margin = report.worst_margin;
    outcome.worst = report.worst.clone();
    outcome.worst_input_margin = report.worst_normal_margin;
    outcome.widest_codes = (report.widest_codes.0 + 1, report.widest_codes.1.clone());
    outcome.tap_width_histogram = report.width_histogram;
    outcome
        .details
        .extend(report.failures.iter().take(20).map(ToString::to_string));
    for failure in metamorphic::check(device, scene)? {
        outcome.details.push(failure);
        outcome.failures += 1;
    }
    Ok(report)
}
