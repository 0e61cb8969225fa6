//! `phongvk conformance` as `cargo test` runs it: the whole catalog on
//! the tests' device (`PHONGVK_DEVICE`, else lavapipe) under validation,
//! held to the device's shipped baseline, and its reports readable.

mod common;

use std::path::Path;

use phongvk::suite::conformance::{run, Options};

#[test]
fn the_catalog_passes_under_validation_and_reports_are_written() {
    let out =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("conformance-{}", std::process::id()));
    let options = Options {
        catalog: Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance"),
        filter: None,
        out: out.clone(),
        jobs: 2,
        device: common::device_choice(),
        validate: true,
        shaders: None,
        isolate: None,
        // Where the device has known bugs, the cases they fail are expected
        // to (and every other case to pass).
        baseline: common::shipped_baseline(),
        pipelines: Default::default(),
        // The floor under any sound verdict, checked below.
        widths: phongvk::suite::raster_verdict::Widths::Explained,
    };
    let run =
        run(&options, &|_, _, _| {}).unwrap_or_else(|e| panic!("{}", common::needs_device(e)));
    let summary = phongvk::suite::conformance::summary(&run);
    let outcomes = &run.cases;
    println!("{summary}");
    assert!(
        outcomes.len() >= 60,
        "the catalog should hold at least 60 cases, has {}",
        outcomes.len()
    );
    let topics: std::collections::BTreeSet<&str> =
        outcomes.iter().map(|o| o.topic.as_str()).collect();
    for topic in [
        "terms",
        "exponent",
        "interpolation",
        "lights",
        "attenuation",
        "normal matrix",
        "back faces",
        "transfer",
        "textures",
        "msaa",
    ] {
        assert!(topics.contains(topic), "no case covers {topic:?}");
    }
    assert!(run.unexpected().next().is_none(), "{summary}");
    // The verdict allows every code the floor's GPUs (exact arithmetic at
    // each snapping the device's model allows, either UNORM rounding) may write: a
    // channel where it does not is a verdict that fails a conformant GPU.
    let floors: usize = outcomes
        .iter()
        .flat_map(|o| &o.raster)
        .map(|r| r.floor_histogram.iter().sum::<usize>())
        .sum();
    assert!(floors > 500_000, "the floor covers {floors} channels");
    for o in outcomes {
        for r in &o.raster {
            assert_eq!(r.floor_outside.0, 0, "{}: {:?}", o.name, r.floor_outside.1);
        }
    }
    assert!(
        outcomes.iter().all(|o| o.deterministic),
        "every case renders bit-identically twice"
    );
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("report.json")).expect("report.json"),
    )
    .expect("valid JSON");
    assert_eq!(json["cases"].as_array().map(Vec::len), Some(outcomes.len()));
    // Which device ran, and the limits the verdicts used.
    for key in [
        "device",
        "driver_name",
        "driver_info",
        "vulkan",
        "sub_pixel_precision_bits",
        "sub_texel_precision_bits",
        "mipmap_precision_bits",
        "sample_positions_4x",
        "arithmetic",
    ] {
        assert!(
            !json["device"][key].is_null(),
            "report.json lacks device.{key}"
        );
    }
    let junit = std::fs::read_to_string(out.join("junit.xml")).expect("junit.xml");
    assert!(
        junit.contains(&format!("tests=\"{}\" failures=\"0\"", outcomes.len()))
            && junit.contains("<property name=\"mipmapPrecisionBits\""),
        "{junit}"
    );
}

/// A case that renders and is checked, but fails: its `[case]` names an
/// expectation kind that does not exist.
// With a light: a case file is read strictly, and a scene without one
// warns (only emission would be drawn), which would stop it before its
// verdict.
const BAD_EXPECT: &str =
    "[case]\ntopic = \"x\"\ndescription = \"unknown expectation\"\nexpect = \"nothing\"\n\
     [output]\nwidth = 32\nheight = 32\n[[light]]\n[[object]]\nmesh = \"sphere\"\nstacks = 8\nslices = 16\n";

