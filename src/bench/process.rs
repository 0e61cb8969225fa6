//! `phongvk bench --process`: two whole commands side by side — phongvk's
//! one-image command against a reference the user names — each run as a
//! child process, alternating A, B, A, B, … so the shared machine's load
//! drifts alike over both; wall time and peak resident memory per run, their
//! medians, and the ratios A / B.
//!
//! Whole processes, because that is what a user waits for and what the
//! issue's yardstick (`/usr/bin/time -f '%e s %M KiB'` around each) compares:
//! loader, device, compile, upload, render, encode and exit, all counted.
//! The peak RSS is the child's `ru_maxrss` from `wait4`, which for a process
//! that ran children of its own (`sh -c …`) is the largest of them and it,
//! as `time` reports it.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use serde::Serialize;

use crate::error::{Error, Result};

use super::timing::{median, sorted};

/// One of the two commands.
#[derive(Clone, Debug)]
pub struct Contender {
    /// How the report names it (`A: phongvk render …`).
    pub label: String,
    /// The program.
    pub program: PathBuf,
    /// Its arguments.
    pub args: Vec<OsString>,
}

impl Contender {
    /// `program args…`, run directly.
    #[must_use]
    pub fn direct(program: &Path, args: &[OsString]) -> Self {
        let name = program.file_name().map_or_else(
            || program.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let mut label = name;
        for a in args {
            label.push(' ');
            label.push_str(&a.to_string_lossy());
        }
        Contender {
            label,
            program: program.to_path_buf(),
            args: args.to_vec(),
        }
    }

    /// A shell command line, run as `sh -c LINE`.
    #[must_use]
    pub fn shell(line: &str) -> Self {
        Contender {
            label: line.to_string(),
            program: PathBuf::from("sh"),
            args: vec!["-c".into(), line.into()],
        }
    }
}

/// Which of the two a run was.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Side {
    /// phongvk's command.
    A,
    /// The reference.
    B,
}

/// One run of one command.
#[derive(Clone, Debug, Serialize)]
pub struct ProcessRun {
    /// 1-based position in the whole sequence, warm-up runs included.
    pub order: usize,
    /// Which command.
    pub side: Side,
    /// A warm-up run: printed, left out of the medians.
    pub warmup: bool,
    /// From spawn to the child reaped, s.
    pub wall_s: f64,
    /// The child's peak resident set (`ru_maxrss`), KiB.
    pub peak_rss_kib: u64,
}

/// One command's medians (and ranges) over its timed runs.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// The command as run.
    pub command: String,
    /// Median wall time, s.
    pub wall_median_s: f64,
    /// Fastest run.
    pub wall_min_s: f64,
    /// Slowest run.
    pub wall_max_s: f64,
    /// Median peak RSS, KiB.
    pub rss_median_kib: u64,
    /// Smallest peak RSS.
    pub rss_min_kib: u64,
    /// Largest peak RSS.
    pub rss_max_kib: u64,
}

/// The whole comparison, as `--out` writes it (`process.json`).
#[derive(Clone, Debug, Serialize)]
pub struct ProcessComparison {
    /// Timed runs of each command.
    pub runs: usize,
    /// Warm-up runs of each command before them.
    pub warmup: usize,
    /// Every run, in the order it ran.
    pub samples: Vec<ProcessRun>,
    /// phongvk's command.
    pub a: Summary,
    /// The reference.
    pub b: Summary,
    /// A's median wall time over B's.
    pub wall_ratio: f64,
    /// A's median peak RSS over B's.
    pub rss_ratio: f64,
}

