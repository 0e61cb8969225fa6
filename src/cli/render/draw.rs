//! The render itself: a scene on the lecture program or the full model (or
//! a user's port), one frame or a batch, written to its file, and a blank
//! image explained.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use phongvk::error::{Error, Result};
use phongvk::lecture::render::Renderer;
use phongvk::lecture::scene::Scene;
use phongvk::model::alpha::Alpha;
use phongvk::model::blank_image;
use phongvk::model::params::{Shading, Transfer};
use phongvk::model::render::{ModelRenderer, Target};
use phongvk::model::scene::ModelScene;
use phongvk::output::{self, FileFormat};
use phongvk::trace;
use phongvk::vulkan::device::Device;
use phongvk::vulkan::offscreen::{Frame, Pixels};
use phongvk::warning::Warnings;

use super::args::RenderArgs;
use super::flag_scene::lecture_as_model;
use super::{report_after, Job};
use crate::cli::progress;
use crate::cli::Messages;

/// `render --frames N`: the turntable, with a progress bar on a terminal.
/// Frames with no covered pixel are reported once, after the batch, with
/// their numbers (an error with `--strict`).
pub(super) fn render_frames(
    scene: &ModelScene,
    args: &RenderArgs,
    frames: u32,
    job: &Job,
    about: &Path,
    device: Arc<Device>,
) -> Result<Messages> {
    let output = job.output;
    let started = Instant::now();
    let options = phongvk::model::batch::BatchOptions {
        frames,
        range: args.frame_range.clone().unwrap_or(0..frames),
        output: output.to_path_buf(),
        compression: args.png_compression.level(),
        encoders: phongvk::model::batch::default_encoders(),
        pipelining: if args.sequential {
            phongvk::model::batch::Pipelining::Plain
        } else {
            phongvk::model::batch::Pipelining::Overlapped
        },
    };
    phongvk::model::batch::validate(&options)?;
    scene.validate()?;
    let count = options.range.len() as u64;
    let bar = progress::bar(count, "{bar:40} {pos}/{len} frames, {per_sec}, ~{eta} left");
    let messages = device.instance.messages();
    let report = phongvk::model::batch::render_batch(&device, scene, &options, &|done| {
        if let Some(bar) = &bar {
            bar.set_position(u64::from(done));
        }
    })?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    drop(device);
    let mut warnings = Warnings::new();
    if let Some(&first) = report.uniform.first() {
        let blank = phongvk::model::batch::turntable(scene, first, frames);
        if let Some(why) = blank_reason(&blank) {
            let list: Vec<String> = report.uniform.iter().map(u32::to_string).collect();
            warnings.push(
                about,
                None,
                format!(
                    "{} of {} frames are one colour (frames {}); frame {first}: {why}",
                    report.uniform.len(),
                    report.frames,
                    list.join(", ")
                ),
            );
        }
    }
    report_after(&warnings, job.strict)?;
    println!(
        "wrote {} frame{} ({} .. {}) in {:.2} s ({:.1} frames/s); {:.0} ms in all",
        report.frames,
        if report.frames == 1 { "" } else { "s" },
        report
            .files
            .first()
            .map(|p| p.display().to_string())
            .unwrap_or_default(),
        report
            .files
            .last()
            .map(|p| p.display().to_string())
            .unwrap_or_default(),
        report.seconds,
        f64::from(report.frames) / report.seconds.max(1e-9),
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(messages)
}

/// One image with the lecture `program` [`prepare`] made: the meshes
/// uploaded into it, then the frame.
pub(super) fn render_scene(
    scene: &Scene,
    job: &Job,
    about: &Path,
    mut program: Renderer,
) -> Result<Messages> {
    scene.validate()?;
    let device = Arc::clone(program.device());
    let drawn = || lecture_as_model(scene, Shading::Phong);
    // The lecture's shader ends in `pow(c, 1/screenGamma)`.
    let gamma = scene
        .panels
        .first()
        .map_or(2.2, |p| p.lighting.screen_gamma);
    let colour = output::PngColour::Gamma(gamma);
    // The lecture program draws opaque (`run` sends coverage alpha to the full model).
    let png = (colour, Alpha::Opaque);
    render_to_file(job, about, png, Some(&drawn), device, move |_| {
        program.upload(scene)?;
        let frame = program.render(scene)?;
        Ok((frame, Box::new(program)))
    })
}

/// Creates the device, lets `render` make a frame (and the objects it used),
/// tears everything down (traced), says if the frame shows nothing of
/// `drawn` (and why), then writes the file, a PNG's codes straightened for
/// coverage `alpha` ([`Alpha::png_codes`]): the one path every render takes
/// from device to disk.
pub(super) fn render_to_file(
    job: &Job,
    about: &Path,
    (colour, alpha): (output::PngColour, Alpha),
    drawn: Option<&dyn Fn() -> ModelScene>,
    device: Arc<Device>,
    render: impl FnOnce(&Arc<Device>) -> Result<(Frame, Box<dyn std::any::Any + Send>)>,
) -> Result<Messages> {
    let messages = device.instance.messages();
    let (mut frame, renderer) = render(&device)?;
    let uniform = matches!(frame.attachments.first(), Some(Pixels::Unorm8(codes)) if blank_image::is_uniform(codes));
    if let (true, Some(drawn)) = (uniform, drawn) {
        let mut warnings = Warnings::new();
        if let Some(why) = blank_reason(&drawn()) {
            warnings.push(about, None, format!("the image is one colour: {why}"));
        }
        report_after(&warnings, job.strict)?;
    }
    // The frame is on the host: the device can be torn down while the file
    // is written, on the other core.
    std::thread::scope(|scope| {
        scope.spawn(move || {
            let started = Instant::now();
            drop(renderer);
            drop(device);
            trace::step(
                started,
                "teardown",
                "every object destroyed in reverse creation order",
            );
        });
        if let Some(Pixels::Unorm8(codes)) = frame.attachments.first_mut() {
            alpha.png_codes(codes);
        }
        write(&frame, job.output, job.compression, colour)
    })?;
    Ok(messages)
}

/// Why a scene's image came out one colour: the fate of its triangles
/// ([`blank_image::fates`], stopping at the first that covers a pixel). Where
/// some cover pixels, the one colour is how they are lit: a face seen from
/// behind, or one no light reaches, is as dark as the background.
pub(super) fn blank_reason(scene: &ModelScene) -> Option<String> {
    let fates = blank_image::fates(scene, true);
    Some(if fates.visible == 0 {
        format!("no pixel is covered; {}", blank_image::likely_cause(&fates))
    } else {
        "triangles cover pixels but all come out one colour: seen from behind \
         (normals facing away; two_sided = true lights them) or lit by no light"
            .to_owned()
    })
}

pub(super) fn render_model(
    scene: &ModelScene,
    job: &Job,
    about: &Path,
    device: Arc<Device>,
) -> Result<Messages> {
    // An EXR is scene-linear and unclamped whatever the display transfer:
    // the transfer (and its clamp) belongs to a display image, a PNG.
    let linear;
    let (target, scene) = match FileFormat::from_path(job.output)? {
        FileFormat::Png => (Target::Codes, scene),
        FileFormat::Exr => {
            linear = ModelScene {
                transfer: Transfer::Linear,
                ..scene.clone()
            };
            (Target::Float, &linear)
        }
    };
    scene.validate()?;
    let png = (scene.transfer.png_colour(), scene.alpha);
    render_to_file(job, about, png, Some(&|| scene.clone()), device, |device| {
        let mut renderer = ModelRenderer::new(device, scene, target)?;
        let frame = renderer.render()?;
        Ok((frame, Box::new(renderer)))
    })
}

/// `render SCENE --shaders DIR`: the scene drawn with a user's port, as the
/// conformance suite draws a case with it (a lecture port from the model's
/// own blocks, `lecture_port`), into a PNG.
pub(super) fn render_port(
    scene: &ModelScene,
    job: &Job,
    about: &Path,
    device: Arc<Device>,
    dir: &Path,
) -> Result<Messages> {
    use phongvk::suite::conformance::{expectation::Expectation, lecture_port};
    use phongvk::suite::interface::Contract;
    if FileFormat::from_path(job.output)? != FileFormat::Png {
        return Err(Error::InvalidParameter(format!(
            "{}: a port's colour is 8-bit codes: --shaders writes a PNG",
            job.output.display()
        )));
    }
    // Coverage alpha rests on every fragment writing alpha 1, which a
    // port's own fragment shader need not do.
    if scene.alpha != Alpha::Opaque {
        return Err(Error::InvalidParameter(format!(
            "{}: --shaders renders a port opaque, as the suite judges it: coverage alpha \
             needs alpha 1 from every fragment, which is the port's own to write",
            about.display()
        )));
    }
    let port = phongvk::suite::user_shaders::UserShaders::compile(dir)?;
    scene.validate()?;
    let shaders = (port.vertex.as_slice(), port.fragment.as_slice());
    let png = (scene.transfer.png_colour(), Alpha::Opaque);
    render_to_file(job, about, png, Some(&|| scene.clone()), device, |device| {
        match port.contract {
            Contract::Model => {
                let mut renderer =
                    ModelRenderer::with_shaders(device, scene, Target::Codes, Some(shaders))?;
                let frame = renderer.render()?;
                Ok((frame, Box::new(renderer) as Box<dyn std::any::Any + Send>))
            }
            Contract::Lecture => {
                lecture_port::lecture_can_draw(scene, Expectation::Shading).map_err(|reason| {
                    Error::InvalidParameter(format!(
                        "{}: the lecture program cannot draw this scene: {reason}",
                        about.display()
                    ))
                })?;
                // The model's renderer prepares the blocks the port draws from.
                let model = ModelRenderer::new(device, scene, Target::Codes)?;
                let mut frames = lecture_port::render(device, scene, model.prepared(), shaders, 1)?;
                let frame = frames.pop().ok_or_else(|| {
                    Error::InvalidParameter("the lecture port rendered no frame".into())
                })?;
                Ok((frame, Box::new(model) as Box<dyn std::any::Any + Send>))
            }
        }
    })
}

/// Writes the frame's colour: a PNG tagged with what its codes hold
/// (`colour`: an sRGB or gAMA chunk, none for linear data), or an EXR.
pub(super) fn write(
    frame: &Frame,
    path: &Path,
    compression: output::PngCompression,
    colour: output::PngColour,
) -> Result<()> {
    let started = Instant::now();
    match frame.attachments.first() {
        Some(Pixels::Unorm8(codes)) => {
            output::write_png_tagged(path, frame.width, frame.height, codes, compression, colour)?;
        }
        Some(Pixels::Float(values)) => output::write_exr(path, frame.width, frame.height, values)?,
        None => {
            return Err(Error::InvalidParameter(
                "the frame has no colour attachment".into(),
            ))
        }
    }
    trace::step(started, "encode + write", path.display());
    Ok(())
}
