//! The OBJ statements before tobj sees them: what the renderer draws goes
//! through unchanged, what it cannot draw is blanked with a warning, and the
//! material statements are taken out to be resolved here.
//!
//! The text handed on has the file's line count, so the line of a fault
//! found later ([`super::obj_fault`]) is the file's own line.
//!
//! **Materials without tobj's material loader.** tobj ends a model at each
//! `o`/`g`, and, with a material library loaded, at each `usemtl`; its line
//! finder would then have to model both. Here every `o`, `g` and `usemtl`
//! becomes `g K`, where group K records the group's name and the `usemtl`
//! in force. tobj then ends models only at `g` lines (the rule
//! [`super::obj_fault`] models), and each model's name K says its material,
//! wherever the `usemtl` stood relative to the `mtllib`.
//!
//! | statement | what happens |
//! |---|---|
//! | `v` `vt` `vn` `f` `s`, comments | to tobj (vertex colours, `v x y z r g b`, are ignored with a warning) |
//! | `o`, `g` | recorded, and replaced by `g K`: group K of [`Statements::groups`] |
//! | `f` with fewer than three corners | dropped, with a warning |
//! | a `vt` or `vn` index of 0 | treated as missing, with a warning (OBJ counts from 1); a `v` index of 0 is an error |
//! | `l`, `p` | polylines and points are not drawn: dropped, with a warning |
//! | `mtllib` | collected: the reader opens the files ([`super::obj`]) |
//! | `usemtl NAME` | recorded, and replaced by `g K` for a new group K: the same name, this material |
//! | free-form geometry, render attributes | not drawn: dropped, with a warning |
//! | anything else | unknown: dropped, with a warning |
//! | a line ending in `\` | continues on the next line, as the format says |
//! | `# …` after a geometry statement's numbers | a comment, cut off |

use std::borrow::Cow;
use std::ops::Range;
use std::path::Path;

use super::mtl::At;
use crate::warning::Warnings;

/// What the statements pass found, and the text tobj should see.
///
/// **The text is not copied.** A 5 MB model is almost all `v`, `vn`, `vt`
/// and `f` lines that go to tobj as they are. So the text for tobj is a list
/// of [`Piece`]s: runs of the file's own lines, borrowed, between the few
/// lines that changed (`g K` for a group, a blank for what is not drawn),
/// which are kept in one buffer of their own. [`Statements::reader`] hands
/// the pieces to tobj in order; [`Statements::joined`] makes the one string
/// only where a fault has to be located.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Statements<'a> {
    /// The decoded file.
    source: &'a str,
    /// The lines that changed, each ending in `\n`, back to back.
    replaced: String,
    /// The text for tobj, in order: one line per line of the file.
    pieces: Vec<Piece>,
    /// The `mtllib` lines: what each names (the rest of the line).
    pub mtllibs: Vec<At<String>>,
    /// The `usemtl` lines: the name (trimmed) and the line.
    pub usemtls: Vec<At<String>>,
    /// The groups: model `K` from tobj is `groups[K]`.
    pub groups: Vec<Group>,
    /// Counts of the statements that were kept.
    pub counts: Counts,
}

/// A stretch of the text for tobj.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Piece {
    /// Lines of the file as they are (a range of [`Statements::source`]).
    Source(Range<usize>),
    /// Changed lines (a range of [`Statements::replaced`]).
    Replaced(Range<usize>),
}

/// A run of faces under one `o`/`g` name and one `usemtl`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Group {
    /// The `o` or `g` name in force (empty before the first).
    pub name: String,
    /// The index into [`Statements::usemtls`] of the `usemtl` in force.
    pub usemtl: Option<usize>,
}

/// How many of each statement a file has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// `v` lines.
    pub positions: usize,
    /// `vt` lines.
    pub tex_coords: usize,
    /// `vn` lines.
    pub normals: usize,
    /// `f` lines drawn (three or more corners).
    pub faces: usize,
    /// `o` and `g` lines.
    pub groups: usize,
    /// `l` lines (not drawn).
    pub polylines: usize,
    /// `p` lines (not drawn).
    pub points: usize,
}

