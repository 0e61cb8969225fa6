//! Each case of a user's port in a child process of its own, as
//! deqp-runner runs a driver's tests: the interface check
//! (`crate::suite::interface`) rules out the mistakes that crash phongvk's
//! side, but a port can still take the driver down — its compiler, its JIT,
//! its rasterizer run the user's code — and a crash there must become the
//! case's `Crash`, naming it, while the run goes on.
//!
//! The parent runs `phongvk conformance --child-case FILE --child-json
//! PATH` (hidden from `--help`) with the run's own options; the child runs
//! the one case as a run in one process does ([`super::case::run`]), writes
//! its failing case's artifacts into the same `--out`, and its
//! [`CaseOutcome`] to `PATH`. A child that dies by a signal, exits non-zero
//! or writes no outcome is the case's crash, with its exit status and the
//! last lines of its stderr.

use std::ffi::OsString;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

use crate::vulkan::driver_filter;

use super::baseline::Outcome;
use super::{CaseOutcome, Options};

/// Lines of a crashed child's stderr its outcome quotes.
const STDERR_LINES: usize = 12;

/// Runs the case in `path` in a child process of `program` (a phongvk
/// binary): its outcome, or its crash.
pub fn run_in_child(path: &Path, options: &Options, program: &Path) -> CaseOutcome {
    let started = Instant::now();
    let name = super::case_name(path);
    let stem = std::env::temp_dir().join(format!(
        "phongvk-case-{}-{}",
        std::process::id(),
        sanitized(&name)
    ));
    let json = stem.with_extension("json");
    let stderr_path = stem.with_extension("stderr");
    let args = arguments(options, path, &json);
    let rerun = format!(
        "{} {}",
        program.display(),
        args.iter()
            .map(|a| a.to_string_lossy())
            .collect::<Vec<_>>()
            .join(" ")
    );
    let crashed = |why: String| CaseOutcome {
        name: name.clone(),
        outcome: Outcome::Crash,
        details: vec![format!("{why}; rerun: {rerun}")],
        seconds: started.elapsed().as_secs_f64(),
        ..CaseOutcome::default()
    };
    let stderr = match std::fs::File::create(&stderr_path) {
        Ok(file) => file,
        Err(e) => return crashed(format!("cannot create {}: {e}", stderr_path.display())),
    };
    let mut command = Command::new(program);
    // The driver filter this process set for itself would reach the child
    // as the user's choice of drivers (stress/process.rs says why that
    // matters): the child sets it itself, as this process did.
    if let Some((variable, _)) = driver_filter::filter_set() {
        command.env_remove(variable);
    }
    let status = command
        .args(&args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(stderr)
        .status();
    let stderr_text = std::fs::read_to_string(&stderr_path).unwrap_or_default();
    let _ = std::fs::remove_file(&stderr_path);
    let written = std::fs::read(&json);
    let _ = std::fs::remove_file(&json);
    let status = match status {
        Ok(status) => status,
        Err(e) => return crashed(format!("cannot start {}: {e}", program.display())),
    };
    let parsed = written
        .ok()
        .and_then(|bytes| serde_json::from_slice::<CaseOutcome>(&bytes).ok());
    match parsed {
        Some(outcome) if status.success() => outcome,
        _ => {
            let lines: Vec<&str> = stderr_text.lines().collect();
            let tail = lines[lines.len().saturating_sub(STDERR_LINES)..].join("\n");
            crashed(format!(
                "the case's process {}{}",
                described(status),
                if tail.is_empty() {
                    String::new()
                } else {
                    format!("; the last lines of its stderr:\n{tail}\n")
                }
            ))
        }
    }
}

/// The child's command line after the program.
fn arguments(options: &Options, case: &Path, json: &Path) -> Vec<OsString> {
    let mut args: Vec<OsString> = options.device.arguments();
    args.extend([
        "conformance".into(),
        "--catalog".into(),
        options.catalog.as_os_str().to_owned(),
        "--out".into(),
        options.out.as_os_str().to_owned(),
        "--child-case".into(),
        case.as_os_str().to_owned(),
        "--child-json".into(),
        json.as_os_str().to_owned(),
    ]);
    if let Some(shaders) = &options.shaders {
        args.extend(["--shaders".into(), shaders.dir.as_os_str().to_owned()]);
    }
    if !options.validate {
        args.push("--no-validation".into());
    }
    if options.pipelines == crate::model::render::Pipelines::Generic {
        args.push("--generic".into());
    }
    args
}

/// How a child that gave no outcome ended, in words: its signal by name
/// where it died by one.
fn described(status: std::process::ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.code(), status.signal()) {
        (_, Some(signal)) => format!(
            "was killed by signal {signal}{}",
            match signal {
                4 => " (SIGILL)",
                6 => " (SIGABRT)",
                7 => " (SIGBUS)",
                8 => " (SIGFPE)",
                9 => " (SIGKILL)",
                11 => " (SIGSEGV)",
                _ => "",
            }
        ),
        (Some(0), None) => "exited 0 but wrote no outcome".into(),
        (Some(code), None) => format!("exited with code {code}"),
        (None, None) => format!("ended ({status})"),
    }
}

/// A case's name as a file name part: what is not ASCII alphanumeric, `-`
/// or `_` becomes `_`.
fn sanitized(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A child that dies by a signal (here a script standing in for
    /// phongvk, which ignores its arguments and sends itself SIGSEGV) is
    /// the case's crash, named, with the signal and the child's stderr; the
    /// parent goes on.
    #[test]
    fn a_child_killed_by_a_signal_is_the_cases_crash() {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("phongvk-isolation-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("scratch folder");
        let program = dir.join("segfaults");
        std::fs::write(
            &program,
            "#!/bin/sh\necho 'the driver fell over' >&2\nkill -SEGV $$\n",
        )
        .expect("script");
        std::fs::set_permissions(&program, std::fs::Permissions::from_mode(0o755)).expect("chmod");
        let options = Options {
            catalog: dir.clone(),
            filter: None,
            out: dir.join("out"),
            jobs: 1,
            device: crate::vulkan::physical_device::DeviceChoice::given(None),
            validate: true,
            shaders: None,
            baseline: None,
            pipelines: Default::default(),
            widths: crate::suite::raster_verdict::Widths::Verdict,
            isolate: Some(program.clone()),
        };
        let outcome = run_in_child(&dir.join("light-spot.toml"), &options, &program);
        assert_eq!(outcome.name, "light-spot");
        assert_eq!(outcome.outcome, Outcome::Crash);
        assert!(!outcome.passed);
        let detail = outcome.details.join("\n");
        assert!(detail.contains("killed by signal 11 (SIGSEGV)"), "{detail}");
        assert!(detail.contains("the driver fell over"), "{detail}");
        assert!(detail.contains("--child-case"), "{detail}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_signal_is_named() {
        use std::os::unix::process::ExitStatusExt;
        let segv = std::process::ExitStatus::from_raw(11);
        assert_eq!(described(segv), "was killed by signal 11 (SIGSEGV)");
        let code = std::process::ExitStatus::from_raw(3 << 8);
        assert_eq!(described(code), "exited with code 3");
    }
}
