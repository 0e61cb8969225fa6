//! `--trace`: one line per Vulkan step, as it runs.
//!
//! Each line gives the time since the process started, the time the step
//! took, the step (the Vulkan call or the phase), and the choices it made
//! (device, formats, memory type, the layouts and masks of each barrier). Read
//! top to bottom, the lines are the flow of the code in `src/vulkan/`, and
//! their times are the time-to-first-pixel breakdown.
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
/// `detail` the choices made. Costs nothing but a branch when tracing is off.
pub fn step(started: Instant, what: &str, detail: impl Display) {
    if !enabled() {
        return;
    }
    let now = Instant::now();
    let since_start = now.duration_since(process_start()).as_secs_f64() * 1e3;
    let took = now.duration_since(started).as_secs_f64() * 1e3;
    let (rss, peak) = memory_kib();
    let (rss, peak) = (rss as f64 / 1024.0, peak as f64 / 1024.0);
    eprintln!("[trace] {since_start:9.2} ms  {took:8.3} ms  {rss:6.1} {peak:6.1} MiB  {what:<28} {detail}");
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

/// Prints a choice or a barrier that takes no measurable time of its own.
pub fn note(what: &str, detail: impl Display) {
    step(Instant::now(), what, detail);
}