/// Free-form geometry statements: curves and surfaces are not drawn.
const FREE_FORM: [&str; 16] = [
    "vp", "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv",
    "sp", "end", "con", "mg",
];

/// Render attributes a real-time renderer has no use for.
const RENDER_ATTRIBUTES: [&str; 10] = [
    "bevel",
    "c_interp",
    "d_interp",
    "lod",
    "usemap",
    "maplib",
    "shadow_obj",
    "trace_obj",
    "ctech",
    "stech",
];

/// Reads the statements of a decoded OBJ (`text`, lines ending in `\n` or
/// `\r\n`); `file` names it in warnings. `Err` is a line and its reason.
pub fn read_statements<'a>(
    file: &Path,
    text: &'a str,
    warnings: &mut Warnings,
) -> Result<Statements<'a>, (usize, String)> {
    let mut s = Statements {
        source: text,
        ..Statements::default()
    };
    let bytes = text.as_bytes();
    let clean = is_clean(bytes);
    // The start of the run of unchanged lines not yet made a piece.
    let mut run = 0;
    let mut start = 0;
    let mut line = 0;
    // One search for line ends over the whole text (it keeps its vector
    // state between lines, unlike a search started afresh on each).
    let mut line_ends = memchr::memchr_iter(b'\n', bytes);
    let mut end_of_line = || line_ends.next().unwrap_or(bytes.len());
    while start < bytes.len() {
        line += 1;
        let end = end_of_line();
        let next = (end + 1).min(bytes.len());
        // Most lines are plain geometry that goes through as it is: a look at
        // their first bytes (and, for a face, its indices) says so and counts
        // them, with nothing allocated.
        let line_bytes = &bytes[start..end];
        let plain = if clean {
            clean_geometry(line_bytes)
        } else {
            plain_geometry(line_bytes)
        };
        if let Some(kind) = plain {
            s.counts.add(kind);
            start = next;
            continue;
        }
        // Anything else takes the full path below (on `str`, every rule).
        // A trailing backslash joins the next line to this statement; the
        // lines it swallowed stay, blank, so that numbering holds.
        let first = text[start..end]
            .strip_suffix('\r')
            .unwrap_or(&text[start..end]);
        let mut statement = Cow::Borrowed(first);
        let mut after = next;
        let mut joined = 0;
        while statement.trim_end().ends_with('\\') && after < bytes.len() {
            let cut = statement.trim_end().len() - 1;
            let mut longer = statement[..cut].to_owned();
            longer.push(' ');
            let end = end_of_line();
            longer.push_str(
                text[after..end]
                    .strip_suffix('\r')
                    .unwrap_or(&text[after..end]),
            );
            statement = Cow::Owned(longer);
            after = (end + 1).min(bytes.len());
            joined += 1;
        }
        let kept = one_statement(file, line, &statement, &mut s, warnings)?;
        if joined == 0 && *kept == *first {
            // Unchanged after all (a `g`-free `s` line, say): part of the run.
            start = next;
            continue;
        }
        s.close_run(run..start);
        let from = s.replaced.len();
        s.replaced.push_str(&kept);
        s.replaced.push('\n');
        for _ in 0..joined {
            s.replaced.push('\n');
        }
        s.pieces.push(Piece::Replaced(from..s.replaced.len()));
        line += joined;
        start = after;
        run = after;
    }
    s.close_run(run..bytes.len());
    Ok(s)
}

/// Whether the whole text is printable ASCII, tabs and line ends, with no
/// `#` and no `\\`: then no line holds a comment, a continuation or
/// whitespace other than spaces and tabs, and [`clean_geometry`] decides a
/// line from its first bytes. One pass the compiler vectorises (no early
/// exit inside a block), about a millisecond for 5 MB.
fn is_clean(bytes: &[u8]) -> bool {
    bytes.chunks(4096).all(|block| {
        block.iter().fold(true, |ok, &b| {
            let printable = (0x20..0x7f).contains(&b) & (b != b'#') & (b != b'\\');
            ok & (printable | (b == b'\n') | (b == b'\r') | (b == b'\t'))
        })
    })
}

