//! Batch rendering: a turntable of `frames` frames of one scene, each camera
//! position rotated about the target around the up axis, written as
//! `NAME-0000.png`, `NAME-0001.png`, … (or `.exr`: scene-linear frames).
//!
//! The device, pipelines, meshes and textures are made once. Two frames are
//! in flight ([`ModelRenderer::for_batch`]): frame k + 1 renders while the
//! host reads frame k back, and PNG encoding runs on worker threads while
//! the next frames render, the files written and synced by threads of their
//! own ([`WRITERS`]). Frame k is a pure function of (scene, k, frames),
//! so any slice ([`BatchOptions::range`]) renders the same bytes as the
//! whole batch: a job array can split a long render over many machines.
//! The scene's alpha applies to every frame: with coverage alpha each PNG
//! frame is straightened on its encoder thread ([`crate::model::alpha`]),
//! and each EXR frame is written premultiplied, as resolved.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use glam::{DQuat, DVec3};

use crate::error::{Error, Result};
use crate::model::alpha::Alpha;
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::ModelScene;
use crate::output::{encode_png_tagged, write_bytes, PngColour, PngCompression};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::{Frame, Pixels};

/// Whether the render and the encoding overlap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pipelining {
    /// Two frames in flight and encoder threads (the default).
    Overlapped,
    /// Render, wait, encode, repeat: the baseline `phongvk bench` compares against.
    Plain,
}

/// What to render and how.
#[derive(Clone, Debug)]
pub struct BatchOptions {
    /// Frames in the whole turntable (one full turn).
    pub frames: u32,
    /// The frames this run renders, `start..end` within `0..frames`.
    pub range: std::ops::Range<u32>,
    /// `NAME.png` or `NAME.exr`: frame k goes to `NAME-kkkk.png` (or
    /// `.exr`, [`frame_path`]).
    pub output: PathBuf,
    /// PNG compression level.
    pub compression: PngCompression,
    /// Encoder threads (Overlapped only; at least 1).
    pub encoders: usize,
    /// Overlapped or plain.
    pub pipelining: Pipelining,
}

/// What a batch did.
#[derive(Clone, Debug)]
pub struct BatchReport {
    /// Frames written.
    pub frames: u32,
    /// From the first submit to the last file renamed into place.
    pub seconds: f64,
    /// The files, in frame order.
    pub files: Vec<PathBuf>,
    /// The turntable numbers of the frames whose every pixel is the same
    /// ([`crate::model::blank_image::is_uniform`]): the frames to explain.
    pub uniform: Vec<u32>,
}

/// One PNG encoder per core. lavapipe's raster threads already take every
/// core while a frame rasterizes, but not while it records, bins, copies or
/// waits, and an encoder waits too, on `fsync`; with one encoder fewer than
/// cores a 100-frame 512² batch here (2 cores) was encode-bound: 1.97 s at
/// default compression against 1.53 s with two (three or four: no further
/// gain beyond the noise). Frames queued for the encoders are bounded by
/// their number.
#[must_use]
pub fn default_encoders() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().max(1))
}

/// Parses `A..B` (half-open) for `--frame-range`.
pub fn parse_range(text: &str) -> std::result::Result<std::ops::Range<u32>, String> {
    let (a, b) = text
        .split_once("..")
        .ok_or_else(|| format!("{text:?}: expected START..END, e.g. 0..50 (END excluded)"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|e| format!("{text:?}: {s:?} is not a frame number: {e}"))
    };
    let (start, end) = (parse(a)?, parse(b)?);
    if start >= end {
        return Err(format!("{text:?}: the range is empty (END is excluded)"));
    }
    Ok(start..end)
}

/// `out.png` → `out-0007.png` for frame 7: at least four digits, more when
/// `frames` needs them, so names sort in frame order.
#[must_use]
pub fn frame_path(output: &Path, frame: u32, frames: u32) -> PathBuf {
    let digits = (frames.saturating_sub(1).max(1).ilog10() + 1).max(4) as usize;
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "frame".into());
    // The output's own extension: `spin.exr` → `spin-0007.exr`.
    let extension = output
        .extension()
        .map_or_else(|| "png".into(), |e| e.to_string_lossy().into_owned());
    output.with_file_name(format!("{stem}-{frame:0digits$}.{extension}"))
}

/// Frame `frame` of `frames`: the camera's eye rotated about the target,
/// around the up axis, by 360°·frame/frames. View-space lights turn with the
/// camera; world-space lights stay.
#[must_use]
pub fn turntable(scene: &ModelScene, frame: u32, frames: u32) -> ModelScene {
    let mut s = scene.clone();
    let angle = std::f64::consts::TAU * f64::from(frame) / f64::from(frames.max(1));
    let axis = scene.camera.up.try_normalize().unwrap_or(DVec3::Y);
    let offset = scene.camera.eye - scene.camera.target;
    s.camera.eye = scene.camera.target + DQuat::from_axis_angle(axis, angle) * offset;
    s
}

