//! `phongvk conformance`: the catalog under both verdicts, the self-test, the
//! single-thread comparison, a user's own shaders.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use phongvk::error::{Error, Result};
use phongvk::vulkan::physical_device::DeviceChoice;

use super::progress;

#[derive(Args)]
pub struct ConformanceArgs {
    /// The folder of cases [default: the catalog built into phongvk, written
    /// out to OUT/catalog beside the reports].
    #[arg(long, value_name = "DIR")]
    pub catalog: Option<PathBuf>,
    /// The expected failures of the device: lines `case-name,Fail` or
    /// `case-name,Crash`, each under a `#` comment giving the reason. The run
    /// passes only when every case does what the file expects (an unexpected
    /// pass fails it too). The shipped ones are in tests/conformance/baselines/.
    #[arg(long, value_name = "FILE")]
    pub baseline: Option<PathBuf>,
    /// Only cases whose name contains this.
    #[arg(long)]
    pub filter: Option<String>,
    /// Where the reports (summary.txt, report.json, junit.xml, cases/) go.
    #[arg(long, default_value = "conformance-report")]
    pub out: PathBuf,
    /// Cases run in parallel.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Run without the validation layer (by default any validation message fails a case).
    #[arg(long)]
    pub no_validation: bool,
    /// Instead of the real shaders, run the catalog against each deliberately
    /// wrong shader variant, and fail unless every one is caught by some case.
    #[arg(long)]
    pub self_test: bool,
    /// Also rerun the catalog in a child process with LP_NUM_THREADS=1 and
    /// require every case to render bit-identically to this run.
    #[arg(long)]
    pub compare_threads: bool,
    /// Judge your own GLSL port instead of phongvk's shaders: DIR/model.vert
    /// and DIR/model.frag (the model's interface), or DIR/lecture.vert and
    /// DIR/lecture.frag (the lecture's), compiled at run time; the interface
    /// is checked before anything runs. Only the raster verdict applies (no
    /// taps). The contract: the manual,
    /// `phongvk::manual::port_contract`; two complete ports are in tests/ports/.
    #[arg(long, value_name = "DIR")]
    pub shaders: Option<PathBuf>,
    /// Render the cases with the generic pipelines, which read the light
    /// count, kinds, transfer and mode from the uniform blocks (by default
    /// each is specialized on what the case's scene fixes, as `render` does).
    #[arg(long)]
    pub generic: bool,
    /// Measure the suite's teeth: mutate the model shaders (or --shaders
    /// DIR's), one token each, and run every mutant through the catalog's
    /// raster verdict until a case fails; prints the mutation score and
    /// every survivor's file:line (OUT/mutation.json has all).
    #[arg(long)]
    pub mutate: bool,
    /// With --mutate: run this many mutants, chosen by --seed.
    #[arg(long, value_name = "N", requires = "mutate")]
    pub sample: Option<usize>,
    /// With --mutate --sample: the seed of the choice.
    #[arg(long, default_value_t = 1, requires = "sample")]
    pub seed: u64,
    /// With --mutate: run only mutant N (by its number in the report;
    /// repeatable), e.g. to see a survivor again after adding a case.
    #[arg(
        long = "mutant",
        value_name = "N",
        requires = "mutate",
        conflicts_with = "sample"
    )]
    pub mutants: Vec<usize>,
    /// With --mutate: fail unless the score is at least this many percent.
    #[arg(long, value_name = "PERCENT", requires = "mutate")]
    pub min_score: Option<f64>,
    /// With --mutate: the reviewed list of equivalent mutants (format in
    /// tests/conformance/mutation/equivalent.txt) [default: that file for
    /// the model shaders, none for --shaders].
    #[arg(long, value_name = "FILE", requires = "mutate")]
    pub equivalents: Option<PathBuf>,
    /// Run this one case file here and write its outcome as JSON to
    /// --child-json: a `--shaders` run's child process for each case
    /// (`suite/conformance/isolation.rs`).
    #[arg(long, value_name = "FILE", hide = true, requires = "child_json")]
    pub child_case: Option<PathBuf>,
    /// Where --child-case writes its outcome.
    #[arg(long, value_name = "FILE", hide = true, requires = "child_case")]
    pub child_json: Option<PathBuf>,
}

