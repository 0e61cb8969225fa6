//! `phongvk conformance`: the cross-checks as a product. A catalog of cases
//! (`tests/conformance/*.toml`: a scene plus a `[case]` table) is rendered,
//! each case twice, and every pixel is held to two verdicts:
//!
//! - the **tap verdict** of [`crate::suite::tap_verdict`], on the GPU's own fragment
//!   inputs (the TAPS variant): the relative bound and the interval verdict,
//!   the inputs against the interpolated reference, and a diagnosis naming
//!   the first failing operation (DIAG variant);
//! - the **raster verdict** of [`crate::suite::raster_verdict`], on the colour alone:
//!   the reference rasterizer's coverage (full, partial, empty) and the
//!   interval verdict on the reference's own interpolants. It is the only
//!   verdict for the user's shaders (`--shaders DIR`), which have no taps.
//!
//! The interval verdicts take each kind of operation's precision column from
//! the shaders' SPIR-V decorations ([`crate::suite::relaxed_precision`]). The
//! outcome is a text summary, a JSON report, a JUnit XML file and, for each
//! failing case, its images (actual, expected, difference, heat map, for
//! each verdict) and a repro.
//!
//! Expectation kinds (`[case] expect`):
//! - `"shading"` (default): every pixel against the reference, under
//!   validation, and the two renders bit-identical.
//! - `"msaa"`: the 1× render passes as above; the 4× resolve passes the
//!   raster verdict with the standard sample positions; and every interior
//!   pixel of it (its 3×3 neighbourhood one triangle in the 1× taps, so its
//!   four samples lie inside that triangle) equals the 1× pixel bit for bit.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use serde::Serialize;

use crate::codes::color_codes;
use crate::error::{Error, Result};
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::ModelScene;
use crate::model::scene_file::{self, CaseDesc};
use crate::output;
use crate::reference::interval::with_relaxed;
use crate::suite::raster_verdict::{check_raster, RasterReport};
use crate::suite::relaxed_precision::Stages;
use crate::suite::tap_verdict::{check_model, ModelReport};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::{Frame, Pixels};
use crate::vulkan::physical_device::DeviceChoice;
use crate::vulkan::shaders;

/// How to run the suite.
#[derive(Clone, Debug)]
pub struct Options {
    /// The folder of `*.toml` cases.
    pub catalog: PathBuf,
    /// Only cases whose name contains this.
    pub filter: Option<String>,
    /// Where the reports go.
    pub out: PathBuf,
    /// Cases run in parallel.
    pub jobs: usize,
    /// The device.
    pub device: DeviceChoice,
    /// Run with the validation layer (any message fails the case).
    pub validate: bool,
    /// The user's shaders (`--shaders DIR`), judged by the raster verdict
    /// alone; `None` runs phongvk's own, with taps, under both verdicts.
    pub shaders: Option<crate::suite::user_shaders::UserShaders>,
}

/// The outcome of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CaseOutcome {
    /// File stem.
    pub name: String,
    /// `[case] topic`.
    pub topic: String,
    /// `[case] description`.
    pub description: String,
    /// Whether it passed.
    pub passed: bool,
    /// Pixels checked against the reference.
    pub pixels: usize,
    /// Failing pixels.
    pub failures: usize,
    /// The largest fraction of its allowance a pixel used.
    pub worst_margin: f64,
    /// Where that was.
    pub worst: String,
    /// The largest fraction of their interpolation bound the tapped inputs
    /// (normalInterp, texCoord) used.
    pub worst_input_margin: f64,
    /// The widest set of 8-bit codes the interval verdict allowed a channel
    /// of a pixel (the number of codes), and where.
    pub widest_codes: (u8, String),
    /// The kinds of operation the shaders' SPIR-V decorates
    /// `RelaxedPrecision`, which the interval verdict bounds by the
    /// half-precision column (empty: single precision throughout).
    pub relaxed: Vec<String>,
    /// Whether the tap verdict ran (phongvk's own shaders; not `--shaders`).
    pub tap_verdict: bool,
    /// The raster verdict, one per render judged (1×, and 4× for `msaa` cases).
    pub raster: Vec<RasterSummary>,
    /// Whether the two renders were bit-identical.
    pub deterministic: bool,
    /// FNV-1a 64 of every attachment of the render, to compare runs (e.g.
    /// with `LP_NUM_THREADS=1`) without keeping the images.
    pub frame_hash: String,
    /// Validation messages.
    pub validation: Vec<String>,
    /// The first failures, or the error that stopped the case.
    pub details: Vec<String>,
    /// Wall time of the case.
    pub seconds: f64,
}