#[test]
fn a_failing_case_writes_its_images_and_repro() {
    // A case whose reference disagrees with the GPU: its mesh is fine but the
    // [case] expects a kind that does not exist, so it fails before checking.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("conformance-bad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("catalog")).expect("dir");
    std::fs::write(dir.join("catalog/bad-expect.toml"), BAD_EXPECT).expect("write");
    let options = Options {
        catalog: dir.join("catalog"),
        filter: None,
        out: dir.join("out"),
        jobs: 1,
        device: common::device_choice(),
        validate: true,
        shaders: None,
        isolate: None,
        baseline: None,
        pipelines: Default::default(),
        widths: Default::default(),
    };
    let outcomes = run(&options, &|_, _, _| {}).expect("run").cases;
    assert_eq!(outcomes.len(), 1);
    assert!(!outcomes[0].passed);
    assert!(
        outcomes[0]
            .details
            .iter()
            .any(|d| d.contains("unknown expect")),
        "{:?}",
        outcomes[0].details
    );
    for file in [
        "actual.png",
        "expected.png",
        "difference.png",
        "heatmap.png",
        "repro.txt",
        "case.toml",
    ] {
        assert!(
            dir.join("out/cases/bad-expect").join(file).exists(),
            "{file} should be written for a failing case"
        );
    }
    let junit = std::fs::read_to_string(dir.join("out/junit.xml")).expect("junit");
    assert!(
        junit.contains("failures=\"1\"") && junit.contains("<failure"),
        "{junit}"
    );
}

#[test]
fn every_mutant_shader_is_caught_by_some_case() {
    // The suite has teeth only if each deliberately wrong variant of the
    // shaders fails at least one case of the catalog.
    let options = Options {
        catalog: Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance"),
        filter: None,
        out: Path::new(env!("CARGO_TARGET_TMPDIR")).join("self-test"),
        jobs: 2,
        device: common::device_choice(),
        validate: true,
        shaders: None,
        isolate: None,
        baseline: common::shipped_baseline(),
        pipelines: Default::default(),
        widths: Default::default(),
    };
    let mutants =
        phongvk::suite::conformance::self_test(&options).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(mutants.len(), 7);
    for m in &mutants {
        println!(
            "{} ({}): caught by {} case(s), e.g. {}",
            m.name,
            m.bug,
            m.caught_by.len(),
            m.first_failure
        );
        assert!(
            !m.caught_by.is_empty(),
            "{} ({}) was caught by no case",
            m.name,
            m.bug
        );
        // What `--shaders` relies on: the raster verdict, with no taps,
        // catches each bug on its own too.
        assert!(
            !m.raster_caught_by.is_empty(),
            "{} ({}) was caught by no case's raster verdict",
            m.name,
            m.bug
        );
    }
}

#[test]
fn single_threaded_lavapipe_renders_the_same_bits() {
    if !common::needs_driver(
        ash::vk::DriverId::MESA_LLVMPIPE,
        "LP_NUM_THREADS is llvmpipe's thread count",
    ) {
        return;
    }
    let out = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("conformance-threads-{}", std::process::id()));
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .args([
            "conformance",
            "--filter",
            "terms",
            "--compare-threads",
            "--out",
        ])
        .arg(&out)
        .arg("--catalog")
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance"))
        .output()
        .expect("run phongvk conformance");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("10 of 10 cases bit-identical"), "{stdout}");
}

/// `phongvk conformance` with `args`, from `dir`: (success, stdout + stderr).
fn conformance_in(dir: &Path, args: &[&str]) -> (bool, String) {
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .arg("conformance")
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run phongvk conformance");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr)
    );
    (run.status.success(), text)
}

/// A fresh folder under the test's temporary directory.
fn fresh(name: &str) -> std::path::PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    dir
}