/// Runs `a` and `b` alternately, `warmup` untimed rounds then `runs` timed
/// ones, A first in each round; `each` sees every run as it ends. A child
/// that cannot start, or ends other than with status 0, stops the whole
/// comparison with an error naming the command and how it ended.
pub fn compare(
    a: &Contender,
    b: &Contender,
    runs: usize,
    warmup: usize,
    each: &mut dyn FnMut(&ProcessRun),
) -> Result<ProcessComparison> {
    if runs == 0 {
        return Err(Error::InvalidParameter("--runs must be at least 1".into()));
    }
    let mut samples = Vec::with_capacity(2 * (runs + warmup));
    for round in 0..warmup + runs {
        for (side, contender) in [(Side::A, a), (Side::B, b)] {
            let (wall_s, peak_rss_kib) = run_once(contender)?;
            let run = ProcessRun {
                order: samples.len() + 1,
                side,
                warmup: round < warmup,
                wall_s,
                peak_rss_kib,
            };
            each(&run);
            samples.push(run);
        }
    }
    let a_summary = summary(&a.label, Side::A, &samples);
    let b_summary = summary(&b.label, Side::B, &samples);
    Ok(ProcessComparison {
        runs,
        warmup,
        wall_ratio: a_summary.wall_median_s / b_summary.wall_median_s,
        rss_ratio: a_summary.rss_median_kib as f64 / b_summary.rss_median_kib.max(1) as f64,
        samples,
        a: a_summary,
        b: b_summary,
    })
}

fn summary(command: &str, side: Side, samples: &[ProcessRun]) -> Summary {
    let timed: Vec<&ProcessRun> = samples
        .iter()
        .filter(|r| r.side == side && !r.warmup)
        .collect();
    let walls = sorted(timed.iter().map(|r| r.wall_s).collect());
    let mut rss: Vec<u64> = timed.iter().map(|r| r.peak_rss_kib).collect();
    rss.sort_unstable();
    Summary {
        command: command.to_string(),
        wall_median_s: median(&walls),
        wall_min_s: walls[0],
        wall_max_s: walls[walls.len() - 1],
        // The upper middle of an even count, as `median` takes it.
        rss_median_kib: rss[rss.len() / 2],
        rss_min_kib: rss[0],
        rss_max_kib: rss[rss.len() - 1],
    }
}

