//! `phongvk conformance` as `cargo test` runs it: the whole catalog on
//! lavapipe under validation, and its reports readable.

use std::path::Path;

use phongvk::suite::conformance::{run, Options};
use phongvk::vulkan::physical_device::DeviceChoice;

#[test]
fn the_catalog_passes_under_validation_and_reports_are_written() {
    let out =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("conformance-{}", std::process::id()));
    let options = Options {
        catalog: Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance"),
        filter: None,
        out: out.clone(),
        jobs: 2,
        device: DeviceChoice::Lavapipe,
        validate: true,
        shaders: None,
    };
    let outcomes = run(&options, &|_, _, _| {}).unwrap_or_else(|e| {
        panic!(
            "{e}\ninstall: apt-get install libvulkan1 mesa-vulkan-drivers vulkan-validationlayers"
        )
    });
    let summary = phongvk::suite::conformance::summary(&outcomes);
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
    assert!(outcomes.iter().all(|o| o.passed), "{summary}");
    assert!(
        outcomes.iter().all(|o| o.deterministic),
        "every case renders bit-identically twice"
    );
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("report.json")).expect("report.json"),
    )
    .expect("valid JSON");
    assert_eq!(json.as_array().map(Vec::len), Some(outcomes.len()));
    let junit = std::fs::read_to_string(out.join("junit.xml")).expect("junit.xml");
    assert!(
        junit.contains(&format!("tests=\"{}\" failures=\"0\"", outcomes.len())),
        "{junit}"
    );
}

#[test]
fn a_failing_case_writes_its_images_and_repro() {
    // A case whose reference disagrees with the GPU: its mesh is fine but the
    // [case] expects a kind that does not exist, so it fails before checking.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("conformance-bad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("catalog")).expect("dir");
    std::fs::write(
        dir.join("catalog/bad-expect.toml"),
        "[case]\ntopic = \"x\"\ndescription = \"unknown expectation\"\nexpect = \"nothing\"\n\
         [output]\nwidth = 32\nheight = 32\n[[object]]\nmesh = \"sphere\"\nstacks = 8\nslices = 16\n",
    )
    .expect("write");
    let options = Options {
        catalog: dir.join("catalog"),
        filter: None,
        out: dir.join("out"),
        jobs: 1,
        device: DeviceChoice::Lavapipe,
        validate: true,
        shaders: None,
    };
    let outcomes = run(&options, &|_, _, _| {}).expect("run");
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
        device: DeviceChoice::Lavapipe,
        validate: true,
        shaders: None,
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
    assert!(stdout.contains("8 of 8 cases bit-identical"), "{stdout}");
}
