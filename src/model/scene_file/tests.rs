use super::{key_line, load_case, parse, Alpha};
use std::path::Path;

/// A sphere under the lecture's light, with `output` as its `[output]` table.
fn scene(output: &str) -> String {
    format!("[output]\n{output}\n\n[[light]]\n\n[[object]]\nmesh = \"sphere\"\n")
}

#[test]
fn alpha_is_read_and_a_background_beside_coverage_is_refused() {
    let path = Path::new("a.toml");
    let read = |output: &str| parse(&scene(output), path).map(|s| s.alpha);
    assert_eq!(read("").ok(), Some(Alpha::Opaque));
    assert_eq!(read("alpha = \"opaque\"").ok(), Some(Alpha::Opaque));
    assert_eq!(read("alpha = \"coverage\"").ok(), Some(Alpha::Coverage));
    let refused = read("alpha = \"coverage\"\nbackground = [0, 0, 0]").unwrap_err();
    assert_eq!(
        refused.to_string(),
        "a.toml:1: background is given but alpha is \"coverage\": the background is transparent"
    );
    assert!(read("alpha = \"clear\"").is_err());
}

#[test]
fn a_conformance_case_is_opaque() {
    let dir = std::env::temp_dir().join(format!("phongvk-case-alpha-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create");
    let case = "[case]\ntopic = \"alpha\"\ndescription = \"a transparent case\"\n\n";
    let path = dir.join("case.toml");
    std::fs::write(&path, format!("{case}{}", scene("alpha = \"coverage\""))).expect("write");
    let refused = load_case(&path)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        refused.contains("case.toml:5: alpha = \"coverage\" in a conformance case"),
        "{refused}"
    );
    std::fs::write(&path, format!("{case}{}", scene(""))).expect("write");
    assert!(load_case(&path).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_keys_line_is_found_in_its_own_table_only() {
    let text = "[[light]]\nposition = [1, 1, 1, 0]\nattenuation = [1, 0, 1]\n\n[[light]]\nspot_exponent = 2\n";
    assert_eq!(key_line(text, 1, "attenuation"), Some(3));
    assert_eq!(key_line(text, 1, "spot_exponent"), None);
    assert_eq!(key_line(text, 5, "spot_exponent"), Some(6));
    // A key that only starts with another's name is not it.
    assert_eq!(
        key_line("[[light]]\nspot_exponent2 = 1\n", 1, "spot_exponent"),
        None
    );
}
