//! Where an OBJ error is: the line of a fault that tobj reports without one.
//!
//! tobj's [`tobj::LoadError`] is a bare kind (`PositionParseError`,
//! `FaceVertexOutOfBounds`, …): it says what was wrong, never on which line.
//! So when tobj refuses a file, the reader runs the file again through tobj's
//! own rules here, line by line, and names the first line those rules refuse:
//!
//! - [`first_fault`] reads the lines as tobj does (split at `\n`, each line
//!   valid UTF-8), counts the `v`, `vt` and `vn` lines read so far, checks
//!   each `v`, `vt`, `vn`, `f`/`l` and `usemtl` line the way tobj's line
//!   parser does, and resolves face corners (relative indices included)
//!   against those counts. Like tobj it checks a face's indices only when
//!   the face's `o`/`g` block is exported (at the next `o`/`g` after a face,
//!   and at the end of the file), against everything read by then; that is
//!   why a face can be refused although a later block adds the vertex it names.
//!   It returns the first line at fault and the [`tobj::LoadError`] tobj
//!   gives for it.
//! - [`locate_tobj_error`] keeps that line only if its kind is the one tobj
//!   reported. Both stop at the first fault by the same rules, so the same
//!   kind is the same line; a different kind means a rule not modelled here
//!   (tobj's `UnrecognizedCharacter`, say), and the message then gets no
//!   line rather than a wrong one. The rules are those of the way
//!   [`Mesh::load_obj`](super::Mesh::load_obj) runs tobj, with no material
//!   library loaded, so here a `usemtl` never ends a block.
//! - Where tobj panics instead (it can, see `run_tobj`), there is no kind
//!   to compare; `Mesh::load_obj` then names [`first_fault`]'s line, if any,
//!   as the likeliest place.
//!
//! [`tobj_reason`] words each kind in terms of the file, for every message.
//!
//! That the rules are tobj's is tested, not assumed. tobj has no line to
//! compare with, so `line_finder_agrees_with_tobj_on_random_files` compares
//! kinds: on 4 000 random files written from OBJ keywords and awkward words
//! (a fixed-seed generator; half of the files start with a valid prefix, so
//! that faces reach the index checks), [`first_fault`] must find nothing
//! where tobj accepts the file, and a fault of tobj's kind wherever tobj
//! refuses it for a kind modelled here; a kind not modelled fails the test.
//!
//! The reader hands tobj text it has prepared ([`super::obj_statements`]:
//! decoded, one `\n` per line, `usemtl` turned into `g`), so these rules
//! see exactly the lines tobj sees, and their numbers are the file's.
//!
//! One more line finder uses the same reading of lines: [`non_finite_line`]
//! finds the first `v`, `vt` or `vn` line
//! with a NaN or infinity, which tobj accepts and the reader then refuses
//! per merged vertex, for a hint in that message.

/// A readable reason for each tobj error, in terms of the OBJ file.
pub(super) fn tobj_reason(error: tobj::LoadError) -> &'static str {
    use tobj::LoadError as E;
    match error {
        E::OpenFileFailed => "the file could not be opened",
        E::ReadError => "the file is not text: a line is not valid UTF-8",
        E::UnrecognizedCharacter => "unrecognised character",
        E::PositionParseError => {
            "a `v` line needs three numbers x y z (optionally followed by w, or by r g b)"
        }
        E::ScalingByZeroError => "a `v` line has w = 0, which would divide the position by zero",
        E::ColorParseError => {
            "a `v` line has the wrong count of values after x y z: \
             expected none, w, or r g b (a trailing comment counts too)"
        }
        E::NormalParseError => "a `vn` line needs three numbers",
        E::TexcoordParseError => "a `vt` line needs at least two numbers u v",
        E::FaceParseError => {
            "a face corner is not one of v, v/vt, v//vn or v/vt/vn with whole-number indices"
        }
        E::MaterialParseError => "a `usemtl` line has no material name",
        E::InvalidObjectName => "invalid object name",
        E::InvalidPolygon => "an `f` line has no vertices",
        E::FaceVertexOutOfBounds => {
            "a face refers to a `v` that does not exist (indices start at 1, \
             and count only `v` lines before the next `o` or `g`)"
        }
        E::FaceTexCoordOutOfBounds => "a face refers to a `vt` that does not exist",
        E::FaceNormalOutOfBounds => "a face refers to a `vn` that does not exist",
        E::FaceColorOutOfBounds => {
            "some `v` lines have a colour (r g b) and a face uses one that has not"
        }
        E::InvalidLoadOptionConfig => "internal error: tobj rejected the load options",
        E::GenericFailure => "tobj reported a failure without saying which",
    }
}