/// Checks the options before anything is rendered or written.
pub fn validate(options: &BatchOptions) -> Result<()> {
    if options.frames == 0 {
        return Err(Error::InvalidParameter(
            "--frames must be at least 1".into(),
        ));
    }
    if options.range.end > options.frames || options.range.is_empty() {
        return Err(Error::InvalidParameter(format!(
            "frame range {}..{} is not inside 0..{} (--frames)",
            options.range.start, options.range.end, options.frames
        )));
    }
    // NAME.png or NAME.exr (anything else is refused here, naming both).
    crate::output::FileFormat::from_path(&options.output)?;
    // Before the device is opened and the first frame rendered: a missing
    // or read-only folder would otherwise be found only at the first write.
    crate::output::check_output_dir(&options.output)?;
    Ok(())
}

/// Renders the batch; `progress(done)` is called after each file is written.
pub fn render_batch(
    device: &Arc<Device>,
    scene: &ModelScene,
    options: &BatchOptions,
    progress: &(dyn Fn(u32) + Sync),
) -> Result<BatchReport> {
    validate(options)?;
    let started = Instant::now();
    // EXR frames are scene-linear and unclamped, whatever the display
    // transfer (as a single EXR is): the scene drawn with none.
    let linear;
    let (target, scene) = match crate::output::FileFormat::from_path(&options.output)? {
        crate::output::FileFormat::Png => (Target::Codes, scene),
        crate::output::FileFormat::Exr => {
            linear = ModelScene {
                transfer: crate::model::params::Transfer::Linear,
                ..scene.clone()
            };
            (Target::Float, &linear)
        }
    };
    let mut renderer = ModelRenderer::for_batch(device, scene, target)?;
    let files: Vec<PathBuf> = options
        .range
        .clone()
        .map(|k| frame_path(&options.output, k, options.frames))
        .collect();
    let mut uniform = Vec::new();
    let settings = FileSettings {
        compression: options.compression,
        colour: scene.transfer.png_colour(),
        alpha: scene.alpha,
    };
    match options.pipelining {
        Pipelining::Plain => {
            for (i, k) in options.range.clone().enumerate() {
                renderer.update(0, &turntable(scene, k, options.frames))?;
                renderer.submit(0)?;
                let frame = renderer.collect(0)?;
                if is_uniform_frame(&frame) {
                    uniform.push(k);
                }
                write_bytes(&files[i], &encode(&files[i], frame, settings)?)?;
                progress(i as u32 + 1);
            }
        }
        Pipelining::Overlapped => {
            uniform = overlapped(&mut renderer, scene, options, &files, settings, progress)?;
        }
    }
    Ok(BatchReport {
        frames: files.len() as u32,
        seconds: started.elapsed().as_secs_f64(),
        files,
        uniform,
    })
}

/// How each frame becomes a file.
#[derive(Clone, Copy)]
struct FileSettings {
    /// The PNG encoder's setting.
    compression: PngCompression,
    /// What a PNG's codes hold (its colour chunks).
    colour: PngColour,
    /// What the alpha channel holds: coverage alpha straightens a PNG's codes.
    alpha: Alpha,
}

/// Whether a frame's colour codes are all one value (it returns at the
/// first pixel that differs, so an ordinary frame costs a few bytes' look).
fn is_uniform_frame(frame: &Frame) -> bool {
    match frame.attachments.first() {
        Some(Pixels::Unorm8(codes)) => crate::model::blank_image::is_uniform(codes),
        // Every pixel's four floats the first pixel's, bit for bit.
        Some(Pixels::Float(values)) => values.chunks_exact(4).all(|p| {
            p.iter()
                .zip(&values[..4])
                .all(|(a, b)| a.to_bits() == b.to_bits())
        }),
        None => false,
    }
}

/// Threads that write the encoded files: each spends nearly all its time
/// in `fsync` (the atomic write's), not on a core, so several overlap their
/// waits. Measured on a 100-frame 512² batch at fast compression (2 cores):
/// when each encoder wrote its own files, the two spent 5.0–6.7 s of
/// thread time writing and syncing against 1.4–2.7 s encoding (3 runs),
/// while the renderer waited 1.9–2.5 s for a free encoder; with the writes
/// on four writers the batch was faster in 8 rounds of 8, alternating
/// (median 7.31 s against 8.23 s on a machine loaded by other work).
pub const WRITERS: usize = 4;