pub fn run(args: &ConformanceArgs, device: DeviceChoice) -> Result<()> {
    let started = Instant::now();
    let catalog = match &args.catalog {
        Some(dir) => dir.clone(),
        None => phongvk::suite::conformance::embedded::write_out(&args.out.join("catalog"))?,
    };
    let options = phongvk::suite::conformance::Options {
        catalog: catalog.clone(),
        baseline: args.baseline.clone(),
        filter: args.filter.clone(),
        out: args.out.clone(),
        jobs: args.jobs,
        device,
        validate: !args.no_validation,
        shaders: args
            .shaders
            .as_deref()
            .map(phongvk::suite::user_shaders::UserShaders::compile)
            .transpose()?,
        pipelines: if args.generic {
            phongvk::model::render::Pipelines::Generic
        } else {
            phongvk::model::render::Pipelines::Specialized
        },
        // The summary's histograms: what the allowed sets are made of.
        widths: phongvk::suite::raster_verdict::Widths::Explained,
        // A port's cases each in a process of their own (a child runs its
        // one case here).
        isolate: match (&args.shaders, &args.child_case) {
            (Some(_), None) => Some(std::env::current_exe().map_err(|source| Error::Io {
                path: "phongvk".into(),
                source,
            })?),
            _ => None,
        },
    };
    if let (Some(case), Some(json)) = (&args.child_case, &args.child_json) {
        return run_child(case, json, &options);
    }
    if options.shaders.is_some() && args.self_test {
        return Err(Error::InvalidParameter(
            "--self-test runs phongvk's own mutants; it does not take --shaders".into(),
        ));
    }
    if args.self_test {
        return self_test(&options, started);
    }
    if args.mutate {
        return mutate(args, options);
    }
    // On a terminal, a progress bar with the failures so far; in a log
    // (CI), one line per case.
    let total = phongvk::suite::conformance::judged_catalog(&options)?
        .0
        .len();
    let bar = progress::bar(
        total as u64,
        "{bar:40} {pos}/{len} cases, {elapsed} elapsed, ~{eta} left  {msg}",
    );
    let failed = std::sync::atomic::AtomicUsize::new(0);
    let progress = |done: usize, total: usize, o: &phongvk::suite::conformance::CaseOutcome| {
        let verdict = match (o.passed, o.failed()) {
            (true, _) => "pass",
            (false, true) => "FAIL",
            (false, false) => "not supported",
        };
        if o.failed() {
            failed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        let line = format!(
            "[{done:>3}/{total}] {verdict} {:<28} {:>7} px  {:.2} s",
            o.name, o.pixels, o.seconds
        );
        match &bar {
            Some(bar) => {
                if !o.passed {
                    bar.println(line);
                }
                bar.set_message(format!(
                    "{} failed; last {}",
                    failed.load(std::sync::atomic::Ordering::Relaxed),
                    o.name
                ));
                bar.inc(1);
            }
            None => eprintln!("{line}"),
        }
    };
    let run = phongvk::suite::conformance::run(&options, &progress)?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    print!("{}", phongvk::suite::conformance::summary(&run));
    if args.compare_threads {
        compare_single_thread(args, &catalog, &run.cases)?;
    }
    println!(
        "reports in {} (summary.txt, report.json, junit.xml); {:.1} s",
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    // NotSupported never fails a run, so a run where no case could run at
    // all would pass having judged nothing: refused.
    if run.cases.iter().all(|c| !c.passed && !c.failed()) {
        return Err(Error::InvalidParameter(format!(
            "none of the {} conformance cases could run on the device (each NotSupported): nothing was judged",
            run.cases.len()
        )));
    }
    let unexpected: Vec<&str> = run.unexpected().map(|c| c.name.as_str()).collect();
    match (unexpected.is_empty(), &args.baseline) {
        (true, _) => Ok(()),
        (false, None) => Err(Error::InvalidParameter(format!(
            "{} of {} conformance cases failed: {}",
            unexpected.len(),
            run.cases.len(),
            unexpected.join(", ")
        ))),
        (false, Some(b)) => Err(Error::InvalidParameter(format!(
            "{} of {} conformance cases did not do what {} expects: {}",
            unexpected.len(),
            run.cases.len(),
            b.display(),
            unexpected.join(", ")
        ))),
    }
}

/// `--child-case FILE --child-json PATH`: the one case, here, its outcome
/// written to `PATH` (a failing case's artifacts go to `--out` as in any
/// run). The parent reads the outcome; a crash here is the case's `Crash`.
fn run_child(
    case: &std::path::Path,
    json: &std::path::Path,
    options: &phongvk::suite::conformance::Options,
) -> Result<()> {
    std::fs::create_dir_all(&options.out).map_err(|source| Error::Io {
        path: options.out.clone(),
        source,
    })?;
    let outcome = phongvk::suite::conformance::case::run(case, options);
    let text = serde_json::to_vec(&outcome).map_err(|e| Error::Encode {
        path: json.to_path_buf(),
        reason: e.to_string(),
    })?;
    phongvk::output::write_bytes(json, &text)
}

/// `--self-test`: the catalog against each deliberately wrong shader, one
/// line per mutant with the cases that caught it; fails unless each is caught.
fn self_test(options: &phongvk::suite::conformance::Options, started: Instant) -> Result<()> {
    let mutants = phongvk::suite::conformance::self_test(options)?;
    for m in &mutants {
        println!(
            "{:<28} {:<62} caught by {:>2} case(s){}",
            m.name,
            m.bug,
            m.caught_by.len(),
            m.caught_by
                .first()
                .map(|c| format!(", first {c}"))
                .unwrap_or_default()
        );
        if !m.first_failure.is_empty() {
            println!("    {}", m.first_failure);
        }
        println!(
            "    raster verdict alone (no taps): caught by {} case(s)",
            m.raster_caught_by.len()
        );
    }
    let missed: Vec<&str> = mutants
        .iter()
        .filter(|m| m.caught_by.is_empty())
        .map(|m| m.name.as_str())
        .collect();
    println!(
        "{} of {} mutants caught; {:.1} s",
        mutants.len() - missed.len(),
        mutants.len(),
        started.elapsed().as_secs_f64()
    );
    if missed.is_empty() {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!(
            "the suite misses {}",
            missed.join(", ")
        )))
    }
}

