//! A scene file's `[[light]]` tables: each read into a [`Light`], checked,
//! and warned of the keys its kind ignores (each at its own line).

use glam::{DVec3, DVec4};
use toml::Spanned;

use super::desc::{LightDesc, SpaceDesc};
use super::{key_line, Source};
use crate::error::Result;
use crate::model::params::{Light, MAX_LIGHTS};
use crate::warning::Warnings;

/// The `[[light]]`s, each checked, then their number; keys that change
/// nothing, and a scene without a light, go into `warnings`.
pub(super) fn lights(
    source: &Source,
    descs: &[Spanned<LightDesc>],
    warnings: &mut Warnings,
) -> Result<Vec<Light>> {
    if descs.is_empty() {
        // Ambient, diffuse and specular are all per light (as OpenGL's
        // GL_LIGHTi), so the image holds the background and emission only.
        warnings.push(
            source.path,
            None,
            "no [[light]]: only emission is drawn (ambient, diffuse and specular come from lights)",
        );
    }
    let mut lights = Vec::with_capacity(descs.len());
    for (i, l) in descs.iter().enumerate() {
        let line = source.line(l);
        let light = light(l.get_ref())
            .map_err(|reason| source.error(line, format!("light {}: {reason}", i + 1)))?;
        light
            .validate(&format!("light {}", i + 1))
            .map_err(source.at_line(line))?;
        unused_light_keys(source, i, l, &light, warnings);
        lights.push(light);
    }
    if lights.len() > MAX_LIGHTS {
        let line = descs.get(MAX_LIGHTS).and_then(|l| source.line(l));
        return Err(source.error(
            line,
            format!(
                "{} lights; at most {} are supported",
                lights.len(),
                MAX_LIGHTS
            ),
        ));
    }
    Ok(lights)
}

/// Warns of the keys of light `i` (read as `light`) that its kind ignores,
/// each at its own line where the table is written out: `attenuation` on a
/// directional light (no distance: `att = power`), `spot_direction` and
/// `spot_exponent` without a cone (`spot_cutoff` 180), and a cone on a
/// directional light, which OpenGL allows but which is one constant factor
/// over the whole scene, since the light comes from one direction.
fn unused_light_keys(
    source: &Source,
    i: usize,
    desc: &Spanned<LightDesc>,
    light: &Light,
    warnings: &mut Warnings,
) {
    let table = source.line(desc);
    let d = desc.get_ref();
    let kind = light.kind();
    let (directional, cone) = (!kind.positional(), kind.cone());
    let mut warn = |key: &str, why: String| {
        let line = table.and_then(|t| key_line(source.text, t, key)).or(table);
        warnings.push(source.path, line, format!("light {}: `{key}` {why}", i + 1));
    };
    if directional && d.attenuation.is_some() {
        warn(
            "attenuation",
            "is ignored: a directional light (position w = 0) has no distance, its attenuation is `power` alone".into(),
        );
    }
    if !cone {
        for (key, given) in [
            ("spot_direction", d.spot_direction.is_some()),
            ("spot_exponent", d.spot_exponent.is_some()),
        ] {
            if given {
                warn(
                    key,
                    "is ignored: the light has no cone (spot_cutoff is 180)".into(),
                );
            }
        }
    } else if directional {
        warn(
            "spot_cutoff",
            "on a directional light (position w = 0): the cone is tested against the one direction the light comes from, so the whole scene is lit with one spot factor (or not at all), not a cone".into(),
        );
    }
}

/// One `[[light]]`; what it leaves out is [`Light::lecture`]'s. Its kind
/// ([`Light::kind`]) follows from the values, checked by [`Light::validate`].
fn light(d: &LightDesc) -> std::result::Result<Light, String> {
    let lecture = Light::lecture();
    let position = match d.position.as_deref() {
        None => lecture.position,
        Some(&[x, y, z]) => DVec4::new(x, y, z, 1.0),
        Some(&[x, y, z, w]) => DVec4::new(x, y, z, w),
        Some(other) => {
            return Err(format!(
                "position needs 3 or 4 numbers, got {}",
                other.len()
            ))
        }
    };
    let color = d.color.map(DVec3::from);
    let pick =
        |own: Option<[f64; 3]>, default: DVec3| own.map(DVec3::from).or(color).unwrap_or(default);
    Ok(Light {
        position,
        space: d.space.unwrap_or(SpaceDesc::View).into(),
        ambient: pick(d.ambient, lecture.ambient),
        diffuse: pick(d.diffuse, lecture.diffuse),
        specular: pick(d.specular, lecture.specular),
        power: d.power.unwrap_or(lecture.power),
        attenuation: d.attenuation.map_or(lecture.attenuation, DVec3::from),
        spot_direction: d.spot_direction.map_or(lecture.spot_direction, DVec3::from),
        spot_cutoff_degrees: d.spot_cutoff.unwrap_or(lecture.spot_cutoff_degrees),
        spot_exponent: d.spot_exponent.unwrap_or(lecture.spot_exponent),
    })
}