/// Encoded files waiting for a writer: a few hundred KB each, so a deep
/// queue costs little memory and absorbs a slow `fsync`.
const WRITE_QUEUE: usize = 4 * WRITERS;

/// The overlapped batch; returns the turntable numbers of uniform frames.
/// Three stages: the renderer (this thread) hands frames to the encoders
/// (PNG, on the cores lavapipe leaves), which hand encoded files to the
/// writers (temporary file, `fsync`, rename): a disk that is slow to sync
/// holds up neither the encoding nor, through it, the rendering.
fn overlapped(
    renderer: &mut ModelRenderer,
    scene: &ModelScene,
    options: &BatchOptions,
    files: &[PathBuf],
    settings: FileSettings,
    progress: &(dyn Fn(u32) + Sync),
) -> Result<Vec<u32>> {
    let encoders = options.encoders.max(1);
    // Both queues bounded, so a slow disk holds the renderer back instead
    // of the frames piling up in memory.
    let (to_encoders, jobs) = sync_channel::<(usize, Frame)>(encoders);
    let jobs: Mutex<Receiver<(usize, Frame)>> = Mutex::new(jobs);
    let (to_writers, encoded) = sync_channel::<(usize, Vec<u8>)>(WRITE_QUEUE);
    let encoded: Mutex<Receiver<(usize, Vec<u8>)>> = Mutex::new(encoded);
    let written = AtomicU32::new(0);
    let failures: Mutex<Failures> = Mutex::new(Failures::default());
    let mut uniform = Vec::new();
    let rendered = std::thread::scope(|threads| -> Result<()> {
        for _ in 0..encoders {
            let to_writers = to_writers.clone();
            let (jobs, failures) = (&jobs, &failures);
            threads.spawn(move || {
                if let Err(e) = yield_to_the_renderer() {
                    eprintln!("warning: a PNG encoder keeps its priority: {e}");
                }
                encode_jobs(jobs, files, settings, &to_writers, failures);
            });
        }
        // The writers end when the last encoder drops its sender.
        drop(to_writers);
        for _ in 0..WRITERS {
            threads.spawn(|| write_jobs(&encoded, files, &written, &failures, progress));
        }
        let result = render_in_flight(
            renderer,
            scene,
            options.range.clone(),
            options.frames,
            |i, frame| {
                if is_uniform_frame(&frame) {
                    uniform.push(options.range.start + i as u32);
                }
                to_encoders
                    .send((i, frame))
                    .map_err(|_| Error::InvalidParameter("the PNG encoders stopped".into()))
            },
        );
        drop(to_encoders);
        result
    });
    // On an error, frames still in flight are waited for when the renderer drops.
    rendered?;
    match failures.into_inner().unwrap_or_default().into_error() {
        Some(error) => Err(error),
        None => Ok(uniform),
    }
}

/// The frames an encoder or writer could not finish: the first error
/// itself, so that a write's failure stays an [`Error::Io`] naming its file,
/// and how many more there were.
#[derive(Default)]
struct Failures {
    first: Option<Error>,
    more: usize,
}

impl Failures {
    fn record(&mut self, error: Error) {
        match self.first {
            None => self.first = Some(error),
            Some(_) => self.more += 1,
        }
    }

    /// The first error, its reason telling of the others.
    fn into_error(self) -> Option<Error> {
        let first = self.first?;
        if self.more == 0 {
            return Some(first);
        }
        let others = format!("(and {} more frame(s) not written)", self.more);
        Some(match first {
            Error::Io { path, source } => Error::Io {
                path,
                source: std::io::Error::new(source.kind(), format!("{source} {others}")),
            },
            Error::Encode { path, reason } => Error::Encode {
                path,
                reason: format!("{reason} {others}"),
            },
            other => Error::InvalidParameter(format!("{other} {others}")),
        })
    }
}

/// Renders the turntable frames `range` (of `frames`) with every frame slot
/// of `renderer` in flight, handing the i-th of them to `each` as it is read
/// back. Frame i renders in slot i mod slots; a slot is collected just
/// before it is reused, so the device always has the next frame while the
/// host reads the last.
pub fn render_in_flight(
    renderer: &mut ModelRenderer,
    scene: &ModelScene,
    range: std::ops::Range<u32>,
    frames: u32,
    mut each: impl FnMut(usize, Frame) -> Result<()>,
) -> Result<()> {
    let in_flight = renderer.frames_in_flight();
    let count = range.len();
    for i in 0..count + in_flight {
        let slot = i % in_flight;
        if i >= in_flight {
            each(i - in_flight, renderer.collect(slot)?)?;
        }
        if i < count {
            let k = range.start + i as u32;
            renderer.update(slot, &turntable(scene, k, frames))?;
            renderer.submit(slot)?;
        }
    }
    Ok(())
}

