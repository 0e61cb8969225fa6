//! What `phongvk conformance --shaders DIR` tells a user whose port differs
//! from the model in one line: the channel that failed, with its code and
//! range, and the part of the colour the codes fit
//! (`src/suite/raster_verdict/explain.rs`).

mod common;

use std::path::{Path, PathBuf};

use common::{phongvk, scratch, text};

/// A copy of phongvk's model shaders in `dir/name`, with `model_lighting.glsl`
/// (which the port `#include`s from its own folder) changed by `edits`,
/// each (old, new) found exactly once.
fn port_with(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let port = dir.join(name);
    std::fs::create_dir_all(&port).expect("port folder");
    let glsl = Path::new(env!("CARGO_MANIFEST_DIR")).join("glsl");
    for file in ["model.vert", "model.frag"] {
        std::fs::copy(glsl.join(file), port.join(file)).expect("copy");
    }
    let mut lighting =
        std::fs::read_to_string(glsl.join("model_lighting.glsl")).expect("model_lighting.glsl");
    for (old, new) in edits {
        assert_eq!(lighting.matches(old).count(), 1, "{old:?} once");
        lighting = lighting.replacen(old, new, 1);
    }
    std::fs::write(port.join("model_lighting.glsl"), lighting).expect("write");
    port
}

/// Runs the conformance case `case` on `port`, which must fail; its output.
fn failing_run(dir: &Path, port: &Path, case: &str) -> String {
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    let out = phongvk(
        dir,
        &[
            "conformance",
            "--catalog",
            catalog.to_str().expect("path"),
            "--filter",
            case,
            "--shaders",
            port.to_str().expect("path"),
            "--out",
            "report",
        ],
    );
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(all.contains(&format!("FAILED {case}")), "{all}");
    all
}

/// The line of `all` that holds `what`.
fn line_with<'a>(all: &'a str, what: &str) -> &'a str {
    all.lines()
        .find(|l| l.contains(what))
        .unwrap_or_else(|| panic!("no line with {what:?} in:\n{all}"))
}

const AMBIENT: &str = "light.other += ambientColor.rgb * lights[j].ambient.rgb +";

#[test]
fn an_attenuated_ambient_is_named_with_its_channel_range_and_code() {
    let dir = scratch("diagnosis-ambient");
    let port = port_with(
        &dir,
        "port",
        &[(
            AMBIENT,
            "light.other += ambientColor.rgb * lights[j].ambient.rgb * attenuation +",
        )],
    );
    let all = failing_run(&dir, &port, "attenuation-quadratic");
    let diagnosis = line_with(&all, "diagnosis:");
    assert!(
        diagnosis.contains("the differences fit the ambient part")
            && diagnosis.contains("times light 0's attenuation"),
        "{all}"
    );
    // The failing pixel: the red channel (the material's ambient is red
    // alone), its code and its allowed range, the others in theirs.
    let pixel = line_with(&all, "raster verdict: full pixel:");
    let red = regex_free_code(pixel, "R code ");
    assert!(red.is_some(), "{pixel}");
    assert!(
        pixel.contains(" outside ") && pixel.contains("..=") && pixel.contains("(by "),
        "{pixel}"
    );
    assert!(pixel.contains("R: ambient 0.1000"), "{pixel}");
}

#[test]
fn specular_not_gated_on_n_dot_l_is_named_and_not_the_ambient() {
    let dir = scratch("diagnosis-specular");
    let port = port_with(
        &dir,
        "port",
        &[
            (
                "if (SPECULAR != 0 && lambertian > 0.0) {",
                "if (SPECULAR != 0) {",
            ),
            ("specular *= min(lambertian * TERMINATOR_RAMP, 1.0);", ""),
        ],
    );
    let all = failing_run(&dir, &port, "attenuation-quadratic");
    let diagnosis = line_with(&all, "diagnosis:");
    assert!(
        diagnosis.contains("the differences fit the specular part"),
        "{all}"
    );
    assert!(!diagnosis.contains("ambient"), "{all}");
}

#[test]
fn a_one_channel_miss_names_only_that_channel() {
    let dir = scratch("diagnosis-one-channel");
    // The ambient part doubled: the material's ambient is red alone, so
    // only R moves.
    let port = port_with(
        &dir,
        "port",
        &[(
            AMBIENT,
            "light.other += 2.0 * ambientColor.rgb * lights[j].ambient.rgb +",
        )],
    );
    let all = failing_run(&dir, &port, "attenuation-quadratic");
    let failures: Vec<&str> = all
        .lines()
        .filter(|l| l.contains("raster verdict: full pixel:"))
        .collect();
    assert!(!failures.is_empty(), "{all}");
    for line in failures {
        assert!(line.contains("pixel: R code "), "{line}");
        for other in ["G code", "B code", "A code"] {
            assert!(!line.contains(other), "{line}");
        }
        assert!(
            line.contains("G 0 in ") && line.contains("B 0 in "),
            "{line}"
        );
    }
    let diagnosis = line_with(&all, "diagnosis:");
    assert!(
        diagnosis.contains("the ambient part") && diagnosis.contains("x2.0"),
        "{all}"
    );
}

/// The code after `label` in `line` ("R code 170 ..." → 170).
fn regex_free_code(line: &str, label: &str) -> Option<u8> {
    let rest = &line[line.find(label)? + label.len()..];
    rest.split_whitespace().next()?.parse().ok()
}