/// `--mutate`: the mutation score of the model shaders, or of `--shaders`.
fn mutate(args: &ConformanceArgs, options: phongvk::suite::conformance::Options) -> Result<()> {
    let options = phongvk::suite::conformance::Options {
        shaders: None,
        // Mutants run in this process (suite::mutation's own workers).
        isolate: None,
        // A mutant needs only pass or fail: the width histograms would
        // double each case's verdict time.
        widths: phongvk::suite::raster_verdict::Widths::Verdict,
        ..options
    };
    std::fs::create_dir_all(&options.out).map_err(|source| Error::Io {
        path: options.out.clone(),
        source,
    })?;
    use phongvk::suite::mutation::{equivalents, Choice, Equivalents};
    // The model shaders' reviewed list is built in; a port brings its own.
    let equivalents = match (&args.equivalents, &args.shaders) {
        (Some(file), _) => Equivalents::read(file)?,
        (None, None) => Equivalents::parse(
            equivalents::MODEL_EQUIVALENTS,
            std::path::Path::new("tests/conformance/mutation/equivalent.txt"),
        )?,
        (None, Some(_)) => Equivalents::default(),
    };
    let report = phongvk::suite::mutation::run(
        &options,
        args.shaders.as_deref(),
        match (args.sample, args.mutants.is_empty()) {
            (Some(n), _) => Choice::Sample { n, seed: args.seed },
            (None, false) => Choice::These(args.mutants.clone()),
            (None, true) => Choice::All,
        },
        &equivalents,
    )?;
    print!("{}", report.text());
    println!(
        "reports in {} (mutation.json, mutation-junit.xml)",
        options.out.display()
    );
    match args.min_score {
        Some(floor) if 100.0 * report.score() < floor => Err(Error::InvalidParameter(format!(
            "mutation score {:.1} % is below --min-score {floor} %",
            100.0 * report.score()
        ))),
        _ => Ok(()),
    }
}

/// Runs the same catalog in a child process with one llvmpipe thread and
/// compares every case's frame hash with this run's.
fn compare_single_thread(
    args: &ConformanceArgs,
    catalog: &std::path::Path,
    outcomes: &[phongvk::suite::conformance::CaseOutcome],
) -> Result<()> {
    let out = args.out.join("single-thread");
    let exe = std::env::current_exe().map_err(|source| Error::Io {
        path: "phongvk".into(),
        source,
    })?;
    let mut child = std::process::Command::new(&exe);
    child
        .args(["conformance", "--jobs", "1", "--catalog"])
        .arg(catalog)
        .arg("--out")
        .arg(&out);
    if let Some(filter) = &args.filter {
        child.args(["--filter", filter]);
    }
    if args.no_validation {
        child.arg("--no-validation");
    }
    if args.generic {
        child.arg("--generic");
    }
    if let Some(dir) = &args.shaders {
        child.arg("--shaders").arg(dir);
    }
    let status = child
        .env("LP_NUM_THREADS", "1")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .map_err(|source| Error::Io {
            path: exe.clone(),
            source,
        })?;
    let report = out.join("report.json");
    let text = std::fs::read_to_string(&report).map_err(|source| Error::Io {
        path: report.clone(),
        source,
    })?;
    let single: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Encode {
        path: report.clone(),
        reason: e.to_string(),
    })?;
    let cases = single["cases"].as_array().cloned().unwrap_or_default();
    let hash_of = |name: &str| {
        cases
            .iter()
            .find(|o| o["name"] == name)
            .and_then(|o| o["frame_hash"].as_str().map(str::to_string))
    };
    let differ: Vec<&str> = outcomes
        .iter()
        .filter(|o| hash_of(&o.name).as_deref() != Some(o.frame_hash.as_str()))
        .map(|o| o.name.as_str())
        .collect();
    println!(
        "LP_NUM_THREADS=1 rerun ({}): {} of {} cases bit-identical",
        if status.success() {
            "passed"
        } else {
            "had failures"
        },
        outcomes.len() - differ.len(),
        outcomes.len()
    );
    if differ.is_empty() {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!(
            "cases render differently with LP_NUM_THREADS=1: {}",
            differ.join(", ")
        )))
    }
}
