//! The mutation operators, on tokens ([`super::tokens`]): each proposes
//! replacing one token's text by another, the way cargo-mutants, Mull and
//! PIT change one operator, constant or call at a time.
//!
//! | operator | what it writes |
//! |---|---|
//! | arithmetic | `+` ↔ `-`, `*` ↔ `/`, and the compound `+=` ↔ `-=`, `*=` ↔ `/=` |
//! | relational, logical | `<` ↔ `<=`, `>` ↔ `>=`, `<` ↔ `>`, `==` ↔ `!=`, `&&` ↔ `||` |
//! | constant | a float literal × 1.05 and × 0.95; `0.0` ↔ `1.0`; a small integer ± 1 |
//! | function | `normalize`, `abs`, `sqrt` removed (the argument kept); `max` ↔ `min`; `inversesqrt` → `sqrt` |
//! | member | a light's or material's `ambient`, `diffuse`, `specular`, `emission` for another; `.x` ↔ `.y`, `.z`/`.w` → `.x`; a longer swizzle reversed |
//! | unary minus | `-` inserted before the operand of `=`, `return` and `(` |
//!
//! The `layout(…)` qualifiers are left alone: a changed binding or location
//! breaks the pipeline, not the lighting, and would kill the mutant for the
//! wrong reason. So is the whole declaration of a specialization constant
//! (`layout(constant_id = N) const int NAME = -1;`): every pipeline sets it,
//! so its default never reaches a pixel.

use super::tokens::{Kind, Token};

/// One proposed change of one token.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edit {
    /// The token's line.
    pub line: usize,
    /// The byte range replaced.
    pub start: usize,
    /// One past its end.
    pub end: usize,
    /// What goes there.
    pub replacement: String,
    /// The mutation, in words.
    pub description: String,
}

/// The members a block's light and material have, which a port may mix up.
const TERMS: [&str; 4] = ["ambient", "diffuse", "specular", "emission"];

/// Every edit the operators propose for `tokens`.
#[must_use]
pub fn edits(tokens: &[Token]) -> Vec<Edit> {
    let mut out = Vec::new();
    let mut layout_depth: Option<usize> = None;
    let mut depth = 0usize;
    let mut to_semicolon = false;
    for (i, t) in tokens.iter().enumerate() {
        if to_semicolon {
            match t.text.as_str() {
                "(" => depth += 1,
                ")" => depth = depth.saturating_sub(1),
                _ => {}
            }
            to_semicolon = t.text != ";";
            continue;
        }
        if layout_depth.is_some() && t.text == "constant_id" {
            to_semicolon = true;
            layout_depth = None;
            continue;
        }
        // Skip layout(...) qualifiers.
        match t.text.as_str() {
            "(" => depth += 1,
            ")" => {
                depth = depth.saturating_sub(1);
                if layout_depth == Some(depth) {
                    layout_depth = None;
                    continue;
                }
            }
            _ => {}
        }
        if t.text == "layout" {
            layout_depth = Some(depth);
        }
        if layout_depth.is_some() {
            continue;
        }
        let prev = i.checked_sub(1).map(|k| tokens[k].text.as_str());
        let next = tokens.get(i + 1).map(|n| n.text.as_str());
        let replace = |to: &str, description: String| Edit {
            line: t.line,
            start: t.start,
            end: t.end,
            replacement: to.to_string(),
            description,
        };
        let swap = |to: &str| replace(to, format!("`{}` → `{to}`", t.text));
        match t.kind {
            Kind::Symbol => {
                let to: &[&str] = match t.text.as_str() {
                    "+" => &["-"],
                    "-" => &["+"],
                    "*" => &["/"],
                    "/" => &["*"],
                    "+=" => &["-="],
                    "-=" => &["+="],
                    "*=" => &["/="],
                    "/=" => &["*="],
                    "<" => &["<=", ">"],
                    "<=" => &["<"],
                    ">" => &[">=", "<"],
                    ">=" => &[">"],
                    "==" => &["!="],
                    "!=" => &["=="],
                    "&&" => &["||"],
                    "||" => &["&&"],
                    _ => &[],
                };
                out.extend(to.iter().map(|to| swap(to)));
            }
            Kind::Number => out.extend(constant(t, &swap)),
            Kind::Ident => {
                if prev == Some(".") {
                    out.extend(member(t, &swap));
                    continue;
                }
                if next == Some("(") {
                    match t.text.as_str() {
                        "normalize" | "abs" | "sqrt" => {
                            out.push(replace("", format!("`{}(…)` → `(…)`", t.text)))
                        }
                        "max" => out.push(swap("min")),
                        "min" => out.push(swap("max")),
                        "inversesqrt" => out.push(swap("sqrt")),
                        _ => {}
                    }
                }
                if matches!(prev, Some("=" | "return" | "(")) && !is_keyword(&t.text) {
                    out.push(replace(
                        &format!("-{}", t.text),
                        format!("`-` inserted before `{}`", t.text),
                    ));
                }
            }
        }
    }
    out
}