#[test]
fn the_built_in_catalog_runs_from_any_directory() {
    // No tests/ here: the cases, textures and models come from the binary.
    let dir = fresh("anywhere");
    let (ok, text) = conformance_in(&dir, &["--filter", "texture-odd", "--out", "report"]);
    assert!(ok, "{text}");
    assert!(text.contains("1 passed, 0 failed"), "{text}");
    assert!(dir
        .join("report/catalog/conformance/texture-odd-trilinear.toml")
        .exists());
    assert!(dir.join("report/catalog/scenes/textures/odd.png").exists());
    // A second run replaces the catalog it wrote; a folder it did not write
    // is left alone.
    let (ok, text) = conformance_in(&dir, &["--filter", "texture-odd", "--out", "report"]);
    assert!(ok, "{text}");
    std::fs::create_dir_all(dir.join("mine/catalog")).expect("dir");
    let (ok, text) = conformance_in(&dir, &["--filter", "texture-odd", "--out", "mine"]);
    assert!(
        !ok && text.contains("is not a catalog phongvk wrote"),
        "{text}"
    );
}

/// The built-in case `terms-ambient-phong` from `dir`, held to a baseline
/// `dir/base.txt` of `text`; the reports go to `dir/r`.
fn one_case_with_baseline(dir: &Path, text: &str) -> (bool, String) {
    std::fs::write(dir.join("base.txt"), text).expect("write");
    let args = [
        "--filter",
        "terms-ambient-phong",
        "--baseline",
        "base.txt",
        "--out",
        "r",
    ];
    conformance_in(dir, &args)
}

#[test]
fn an_unexpected_pass_fails_the_run_and_names_the_case() {
    let dir = fresh("baseline-stale");
    let (ok, text) = one_case_with_baseline(
        &dir,
        "# reason: a bug that was fixed since\nterms-ambient-phong,Fail\n",
    );
    assert!(!ok, "{text}");
    assert!(
        text.contains(
            "UNEXPECTED terms-ambient-phong: passed, but the baseline expects Fail \
             (reason: a bug that was fixed since): the baseline is stale"
        ),
        "{text}"
    );
    assert!(
        text.contains("did not do what base.txt expects: terms-ambient-phong"),
        "{text}"
    );
    let junit = std::fs::read_to_string(dir.join("r/junit.xml")).expect("junit");
    assert!(
        junit.contains("failures=\"1\"") && junit.contains("UnexpectedPass"),
        "{junit}"
    );
}

#[test]
fn an_unexpected_failure_fails_the_run_and_an_expected_one_does_not() {
    let dir = fresh("baseline-fail");
    std::fs::create_dir_all(dir.join("catalog")).expect("dir");
    // Checked, and failed: its [case] names no expectation kind.
    std::fs::write(dir.join("catalog/bad-expect.toml"), BAD_EXPECT).expect("write");
    // Stopped before its verdict (its mesh does not exist): a Crash.
    std::fs::write(
        dir.join("catalog/no-mesh.toml"),
        "[case]\ntopic = \"x\"\ndescription = \"missing mesh\"\n\
         [output]\nwidth = 32\nheight = 32\n[[light]]\n[[object]]\nmesh = \"nowhere.obj\"\n",
    )
    .expect("write");
    let catalog = ["--catalog", "catalog", "--out", "r"];
    let with = |baseline: &str, text: &str| {
        std::fs::write(dir.join(baseline), text).expect("write");
        conformance_in(&dir, &[&catalog[..], &["--baseline", baseline]].concat())
    };
    // Unexpected: the empty baseline expects both to pass.
    let (ok, text) = with("empty.txt", "# nothing expected to fail\n");
    assert!(!ok, "{text}");
    assert!(
        text.contains("UNEXPECTED bad-expect: Fail, where the baseline expects a pass")
            && text.contains("UNEXPECTED no-mesh: Crash, where the baseline expects a pass")
            && text.contains("did not do what empty.txt expects: bad-expect, no-mesh"),
        "{text}"
    );
    // The wrong kind expected is still unexpected.
    let (ok, text) = with(
        "swapped.txt",
        "# wrong kind\nbad-expect,Crash\n# wrong kind\nno-mesh,Fail\n",
    );
    assert!(!ok, "{text}");
    assert!(
        text.contains("UNEXPECTED bad-expect: Fail, where the baseline expects Crash (wrong kind)")
            && text.contains(
                "UNEXPECTED no-mesh: Crash, where the baseline expects Fail (wrong kind)"
            ),
        "{text}"
    );
    // Both expected: the run passes, and says so.
    let (ok, text) = with(
        "known.txt",
        "# the case names no expectation kind\nbad-expect,Fail\n# its mesh is missing\nno-mesh,Crash\n",
    );
    assert!(ok, "{text}");
    assert!(
        text.contains("0 Pass, 2 ExpectedFail, 0 Fail, 0 Crash, 0 UnexpectedPass"),
        "{text}"
    );
    assert!(text.contains("(expected by the baseline)"), "{text}");
    let junit = std::fs::read_to_string(dir.join("r/junit.xml")).expect("junit");
    assert!(
        junit.contains("failures=\"0\"") && junit.contains("<system-out>"),
        "{junit}"
    );
}

