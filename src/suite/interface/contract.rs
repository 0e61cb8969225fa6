//! What phongvk provides to a port's shaders and what it expects of them,
//! derived from the host's side: the descriptor set layouts of
//! `src/model/render.rs` (`model_layout`) and `src/lecture/render.rs`, the
//! std140 blocks of `src/shader_interface/{model_blocks,lecture_block}.rs`
//! (offsets by `offset_of!`, array lengths and strides by the host's own
//! constants and sizes), the vertex attributes of `src/vulkan/pipeline.rs`
//! (over [`crate::mesh::Vertex`]) and the specialization constants of
//! [`crate::model::variant::FrameConstants::constants`].
//!
//! What cannot be read from a Rust type — a member's GLSL name and type,
//! a constant's name — is written here once; the unit test of
//! [`super`] holds it to phongvk's own SPIR-V, so it cannot drift from
//! `glsl/` either.

use std::mem::{offset_of, size_of};

use crate::lecture::lighting::LectureBlock;
use crate::model::blocks::{FrameBlock, LightBlock, ObjectBlock};
use crate::model::params::MAX_LIGHTS;

/// One member of a std140 block as the host writes it.
#[derive(Clone, Copy, Debug)]
pub struct MemberSpec {
    /// The GLSL name (`flags`).
    pub name: &'static str,
    /// The GLSL type of one element (`ivec4`, or the struct's name `Light`).
    pub ty: &'static str,
    /// Elements, for an array member.
    pub length: Option<usize>,
    /// Its byte offset in the block (or in its struct).
    pub offset: usize,
    /// For an array: the host's element size, which std140's ArrayStride
    /// must equal.
    pub stride: Option<usize>,
    /// For an array of structs: the struct's members.
    pub members: &'static [MemberSpec],
}

impl MemberSpec {
    const fn plain(name: &'static str, ty: &'static str, offset: usize) -> Self {
        MemberSpec {
            name,
            ty,
            length: None,
            offset,
            stride: None,
            members: &[],
        }
    }

    /// The member's type as GLSL spells it, `ivec4[8]`.
    #[must_use]
    pub fn spelled(&self) -> String {
        match self.length {
            Some(n) => format!("{}[{n}]", self.ty),
            None => self.ty.to_string(),
        }
    }
}