/// The constant perturbations of a number literal.
fn constant(t: &Token, swap: &dyn Fn(&str) -> Edit) -> Vec<Edit> {
    let text = t.text.trim_end_matches(['f', 'F', 'u', 'U']);
    let is_float = text.contains(['.', 'e', 'E']);
    let mut out = Vec::new();
    if is_float {
        let Ok(v) = text.parse::<f64>() else {
            return out;
        };
        match v {
            0.0 => out.push(swap("1.0")),
            1.0 => out.push(swap("0.0")),
            _ => {}
        }
        if v != 0.0 {
            for factor in [1.05, 0.95] {
                out.push(swap(&format_float(v * factor)));
            }
        }
    } else if let Ok(v) = text.parse::<i64>() {
        if (0..=4).contains(&v) {
            out.push(swap(&(v + 1).to_string()));
            if v > 0 {
                out.push(swap(&(v - 1).to_string()));
            }
        }
    }
    out
}

/// A float as a GLSL literal (always with a point).
fn format_float(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains(['.', 'e']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// The member mix-ups of `.name`.
fn member(t: &Token, swap: &dyn Fn(&str) -> Edit) -> Vec<Edit> {
    if TERMS.contains(&t.text.as_str()) {
        return TERMS
            .iter()
            .filter(|m| **m != t.text)
            .map(|m| swap(m))
            .collect();
    }
    let swizzle = !t.text.is_empty() && t.text.chars().all(|c| "xyzw".contains(c));
    if !swizzle {
        return Vec::new();
    }
    match t.text.as_str() {
        "x" => vec![swap("y")],
        "y" => vec![swap("x")],
        "z" | "w" => vec![swap("x")],
        s => {
            let reversed: String = s.chars().rev().collect();
            if reversed == s {
                Vec::new()
            } else {
                vec![swap(&reversed)]
            }
        }
    }
}

/// Whether `name` is a GLSL keyword a minus cannot precede.
fn is_keyword(name: &str) -> bool {
    matches!(
        name,
        "if" | "else"
            | "for"
            | "while"
            | "return"
            | "const"
            | "in"
            | "out"
            | "inout"
            | "uniform"
            | "flat"
            | "true"
            | "false"
            | "void"
            | "bool"
            | "int"
            | "float"
    )
}

#[cfg(test)]
mod tests {
    use super::super::tokens::active_tokens;
    use super::*;

    fn described(src: &str) -> Vec<String> {
        edits(&active_tokens(src))
            .into_iter()
            .map(|e| e.description)
            .collect()
    }

    #[test]
    fn each_operator_proposes_its_edits() {
        let d = described("x = max(a.diffuse, 0.5) * b.xy;\n");
        for want in [
            "`-` inserted before `max`",
            "`max` → `min`",
            "`diffuse` → `ambient`",
            "`diffuse` → `specular`",
            "`0.5` → `0.525`",
            "`0.5` → `0.475`",
            "`*` → `/`",
            "`xy` → `yx`",
        ] {
            assert!(d.iter().any(|s| s == want), "{want} missing from {d:?}");
        }
    }

    #[test]
    fn layout_qualifiers_are_left_alone() {
        let d = described(
            "layout(location = 0) in vec3 n;\nlayout(set = 1, binding = 0) uniform sampler2D t;\n\
             layout(constant_id = 2) const int TRANSFER = -1;\n",
        );
        assert!(d.is_empty(), "{d:?}");
        // And what follows them is mutated again.
        let d = described("layout(constant_id = 2) const int T = -1;\nx = a + b;\n");
        assert_eq!(d, ["`-` inserted before `a`", "`+` → `-`"]);
    }

    #[test]
    fn an_edit_replaces_exactly_its_token() {
        let src = "a = b + 1.0;\n";
        let e = edits(&active_tokens(src));
        let plus = e.iter().find(|e| e.description == "`+` → `-`").expect("+");
        let mut mutated = src.to_string();
        mutated.replace_range(plus.start..plus.end, &plus.replacement);
        assert_eq!(mutated, "a = b - 1.0;\n");
    }
}