#[test]
fn a_malformed_baseline_names_its_file_and_line() {
    let dir = fresh("baseline-bad");
    let (ok, text) = one_case_with_baseline(
        &dir,
        "# fine\nterms-ambient-phong,Fail\n\n# typo\nno-such-case,Fail\n",
    );
    assert!(!ok, "{text}");
    assert!(
        text.contains("base.txt:5: no case `no-such-case` in the catalog"),
        "{text}"
    );
    let (ok, text) = conformance_in(&dir, &["--baseline", "missing.txt"]);
    assert!(!ok && text.contains("missing.txt"), "{text}");
}

#[test]
fn the_shipped_baselines_parse_against_the_catalog() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    let cases: Vec<String> = std::fs::read_dir(&root)
        .expect("catalog")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| phongvk::suite::conformance::case_name(&p))
        .collect();
    let baselines: Vec<_> = std::fs::read_dir(root.join("baselines"))
        .expect("baselines")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    assert!(
        baselines.len() >= 2,
        "one baseline per implementation tested"
    );
    for path in baselines {
        phongvk::suite::conformance::baseline::Baseline::read(&path, &cases)
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn a_mutation_run_leaves_out_what_the_baseline_expects_to_fail_and_names_it() {
    // SwiftShader's baseline (the driver's mirrored sample depth) names two
    // cases; the mutation sample there judges the other 81, and says so.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    let options = |baseline: Option<&str>| Options {
        catalog: root.clone(),
        filter: None,
        out: fresh("mutation-left-out"),
        jobs: 1,
        device: common::device_choice(),
        validate: true,
        shaders: None,
        isolate: None,
        baseline: baseline.map(|b| root.join("baselines").join(b)),
        pipelines: Default::default(),
        widths: Default::default(),
    };
    let all = phongvk::suite::conformance::catalog(&options(None)).expect("catalog");
    let (kept, left_out) =
        phongvk::suite::conformance::expected_to_pass(&options(Some("swiftshader-generic.txt")))
            .unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = left_out.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["msaa-4-cubes", "msaa-4-depth-crossing"]);
    assert!(
        left_out.iter().all(|(_, why)| why.contains("mirrored")),
        "{left_out:?}"
    );
    assert_eq!(kept.len() + 2, all.len());
    assert!(kept
        .iter()
        .all(|k| !k.to_string_lossy().contains("msaa-4-cubes")));
    // Without a baseline, or with one that expects nothing to fail, nothing
    // is left out.
    let (kept, left_out) =
        phongvk::suite::conformance::expected_to_pass(&options(Some("lavapipe-mesa-22.3.6.txt")))
            .unwrap_or_else(|e| panic!("{e}"));
    assert!(left_out.is_empty() && kept.len() == all.len());
}