/// [`plain_geometry`] for a line of a text [`is_clean`] accepted: a `v`,
/// `vt` or `vn` line from its keyword alone, a face from its count of
/// corners and a look at each `0` in it. An index of 0 is a `0` after a
/// space, tab, `/` or sign; any such `0` sends the line the full way
/// (which also takes `05`, harmlessly).
fn clean_geometry(line: &[u8]) -> Option<Plain> {
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    match line {
        [b'v', b' ' | b'\t', ..] => Some(Plain::Position),
        [b'v', b't', b' ' | b'\t', ..] => Some(Plain::TexCoord),
        [b'v', b'n', b' ' | b'\t', ..] => Some(Plain::Normal),
        [b'f', b' ' | b'\t', corners @ ..] => {
            // One pass: count the corners, and stop at a `0` that starts an
            // index (after a space, tab, `/` or sign).
            let mut count = 0;
            let mut before = b' ';
            for &b in corners {
                let gap = |c: u8| c == b' ' || c == b'\t';
                if b == b'0' && (gap(before) || matches!(before, b'/' | b'+' | b'-')) {
                    return None;
                }
                count += usize::from(gap(before) && !gap(b));
                before = b;
            }
            (count >= 3).then_some(Plain::Face)
        }
        _ => None,
    }
}

/// The statements that [`plain_geometry`] recognises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Plain {
    Position,
    TexCoord,
    Normal,
    Face,
}

/// Whether a line is a `v`, `vt`, `vn` or `f` statement that goes to tobj
/// unchanged under every rule of [`one_statement`]: printable ASCII (so
/// ASCII whitespace is all the whitespace there is), no `#` or `\\`, a
/// face with three or more corners none of whose
/// indices is made only of zeros and signs. `None` sends the line the full
/// way, which decides it by those same rules; the fast path only ever says
/// yes where that way would keep the line as it is (a unit test runs both).
fn plain_geometry(line: &[u8]) -> Option<Plain> {
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    let mut i = line.iter().position(|&b| b != b' ' && b != b'\t')?;
    let keyword_start = i;
    while i < line.len() && line[i] != b' ' && line[i] != b'\t' {
        i += 1;
    }
    let kind = match &line[keyword_start..i] {
        b"v" => Plain::Position,
        b"vt" => Plain::TexCoord,
        b"vn" => Plain::Normal,
        b"f" => Plain::Face,
        _ => return None,
    };
    let face = kind == Plain::Face;
    let mut tokens = 0;
    let mut in_token = false;
    // The current index of a face corner: its length and whether every byte
    // so far is `0`, `+` or `-` (a candidate for index 0).
    let mut part = 0;
    let mut zero_like = true;
    for &b in &line[i..] {
        match b {
            b' ' | b'\t' => {
                if face && part > 0 && zero_like {
                    return None;
                }
                in_token = false;
                part = 0;
                zero_like = true;
            }
            b'/' if face => {
                if part > 0 && zero_like {
                    return None;
                }
                part = 0;
                zero_like = true;
            }
            b'#' | b'\\' => return None,
            0x21..=0x7e => {
                if !in_token {
                    tokens += 1;
                    in_token = true;
                }
                part += 1;
                zero_like &= matches!(b, b'0' | b'+' | b'-');
            }
            _ => return None,
        }
    }
    if face && part > 0 && zero_like {
        return None;
    }
    match kind {
        Plain::Face if tokens < 3 => None,
        _ => Some(kind),
    }
}

impl Counts {
    fn add(&mut self, kind: Plain) {
        match kind {
            Plain::Position => self.positions += 1,
            Plain::TexCoord => self.tex_coords += 1,
            Plain::Normal => self.normals += 1,
            Plain::Face => self.faces += 1,
        }
    }
}