/// Every case file of the catalog, sorted, filtered.
pub fn catalog(options: &Options) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(&options.catalog).map_err(|source| Error::Io {
        path: options.catalog.clone(),
        source,
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| {
            options.filter.as_ref().is_none_or(|f| {
                p.file_stem()
                    .is_some_and(|s| s.to_string_lossy().contains(f.as_str()))
            })
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(Error::InvalidParameter(format!(
            "{}: no conformance case (*.toml){}",
            options.catalog.display(),
            options
                .filter
                .as_ref()
                .map(|f| format!(" matches {f:?}"))
                .unwrap_or_default()
        )));
    }
    Ok(files)
}

/// Runs the catalog and writes the reports; `progress` is called after each case.
pub fn run(
    options: &Options,
    progress: &(dyn Fn(usize, usize, &CaseOutcome) + Sync),
) -> Result<Vec<CaseOutcome>> {
    let files = catalog(options)?;
    std::fs::create_dir_all(&options.out).map_err(|source| Error::Io {
        path: options.out.clone(),
        source,
    })?;
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, CaseOutcome)>> = Mutex::new(Vec::with_capacity(files.len()));
    std::thread::scope(|scope| {
        for _ in 0..options.jobs.clamp(1, files.len()) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(path) = files.get(i) else { break };
                let outcome = run_case(path, options);
                let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
                progress(finished, files.len(), &outcome);
                if let Ok(mut r) = results.lock() {
                    r.push((i, outcome));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|(i, _)| *i);
    let outcomes: Vec<CaseOutcome> = results.into_iter().map(|(_, o)| o).collect();
    write_reports(&options.out, &outcomes)?;
    Ok(outcomes)
}

fn run_case(path: &Path, options: &Options) -> CaseOutcome {
    let started = Instant::now();
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut outcome = CaseOutcome {
        name: name.clone(),
        topic: String::new(),
        description: String::new(),
        passed: false,
        pixels: 0,
        failures: 0,
        worst_margin: 0.0,
        worst: String::new(),
        worst_input_margin: 0.0,
        widest_codes: (0, String::new()),
        relaxed: Vec::new(),
        tap_verdict: false,
        raster: Vec::new(),
        deterministic: false,
        frame_hash: String::new(),
        validation: Vec::new(),
        details: Vec::new(),
        seconds: 0.0,
    };
    match render_and_check(path, options, &mut outcome) {
        Ok(()) => {}
        Err(e) => outcome.details.push(e.to_string()),
    }
    outcome.passed = outcome.details.is_empty()
        && outcome.failures == 0
        && outcome.deterministic
        && outcome.validation.is_empty()
        && outcome.pixels > 0;
    outcome.seconds = started.elapsed().as_secs_f64();
    outcome
}

fn render_and_check(path: &Path, options: &Options, outcome: &mut CaseOutcome) -> Result<()> {
    let (case, mut scene): (CaseDesc, ModelScene) = scene_file::load_case(path)?;
    outcome.topic = case.topic.clone();
    outcome.description = case.description.clone();
    let expect = case.expect.as_deref().unwrap_or("shading");
    if !matches!(expect, "shading" | "msaa") {
        // Still rendered and judged as "shading", so the report has images.
        outcome.details.push(format!(
            "unknown expect = {expect:?} (\"shading\" or \"msaa\")"
        ));
    }
    let msaa = scene.msaa;
    scene.msaa = 1;
    let device = Device::new(&options.device, options.validate)?;
    let messages = device.instance.messages();
    // The user's shaders write only the colour: the raster verdict alone
    // judges them. phongvk's own run with taps, for both verdicts.
    let (target, replacement) = match &options.shaders {
        Some(user) => (
            Target::Codes,
            Some((user.vertex.as_slice(), user.fragment.as_slice())),
        ),
        None => (Target::Taps, None),
    };
    // The precision column each kind of operation gets, from the SPIR-V's
    // RelaxedPrecision decorations.
    let relaxed = match &options.shaders {
        Some(user) => user.relaxed,
        None => Stages::of(shaders::MODEL_VERT, shaders::MODEL_TAPS_FRAG)?,
    };
    outcome.relaxed = relaxed.names();
    let mut renderer = ModelRenderer::with_shaders(&device, &scene, target, replacement)?;
    let first = renderer.render()?;
    let second = renderer.render()?;
    outcome.deterministic = first == second;
    outcome.frame_hash = frame_hash(&first);
    if !outcome.deterministic {
        outcome
            .details
            .push("the two renders of the case differ".into());
    }
    let textures = renderer.draw_textures();
    let codes = color_codes(&first)?;
    let raster = check_raster(
        &scene,
        renderer.prepared(),
        &textures,
        renderer.raster_setup(1),
        codes,
        relaxed,
        renderer.precision(),
    );
    outcome.add_raster(&raster, 1);
    let mut report = ModelReport::default();
    if options.shaders.is_none() {
        // phongvk's own shaders (the only ones with taps).
        outcome.tap_verdict = true;
        report = with_relaxed(relaxed.fragment, || {
            check_model(
                &scene,
                renderer.prepared(),
                &textures,
                renderer.precision(),
                &first,
            )
        });
        if !report.failures.is_empty() {
            let named = diagnosis(&device, &scene, None, &renderer, &first, &report)?;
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
        outcome
            .details
            .extend(report.failures.iter().take(20).map(ToString::to_string));
        for failure in metamorphic(&device, &scene, &first)? {
            outcome.details.push(failure);
            outcome.failures += 1;
        }
    }
    let mut resolved_raster = None;
    if expect == "msaa" {
        scene.msaa = msaa;
        let mut resolved_renderer =
            ModelRenderer::with_shaders(&device, &scene, Target::Codes, replacement)?;
        let resolved = resolved_renderer.render()?;
        let codes = color_codes(&resolved)?;
        let raster = check_raster(
            &scene,
            resolved_renderer.prepared(),
            &resolved_renderer.draw_textures(),
            resolved_renderer.raster_setup(msaa),
            codes,
            relaxed,
            resolved_renderer.precision(),
        );
        drop(resolved_renderer);
        outcome.add_raster(&raster, msaa);
        if options.shaders.is_none() {
            let (interior, mismatches) = msaa_interior(&first, &resolved);
            if interior == 0 {
                outcome
                    .details
                    .push("msaa: no interior pixel to compare".into());
            }
            outcome.details.extend(mismatches.iter().take(20).map(|(x, y)| {
                format!("({x}, {y}): an interior pixel of the {msaa}x resolve differs from the 1x render")
            }));
            outcome.failures += mismatches.len();
        }
        resolved_raster = Some((raster, resolved, msaa));
    }
    drop(renderer);
    drop(device);
    outcome.validation = messages.all();
    if !outcome.passed_so_far() {
        let rasters: Vec<_> = std::iter::once((raster, first, 1))
            .chain(resolved_raster)
            .collect();
        write_failure_artifacts(&options.out, path, outcome, &report, &rasters)?;
    }
    Ok(())
}

/// The metamorphic checks, which hold exactly, on the linear-colour tap:
///
/// - **Channel permutation**: rotating the RGB channels of every light,
///   material, texture and the background rotates every output channel, bit
///   for bit (each channel is the same arithmetic on its own values).
/// - **Doubling**: doubling every light intensity and emission doubles the
///   linear colour, bit for bit (scaling by 2 commutes with every rounding),
///   except where a product passed through the denormal range, which a
///   driver may flush to zero: an absolute 2⁻¹⁰⁰ covers those.
///
/// Returns one message per relation that fails, naming the first pixel.
fn metamorphic(
    device: &std::sync::Arc<Device>,
    scene: &ModelScene,
    frame: &Frame,
) -> Result<Vec<String>> {
    let rotate = |v: glam::DVec3| glam::DVec3::new(v.y, v.z, v.x);
    let mut permuted = scene.clone();
    permuted.background = rotate(scene.background);
    for light in &mut permuted.lights {
        light.ambient = rotate(light.ambient);
        light.diffuse = rotate(light.diffuse);
        light.specular = rotate(light.specular);
    }
    for object in &mut permuted.objects {
        let m = &mut object.material;
        m.ambient = rotate(m.ambient);
        m.diffuse = rotate(m.diffuse);
        m.specular = rotate(m.specular);
        m.emission = rotate(m.emission);
    }
    for texture in &mut permuted.textures {
        for t in &mut texture.texels {
            *t = [t[1], t[2], t[0], t[3]];
        }
    }
    let mut doubled = scene.clone();
    for light in &mut doubled.lights {
        light.ambient *= 2.0;
        light.diffuse *= 2.0;
        light.specular *= 2.0;
    }
    for object in &mut doubled.objects {
        object.material.emission *= 2.0;
    }
    let linear = |f: &Frame| match f.attachments.get(1) {
        Some(Pixels::Float(v)) => v.clone(),
        _ => Vec::new(),
    };
    let covered = |f: &Frame| match f.attachments.get(2) {
        Some(Pixels::Float(v)) => v.chunks_exact(4).map(|p| p[3] != 0.0).collect::<Vec<_>>(),
        _ => Vec::new(),
    };
    let base = linear(frame);
    let mask = covered(frame);
    let mut failures = Vec::new();
    let width = frame.width as usize;
    for (name, variant) in [("channel permutation", &permuted), ("doubling", &doubled)] {
        let mut renderer = ModelRenderer::new(device, variant, Target::Taps)?;
        let other = linear(&renderer.render()?);
        drop(renderer);
        let bad = (0..mask.len()).filter(|&i| mask[i]).find(|&i| {
            let (a, b) = (&base[4 * i..4 * i + 3], &other[4 * i..4 * i + 3]);
            if name == "doubling" {
                (0..3).any(|k| (f64::from(b[k]) - 2.0 * f64::from(a[k])).abs() > 2f64.powi(-100))
            } else {
                b != [a[1], a[2], a[0]]
            }
        });
        if let Some(i) = bad {
            failures.push(format!(
                "metamorphic {name} fails at ({}, {}): {:?} then {:?}",
                i % width,
                i / width,
                &base[4 * i..4 * i + 3],
                &other[4 * i..4 * i + 3]
            ));
        }
    }
    Ok(failures)
}

/// The counts of one raster verdict ([`crate::suite::raster_verdict`]).
#[derive(Clone, Debug, Serialize)]
pub struct RasterSummary {
    /// Samples per pixel of the render judged.
    pub samples: u32,
    /// Pixels fully covered by one triangle.
    pub full: usize,
    /// Pixels on an edge or a depth tie.
    pub partial: usize,
    /// Pixels no triangle may touch.
    pub empty: usize,
    /// Pixels no bound could be derived for.
    pub unconstrained: usize,
    /// Failing pixels.
    pub failures: usize,
    /// The widest allowed code set of a full pixel's channel (number of codes), and where.
    pub widest_codes: (u16, String),
    /// Full-pixel channels whose allowed set has 1, 2, 3–4, 5–16, more codes.
    pub width_histogram: [usize; 5],
}

impl CaseOutcome {
    fn add_raster(&mut self, r: &RasterReport, samples: u32) {
        self.raster.push(RasterSummary {
            samples,
            full: r.full,
            partial: r.partial,
            empty: r.empty,
            unconstrained: r.unconstrained,
            failures: r.failures.len(),
            widest_codes: (u16::from(r.widest_codes.0) + 1, r.widest_codes.1.clone()),
            width_histogram: r.width_histogram,
        });
        self.pixels += r.full + r.partial + r.empty;
        self.failures += r.failures.len();
        self.details.extend(
            r.failures
                .iter()
                .take(20)
                .map(|f| format!("{samples}x: {f}")),
        );
    }

    fn passed_so_far(&self) -> bool {
        self.details.is_empty()
            && self.failures == 0
            && self.deterministic
            && self.validation.is_empty()
    }
}

/// Renders `scene` again with the DIAG variant (or `shaders`' one) and names
/// the failing operation at up to five of the report's failing pixels.
fn diagnosis(
    device: &std::sync::Arc<Device>,
    scene: &ModelScene,
    shaders: Option<(&[u8], &[u8])>,
    taps_renderer: &ModelRenderer,
    taps: &Frame,
    report: &ModelReport,
) -> Result<Vec<String>> {
    let mut pixels: Vec<(u32, u32)> = report.failures.iter().map(|f| (f.x, f.y)).collect();
    pixels.dedup();
    pixels.truncate(5);
    let mut renderer = ModelRenderer::with_shaders(
        device,
        scene,
        crate::model::render::Target::Diagnostics,
        shaders,
    )?;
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
    named.extend(crate::suite::tap_verdict::diagnose(
        taps_renderer.prepared(),
        &taps_renderer.draw_textures(),
        taps_renderer.precision(),
        taps,
        &diag,
        &after,
    ));
    Ok(named)
}

/// FNV-1a (64-bit) over the bytes of every attachment, as hex.
#[must_use]
pub fn frame_hash(frame: &Frame) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |byte: u8| {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    };
    for attachment in &frame.attachments {
        match attachment {
            Pixels::Unorm8(bytes) => bytes.iter().copied().for_each(&mut eat),
            Pixels::Float(values) => values
                .iter()
                .flat_map(|v| v.to_le_bytes())
                .for_each(&mut eat),
        }
    }
    format!("{hash:016x}")
}

/// Interior pixels of a 1× taps frame (3×3 neighbourhood one draw and one
/// triangle, or all background) and those whose resolved codes differ.
#[must_use]
pub fn msaa_interior(taps: &Frame, resolved: &Frame) -> (usize, Vec<(u32, u32)>) {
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

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn write_failure_artifacts(
    out: &Path,
    case: &Path,
    outcome: &CaseOutcome,
    report: &ModelReport,
    rasters: &[(RasterReport, Frame, u32)],
) -> Result<()> {
    let dir = out.join("cases").join(&outcome.name);
    // The first is the 1× render the tap verdict judged too.
    let Some((_, frame, _)) = rasters.first() else {
        return Ok(());
    };
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    for (raster, judged, samples) in rasters.iter().filter(|(r, _, _)| !r.passed()) {
        let (w, h) = (judged.width, judged.height);
        let Ok(actual) = color_codes(judged) else {
            continue;
        };
        let difference: Vec<u8> = actual
            .iter()
            .zip(&raster.expected)
            .enumerate()
            .map(|(i, (a, e))| {
                if i % 4 == 3 {
                    255
                } else {
                    a.abs_diff(*e).saturating_mul(32)
                }
            })
            .collect();
        let prefix = format!("raster-{samples}x-");
        output::write_comparison(
            &dir,
            &prefix,
            (w, h),
            [actual, &raster.expected, &difference],
        )?;
        // Heat map in codes outside the allowed set: black = inside,
        // dark red = 1 code out, bright red = 8 or more.
        let heat: Vec<u8> = raster
            .margins
            .iter()
            .flat_map(|&m| {
                let t = if m > 0.0 {
                    96 + (m.min(8.0) * 19.875) as u8
                } else {
                    0
                };
                [t, 0, 0, 255]
            })
            .collect();
        output::write_png(&dir.join(format!("{prefix}heatmap.png")), w, h, &heat)?;
    }
    let (w, h) = (frame.width, frame.height);
    if report.actual.len() == (w * h * 4) as usize {
        output::write_comparison(
            &dir,
            "",
            (w, h),
            [&report.actual, &report.expected, &report.difference],
        )?;
        // Heat map: black = exact, green → yellow = using the allowance, red = outside it.
        let heat: Vec<u8> = report
            .margins
            .iter()
            .flat_map(|&m| {
                if m > 1.0 {
                    [255, 0, 0, 255]
                } else {
                    let t = (m.clamp(0.0, 1.0) * 255.0) as u8;
                    [t, if m > 0.0 { 128u8.max(t) } else { 0 }, 0, 255]
                }
            })
            .collect();
        output::write_png(&dir.join("heatmap.png"), w, h, &heat)?;
    }
    let mut repro = format!(
        "# Repro for conformance case {}\n# {}\n\nphongvk render {} --validate\n\nFailing pixels (x, y): reason\n",
        outcome.name,
        outcome.description,
        case.canonicalize().unwrap_or_else(|_| case.to_path_buf()).display()
    );
    for f in &report.failures {
        repro.push_str(&format!(
            "{f}
"
        ));
    }
    for d in &outcome.details {
        repro.push_str(&format!("{d}\n"));
    }
    for v in &outcome.validation {
        repro.push_str(&format!("validation: {v}\n"));
    }
    std::fs::write(dir.join("repro.txt"), repro).map_err(io(&dir))?;
    std::fs::copy(case, dir.join("case.toml")).map_err(io(case))?;
    Ok(())
}

/// The one-paragraph summary printed at the end and written to `summary.txt`.
#[must_use]
pub fn summary(outcomes: &[CaseOutcome]) -> String {
    let passed = outcomes.iter().filter(|o| o.passed).count();
    let pixels: usize = outcomes.iter().map(|o| o.pixels).sum();
    let worst = outcomes
        .iter()
        .max_by(|a, b| a.worst_margin.total_cmp(&b.worst_margin));
    let inputs = outcomes
        .iter()
        .max_by(|a, b| a.worst_input_margin.total_cmp(&b.worst_input_margin));
    let mut text = format!(
        "{passed} passed, {} failed\n{} cases, {pixels} pixels checked\n",
        outcomes.len() - passed,
        outcomes.len(),
    );
    if outcomes.iter().any(|o| o.tap_verdict) {
        text.push_str(&format!(
            "tap verdict (the GPU's own inputs): worst shading margin {:.3} of its allowance{}; \
             worst input interpolation margin {:.3}{}\n",
            worst.map_or(0.0, |w| w.worst_margin),
            worst
                .map(|w| format!(" in {}: {}", w.name, w.worst))
                .unwrap_or_default(),
            inputs.map_or(0.0, |w| w.worst_input_margin),
            inputs
                .map(|w| format!(" in {}", w.name))
                .unwrap_or_default()
        ));
    } else {
        text.push_str("tap verdict: not run (the user's shaders write no taps)\n");
    }
    if let Some(w) = outcomes
        .iter()
        .filter(|o| o.tap_verdict)
        .max_by_key(|o| o.widest_codes.0)
    {
        text.push_str(&format!(
            "widest allowed set of 8-bit codes (interval verdict): {} codes, in {} at {}\n",
            w.widest_codes.0, w.name, w.widest_codes.1
        ));
    }
    let rasters: Vec<(&CaseOutcome, &RasterSummary)> = outcomes
        .iter()
        .flat_map(|o| o.raster.iter().map(move |r| (o, r)))
        .collect();
    let total =
        |pick: fn(&RasterSummary) -> usize| rasters.iter().map(|(_, r)| pick(r)).sum::<usize>();
    text.push_str(&format!(
        "raster verdict (reference rasterizer, no taps): {} full, {} partial, {} empty, {} unconstrained pixels; {} failure(s)\n",
        total(|r| r.full),
        total(|r| r.partial),
        total(|r| r.empty),
        total(|r| r.unconstrained),
        total(|r| r.failures)
    ));
    let histogram = rasters.iter().fold([0usize; 5], |mut h, (_, r)| {
        for (a, b) in h.iter_mut().zip(r.width_histogram) {
            *a += b;
        }
        h
    });
    text.push_str(&format!(
        "allowed set per channel of the full pixels (raster verdict): 1 code {}, 2 codes {}, 3-4 codes {}, 5-16 codes {}, more {}\n",
        histogram[0], histogram[1], histogram[2], histogram[3], histogram[4]
    ));
    if let Some((o, r)) = rasters.iter().max_by_key(|(_, r)| r.widest_codes.0) {
        text.push_str(&format!(
            "widest allowed set of a fully covered pixel (raster verdict): {} codes, in {} ({}x) at {}\n",
            r.widest_codes.0, o.name, r.samples, r.widest_codes.1
        ));
    }
    let mut relaxed: Vec<&str> = outcomes
        .iter()
        .flat_map(|o| o.relaxed.iter().map(String::as_str))
        .collect();
    relaxed.sort_unstable();
    relaxed.dedup();
    text.push_str(&if relaxed.is_empty() {
        "precision: no RelaxedPrecision in the shaders' SPIR-V; every operation bounded by the single-precision column\n".to_string()
    } else {
        format!(
            "precision: RelaxedPrecision in the shaders' SPIR-V; the half-precision column bounds {}\n",
            relaxed.join(", ")
        )
    });
    for o in outcomes.iter().filter(|o| !o.passed) {
        text.push_str(&format!(
            "FAILED {} ({}): {} failing pixel(s)\n",
            o.name, o.topic, o.failures
        ));
        for d in o.details.iter().take(5) {
            text.push_str(&format!("  {d}\n"));
        }
        for v in o.validation.iter().take(5) {
            text.push_str(&format!("  validation: {v}\n"));
        }
    }
    text
}

fn write_reports(out: &Path, outcomes: &[CaseOutcome]) -> Result<()> {
    let text = summary(outcomes);
    std::fs::write(out.join("summary.txt"), &text).map_err(io(out))?;
    let json = serde_json::to_string_pretty(outcomes).map_err(|e| Error::Encode {
        path: out.join("report.json"),
        reason: e.to_string(),
    })?;
    std::fs::write(out.join("report.json"), json).map_err(io(out))?;
    std::fs::write(out.join("junit.xml"), junit(outcomes)).map_err(io(out))?;
    Ok(())
}

/// JUnit XML, as CI systems read it: one testcase per case, classname = topic.
#[must_use]
pub fn junit(outcomes: &[CaseOutcome]) -> String {
    let escape = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
            .replace('"', "&quot;")
    };
    let failures = outcomes.iter().filter(|o| !o.passed).count();
    let time: f64 = outcomes.iter().map(|o| o.seconds).sum();
    let mut xml = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"phongvk conformance\" tests=\"{}\" failures=\"{failures}\" time=\"{time:.3}\">\n",
        outcomes.len()
    );
    for o in outcomes {
        xml.push_str(&format!(
            "  <testcase classname=\"{}\" name=\"{}\" time=\"{:.3}\">",
            escape(&o.topic),
            escape(&o.name),
            o.seconds
        ));
        if !o.passed {
            let mut body = o.details.join("\n");
            for v in &o.validation {
                body.push_str(&format!("\nvalidation: {v}"));
            }
            xml.push_str(&format!(
                "\n    <failure message=\"{} failing pixel(s)\">{}</failure>\n  ",
                o.failures,
                escape(&body)
            ));
        }
        xml.push_str("</testcase>\n");
    }
    xml.push_str("</testsuite>\n");
    xml
}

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

/// The suite's self-test: runs the catalog (shading cases) against every
/// mutant of [`crate::vulkan::shaders::MUTANTS`] and reports which cases
/// catch each. A suite that lets one through has no teeth for that bug.
pub fn self_test(options: &Options) -> Result<Vec<MutantOutcome>> {
    use crate::vulkan::shaders::MUTANTS;
    let files = catalog(options)?;
    let next = AtomicUsize::new(0);
    // Per case: for each mutant, the first failure if the case caught it.
    let found: Mutex<Vec<(usize, Catches)>> = Mutex::new(Vec::new());
    let errors: Mutex<Vec<String>> = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..options.jobs.clamp(1, files.len()) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(path) = files.get(i) else { break };
                match catches(path, options) {
                    Ok(per_mutant) => {
                        if let Ok(mut f) = found.lock() {
                            f.push((i, per_mutant));
                        }
                    }
                    Err(e) => {
                        if let Ok(mut errs) = errors.lock() {
                            errs.push(format!("{}: {e}", path.display()));
                        }
                    }
                }
            });
        }
    });
    let errors = errors.into_inner().unwrap_or_default();
    if !errors.is_empty() {
        return Err(Error::InvalidParameter(format!(
            "the self-test could not run: {}",
            errors.join("; ")
        )));
    }
    let mut found = found.into_inner().unwrap_or_default();
    found.sort_by_key(|(i, _)| *i);
    let name_of = |i: usize| {
        files[i]
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    Ok(MUTANTS
        .iter()
        .enumerate()
        .map(|(m, mutant)| {
            let caught: Vec<(String, String)> = found
                .iter()
                .filter_map(|(i, per)| per[m].0.as_ref().map(|why| (name_of(*i), why.clone())))
                .collect();
            let raster_caught_by: Vec<String> = found
                .iter()
                .filter(|(_, per)| per[m].1)
                .map(|(i, _)| name_of(*i))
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
        })
        .collect())
}

/// Per mutant: the full suite's first failure, and whether the raster verdict alone failed.
type Catches = Vec<(Option<String>, bool)>;

/// Renders one case with every mutant: per mutant, Some(first failure)
/// where the full suite caught it, and whether the raster verdict alone did.
fn catches(path: &Path, options: &Options) -> Result<Catches> {
    use crate::vulkan::shaders::MUTANTS;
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
            &renderer.draw_textures(),
            renderer.precision(),
            &frame,
        );
        let named = if report.failures.is_empty() {
            Vec::new()
        } else {
            diagnosis(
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
            &renderer.draw_textures(),
            renderer.raster_setup(1),
            color_codes(&frame)?,
            Stages::default(),
            renderer.precision(),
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