/// Spawns `contender` with no input, its output dropped and its standard
/// error kept in a temporary file (for the error message only), and reaps
/// it with `wait4`: wall time from spawn to reaping, s, and `ru_maxrss`, KiB.
fn run_once(contender: &Contender) -> Result<(f64, u64)> {
    // One name per run: comparisons may run on several threads (the tests).
    static RUNS: AtomicU64 = AtomicU64::new(0);
    let stderr_path = std::env::temp_dir().join(format!(
        "phongvk-bench-process-{}-{}.stderr",
        std::process::id(),
        RUNS.fetch_add(1, Ordering::Relaxed)
    ));
    let stderr = std::fs::File::create(&stderr_path).map_err(|source| Error::Io {
        path: stderr_path.clone(),
        source,
    })?;
    let mut command = Command::new(&contender.program);
    // The driver filter this process set for itself (`main`) is not the
    // children's: each runs in the environment the user gave phongvk, so
    // that a reference command or an older phongvk is measured as it runs
    // alone (a phongvk child sets the filter again for itself).
    if let Some((variable, _)) = crate::vulkan::driver_filter::filter_set() {
        command.env_remove(variable);
    }
    let started = Instant::now();
    let child = command
        .args(&contender.args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(stderr)
        .spawn()
        .map_err(|source| Error::Io {
            path: contender.program.clone(),
            source,
        })?;
    let reaped = reap(child.id());
    let wall_s = started.elapsed().as_secs_f64();
    let error_text = std::fs::read_to_string(&stderr_path).unwrap_or_default();
    let _ = std::fs::remove_file(&stderr_path);
    let (status, peak_rss_kib) = reaped
        .map_err(|e| Error::InvalidParameter(format!("{}: wait4 failed: {e}", contender.label)))?;
    if let Some(ended) = failure(status) {
        let tail: Vec<&str> = error_text.lines().rev().take(5).collect();
        let said = if tail.is_empty() {
            String::new()
        } else {
            let lines: Vec<&str> = tail.into_iter().rev().collect();
            format!("; its last words: {}", lines.join(" | "))
        };
        return Err(Error::InvalidParameter(format!(
            "`{}` {ended}{said}",
            contender.label
        )));
    }
    Ok((wall_s, peak_rss_kib))
}

/// Waits for the child `pid` with `wait4`, retrying on a signal: its raw
/// status and peak RSS (KiB: Linux's unit for `ru_maxrss`). The child is
/// reaped here, so its `std::process::Child` is dropped without a wait.
fn reap(pid: u32) -> std::io::Result<(libc::c_int, u64)> {
    let pid = libc::pid_t::try_from(pid).map_err(std::io::Error::other)?;
    loop {
        let mut status: libc::c_int = 0;
        // SAFETY: a zeroed rusage is a valid value of the plain C struct.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        // SAFETY: pointers to two live locals, for the duration of the call.
        let got = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
        if got == pid {
            return Ok((status, u64::try_from(usage.ru_maxrss).unwrap_or(0)));
        }
        let error = std::io::Error::last_os_error();
        if error.kind() != std::io::ErrorKind::Interrupted {
            return Err(error);
        }
    }
}

/// How a child that did not succeed ended, from its raw `wait4` status:
/// `None` for exit status 0.
fn failure(status: libc::c_int) -> Option<String> {
    if libc::WIFEXITED(status) {
        match libc::WEXITSTATUS(status) {
            0 => None,
            code => Some(format!("ended with exit status {code}")),
        }
    } else if libc::WIFSIGNALED(status) {
        Some(format!("was killed by signal {}", libc::WTERMSIG(status)))
    } else {
        Some(format!("ended with wait status {status:#x}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_child_that_fails_is_named_with_its_status() {
        let e = run_once(&Contender::shell("echo no >&2; exit 3")).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("exit status 3"), "{text}");
        assert!(text.contains("echo no"), "{text}");
        assert!(text.contains("last words: no"), "{text}");
        let e = run_once(&Contender::shell("kill -9 $$")).unwrap_err();
        assert!(e.to_string().contains("signal 9"), "{e}");
    }

    #[test]
    fn a_missing_program_is_named() {
        let missing = Path::new("/nonexistent/phongvk-no-such-program");
        let e = run_once(&Contender::direct(missing, &[])).unwrap_err();
        assert!(
            e.to_string()
                .contains("/nonexistent/phongvk-no-such-program"),
            "{e}"
        );
    }

    #[test]
    fn runs_alternate_and_warmups_stay_out_of_the_medians() {
        let mut seen = Vec::new();
        let report = compare(
            &Contender::shell("true"),
            &Contender::shell(":"),
            3,
            1,
            &mut |r| seen.push((r.order, r.side, r.warmup)),
        )
        .unwrap();
        let sides: Vec<Side> = seen.iter().map(|s| s.1).collect();
        assert_eq!(
            sides,
            [
                Side::A,
                Side::B,
                Side::A,
                Side::B,
                Side::A,
                Side::B,
                Side::A,
                Side::B
            ]
        );
        assert_eq!(seen.iter().filter(|s| s.2).count(), 2);
        assert!(seen[..2].iter().all(|s| s.2) && seen[2..].iter().all(|s| !s.2));
        assert_eq!(
            seen.iter().map(|s| s.0).collect::<Vec<_>>(),
            (1..=8).collect::<Vec<_>>()
        );
        assert_eq!(report.samples.len(), 8);
        // A shell really ran: it has a resident set.
        assert!(report.a.rss_min_kib > 0 && report.b.rss_min_kib > 0);
        assert!(report.a.wall_min_s <= report.a.wall_median_s);
        assert!(report.a.wall_median_s <= report.a.wall_max_s);
    }

    #[test]
    fn no_runs_is_an_error() {
        let t = Contender::shell("true");
        assert!(compare(&t, &t, 0, 0, &mut |_| {}).is_err());
    }
}
