//! The MTL reader: the materials an OBJ's `mtllib` names, read line by line
//! so that every warning and error names its line.
//!
//! tobj has an MTL parser, but it keeps no line numbers (every warning here
//! names one) and panics on a colour with fewer than three numbers, which the
//! MTL format allows (`Ks 0` is grey, r = g = b). This reader takes the
//! statements the renderer draws and says what it drops:
//!
//! | statement | what happens |
//! |---|---|
//! | `newmtl NAME` | starts a material; the name may hold spaces, or be empty |
//! | `Ka` `Kd` `Ks` `Ke` `r [g b]` | the colour; one number is grey |
//! | `Ns s` | the shininess (the model clamps it to its range, with a warning) |
//! | `illum n` | 0 constant colour, 1 no highlight, 2 highlight; 3–10 (ray tracing) drawn as 2, with a warning |
//! | `map_Kd [options] FILE` | the diffuse texture; `-clamp on` clamps, other options are ignored with a warning |
//! | `d`, `Tr` | opaque is drawn; a transparent value warns (not drawn) |
//! | `Ni`, `Tf`, `sharpness` | accepted without effect: they act only through transparency or reflection |
//! | other maps, PBR terms | not drawn, with a warning |
//! | anything else | an unknown statement: ignored, with a warning |
//!
//! The reader reports what the file says, each value with its line; the
//! model decides what a value may be (`model::scene_file`).

use std::path::{Path, PathBuf};

use crate::warning::Warnings;

/// A value from a file and the 1-based line it is on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct At<T> {
    /// The value as written.
    pub value: T,
    /// Its line.
    pub line: usize,
}

/// A `map_Kd`: the file (found as `mesh/file_lookup.rs` says) and how to wrap.
#[derive(Clone, Debug, PartialEq)]
pub struct MtlTexture {
    /// The image file.
    pub path: PathBuf,
    /// The `map_Kd` line.
    pub line: usize,
    /// `-clamp on`: clamp to the edge instead of repeating.
    pub clamp: bool,
}

/// A material from an MTL file; what the file leaves out is `None`.
#[derive(Clone, Debug, PartialEq)]
pub struct MtlMaterial {
    /// `newmtl` name (may be empty: Blender writes `newmtl ` for an unnamed one).
    pub name: String,
    /// The MTL file it came from.
    pub file: PathBuf,
    /// The `newmtl` line.
    pub line: usize,
    /// `Ka`.
    pub ambient: Option<At<[f32; 3]>>,
    /// `Kd`.
    pub diffuse: Option<At<[f32; 3]>>,
    /// `Ks`.
    pub specular: Option<At<[f32; 3]>>,
    /// `Ke`.
    pub emission: Option<At<[f32; 3]>>,
    /// `Ns`.
    pub shininess: Option<At<f32>>,
    /// `illum` (0, 1 or 2 after the reader's repair).
    pub illum: Option<At<u32>>,
    /// `map_Kd`, if its file was found (a missing one is a warning).
    pub diffuse_texture: Option<MtlTexture>,
}

/// An MTL error: its line and why.
pub type MtlError = (usize, String);

/// Reads the materials of one MTL file's text (already decoded);
/// `file` names it in warnings, and its folder anchors `map_Kd` files.
pub fn parse_mtl(
    file: &Path,
    text: &str,
    warnings: &mut Warnings,
) -> Result<Vec<MtlMaterial>, MtlError> {
    let folder = file.parent().unwrap_or(Path::new(""));
    let mut materials: Vec<MtlMaterial> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.trim();
        let (keyword, rest) = content
            .split_once(char::is_whitespace)
            .map_or((content, ""), |(k, r)| (k, r.trim()));
        if keyword.is_empty() || keyword.starts_with('#') {
            continue;
        }
        if keyword == "newmtl" {
            if let Some(earlier) = materials.iter().find(|m| m.name == rest) {
                warnings.push(
                    file,
                    Some(line),
                    format!(
                        "material {rest:?} is defined again (first at line {}); the later definition is used",
                        earlier.line
                    ),
                );
            }
            materials.push(MtlMaterial {
                name: rest.to_owned(),
                file: file.to_path_buf(),
                line,
                ambient: None,
                diffuse: None,
                specular: None,
                emission: None,
                shininess: None,
                illum: None,
                diffuse_texture: None,
            });
            continue;
        }
        let Some(material) = materials.last_mut() else {
            warnings.push(
                file,
                Some(line),
                format!("`{keyword}` before any `newmtl`; ignored"),
            );
            continue;
        };
        statement(folder, file, line, keyword, rest, material, warnings)?;
    }
    Ok(materials)
}