#[test]
fn the_summary_names_the_arithmetic_it_assumed_and_the_fallback_never_allows_less() {
    // llvmpipe and SwiftShader are judged by their named models (a vertex
    // snapped to the nearest grid point, src/model/implementation.rs);
    // PHONGVK_ARITHMETIC=spec asks for the spec alone, which may only allow
    // more codes, never fewer; any other value is refused.
    let dir = fresh("arithmetic");
    let summary = |variable: Option<&str>, out: &str| {
        let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_phongvk"));
        command
            .args([
                "conformance",
                "--filter",
                "shading-phong-cube",
                "--out",
                out,
            ])
            .current_dir(&dir)
            .env_remove("PHONGVK_ARITHMETIC");
        if let Some(v) = variable {
            command.env("PHONGVK_ARITHMETIC", v);
        }
        let run = command.output().expect("run phongvk conformance");
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&run.stdout),
            String::from_utf8_lossy(&run.stderr)
        );
        (run.status.success(), text)
    };
    let share = |text: &str| -> f64 {
        let lead = "allowed set per channel of the full pixels (raster verdict): ";
        let line = text.lines().find_map(|l| l.strip_prefix(lead)).expect(lead);
        let before = line.split(" % at most 2 codes").next().expect("a share");
        before
            .rsplit(' ')
            .next()
            .unwrap()
            .parse()
            .expect("a number")
    };
    let (ok, named) = summary(None, "named");
    assert!(ok, "{named}");
    let (ok, fallback) = summary(Some("spec"), "fallback");
    assert!(ok, "{fallback}");
    let known = matches!(
        common::device_driver().0,
        ash::vk::DriverId::MESA_LLVMPIPE | ash::vk::DriverId::GOOGLE_SWIFTSHADER
    );
    let lead = "arithmetic the verdicts assume: ";
    assert!(
        named.contains(&format!("{lead}llvmpipe's (snapping to the nearest"))
            || named.contains(&format!("{lead}SwiftShader's (snapping to the nearest"))
            || (!known && named.contains(&format!("{lead}the fallback"))),
        "{named}"
    );
    assert!(
        fallback.contains(&format!(
            "{lead}the fallback (the spec alone) (snapping either grid point"
        )),
        "{fallback}"
    );
    assert!(share(&fallback) <= share(&named), "{named}\n{fallback}");
    if known {
        assert!(share(&fallback) < share(&named), "{named}\n{fallback}");
    }
    let (ok, text) = summary(Some("nearest"), "bogus");
    assert!(
        !ok && text.contains("PHONGVK_ARITHMETIC=\"nearest\""),
        "{text}"
    );
}

#[test]
fn llvmpipe_s_brilinear_shortcut_fails_the_trilinear_cases() {
    if !common::needs_driver(
        ash::vk::DriverId::MESA_LLVMPIPE,
        "GALLIVM_PERF=brilinear is llvmpipe's shortcut",
    ) {
        return;
    }
    // A driver bug the suite did not choose: GALLIVM_PERF=brilinear makes
    // llvmpipe snap most of the blend between two mip levels to one level
    // (lp_build_brilinear_lod), which no LOD accuracy allows. The LOD band
    // derived in src/reference/lod.rs must still reject it.
    let dir = fresh("brilinear");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .args([
            "conformance",
            "--filter",
            "texture-trilinear-clamp",
            "--out",
            "r",
        ])
        .env("GALLIVM_PERF", "brilinear")
        .current_dir(&dir)
        .output()
        .expect("run phongvk conformance");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(!run.status.success(), "{stdout}");
    assert!(
        stdout.contains("FAILED texture-trilinear-clamp") && stdout.contains("`colorLinear`"),
        "{stdout}"
    );
}

