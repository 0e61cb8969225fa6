//! The kinds of light the full model's shaders tell apart, declared once.
//!
//! [`LightKind`] names the kinds, [`LightKind::ALL`] lists them and
//! [`LightKind::traits`] says what each one has — a position, a cone,
//! attenuation with distance — in the terms the shaders test. Everything
//! else is derived from that declaration: the specialization masks of
//! `glsl/model_lighting.glsl` ([`MASKS`]: `POSITIONAL`, `SPOT`,
//! `ATTENUATED`, set per light by [`crate::model::variant`]), the generic
//! `shade()`'s own tests of a light's block ([`LightKind::new`], read back by
//! [`crate::shader_interface::model_blocks::LightBlock::kind`] and the
//! reference's `LightU::kind`), the twins' branches, and the scene keys a
//! kind ignores (the scene reader's warnings). A new kind is a compile error
//! in each `match` below; `tests/light_kinds.rs` then names what the
//! declaration alone cannot change: the GLSL's masks and the interface
//! contract (which must tell every kind apart), and a catalog case that
//! draws it.

/// What kind of light a [`crate::model::params::Light`] is: which terms of the model it has.
///
/// The kind is derived from the light's values ([`crate::model::params::Light::kind`]) and read
/// back from its block the same way ([`crate::model::blocks::LightBlock::kind`]),
/// never stored beside them, so it cannot disagree with what the shader
/// reads. What a kind has is declared once, in [`LightKind::traits`].
///
/// Attenuation with distance is a property of the positional kinds, not a
/// kind of its own: only a light at a position has a distance, whether the
/// divisor `c + l·d + q·d²` depends on it is the same question for a point
/// and a spot light (the `ATTENUATED` mask: the shader skips `length()`
/// where it does not), and as a kind it would double the positional kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightKind {
    /// w = 0: parallel rays shining from direction xyz; no distance, so
    /// `att = power`.
    Directional,
    /// w = 0 with a cone, as OpenGL allows: the cone is tested against the
    /// one direction the light shines from, so its spot factor is one
    /// constant over the whole scene (0 outside the cone).
    DirectionalSpot,
    /// w = 1 with no cone (cutoff 180°).
    Point {
        /// The linear or quadratic factor is non-zero: `att` varies with distance.
        attenuated: bool,
    },
    /// w = 1 with a cone of half-angle `spot_cutoff_degrees` about `spot_direction`.
    Spot {
        /// The linear or quadratic factor is non-zero: `att` varies with distance.
        attenuated: bool,
    },
}

/// What a kind of light has, in the terms the shaders test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Traits {
    /// Its name in messages and reports.
    pub name: &'static str,
    /// It has a position (w = 1), so a direction and a distance per point;
    /// otherwise it shines from one direction (w = 0). The `POSITIONAL` mask.
    pub positional: bool,
    /// It has a cone (`spot_cutoff` below 180°; `spotParams.y` = 1). The
    /// `SPOT` mask.
    pub cone: bool,
    /// Its attenuation varies with distance (a non-zero linear or quadratic
    /// factor), which only a positional light has. The `ATTENUATED` mask.
    pub attenuated: bool,
}

impl LightKind {
    /// Every kind, each once: what the tests and the derived tables go over.
    pub const ALL: [LightKind; 6] = [
        LightKind::Directional,
        LightKind::DirectionalSpot,
        LightKind::Point { attenuated: false },
        LightKind::Point { attenuated: true },
        LightKind::Spot { attenuated: false },
        LightKind::Spot { attenuated: true },
    ];

    /// The declaration: what each kind has.
    #[must_use]
    pub const fn traits(self) -> Traits {
        match self {
            LightKind::Directional => Traits {
                name: "directional",
                positional: false,
                cone: false,
                attenuated: false,
            },
            LightKind::DirectionalSpot => Traits {
                name: "directional spot",
                positional: false,
                cone: true,
                attenuated: false,
            },
            LightKind::Point { attenuated } => Traits {
                name: if attenuated {
                    "attenuated point"
                } else {
                    "point"
                },
                positional: true,
                cone: false,
                attenuated,
            },
            LightKind::Spot { attenuated } => Traits {
                name: if attenuated {
                    "attenuated spot"
                } else {
                    "spot"
                },
                positional: true,
                cone: true,
                attenuated,
            },
        }
    }

    /// Whether it has a position: [`Traits::positional`].
    #[must_use]
    pub const fn positional(self) -> bool {
        self.traits().positional
    }

    /// Whether it has a cone: [`Traits::cone`].
    #[must_use]
    pub const fn cone(self) -> bool {
        self.traits().cone
    }

    /// Whether its attenuation varies with distance: [`Traits::attenuated`].
    #[must_use]
    pub const fn attenuated(self) -> bool {
        self.traits().attenuated
    }

    /// Its name: [`Traits::name`].
    #[must_use]
    pub const fn name(self) -> &'static str {
        self.traits().name
    }

    /// The kind of a light that is `directional` (or positional), has a
    /// `cone` or not, and is `attenuated` by distance or not (which a
    /// directional light, without a distance, never is): the inverse of
    /// [`LightKind::traits`], as `shade()` decides it from a light's values.
    #[must_use]
    pub fn new(directional: bool, cone: bool, attenuated: bool) -> Self {
        match (directional, cone) {
            (true, false) => LightKind::Directional,
            (true, true) => LightKind::DirectionalSpot,
            (false, false) => LightKind::Point { attenuated },
            (false, true) => LightKind::Spot { attenuated },
        }
    }
}

/// One specialization mask of `glsl/model_lighting.glsl`: bit n is set when
/// the object's n-th light has the trait.
#[derive(Clone, Copy, Debug)]
pub struct Mask {
    /// The GLSL constant's name.
    pub name: &'static str,
    /// Its `constant_id`.
    pub constant_id: u32,
    /// Whether a light of a kind sets its bit.
    pub of: fn(LightKind) -> bool,
}

/// The masks that tell the kinds apart, in `constant_id` order (each kind
/// has its own pattern of them: `tests/light_kinds.rs`).
pub const MASKS: [Mask; 3] = [
    Mask {
        name: "POSITIONAL",
        constant_id: 8,
        of: LightKind::positional,
    },
    Mask {
        name: "SPOT",
        constant_id: 9,
        of: LightKind::cone,
    },
    Mask {
        name: "ATTENUATED",
        constant_id: 10,
        of: LightKind::attenuated,
    },
];