/// The file's lines as tobj reads them (split at `\n`; a `\r` before it is
/// whitespace to every check below).
fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, Result<&str, std::str::Utf8Error>)> {
    bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .map(|(i, line)| (i + 1, std::str::from_utf8(line)))
}

/// Finds the 1-based line behind a tobj error by re-running tobj's own rules.
///
/// The line is returned only if the first fault found here is of the kind tobj
/// reported, so a gap in these rules yields no line rather than a wrong one.
pub(super) fn locate_tobj_error(bytes: &[u8], error: tobj::LoadError) -> Option<usize> {
    let (line, found) = first_fault(bytes)?;
    (found == error).then_some(line)
}

/// What tobj has read so far; indices are resolved and checked against it.
#[derive(Default)]
struct Counts {
    positions: usize,
    tex_coords: usize,
    normals: usize,
    /// Colour components, as tobj counts them: r g b per coloured `v`.
    colour_components: usize,
}

/// One face corner's indices, 0-based; `None` is a missing component.
/// Relative (negative) indices are already resolved, and may be negative.
type Corner = [Option<isize>; 3];

/// The first line that tobj would reject and why, simulating its parse (line
/// by line) and its export of faces (at each `o`/`g` and at the end).
pub(super) fn first_fault(bytes: &[u8]) -> Option<(usize, tobj::LoadError)> {
    use tobj::LoadError as E;
    let mut counts = Counts::default();
    // Faces of the current `o`/`g` block, exported (and only then
    // bounds-checked) when the block ends, as tobj does.
    let mut block: Vec<(usize, Vec<Corner>)> = Vec::new();
    let mut faces_in_block = false;
    for (number, line) in lines(bytes) {
        let Ok(line) = line else {
            return Some((number, E::ReadError));
        };
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                if let Err(error) = parse_position(words) {
                    return Some((number, error));
                }
                counts.positions += 1;
                counts.colour_components += colour_components(line);
            }
            Some("vt") => {
                if parse_floats(words, 2).is_none() {
                    return Some((number, E::TexcoordParseError));
                }
                counts.tex_coords += 1;
            }
            Some("vn") => {
                if parse_floats(words, 3).is_none() {
                    return Some((number, E::NormalParseError));
                }
                counts.normals += 1;
            }
            Some("f" | "l") => {
                let corners: Option<Vec<Corner>> =
                    words.map(|word| parse_corner(word, &counts)).collect();
                let Some(corners) = corners else {
                    return Some((number, E::FaceParseError));
                };
                faces_in_block = true;
                // Points and lines are ignored, so tobj never checks them.
                if corners.is_empty() || corners.len() >= 3 {
                    block.push((number, corners));
                }
            }
            // tobj ends a model only if it has faces, points and lines included.
            Some("o" | "g") if faces_in_block => {
                if let Some(fault) = export_fault(&block, &counts) {
                    return Some(fault);
                }
                block.clear();
                faces_in_block = false;
            }
            // Split at a space, not any whitespace, exactly as tobj does. With
            // no material library loaded, `usemtl` never ends a model.
            Some("usemtl") if line.split_once(' ').unwrap_or_default().1.trim().is_empty() => {
                return Some((number, E::MaterialParseError));
            }
            _ => {}
        }
    }
    export_fault(&block, &counts)
}