/// One encoder thread: takes frames off `jobs` until the renderer hangs up,
/// encodes each and hands it to the writers (or its error to `failures`).
fn encode_jobs(
    jobs: &Mutex<Receiver<(usize, Frame)>>,
    files: &[PathBuf],
    settings: FileSettings,
    to_writers: &SyncSender<(usize, Vec<u8>)>,
    failures: &Mutex<Failures>,
) {
    loop {
        let job = match jobs.lock() {
            Ok(receiver) => receiver.recv(),
            Err(_) => break,
        };
        let Ok((i, frame)) = job else { break };
        match encode(&files[i], frame, settings) {
            Ok(bytes) => {
                if to_writers.send((i, bytes)).is_err() {
                    break;
                }
            }
            Err(e) => record(failures, e),
        }
    }
}

/// One writer thread: takes encoded files off `encoded` until the encoders
/// hang up, writes each atomically and counts it in `written` (or its error
/// in `failures`).
fn write_jobs(
    encoded: &Mutex<Receiver<(usize, Vec<u8>)>>,
    files: &[PathBuf],
    written: &AtomicU32,
    failures: &Mutex<Failures>,
    progress: &(dyn Fn(u32) + Sync),
) {
    loop {
        let job = match encoded.lock() {
            Ok(receiver) => receiver.recv(),
            Err(_) => break,
        };
        let Ok((i, bytes)) = job else { break };
        match write_bytes(&files[i], &bytes) {
            Ok(()) => progress(written.fetch_add(1, Ordering::Relaxed) + 1),
            Err(e) => record(failures, e),
        }
    }
}

fn record(failures: &Mutex<Failures>, error: Error) {
    if let Ok(mut f) = failures.lock() {
        f.record(error);
    }
}

/// Lowers the calling thread to nice 19. lavapipe's raster threads keep
/// every core busy while a frame rasterizes, but not while it is recorded,
/// binned and copied (one thread): an encoder at the lowest priority runs in
/// those gaps instead of taking a share of the cores from the rasterizer.
/// Linux keeps a nice value per thread, so this thread alone is lowered.
/// A 100-frame 512² batch here (2 cores, two encoders, medians of 5 runs
/// alternating): fast compression 0.86 s → 0.71 s; default compression, where
/// the encoders are the bottleneck and run whenever the renderer waits for
/// them, 1.47 s → 1.53 s, within the runs' spread.
fn yield_to_the_renderer() -> std::result::Result<(), String> {
    // SAFETY: plain system calls on the calling thread's id; no pointers.
    let result = unsafe { libc::setpriority(libc::PRIO_PROCESS, libc::gettid() as libc::id_t, 19) };
    if result == 0 {
        Ok(())
    } else {
        Err(format!(
            "setpriority(this thread, 19): {}",
            std::io::Error::last_os_error()
        ))
    }
}

/// A frame's file, in memory: a PNG tagged with what its codes hold (with
/// coverage alpha, straight: [`Alpha::png_codes`]), or an EXR of its linear
/// values (premultiplied by coverage as resolved, as OpenEXR stores them).
fn encode(path: &Path, mut frame: Frame, settings: FileSettings) -> Result<Vec<u8>> {
    match frame.attachments.first_mut() {
        Some(Pixels::Unorm8(codes)) => {
            settings.alpha.png_codes(codes);
            // A 512² frame of a lit sphere encodes to a few hundred KB.
            let mut bytes = Vec::with_capacity(codes.len() / 4);
            encode_png_tagged(
                &mut bytes,
                frame.width,
                frame.height,
                codes,
                settings.compression.encoding(),
                settings.colour,
            )
            .map_err(|reason| Error::Encode {
                path: path.to_path_buf(),
                reason,
            })?;
            Ok(bytes)
        }
        Some(Pixels::Float(values)) => crate::output::encode_exr(frame.width, frame.height, values)
            .map_err(|reason| Error::Encode {
                path: path.to_path_buf(),
                reason,
            }),
        None => Err(Error::InvalidParameter(
            "a batch frame has no colour attachment".into(),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_names_sort_in_frame_order() {
        let out = Path::new("dir/spin.png");
        assert_eq!(frame_path(out, 7, 100), Path::new("dir/spin-0007.png"));
        assert_eq!(
            frame_path(out, 12345, 20000),
            Path::new("dir/spin-12345.png")
        );
        assert_eq!(frame_path(out, 3, 1), Path::new("dir/spin-0003.png"));
    }

    #[test]
    fn ranges_are_half_open_and_checked() {
        assert_eq!(parse_range("0..50"), Ok(0..50));
        assert!(parse_range("5..5").is_err());
        assert!(parse_range("7").is_err());
        assert!(parse_range("a..3").is_err());
    }
}
