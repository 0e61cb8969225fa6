//! The OBJ error locator against tobj itself.

use std::path::Path;

use crate::mesh::obj::{parse_obj, run_tobj};
use crate::mesh::obj_fault::first_fault;

/// A tiny deterministic generator, so the agreement test below needs no crate.
struct Lcg(u64);

impl Lcg {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) as usize % n
    }
}

#[test]
fn line_finder_agrees_with_tobj_on_random_files() {
    // The line finder claims to re-run tobj's rules. So on files tobj
    // accepts it must find nothing, and where tobj rejects a file for a
    // reason it models, it must find a fault of that same kind.
    use tobj::LoadError as E;
    const KEYWORDS: [&str; 13] = [
        "v", "v", "v", "vt", "vn", "f", "f", "l", "o", "g", "usemtl", "#", "s",
    ];
    const WORDS: [&str; 24] = [
        "1", "2", "3", "-1", "-2", "0", "0.5", "1e-50", "1/1", "1//1", "1/1/1", "-1/-1/-1",
        "2/0/1", "x", "nan", "#", "/", "//", "1/1/1/1", "+2", "4", "mat", "-9", "1/-9/-9",
    ];
    let modelled = [
        E::ReadError,
        E::PositionParseError,
        E::ScalingByZeroError,
        E::ColorParseError,
        E::NormalParseError,
        E::TexcoordParseError,
        E::FaceParseError,
        E::MaterialParseError,
        E::InvalidPolygon,
        E::FaceVertexOutOfBounds,
        E::FaceTexCoordOutOfBounds,
        E::FaceNormalOutOfBounds,
        E::FaceColorOutOfBounds,
    ];
    let mut random = Lcg(0x5eed);
    let (mut accepted, mut located) = (0, 0);
    for _ in 0..4000 {
        // Half the files start well, so that faces often get as far as
        // tobj's index checks.
        let mut text = match random.below(2) {
            0 => String::new(),
            _ => "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n".to_owned(),
        };
        for _ in 0..random.below(10) + 1 {
            text.push_str(KEYWORDS[random.below(KEYWORDS.len())]);
            for _ in 0..random.below(6) {
                text.push(' ');
                text.push_str(WORDS[random.below(WORDS.len())]);
            }
            text.push('\n');
        }
        let found = first_fault(text.as_bytes());
        match run_tobj(text.as_bytes()) {
            Ok(Ok(_)) => {
                accepted += 1;
                assert_eq!(found, None, "tobj accepts {text:?}");
            }
            Ok(Err(error)) if modelled.contains(&error) => {
                located += 1;
                assert_eq!(found.map(|f| f.1), Some(error), "{text:?}");
            }
            Ok(Err(error)) => panic!("unmodelled tobj error {error:?} on {text:?}"),
            // A panic is what the catch is for; nothing to compare.
            Err(_) => {}
        }
        // And whatever the file, loading answers instead of panicking.
        let _ = parse_obj(Path::new("random.obj"), text.as_bytes());
    }
    // The generator must reach both sides for the test to mean anything.
    assert!(
        accepted > 100 && located > 100,
        "{accepted} accepted, {located} located"
    );
}
