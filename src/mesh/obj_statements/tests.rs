use super::*;

/// The fast path may only ever say "unchanged" where the full rules
/// keep the line as it is and count it the same: every line of a
/// generated corpus is put through both.
#[test]
fn the_fast_path_agrees_with_the_full_rules() {
    let words = [
        "v", "vt", "vn", "f", "s", "g", "l", "1", "2", "-1", "0", "00", "+0", "-0", "1/2", "1//3",
        "0/1", "1/0", "1/2/0", "2/2/2", "0.5", "1e3", "#", "#x", "\\", "x", "é", "\t", "-", "+",
        "//", "7/", "/7",
    ];
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut below = |n: usize| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % n as u64) as usize
    };
    let (mut fast, mut full, mut cleans) = (0, 0, 0);
    for _ in 0..50_000 {
        let mut line = String::new();
        if below(4) == 0 {
            line.push(' ');
        }
        line.push_str(["v", "vt", "vn", "f"][below(4)]);
        for _ in 0..below(8) {
            line.push_str([" ", "\t", "  "][below(3)]);
            line.push_str(words[below(words.len())]);
        }
        let mut s = Statements::default();
        let mut warnings = Warnings::new();
        let kept = one_statement(Path::new("t.obj"), 1, &line, &mut s, &mut warnings);
        let clean = is_clean(line.as_bytes());
        let decided = [
            plain_geometry(line.as_bytes()),
            clean.then(|| clean_geometry(line.as_bytes())).flatten(),
        ];
        if clean {
            cleans += 1;
        }
        for decided in decided {
            match decided {
                Some(kind) => {
                    fast += 1;
                    let kept = kept
                        .as_ref()
                        .expect("the fast path took a line the rules refuse");
                    assert_eq!(&**kept, line.trim(), "{line:?}");
                    assert!(warnings.as_slice().is_empty(), "{line:?}");
                    let mut counts = Counts::default();
                    counts.add(kind);
                    assert_eq!(counts, s.counts, "{line:?}");
                }
                None => full += 1,
            }
        }
    }
    assert!(cleans > 5_000, "{cleans} clean lines");
    // Both ways must be taken often for the comparison to mean anything.
    assert!(fast > 5_000 && full > 5_000, "{fast} fast, {full} full");
}

#[test]
fn unchanged_lines_are_borrowed_and_changed_ones_replaced_in_place() {
    let text =
        "v 0 0 0\r\nv 1 0 0\nv 0 1 0\ng top\n# note\nf 1 2 3\nusemtl red\nf 1 2 \\\n 3\nf 3 2 1";
    let mut warnings = Warnings::new();
    let s = read_statements(Path::new("t.obj"), text, &mut warnings).unwrap();
    assert_eq!(
        s.joined(),
        "v 0 0 0\r\nv 1 0 0\nv 0 1 0\ng 0\n\nf 1 2 3\ng 1\nf 1 2   3\n\nf 3 2 1"
    );
    // Three runs of the file's own lines, between the changed ones.
    let sources = s
        .pieces
        .iter()
        .filter(|p| matches!(p, Piece::Source(_)))
        .count();
    assert_eq!(sources, 3, "{:?}", s.pieces);
    let mut read = String::new();
    std::io::Read::read_to_string(&mut s.reader(), &mut read).unwrap();
    assert_eq!(read, s.joined());
    assert_eq!(s.counts.faces, 3);
    assert_eq!(s.counts.positions, 3);
}