/// One statement: what tobj should see on its line.
fn one_statement<'a>(
    file: &Path,
    line: usize,
    statement: &'a str,
    s: &mut Statements,
    warnings: &mut Warnings,
) -> Result<Cow<'a, str>, (usize, String)> {
    let mut content = statement.trim();
    let keyword = content.split(char::is_whitespace).next().unwrap_or("");
    // A comment after the numbers of a geometry statement (`v 1 2 3 # top`)
    // is cut off, as other readers do; tobj would read its words as values.
    // Names (`g`, `usemtl`, `mtllib`) keep a `#`, which may be part of them.
    if matches!(keyword, "v" | "vt" | "vn" | "f" | "l" | "p" | "s") {
        content = content.split('#').next().unwrap_or("").trim_end();
    }
    let (keyword, rest) = content
        .split_once(char::is_whitespace)
        .map_or((content, ""), |(k, r)| (k, r.trim()));
    let mut warn = |message: String| warnings.push(file, Some(line), message);
    match keyword {
        "" => Ok(Cow::Borrowed("")),
        k if k.starts_with('#') => Ok(Cow::Borrowed("")),
        // Vertex colours (`v x y z r g b`) are warned of once tobj has read
        // them ([`Statements::coloured_vertex_lines`]), so that no `v` line
        // needs its numbers counted here.
        "v" => {
            s.counts.positions += 1;
            Ok(Cow::Borrowed(content))
        }
        "vt" => {
            s.counts.tex_coords += 1;
            Ok(Cow::Borrowed(content))
        }
        "vn" => {
            s.counts.normals += 1;
            Ok(Cow::Borrowed(content))
        }
        "f" => face(content, rest, line, s, &mut warn),
        "o" | "g" => {
            s.counts.groups += 1;
            let usemtl = s.groups.last().and_then(|g| g.usemtl);
            Ok(Cow::Owned(s.new_group(rest.to_owned(), usemtl)))
        }
        "s" => Ok(Cow::Borrowed(content)),
        "l" => {
            s.counts.polylines += 1;
            warn("`l` (a polyline) is not drawn; ignored".into());
            Ok(Cow::Borrowed(""))
        }
        "p" => {
            s.counts.points += 1;
            warn("`p` (points) is not drawn; ignored".into());
            Ok(Cow::Borrowed(""))
        }
        "mtllib" => {
            s.mtllibs.push(At {
                value: rest.to_owned(),
                line,
            });
            Ok(Cow::Borrowed(""))
        }
        "usemtl" => {
            s.usemtls.push(At {
                value: rest.to_owned(),
                line,
            });
            let name = s.groups.last().map(|g| g.name.clone()).unwrap_or_default();
            Ok(Cow::Owned(s.new_group(name, Some(s.usemtls.len() - 1))))
        }
        k if FREE_FORM.contains(&k) => {
            warn(format!("free-form geometry (`{k}`) is not drawn; ignored"));
            Ok(Cow::Borrowed(""))
        }
        k if RENDER_ATTRIBUTES.contains(&k) => {
            warn(format!(
                "`{k}` (a render attribute) is not supported; ignored"
            ));
            Ok(Cow::Borrowed(""))
        }
        k => {
            warn(format!("unknown statement `{k}`; ignored"));
            Ok(Cow::Borrowed(""))
        }
    }
}

/// An `f` line (`content`, its corners `rest`): dropped if it has fewer
/// than three corners; a 0 index is an error for `v` and a warning for `vt`
/// and `vn`.
fn face<'a>(
    content: &'a str,
    rest: &str,
    line: usize,
    s: &mut Statements,
    warn: &mut impl FnMut(String),
) -> Result<Cow<'a, str>, (usize, String)> {
    let count = rest.split_whitespace().count();
    if count < 3 {
        warn(format!(
            "a face with {count} corner(s) is not a polygon; dropped"
        ));
        return Ok(Cow::Borrowed(""));
    }
    for (k, corner) in rest.split_whitespace().enumerate() {
        for (slot, part) in corner.split('/').enumerate().take(3) {
            // Only a part made of zeros and signs can be 0; the rest are
            // left to tobj's parse (a cheap test on every corner of a big file).
            let maybe_zero =
                !part.is_empty() && part.bytes().all(|b| matches!(b, b'0' | b'+' | b'-'));
            if !maybe_zero || part.parse::<i64>() != Ok(0) {
                continue;
            }
            let attribute = ["v", "vt", "vn"][slot];
            if slot == 0 {
                return Err((
                    line,
                    format!(
                        "corner {} (`{corner}`): `v` index 0 does not exist (OBJ counts from 1)",
                        k + 1
                    ),
                ));
            }
            warn(format!(
                "`{attribute}` index 0 does not exist (OBJ counts from 1); that corner has no `{attribute}`"
            ));
        }
    }
    s.counts.faces += 1;
    Ok(Cow::Borrowed(content))
}

