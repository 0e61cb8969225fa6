//! The ports in `tests/ports/`, judged by `phongvk conformance --shaders`
//! as a user runs it: the manual's minimal complete port of the model and a
//! student's port of the lecture's two shaders pass, so the contract the
//! manual writes down cannot drift from the interface phongvk provides; and
//! a one-line modelling difference in a lecture port fails.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{phongvk, scratch, text};

fn ports() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ports")
}

/// `phongvk conformance --shaders PORT`, on the cases `filter` names (all
/// without one), held to `baseline` where given.
fn conformance(dir: &Path, port: &Path, filter: Option<&str>, baseline: Option<&Path>) -> Output {
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    let mut args = vec![
        "conformance",
        "--catalog",
        catalog.to_str().expect("path"),
        "--shaders",
        port.to_str().expect("path"),
        "--out",
        "report",
    ];
    if let Some(filter) = filter {
        args.extend(["--filter", filter]);
    }
    if let Some(baseline) = baseline {
        args.extend(["--baseline", baseline.to_str().expect("path")]);
    }
    phongvk(dir, &args)
}

/// The number of `*.toml` cases in the catalog.
fn catalog_size() -> usize {
    std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance"))
        .expect("catalog")
        .filter_map(Result::ok)
        .filter(|e| e.path().extension().is_some_and(|x| x == "toml"))
        .count()
}

#[test]
fn the_readmes_minimal_model_port_passes_every_case() {
    let dir = scratch("ports-model");
    let cases = catalog_size();
    // Held to the device's shipped baseline, where its driver has known
    // bugs (SwiftShader's mirrored sample depth fails a case for any port).
    let baseline = common::shipped_baseline();
    let out = conformance(&dir, &ports().join("model"), None, baseline.as_deref());
    let all = text(&out);
    let judged = if baseline.is_some() {
        " 0 Fail, 0 Crash, 0 UnexpectedPass".to_string()
    } else {
        format!("{cases} passed, 0 failed")
    };
    assert!(
        all.contains(&format!("{cases} cases")) && all.contains(&judged),
        "{all}"
    );
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    assert!(all.contains("the model's interface"), "{all}");
}

#[test]
fn a_students_lecture_port_passes_the_cases_the_lecture_program_can_draw() {
    let dir = scratch("ports-lecture");
    let out = conformance(&dir, &ports().join("lecture"), None, None);
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    assert!(all.contains("the lecture's interface"), "{all}");
    // Said how many, and of how many; the rest are named, not skipped
    // silently.
    let cases = catalog_size();
    let line = all
        .lines()
        .find(|l| l.starts_with("judged on the "))
        .unwrap_or_else(|| panic!("no count of the cases judged: {all}"));
    let judged: usize = line["judged on the ".len()..]
        .split(' ')
        .next()
        .and_then(|n| n.parse().ok())
        .expect("a count");
    assert!(
        line.contains(&format!("of {cases} catalog case(s)")),
        "{line}"
    );
    assert!(judged >= 30 && judged < cases, "{line}");
    assert!(all.contains(&format!("{judged} passed, 0 failed")), "{all}");
    assert!(line.contains("texture-nearest-clamp"), "{line}");
}

#[test]
fn a_lecture_port_with_the_phong_exponent_over_3_fails() {
    let dir = scratch("ports-lecture-over-3");
    let port = dir.join("port");
    std::fs::create_dir_all(&port).expect("port folder");
    let lecture = ports().join("lecture");
    std::fs::copy(lecture.join("lecture.vert"), port.join("lecture.vert")).expect("copy");
    let frag = std::fs::read_to_string(lecture.join("lecture.frag")).expect("lecture.frag");
    let wrong = frag.replacen("shininess/4.0", "shininess/3.0", 1);
    assert_ne!(wrong, frag, "the Phong exponent is in the port");
    std::fs::write(port.join("lecture.frag"), wrong).expect("write");
    let out = conformance(&dir, &port, Some("phong"), None);
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(all.contains("FAILED exponent-8-phong"), "{all}");
    // Blinn–Phong does not use the exponent over 4: those cases still pass.
    assert!(!all.contains("FAILED exponent-8-blinn-phong"), "{all}");
}