#[test]
fn mutation_testing_scores_a_reproducible_sample() {
    let dir = fresh("mutate");
    let args = [
        "--mutate",
        "--sample",
        "3",
        "--seed",
        "5",
        "--filter",
        "terms-summed-phong",
        "--jobs",
        "2",
        "--out",
        "m",
    ];
    let (ok, text) = conformance_in(&dir, &args);
    assert!(ok, "{text}");
    assert!(
        text.contains("generated, 3 run:") && text.contains("score"),
        "{text}"
    );
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("m/mutation.json")).expect("mutation.json"),
    )
    .expect("valid JSON");
    let mutants = json["mutants"].as_array().expect("mutants");
    assert_eq!(mutants.len(), 3);
    // The same seed picks the same mutants.
    let (ok, again) = conformance_in(&dir, &args);
    assert!(ok, "{again}");
    let first_line = |t: &str| {
        t.lines()
            .find(|l| l.starts_with("mutants:"))
            .map(|l| l.split(';').next().unwrap_or("").to_string())
    };
    assert_eq!(first_line(&text), first_line(&again));
    assert!(dir.join("m/mutation-junit.xml").is_file());
    // A floor above every possible score fails the run, saying so.
    let mut floor = args.to_vec();
    floor.extend(["--min-score", "100.1"]);
    let (ok, text) = conformance_in(&dir, &floor);
    assert!(!ok && text.contains("below --min-score"), "{text}");
}

#[test]
fn a_stale_equivalent_entry_refuses_the_mutation_run_before_any_mutant() {
    // An entry whose line the shaders no longer have, in a sample of one
    // that could never have tried it: the list is held to every generated
    // mutant, so the run refuses, naming the entry's file and line.
    let dir = fresh("stale-equivalent");
    let entry = "model.vert: `+` → `-` in x = b«+»c;";
    std::fs::write(
        dir.join("list.txt"),
        format!("# why it would be equivalent\n{entry}\n"),
    )
    .expect("write the list");
    let (ok, text) = conformance_in(
        &dir,
        &[
            "--mutate",
            "--sample",
            "1",
            "--equivalents",
            "list.txt",
            "--out",
            "m",
        ],
    );
    assert!(!ok, "{text}");
    assert!(
        text.contains(&format!("list.txt:2: `{entry}` names no mutant")),
        "{text}"
    );
    // Refused before the original compiled, let alone a mutant.
    assert!(!dir.join("m/mutants").exists(), "{text}");
}

#[test]
fn a_case_beyond_the_device_s_limits_is_not_supported_and_does_not_fail_the_run() {
    // deqp's NotSupported: a case the device cannot run (here an image one
    // texel wider than its maxImageDimension2D) is counted apart, with the
    // limit named, and the run still passes; it is no verdict on the device.
    let max = {
        let (device, _) = common::validated_device();
        let limits = &device.physical.limits;
        limits
            .max_image_dimension2_d
            .min(limits.max_framebuffer_width)
    };
    if max >= 65_536 {
        common::skip_for_driver(&format!(
            "maxImageDimension2D {max}: no scene file size (at most 65536) exceeds it"
        ));
        return;
    }
    let dir = fresh("not-supported");
    let fits = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance/terms-ambient-phong.toml"),
    )
    .expect("read a catalog case");
    let too_wide = fits
        .replace("width = 96", &format!("width = {}", max + 1))
        .replace("height = 96", "height = 2");
    std::fs::create_dir_all(dir.join("cat")).expect("dir");
    std::fs::write(dir.join("cat/too-wide.toml"), too_wide).expect("write the case");
    // Alone, it leaves nothing judged, which is refused, not passed.
    let (ok, text) = conformance_in(&dir, &["--catalog", "cat", "--out", "r"]);
    assert!(!ok && text.contains("nothing was judged"), "{text}");
    std::fs::write(dir.join("cat/fits.toml"), fits).expect("write the case");
    let (ok, text) = conformance_in(&dir, &["--catalog", "cat", "--out", "r"]);
    assert!(ok, "{text}");
    assert!(
        text.contains("1 passed, 0 failed, 1 not supported by the device")
            && text.contains("NOT SUPPORTED too-wide")
            && text.contains("maxImageDimension2D"),
        "{text}"
    );
    let junit = std::fs::read_to_string(dir.join("r/junit.xml")).expect("junit.xml");
    assert!(
        junit.contains("skipped=\"1\"") && junit.contains("<skipped message="),
        "{junit}"
    );
}
