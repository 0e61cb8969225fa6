//! A light kind is declared once (`src/shader_interface/light_kind.rs`:
//! [`LightKind::ALL`] and [`LightKind::traits`]); the compiler names every
//! `match` on the kinds, and these tests name what it cannot: the shaders
//! must tell every kind apart through the masks, the GLSL and the port's
//! contract must declare each mask where the declaration puts it, the
//! pipelines must write each mask at its `constant_id`, and the catalog must
//! draw every kind. Adding a kind to the enum and to `ALL` makes each of
//! them fail with the place to change.

use std::collections::BTreeMap;
use std::path::Path;

use phongvk::model::scene_file::load_case;
use phongvk::model::variant::{FrameConstants, Variant};
use phongvk::shader_interface::light_kind::{LightKind, MASKS};
use phongvk::shader_interface::model_blocks::{FrameBlock, LightBlock, MAX_LIGHTS};
use phongvk::shader_interface::shading::Shading;
use phongvk::suite::interface::contract::MODEL;

/// The masks' bits of a kind, in [`MASKS`] order.
fn pattern(kind: LightKind) -> Vec<bool> {
    MASKS.iter().map(|m| (m.of)(kind)).collect()
}

#[test]
fn the_declaration_lists_each_kind_once_and_inverts_the_shaders_tests() {
    for (i, kind) in LightKind::ALL.iter().enumerate() {
        assert!(
            !LightKind::ALL[..i].contains(kind),
            "{kind:?} is twice in LightKind::ALL"
        );
        let t = kind.traits();
        assert!(
            t.positional || !t.attenuated,
            "{kind:?}: only a positional light has a distance to attenuate by"
        );
        // `shade()` decides a kind from a light's values (position w, the
        // cone flag, the attenuation factors): LightKind::new must give
        // back the declared kind from its declared traits.
        assert_eq!(
            LightKind::new(!t.positional, t.cone, t.attenuated),
            *kind,
            "LightKind::new does not give {kind:?} back from its traits: \
             change LightKind::new and the block readers (LightBlock::kind, \
             reference::model::LightU::kind, model::params::Light::kind)"
        );
    }
    // And every value a light's block can hold lands on a declared kind.
    for directional in [false, true] {
        for cone in [false, true] {
            for attenuated in [false, true] {
                let kind = LightKind::new(directional, cone, attenuated);
                assert!(
                    LightKind::ALL.contains(&kind),
                    "{kind:?} is not in LightKind::ALL"
                );
                assert_eq!(kind.positional(), !directional, "{kind:?}");
                assert_eq!(kind.cone(), cone, "{kind:?}");
            }
        }
    }
}

#[test]
fn the_masks_tell_every_kind_apart() {
    let mut seen: BTreeMap<Vec<bool>, LightKind> = BTreeMap::new();
    for kind in LightKind::ALL {
        if let Some(other) = seen.insert(pattern(kind), kind) {
            panic!(
                "{kind:?} and {other:?} set the same masks ({:?}), so the specialized \
                 shaders cannot tell them apart. A new kind needs its own mask: a \
                 `layout(constant_id = N) const int NAME` in glsl/model_lighting.glsl and \
                 its use in shade(), an entry in MASKS (src/shader_interface/light_kind.rs), \
                 the port's contract (MODEL_CONSTANTS in src/suite/interface/contract.rs), \
                 and the twins' branches (src/reference/model.rs, src/reference/interval/model.rs)",
                MASKS.map(|m| m.name)
            );
        }
    }
}

#[test]
fn the_glsl_and_the_contract_declare_each_mask_where_the_declaration_puts_it() {
    let glsl = include_str!("../glsl/model_lighting.glsl");
    for mask in MASKS {
        let declared = format!(
            "layout(constant_id = {}) const int {} = 0;",
            mask.constant_id, mask.name
        );
        assert!(
            glsl.contains(&declared),
            "glsl/model_lighting.glsl does not declare `{declared}`"
        );
        // The generic path reads the trait from the block; the specialized
        // one from the mask's bit n: both must be there.
        let used = format!("(({} >> n) & 1) != 0", mask.name);
        assert!(
            glsl.contains(&used),
            "glsl/model_lighting.glsl's shade() never tests `{used}`"
        );
        let spec = MODEL
            .spec_constants
            .iter()
            .find(|s| s.id == mask.constant_id)
            .unwrap_or_else(|| {
                panic!(
                    "the model's contract (src/suite/interface/contract.rs) has no \
                     constant_id {} for {}",
                    mask.constant_id, mask.name
                )
            });
        assert_eq!(
            spec.name, mask.name,
            "constant_id {} in the contract",
            mask.constant_id
        );
    }
}

#[test]
fn the_pipelines_write_each_mask_at_its_constant_id() {
    let frame = FrameBlock {
        counts: [1, 0, 0, 0],
        screen: [2.2, 0.0, 0.0, 0.0],
        lights: [LightBlock::default(); MAX_LIGHTS],
    };
    let mut kinds = [0u32; MASKS.len()];
    for (i, bits) in kinds.iter_mut().enumerate() {
        *bits = 0b1011 << i;
    }
    let variant = Variant {
        shading: Shading::Phong,
        lights: 4,
        mode: 1,
        specular: true,
        textured: false,
        kinds,
        prefix: true,
    };
    let constants = FrameConstants::of(&frame, true).constants(&variant);
    for (mask, bits) in MASKS.iter().zip(kinds) {
        assert_eq!(
            constants[mask.constant_id as usize], bits as i32,
            "{} (constant_id {}) in FrameConstants::constants",
            mask.name, mask.constant_id
        );
    }
}

/// The kinds no catalog case draws yet (the stress suite's random scenes
/// do): a known gap, listed so that it cannot grow unseen. A kind leaves the
/// list when a case draws it (the test below then says so), and a new kind
/// is not on it.
const NOT_YET_IN_THE_CATALOG: [LightKind; 2] = [
    LightKind::DirectionalSpot,
    LightKind::Spot { attenuated: true },
];

#[test]
fn the_catalog_draws_every_kind() {
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    let mut drawn: BTreeMap<&str, String> = BTreeMap::new();
    let mut cases: Vec<_> = std::fs::read_dir(&catalog)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    cases.sort();
    assert!(
        cases.len() > 50,
        "{} cases in {}",
        cases.len(),
        catalog.display()
    );
    for case in &cases {
        let (_, scene) = load_case(case).unwrap_or_else(|e| panic!("{}: {e}", case.display()));
        for light in &scene.lights {
            drawn
                .entry(light.kind().name())
                .or_insert_with(|| case.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    for kind in LightKind::ALL {
        let listed = NOT_YET_IN_THE_CATALOG.contains(&kind);
        match drawn.get(kind.name()) {
            None => assert!(
                listed,
                "no case of tests/conformance/ has a {} light ({kind:?}): add one, so that \
                 the suite's verdicts and mutants see the kind (kinds drawn: {drawn:?})",
                kind.name()
            ),
            Some(case) => assert!(
                !listed,
                "{case} draws a {} light: take {kind:?} off NOT_YET_IN_THE_CATALOG",
                kind.name()
            ),
        }
    }
}