/// One statement inside a material.
fn statement(
    folder: &Path,
    file: &Path,
    line: usize,
    keyword: &str,
    rest: &str,
    m: &mut MtlMaterial,
    warnings: &mut Warnings,
) -> Result<(), MtlError> {
    fn at<T>(value: T, line: usize) -> At<T> {
        At { value, line }
    }
    match keyword {
        "Ka" => m.ambient = Some(at(colour(keyword, rest).map_err(|e| (line, e))?, line)),
        "Kd" => m.diffuse = Some(at(colour(keyword, rest).map_err(|e| (line, e))?, line)),
        "Ks" => m.specular = Some(at(colour(keyword, rest).map_err(|e| (line, e))?, line)),
        "Ke" => m.emission = Some(at(colour(keyword, rest).map_err(|e| (line, e))?, line)),
        "Ns" => m.shininess = Some(at(number(keyword, rest).map_err(|e| (line, e))?, line)),
        "illum" => {
            let n: u32 = rest
                .split_whitespace()
                .next()
                .and_then(|w| w.parse().ok())
                .filter(|&n| n <= 10)
                .ok_or_else(|| {
                    (
                        line,
                        format!("`illum` needs a model number 0..=10, not {rest:?}"),
                    )
                })?;
            if n > 2 {
                warnings.push(
                    file,
                    Some(line),
                    format!("illum {n} (ray-traced reflection or refraction) is drawn as illum 2"),
                );
            }
            m.illum = Some(at(n.min(2), line));
        }
        "d" | "Tr" => {
            let value = number(keyword, rest).map_err(|e| (line, e))?;
            let opacity = if keyword == "d" { value } else { 1.0 - value };
            if opacity < 1.0 {
                warnings.push(
                    file,
                    Some(line),
                    format!(
                        "`{keyword} {value}`: transparency is not drawn; the material is opaque"
                    ),
                );
            }
        }
        "Ni" | "Tf" | "sharpness" => {}
        "map_Kd" => m.diffuse_texture = texture(folder, file, line, rest, warnings),
        "map_Ka" | "map_Ks" | "map_Ns" | "map_d" | "map_Ke" | "map_Bump" | "map_bump" | "bump"
        | "disp" | "decal" | "refl" | "norm" | "map_Pr" | "map_Pm" | "map_Ps" | "map_Px" => {
            warnings.push(
                file,
                Some(line),
                format!("`{keyword}` maps are not drawn (only `map_Kd`); ignored"),
            );
        }
        "Pr" | "Pm" | "Ps" | "Pc" | "Pcr" | "aniso" | "anisor" => warnings.push(
            file,
            Some(line),
            format!("`{keyword}` (a physically based term) is not part of the model; ignored"),
        ),
        _ => warnings.push(
            file,
            Some(line),
            format!("unknown statement `{keyword}`; ignored"),
        ),
    }
    Ok(())
}

/// `r [g b]`: one number is grey (r = g = b), as the MTL format says.
fn colour(keyword: &str, rest: &str) -> Result<[f32; 3], String> {
    let words: Vec<&str> = rest.split_whitespace().collect();
    if matches!(words.first(), Some(&("spectral" | "xyz"))) {
        return Err(format!(
            "`{keyword} {}` colours are not supported: give r g b",
            words[0]
        ));
    }
    let values: Option<Vec<f32>> = words.iter().map(|w| parse_finite(w)).collect();
    match values.as_deref() {
        Some(&[grey]) => Ok([grey; 3]),
        Some(&[r, g, b]) => Ok([r, g, b]),
        _ => Err(format!(
            "`{keyword}` needs three finite numbers r g b (or one, for grey), not {rest:?}"
        )),
    }
}

/// One finite number (words after it are ignored, as other readers do).
fn number(keyword: &str, rest: &str) -> Result<f32, String> {
    rest.split_whitespace()
        .next()
        .and_then(parse_finite)
        .ok_or_else(|| format!("`{keyword}` needs a finite number, not {rest:?}"))
}

fn parse_finite(word: &str) -> Option<f32> {
    word.parse::<f32>().ok().filter(|x| x.is_finite())
}

/// The options a `map_` statement may have before its file, and how many
/// values each takes (`-o`, `-s`, `-t` take one to three numbers).
fn option_arity(option: &str) -> Option<(usize, usize)> {
    match option {
        "-blendu" | "-blendv" | "-bm" | "-boost" | "-cc" | "-clamp" | "-imfchan" | "-texres" => {
            Some((1, 1))
        }
        "-mm" => Some((2, 2)),
        "-o" | "-s" | "-t" => Some((1, 3)),
        _ => None,
    }
}

/// A `map_Kd` line: its options, then the file (which may hold spaces).
fn texture(
    folder: &Path,
    file: &Path,
    line: usize,
    rest: &str,
    warnings: &mut Warnings,
) -> Option<MtlTexture> {
    let mut clamp = false;
    let mut rest = rest.trim_start();
    while let Some((option, after)) = rest
        .split_once(char::is_whitespace)
        .filter(|(o, _)| o.starts_with('-'))
    {
        let Some((least, most)) = option_arity(option) else {
            break;
        };
        let mut after = after.trim_start();
        let mut values = Vec::new();
        while values.len() < most {
            let (word, next) = after.split_once(char::is_whitespace).unwrap_or((after, ""));
            let takes = if least == most || values.len() < least {
                !word.is_empty()
            } else {
                word.parse::<f32>().is_ok()
            };
            if !takes {
                break;
            }
            values.push(word);
            after = next.trim_start();
        }
        if option == "-clamp" {
            clamp = values.first() == Some(&"on");
        } else {
            warnings.push(
                file,
                Some(line),
                format!("`map_Kd {option}` is not supported; the option is ignored"),
            );
        }
        rest = after;
    }
    match super::file_lookup::find(folder, rest) {
        Ok(found) => {
            if let Some(guess) = found.guess {
                warnings.push(file, Some(line), format!("map_Kd: {guess}"));
            }
            Some(MtlTexture {
                path: found.path,
                line,
                clamp,
            })
        }
        Err(why) => {
            warnings.push(
                file,
                Some(line),
                format!("map_Kd {rest:?}: {why}; drawn untextured"),
            );
            None
        }
    }
}