impl<'a> Statements<'a> {
    /// Starts group K and returns its line for tobj, `g K`.
    fn new_group(&mut self, name: String, usemtl: Option<usize>) -> String {
        self.groups.push(Group { name, usemtl });
        format!("g {}", self.groups.len() - 1)
    }

    /// The group a tobj model belongs to, by the name tobj gave it (`K`, or
    /// its own name for faces before any group line).
    #[must_use]
    pub fn group_of(&self, model_name: &str) -> Option<&Group> {
        model_name
            .parse::<usize>()
            .ok()
            .and_then(|k| self.groups.get(k))
    }

    /// Ends the current run of unchanged lines (if it holds any).
    fn close_run(&mut self, run: Range<usize>) {
        if !run.is_empty() {
            self.pieces.push(Piece::Source(run));
        }
    }

    /// The text for tobj, piece by piece, as a reader: nothing is copied.
    #[must_use]
    pub fn reader(&self) -> PiecesReader<'_> {
        PiecesReader {
            statements: self,
            piece: 0,
            offset: 0,
        }
    }

    /// The lines of the `v` statements with six numbers (vertex colours), for
    /// the warning: looked for only when tobj found colours, since a clean
    /// `v` line is passed on from its keyword alone.
    #[must_use]
    pub fn coloured_vertex_lines(&self) -> Vec<usize> {
        self.source
            .lines()
            .enumerate()
            .filter(|(_, l)| {
                let mut words = l.split('#').next().unwrap_or("").split_whitespace();
                words.next() == Some("v") && words.count() == 6
            })
            .map(|(k, _)| k + 1)
            .collect()
    }

    /// How many of the file's lines tobj sees changed (blanked, or made `g K`).
    #[must_use]
    pub fn changed_lines(&self) -> usize {
        memchr::memchr_iter(b'\n', self.replaced.as_bytes()).count()
    }

    /// The text for tobj as one string: one line per line of the file. Made
    /// only where it is needed whole (to locate a fault after tobj failed).
    #[must_use]
    pub fn joined(&self) -> String {
        let mut text = String::with_capacity(self.source.len() + 1);
        for piece in &self.pieces {
            text.push_str(self.piece_text(piece));
        }
        text
    }

    fn piece_text(&self, piece: &Piece) -> &str {
        match piece {
            Piece::Source(r) => &self.source[r.clone()],
            Piece::Replaced(r) => &self.replaced[r.clone()],
        }
    }
}

/// [`Statements::reader`]: the pieces in order, as one stream of bytes.
pub struct PiecesReader<'s> {
    statements: &'s Statements<'s>,
    piece: usize,
    /// Bytes of the current piece already consumed.
    offset: usize,
}

impl std::io::Read for PiecesReader<'_> {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        use std::io::BufRead;
        let available = self.fill_buf()?;
        let n = available.len().min(out.len());
        out[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl std::io::BufRead for PiecesReader<'_> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        let pieces = &self.statements.pieces;
        while let Some(piece) = pieces.get(self.piece) {
            let text = self.statements.piece_text(piece).as_bytes();
            if self.offset < text.len() {
                return Ok(&text[self.offset..]);
            }
            self.piece += 1;
            self.offset = 0;
        }
        Ok(&[])
    }

    fn consume(&mut self, amount: usize) {
        self.offset += amount;
    }
}

#[cfg(test)]
mod tests;
