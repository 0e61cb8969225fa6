//! The stress suite's short run (`phongvk stress --scenes 10000` is the full
//! one): randomized scenes at every hazard, on the tests' device
//! (`PHONGVK_DEVICE`, else lavapipe) under validation.

mod common;

use phongvk::suite::stress::{run, Options, Processes, HAZARDS};

#[test]
fn randomized_scenes_at_every_hazard_stay_finite_bounded_and_stable() {
    let options = Options {
        scenes: 210,
        seed: 3,
        jobs: 1,
        device: common::device_choice(),
        validate: true,
        hazards: Vec::new(),
        unguarded: None,
        processes: Processes::One,
    };
    let report = run(&options, &|_| {})
        .unwrap_or_else(|e| panic!("the stress suite: {}", common::needs_device(e)));
    println!("{report}");
    assert!(
        report.passed(),
        "{report}\n{}",
        report.validation.join("\n")
    );
    assert_eq!(report.scenes, 210);
    assert_eq!(report.classes.len(), HAZARDS.len());
    for (hazard, class) in &report.classes {
        // Every class was drawn and judged on real pixels, and the stability
        // check compared some.
        assert!(class.scenes >= 10, "{hazard:?}: {} scenes", class.scenes);
        assert!(class.full_pixels > 0, "{hazard:?}: no full pixel");
        assert!(class.stable_pixels > 0, "{hazard:?}: nothing compared");
        assert_eq!(class.non_finite, 0, "{hazard:?}");
    }
}

/// The scenes the first full run found failing (shrunk by proptest): Gouraud
/// interpolation undershot 0 by 5·10⁻³⁸ where the vertex colours were tiny,
/// `pow` of the negative value was NaN, and lavapipe's `min(NaN, 1)` made
/// the channel 255 where the reference allowed 0..=1. Fixed by clamping
/// the linear colour at 0 before the transfer (glsl/model_lighting.glsl).
#[test]
fn the_scenes_the_stress_suite_found_stay_fixed() {
    use phongvk::lecture::lighting::Mode;
    use phongvk::model::params::Shading;
    use phongvk::suite::stress::{check_case, Hazard, StressCase};
    let device = phongvk::vulkan::device::Device::new(&common::device_choice(), true)
        .unwrap_or_else(|e| panic!("{}", common::needs_device(e)));
    let messages = device.instance.messages();
    let found = [
        StressCase {
            hazard: Hazard::Shininess,
            shading: Shading::Gouraud,
            mode: Mode::BlinnPhong,
            transfer: 0,
            two_sided: false,
            knobs: [0.5655735423682757, 0.0, 0.0],
            direction: [0.0, 0.0, 0.0],
            exact: false,
        },
        StressCase {
            hazard: Hazard::Scale,
            shading: Shading::Gouraud,
            mode: Mode::BlinnPhong,
            transfer: 0,
            two_sided: false,
            knobs: [0.9383141172298549, 0.0, 0.8912333306911786],
            direction: [0.3844422319198479, 0.6712548361801753, -0.5566614404579512],
            exact: false,
        },
    ];
    for case in &found {
        let class = check_case(&device, case, None).unwrap_or_else(|e| panic!("{case:?}: {e}"));
        assert!(class.full_pixels > 0, "{case:?}");
    }
    drop(device);
    assert!(messages.all().is_empty(), "{:?}", messages.all());
}

/// The suite's self-test: with one guard taken out (the `UNGUARDED_*`
/// variants of the shaders), a scene at that guard's hazard fails, and with
/// phongvk's shaders it passes — the checks can fail, and each of these
/// guards is what makes them pass on the device.
#[test]
fn each_unguarded_variant_fails_on_its_hazard_where_the_guarded_shaders_pass() {
    use phongvk::lecture::lighting::Mode;
    use phongvk::model::params::Shading;
    use phongvk::suite::planted::UNGUARDED;
    use phongvk::suite::stress::{check_case, Hazard, StressCase};
    let device = phongvk::vulkan::device::Device::new(&common::device_choice(), true)
        .unwrap_or_else(|e| panic!("{}", common::needs_device(e)));
    let messages = device.instance.messages();
    let case = |hazard, shading, knobs, exact| StressCase {
        hazard,
        shading,
        mode: Mode::BlinnPhong,
        transfer: 0,
        two_sided: false,
        knobs,
        direction: [0.0; 3],
        exact,
    };
    let hazards = [
        // Shininess 0 on a square seen from behind, lit from the front:
        // H·N < 0, so pow(0, 0) — lavapipe's 0 against the defined 1.
        (
            "UNGUARDED_POW",
            case(Hazard::Shininess, Shading::Phong, [0.0, 0.5, 0.0], true),
        ),
        // The light exactly at a vertex, lit per vertex: 40 / 0 · 0 = NaN.
        (
            "UNGUARDED_ATTENUATION",
            case(
                Hazard::LightAtSurface,
                Shading::Gouraud,
                [0.3, 0.0, 0.0],
                true,
            ),
        ),
        // The stress suite's own find: Gouraud undershoot, pow(−5e-38) = NaN.
        (
            "UNGUARDED_NEGATIVE",
            case(
                Hazard::Shininess,
                Shading::Gouraud,
                [0.5655735423682757, 0.0, 0.0],
                false,
            ),
        ),
    ];
    for unguarded in UNGUARDED {
        let (_, scene) = hazards
            .iter()
            .find(|(name, _)| *name == unguarded.name)
            .unwrap_or_else(|| panic!("{} has no hazard scene here", unguarded.name));
        // Two of these hazards show only on the driver they were found on,
        // though the guards are needed everywhere. pow(0, 0) is undefined
        // (GLSL.std.450 Pow: "undefined if x = 0 and y <= 0"): llvmpipe's is 0,
        // SwiftShader's 1, where the unguarded shader is right by chance. The
        // Gouraud undershoot below 0 is where llvmpipe's interpolation put
        // it in this scene; SwiftShader's (4 subpixel bits, its own plane
        // arithmetic) stays at or above 0 there.
        let llvmpipe_only = match unguarded.name {
            "UNGUARDED_POW" => Some("pow(0, 0) = 0 is llvmpipe's"),
            "UNGUARDED_NEGATIVE" => Some("the undershoot is where llvmpipe's interpolation put it"),
            _ => None,
        };
        if let Some(why) = llvmpipe_only {
            if device.physical.driver_id != ash::vk::DriverId::MESA_LLVMPIPE {
                common::skip_for_driver(&format!(
                    "{}: {why}; the device is {} ({:?})",
                    unguarded.name, device.physical.name, device.physical.driver_id
                ));
                continue;
            }
        }
        check_case(&device, scene, None)
            .unwrap_or_else(|e| panic!("guarded, {scene:?} must pass: {e}"));
        let failure = check_case(&device, scene, Some(unguarded.name)).expect_err(&format!(
            "{} ({}) must fail on {scene:?}",
            unguarded.name, unguarded.guard
        ));
        println!("{}: {}", unguarded.name, &failure[..failure.len().min(300)]);
    }
    drop(device);
    assert!(messages.all().is_empty(), "{:?}", messages.all());
}
