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
use std::path::Path;

use super::mtl::At;
use crate::warning::Warnings;

/// What the statements pass found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Statements {
    /// The text tobj should see: one line per line of the file.
    text: String,
    /// The `mtllib` lines: what each names (the rest of the line).
    pub mtllibs: Vec<At<String>>,
    /// The `usemtl` lines: the name (trimmed) and the line.
    pub usemtls: Vec<At<String>>,
    /// The groups: model `K` from tobj is `groups[K]`.
    pub groups: Vec<Group>,
    /// Counts of the statements that were kept.
    pub counts: Counts,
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

/// Reads the statements of a decoded OBJ (`text`, one `\n` per line);
/// `file` names it in warnings. `Err` is a line and its reason.
pub fn read_statements(
    file: &Path,
    text: &str,
    warnings: &mut Warnings,
) -> Result<Statements, (usize, String)> {
    let mut s = Statements {
        text: String::with_capacity(text.len() + 1),
        ..Statements::default()
    };
    let mut raw = text.lines().enumerate().peekable();
    while let Some((index, first)) = raw.next() {
        let line = index + 1;
        // A trailing backslash joins the next line to this statement; the
        // lines it swallowed stay, blank, so that numbering holds.
        let mut statement = std::borrow::Cow::Borrowed(first);
        let mut joined = 0;
        while statement.trim_end().ends_with('\\') && raw.peek().is_some() {
            let cut = statement.trim_end().len() - 1;
            let mut longer = statement[..cut].to_owned();
            longer.push(' ');
            if let Some((_, next)) = raw.next() {
                longer.push_str(next);
            }
            statement = std::borrow::Cow::Owned(longer);
            joined += 1;
        }
        let kept = one_statement(file, line, &statement, &mut s, warnings)?;
        s.text.push_str(&kept);
        s.text.push('\n');
        for _ in 0..joined {
            s.text.push('\n');
        }
    }
    Ok(s)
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
        "v" => {
            s.counts.positions += 1;
            if rest.split_whitespace().count() == 6 {
                warn("vertex colours (`v x y z r g b`) are not drawn; ignored".into());
            }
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

impl Statements {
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

    /// The text for tobj: one line per line of the file.
    #[must_use]
    pub fn text(&self) -> &str {
        &self.text
    }
}
