//! `--trace`: one line per Vulkan call, and per phase, as it runs.
//!
//! Every Vulkan call the run makes is a line — creation, queries, recording
//! (begin, barriers, begin/end rendering, binds, draws, copies, end),
//! submission, waits, mapping and every destroy — as are the CPU phases
//! around them (building a mesh, encoding the PNG). Each line gives the time
//! since the process started, the time the call took, the call, the source
//! line that made it (`src/vulkan/offscreen.rs:212`, from
//! [`std::panic::Location::caller`]: each function here is
//! `#[track_caller]`), and its parameters' essentials (formats, sizes, memory
//! type, the layouts and masks of each barrier). Read top to bottom, the
//! lines are the flow of the code in `src/vulkan/`, and their times are the
//! time-to-first-pixel breakdown.
//!
//! A call is traced where it is made, in the code a reader reads:
//! `trace::call("vkCreateFence", detail, || unsafe { d.create_fence(..) })`
//! times the call and prints its line; with tracing off it costs one branch.
//!
//! Each line also gives the process's resident memory when the step ended
//! and its peak so far (`VmRSS` and `VmHWM` of `/proc/self/status`, in MiB):
//! a step whose peak jumps is the one that made the run's high-water mark.

use std::fmt::Display;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;
use std::time::Instant;

static ENABLED: AtomicBool = AtomicBool::new(false);
static START: OnceLock<Instant> = OnceLock::new();

/// Turns tracing on for the rest of the process.
pub fn enable() {
    process_start();
    ENABLED.store(true, Ordering::Relaxed);
}

/// Whether `--trace` is on.
#[must_use]
pub fn enabled() -> bool {
    ENABLED.load(Ordering::Relaxed)
}

/// The instant the trace clock started (the first call into this module).
pub fn process_start() -> Instant {
    *START.get_or_init(Instant::now)
}

/// Prints one step that began at `started`: `what` is the call or phase,
/// `detail` the choices made; the line names the caller's source line.
/// Costs nothing but a branch when tracing is off.
#[track_caller]
pub fn step(started: Instant, what: &str, detail: impl Display) {
    if !enabled() {
        return;
    }
    let now = Instant::now();
    let since_start = now.duration_since(process_start()).as_secs_f64() * 1e3;
    let took = now.duration_since(started).as_secs_f64() * 1e3;
    let (rss, peak) = memory_kib();
    let (rss, peak) = (rss as f64 / 1024.0, peak as f64 / 1024.0);
    let at = std::panic::Location::caller();
    let at = format!("{}:{}", at.file(), at.line());
    eprintln!(
        "[trace] {since_start:9.2} ms  {took:8.3} ms  {rss:6.1} {peak:6.1} MiB  {what:<32} {at:<34} {detail}"
    );
}

/// Makes the Vulkan call `f` (named `what`, e.g. `vkCreateImage`) and
/// prints its line with the time it took and `detail`, its parameters'
/// essentials. The caller's source line is the one printed.
#[track_caller]
pub fn call<T>(what: &str, detail: impl Display, f: impl FnOnce() -> T) -> T {
    if !enabled() {
        return f();
    }
    let started = Instant::now();
    let result = f();
    step(started, what, detail);
    result
}

/// The process's resident set and its peak so far, in KiB (Linux; zeros
/// elsewhere): `VmRSS` and `VmHWM` of `/proc/self/status`, which the kernel
/// keeps exact, unlike `statm` pages times an assumed page size. `--trace`
/// and the stress suite's memory samples both read it here.
#[must_use]
pub fn memory_kib() -> (u64, u64) {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let field = |name: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|rest| rest.split_whitespace().next()?.parse::<u64>().ok())
            .unwrap_or(0)
    };
    (field("VmRSS:"), field("VmHWM:"))
}

/// A detail formatted only when its line is printed: for a detail built
/// from a list, which `format_args!` would build before the call even with
/// tracing off. (std's `fmt::from_fn` does this from Rust 1.93, above the
/// crate's `rust-version`.)
pub fn lazy<F: Fn(&mut std::fmt::Formatter<'_>) -> std::fmt::Result>(write: F) -> impl Display {
    struct Lazy<F>(F);
    impl<F: Fn(&mut std::fmt::Formatter<'_>) -> std::fmt::Result> Display for Lazy<F> {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            (self.0)(f)
        }
    }
    Lazy(write)
}

/// Prints a choice or a barrier that takes no measurable time of its own.
#[track_caller]
pub fn note(what: &str, detail: impl Display) {
    step(Instant::now(), what, detail);
}