/// What the host binds at one (set, binding).
#[derive(Clone, Copy, Debug)]
pub enum ResourceKind {
    /// A std140 uniform block with these members.
    UniformBlock(&'static [MemberSpec]),
    /// A combined image sampler of a 2D image (`sampler2D`).
    Sampler2D,
}

/// One descriptor phongvk's pipeline layout holds.
#[derive(Clone, Copy, Debug)]
pub struct Resource {
    /// The descriptor set.
    pub set: u32,
    /// The binding in it.
    pub binding: u32,
    /// The block's or the sampler's GLSL name (`Object`, `diffuseTexture`).
    pub name: &'static str,
    /// What is bound there.
    pub kind: ResourceKind,
    /// The binding's stage flags hold the fragment stage only.
    pub fragment_only: bool,
}

/// One vertex attribute of the vertex buffer.
#[derive(Clone, Copy, Debug)]
pub struct VertexInput {
    /// Its location.
    pub location: u32,
    /// The GLSL type its format fills (`R32G32B32_SFLOAT`: `vec3`).
    pub ty: &'static str,
    /// The name `glsl/` gives it.
    pub name: &'static str,
}

/// One specialization constant the host writes (4 bytes, an `i32`, at
/// offset 4 × id: `src/vulkan/pipeline.rs`).
#[derive(Clone, Copy, Debug)]
pub struct SpecSpec {
    /// Its `constant_id`.
    pub id: u32,
    /// The name `glsl/` gives it.
    pub name: &'static str,
    /// What the host writes, for the message.
    pub writes: &'static str,
    /// `Some(why)` when a port must declare it (in its fragment shader).
    pub required: Option<&'static str>,
}

/// The whole interface one pair of shaders must keep.
#[derive(Clone, Copy, Debug)]
pub struct Interface {
    /// The vertex shader's file name.
    pub vertex_file: &'static str,
    /// The fragment shader's file name.
    pub fragment_file: &'static str,
    /// The pipeline layout's descriptors.
    pub resources: &'static [Resource],
    /// The vertex buffer's attributes.
    pub vertex_inputs: &'static [VertexInput],
    /// The specialization constants the host writes.
    pub spec_constants: &'static [SpecSpec],
    /// The one colour attachment: location 0, its GLSL type and `glsl/`'s name.
    pub fragment_output: (u32, &'static str, &'static str),
}

/// std140 rounds every array element up to 16 bytes; the host's arrays are
/// of 16-byte vectors and 128-byte lights, so the host's element sizes are
/// the strides.
const LIGHT: &[MemberSpec] = &[
    MemberSpec::plain("position", "vec4", offset_of!(LightBlock, position)),
    MemberSpec::plain("ambient", "vec4", offset_of!(LightBlock, ambient)),
    MemberSpec::plain("diffuse", "vec4", offset_of!(LightBlock, diffuse)),
    MemberSpec::plain("specular", "vec4", offset_of!(LightBlock, specular)),
    MemberSpec::plain("attenuation", "vec4", offset_of!(LightBlock, attenuation)),
    MemberSpec::plain(
        "spotDirection",
        "vec4",
        offset_of!(LightBlock, spot_direction),
    ),
    MemberSpec::plain("spotParams", "vec4", offset_of!(LightBlock, spot_params)),
    MemberSpec::plain("halfDir", "vec4", offset_of!(LightBlock, half_dir)),
];

const OBJECT: &[MemberSpec] = &[
    MemberSpec::plain("projection", "mat4", offset_of!(ObjectBlock, projection)),
    MemberSpec::plain("modelview", "mat4", offset_of!(ObjectBlock, modelview)),
    MemberSpec::plain("normalMat", "mat4", offset_of!(ObjectBlock, normal_mat)),
    MemberSpec::plain(
        "ambientColor",
        "vec4",
        offset_of!(ObjectBlock, ambient_color),
    ),
    MemberSpec::plain(
        "diffuseColor",
        "vec4",
        offset_of!(ObjectBlock, diffuse_color),
    ),
    MemberSpec::plain("specColor", "vec4", offset_of!(ObjectBlock, spec_color)),
    MemberSpec::plain(
        "emissionColor",
        "vec4",
        offset_of!(ObjectBlock, emission_color),
    ),
    MemberSpec::plain("flags", "ivec4", offset_of!(ObjectBlock, flags)),
    MemberSpec {
        name: "lightList",
        ty: "ivec4",
        length: Some(MAX_LIGHTS / 4),
        offset: offset_of!(ObjectBlock, light_list),
        stride: Some(size_of::<[i32; 4]>()),
        members: &[],
    },
];

const FRAME: &[MemberSpec] = &[
    MemberSpec::plain("counts", "ivec4", offset_of!(FrameBlock, counts)),
    MemberSpec::plain("screen", "vec4", offset_of!(FrameBlock, screen)),
    MemberSpec {
        name: "lights",
        ty: "Light",
        length: Some(MAX_LIGHTS),
        offset: offset_of!(FrameBlock, lights),
        stride: Some(size_of::<LightBlock>()),
        members: LIGHT,
    },
];

const LECTURE: &[MemberSpec] = &[
    MemberSpec::plain("projection", "mat4", offset_of!(LectureBlock, projection)),
    MemberSpec::plain("modelview", "mat4", offset_of!(LectureBlock, modelview)),
    MemberSpec::plain("normalMat", "mat4", offset_of!(LectureBlock, normal_mat)),
    MemberSpec::plain("lightPos", "vec3", offset_of!(LectureBlock, light_pos)),
    MemberSpec::plain("lightPower", "float", offset_of!(LectureBlock, light_power)),
    MemberSpec::plain("lightColor", "vec3", offset_of!(LectureBlock, light_color)),
    MemberSpec::plain("shininess", "float", offset_of!(LectureBlock, shininess)),
    MemberSpec::plain(
        "ambientColor",
        "vec3",
        offset_of!(LectureBlock, ambient_color),
    ),
    MemberSpec::plain(
        "screenGamma",
        "float",
        offset_of!(LectureBlock, screen_gamma),
    ),
    MemberSpec::plain(
        "diffuseColor",
        "vec3",
        offset_of!(LectureBlock, diffuse_color),
    ),
    MemberSpec::plain("mode", "int", offset_of!(LectureBlock, mode)),
    MemberSpec::plain("specColor", "vec3", offset_of!(LectureBlock, spec_color)),
];

/// `src/vulkan/pipeline.rs`: binding 0, `R32G32B32_SFLOAT`, `R32G32_SFLOAT`,
/// `R32G32B32_SFLOAT` over [`crate::mesh::Vertex`]; both programs share it.
const VERTEX_INPUTS: &[VertexInput] = &[
    VertexInput {
        location: 0,
        ty: "vec3",
        name: "inputPosition",
    },
    VertexInput {
        location: 1,
        ty: "vec2",
        name: "inputTexCoord",
    },
    VertexInput {
        location: 2,
        ty: "vec3",
        name: "inputNormal",
    },
];

/// Every constant but `SHADING` only lets the scene analysis fold a branch
/// the uniform blocks decide anyway: its default (−1, or 0/1 as in
/// `glsl/model_lighting.glsl`) reads the blocks, and phongvk requires the
/// generic pipeline to match every specialized one bit for bit
/// (`tests/specialization.rs`). A port without it reads the blocks each
/// time and renders the same image, so leaving it out is fine. `SHADING`
/// is different: nothing in the blocks says whether a draw is flat,
/// Gouraud or Phong.
const MODEL_CONSTANTS: &[SpecSpec] = &[
    SpecSpec {
        id: 0,
        name: "SHADING",
        writes: "an int (0 flat, 1 Gouraud, 2 Phong)",
        required: Some(
            "it is the only thing that tells flat (0), Gouraud (1) and Phong (2) shading apart, \
             so without it the flat and Gouraud cases cannot pass",
        ),
    },
    SpecSpec {
        id: 1,
        name: "LIGHT_COUNT",
        writes: "an int (the lights the object is lit by, -1: read the blocks)",
        required: None,
    },
    SpecSpec {
        id: 2,
        name: "TRANSFER",
        writes: "an int (0 none, 1 gamma, 2 sRGB, -1: counts.y)",
        required: None,
    },
    SpecSpec {
        id: 3,
        name: "ORTHOGRAPHIC",
        writes: "an int (0 or 1, -1: counts.z)",
        required: None,
    },
    SpecSpec {
        id: 4,
        name: "MODE",
        writes: "an int (1 Blinn-Phong, 2 Phong, -1: flags.x)",
        required: None,
    },
    SpecSpec {
        id: 5,
        name: "SPECULAR",
        writes: "an int (0: k_s = 0 for every object drawn, 1 otherwise)",
        required: None,
    },
    SpecSpec {
        id: 6,
        name: "TEXTURED",
        writes: "an int (0 untextured, 1 textured)",
        required: None,
    },
    SpecSpec {
        id: 7,
        name: "KINDS_KNOWN",
        writes: "an int (1: the light-kind masks hold)",
        required: None,
    },
    SpecSpec {
        id: 8,
        name: "POSITIONAL",
        writes: "an int (a bit mask of the object's point and spot lights)",
        required: None,
    },
    SpecSpec {
        id: 9,
        name: "SPOT",
        writes: "an int (a bit mask of the object's lights with a cone)",
        required: None,
    },
    SpecSpec {
        id: 10,
        name: "ATTENUATED",
        writes: "an int (a bit mask of the object's attenuated lights)",
        required: None,
    },
    SpecSpec {
        id: 11,
        name: "LIST_IS_PREFIX",
        writes: "an int (1: lightList[n] = n)",
        required: None,
    },
    SpecSpec {
        id: 12,
        name: "INFINITE_VIEWER",
        writes: "an int (0 or 1, -1: counts.w)",
        required: None,
    },
];

/// How many constants the host writes: the length of
/// [`FrameConstants::constants`](crate::model::variant::FrameConstants::constants)'s
/// array, read from its signature (whose `i32` is why every one is an `int`).
#[must_use]
pub fn host_constant_count() -> usize {
    fn length<const N: usize>(
        _: fn(&crate::model::variant::FrameConstants, &crate::model::variant::Variant) -> [i32; N],
    ) -> usize {
        N
    }
    length(crate::model::variant::FrameConstants::constants)
}

/// The model program: `model_layout` in `src/model/render.rs`.
pub const MODEL: Interface = Interface {
    vertex_file: "model.vert",
    fragment_file: "model.frag",
    resources: &[
        Resource {
            set: 0,
            binding: 0,
            name: "Object",
            kind: ResourceKind::UniformBlock(OBJECT),
            fragment_only: false,
        },
        Resource {
            set: 0,
            binding: 1,
            name: "Frame",
            kind: ResourceKind::UniformBlock(FRAME),
            fragment_only: false,
        },
        Resource {
            set: 1,
            binding: 0,
            name: "diffuseTexture",
            kind: ResourceKind::Sampler2D,
            fragment_only: true,
        },
    ],
    vertex_inputs: VERTEX_INPUTS,
    spec_constants: MODEL_CONSTANTS,
    fragment_output: (0, "vec4", "fragColor"),
};

/// The lecture program: `Renderer::program` in `src/lecture/render.rs`
/// (one dynamic uniform block, no specialization).
pub const LECTURE_PROGRAM: Interface = Interface {
    vertex_file: "lecture.vert",
    fragment_file: "lecture.frag",
    resources: &[Resource {
        set: 0,
        binding: 0,
        name: "Lecture",
        kind: ResourceKind::UniformBlock(LECTURE),
        fragment_only: false,
    }],
    vertex_inputs: VERTEX_INPUTS,
    spec_constants: &[],
    fragment_output: (0, "vec4", "fragColor"),
};