/// The first fault tobj's face export would hit in one block.
fn export_fault(
    block: &[(usize, Vec<Corner>)],
    counts: &Counts,
) -> Option<(usize, tobj::LoadError)> {
    use tobj::LoadError as E;
    // A component is out of bounds if it resolved below zero or past the end.
    let out = |index: isize, count: usize| usize::try_from(index).map_or(true, |i| i >= count);
    for (number, corners) in block {
        if corners.is_empty() {
            return Some((*number, E::InvalidPolygon));
        }
        for [v, vt, vn] in corners {
            // A missing `v` is out of bounds; a missing `vt` or `vn` is fine,
            // and so is any `vt` or `vn` while the file has none at all.
            if v.is_none_or(|v| out(v, counts.positions)) {
                return Some((*number, E::FaceVertexOutOfBounds));
            }
            if counts.tex_coords > 0 && vt.is_some_and(|vt| out(vt, counts.tex_coords)) {
                return Some((*number, E::FaceTexCoordOutOfBounds));
            }
            if counts.normals > 0 && vn.is_some_and(|vn| out(vn, counts.normals)) {
                return Some((*number, E::FaceNormalOutOfBounds));
            }
            let coloured = |v: isize| usize::try_from(v).map_or(0, |v| v.saturating_mul(3) + 3);
            if counts.colour_components > 0
                && v.is_some_and(|v| coloured(v) > counts.colour_components)
            {
                return Some((*number, E::FaceColorOutOfBounds));
            }
        }
    }
    None
}

/// Checks a `v` line's values after the keyword the way tobj does.
fn parse_position<'a>(mut words: impl Iterator<Item = &'a str>) -> Result<(), tobj::LoadError> {
    use tobj::LoadError as E;
    if parse_floats(&mut words, 3).is_none() {
        return Err(E::PositionParseError);
    }
    let Some(first) = words.next() else {
        return Ok(());
    };
    match (words.next(), words.next()) {
        (None, _) => match first.parse::<f32>() {
            Ok(0.0) => Err(E::ScalingByZeroError),
            Ok(_) => Ok(()),
            Err(_) => Err(E::PositionParseError),
        },
        (Some(_), None) => Err(E::ColorParseError),
        (Some(_), Some(_)) if words.next().is_some() => Err(E::ColorParseError),
        (Some(_), Some(_)) => Ok(()),
    }
}

/// How many colour components tobj keeps from a valid `v` line: of r g b, those
/// before the first that is not a number.
fn colour_components(line: &str) -> usize {
    let words: Vec<&str> = line.split_whitespace().skip(4).collect();
    if words.len() != 3 {
        return 0;
    }
    words
        .iter()
        .take_while(|w| w.parse::<f32>().is_ok())
        .count()
}

/// The first `n` numbers of a line, or `None` if fewer than `n` parse.
fn parse_floats<'a>(words: impl Iterator<Item = &'a str>, n: usize) -> Option<Vec<f32>> {
    let values: Vec<f32> = words
        .take(n)
        .map(str::parse::<f32>)
        .collect::<Result<_, _>>()
        .ok()?;
    (values.len() == n).then_some(values)
}

/// One face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, resolved like tobj:
/// `k` becomes `k - 1` (so 0 becomes −1, which tobj reads as "missing"), and
/// a negative `k` counts back from what has been read so far.
fn parse_corner(word: &str, counts: &Counts) -> Option<Corner> {
    let mut corner: Corner = [None; 3];
    let sizes = [counts.positions, counts.tex_coords, counts.normals];
    for (slot, part) in word.split('/').enumerate() {
        if part.is_empty() {
            continue;
        }
        let value: isize = part.parse().ok()?;
        let size = isize::try_from(*sizes.get(slot)?).ok()?;
        let resolved = if value < 0 {
            size.checked_add(value)?
        } else {
            value - 1
        };
        // tobj's "missing" is usize::MAX, which is what −1 becomes.
        *corner.get_mut(slot)? = (resolved != -1).then_some(resolved);
    }
    Some(corner)
}

/// The first line with keyword `keyword` (`v`, `vt` or `vn`) holding a
/// non-finite value as tobj would store it, for a hint in error messages.
pub(super) fn non_finite_line(bytes: &[u8], keyword: &str) -> Option<usize> {
    let arity = if keyword == "vt" { 2 } else { 3 };
    lines(bytes).find_map(|(number, line)| {
        let mut words = line.ok()?.split_whitespace();
        if words.next() != Some(keyword) {
            return None;
        }
        let mut values = parse_floats(&mut words, arity)?;
        // tobj divides a position by its w when exactly one more value follows.
        let rest: Vec<&str> = words.collect();
        if let ("v", [w]) = (keyword, rest.as_slice()) {
            let w: f32 = w.parse().ok()?;
            values.iter_mut().for_each(|x| *x /= w);
        }
        values.iter().any(|x| !x.is_finite()).then_some(number)
    })
}
