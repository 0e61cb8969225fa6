//! `phongvk render SCENE` with flags beside the scene file: each flag either
//! overrides the scene's value or is refused, never ignored.
//!
//! A scene file says everything about the image; the flags of a render
//! without one build a scene of their own (the lecture's light and
//! material, one mesh). Beside a scene file, the flags that name a value
//! the file has too — the image's size, the camera, the clear colour, the
//! shading and specular mode of every object — override it; the flags that
//! build the file-less scene (the mesh, its transform, the lecture's light,
//! material and gamma) have no value to override and are refused, naming
//! where the scene keeps that value.
//!
//! One override sets another value aside: `--alpha coverage` makes the
//! background transparent, so a scene's background colour is not drawn;
//! [`apply`] says so (a warning, an error with `--strict`), never silently.
//! `--background` beside a scene whose alpha is coverage would be dropped
//! the same way, and is refused.

use glam::DVec3;

use phongvk::lecture::lighting::Mode;
use phongvk::model::alpha::Alpha;
use phongvk::model::params::{Shading, Transfer};
use phongvk::model::scene::ModelScene;

use super::args::{ModeArg, RenderArgs, ShadingArg, TransferArg};

/// The flags that override a scene file's value, by their clap ids, with
/// what they set (for `--help` and the messages).
pub const OVERRIDES: &[(&str, &str)] = &[
    ("width", "[output] width"),
    ("height", "[output] height"),
    ("eye", "[camera] eye"),
    ("target", "[camera] target"),
    ("up", "[camera] up"),
    ("fov_y", "[camera] fov_y"),
    ("near", "[camera] near"),
    ("far", "[camera] far"),
    ("background", "[output] background"),
    ("shading", "every object's shading"),
    ("mode", "every object's mode"),
    ("msaa", "[output] msaa"),
    ("transfer", "[output] transfer"),
    ("gamma", "[output] gamma, with the gamma transfer"),
    ("alpha", "[output] alpha"),
];

/// The flags that build the scene of a render without a file, refused
/// beside one, each with where a scene file keeps what it would set.
const REFUSED: &[(&str, &str, &str)] = &[
    ("scale", "--scale", "each [[object]]'s scale"),
    ("rotate_y", "--rotate-y", "each [[object]]'s rotate"),
    ("translate", "--translate", "each [[object]]'s translate"),
    ("shininess", "--shininess", "each [[material]]'s shininess"),
    ("light_pos", "--light-pos", "each [[light]]'s position"),
    ("light_power", "--light-power", "each [[light]]'s power"),
];

/// `Err` with the message that refuses the flags `given` (clap ids given
/// on the command line) that have no meaning beside a scene file.
pub fn check(given: &[String]) -> Result<(), String> {
    let refused: Vec<String> = REFUSED
        .iter()
        .filter(|(id, ..)| given.iter().any(|g| g == id))
        .map(|(_, flag, place)| format!("{flag} (the scene sets {place})"))
        .collect();
    if refused.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "beside a scene file, {} cannot apply: the file sets what they would. Flags that \
             override a scene: {}",
            refused.join(", "),
            OVERRIDES
                .iter()
                .map(|(id, _)| format!("--{}", id.replace('_', "-")))
                .collect::<Vec<_>>()
                .join(", ")
        ))
    }
}

/// The overriding flags of `args` that were given, applied to `scene`; the
/// scene is validated after, as a file's values are. Returns what an
/// override set aside, one warning each: the scene's background under
/// `--alpha coverage`. `Err`: `--gamma` beside a scene whose transfer
/// (after `--transfer`) is not a gamma; `--background` beside a scene whose
/// alpha (after `--alpha`) is coverage.
pub fn apply(scene: &mut ModelScene, args: &RenderArgs) -> Result<Vec<String>, String> {
    let given = |id: &str| args.given.iter().any(|g| g == id);
    let mut set_aside = Vec::new();
    // Before the background: whether it can be drawn depends on the alpha.
    if let Some(alpha) = args.alpha {
        scene.alpha = alpha.alpha();
        let [r, g, b] = scene.background.to_array();
        if scene.alpha == Alpha::Coverage && [r, g, b] != [0.0; 3] && !given("background") {
            set_aside.push(format!(
                "the scene's background [{r}, {g}, {b}] is not drawn: --alpha coverage makes \
                 the background transparent (0, 0, 0, 0)"
            ));
            scene.background = DVec3::ZERO;
        }
    }
    if given("width") {
        scene.width = args.width;
    }
    if given("height") {
        scene.height = args.height;
    }
    let camera = &mut scene.camera;
    if let Some(eye) = args.eye {
        camera.eye = eye;
    }
    let set = |flag: &str, value: DVec3, field: &mut DVec3| {
        if given(flag) {
            *field = value;
        }
    };
    set("target", args.target, &mut camera.target);
    set("up", args.up, &mut camera.up);
    if given("fov_y") {
        camera.fov_y_degrees = args.fov_y;
    }
    if given("near") {
        camera.near = args.near;
    }
    if given("far") {
        camera.far = args.far;
    }
    if given("background") {
        if scene.alpha == Alpha::Coverage {
            return Err(format!(
                "--background {},{},{} would not be drawn: the scene's alpha is \"coverage\", \
                 whose background is transparent (add --alpha opaque to draw it)",
                args.background.x, args.background.y, args.background.z
            ));
        }
        scene.background = args.background;
    }
    if let Some(shading) = args.shading {
        let shading = match shading {
            ShadingArg::Flat => Shading::Flat,
            ShadingArg::Gouraud => Shading::Gouraud,
            ShadingArg::Phong => Shading::Phong,
        };
        scene.objects.iter_mut().for_each(|o| o.shading = shading);
    }
    if given("mode") {
        let mode = match args.mode {
            ModeArg::BlinnPhong => Mode::BlinnPhong,
            ModeArg::Phong => Mode::Phong,
        };
        scene.objects.iter_mut().for_each(|o| o.mode = mode);
    }
    if let Some(msaa) = args.msaa {
        scene.msaa = msaa;
    }
    if let Some(transfer) = args.transfer {
        scene.transfer = match transfer {
            // The scene's own gamma where it has one, else --gamma's value.
            TransferArg::Gamma => match scene.transfer {
                Transfer::Gamma(g) if !given("gamma") => Transfer::Gamma(g),
                _ => Transfer::Gamma(args.gamma),
            },
            TransferArg::Srgb => Transfer::Srgb,
            TransferArg::SrgbTarget => Transfer::SrgbTarget,
            TransferArg::Linear => Transfer::Linear,
        };
    }
    if given("gamma") {
        match scene.transfer {
            Transfer::Gamma(_) => scene.transfer = Transfer::Gamma(args.gamma),
            other => {
                return Err(format!(
                    "--gamma {} sets the gamma of the gamma transfer, but the scene's transfer \
                     is {other:?} (add --transfer gamma to change it)",
                    args.gamma
                ))
            }
        }
    }
    Ok(set_aside)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flag_that_builds_the_file_less_scene_is_refused_by_name() {
        assert!(check(&["width".into(), "eye".into(), "gamma".into()]).is_ok());
        let message = check(&["light_pos".into(), "width".into(), "scale".into()]).unwrap_err();
        assert!(message.contains("--scale (the scene sets each [[object]]'s scale)"));
        assert!(message.contains("--light-pos (the scene sets each [[light]]'s position)"));
        assert!(!message.contains("--width ("), "{message}");
        assert!(message.contains("--fov-y"));
        assert!(message.contains("--alpha"), "{message}");
    }
}
