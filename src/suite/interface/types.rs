//! The types a shader's interface is made of, as read from SPIR-V, and how
//! GLSL spells them: the user wrote GLSL, so every message names a type the
//! way their source does (`vec3`, `ivec4[8]`, `sampler2D`), not by its
//! SPIR-V opcode.

use std::fmt;

/// A scalar: SPIR-V's OpTypeBool, OpTypeInt and OpTypeFloat.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scalar {
    /// `bool`.
    Bool,
    /// `int` / `uint` (or their 8-, 16- and 64-bit kin).
    Int {
        /// Signedness as declared (`int` 1, `uint` 0).
        signed: bool,
        /// Bits.
        width: u32,
    },
    /// `float` / `double` (or `float16_t`).
    Float {
        /// Bits.
        width: u32,
    },
}

impl Scalar {
    /// The scalar's own name (`float`, `int`, …).
    fn name(self) -> String {
        match self {
            Scalar::Bool => "bool".into(),
            Scalar::Int {
                signed: true,
                width: 32,
            } => "int".into(),
            Scalar::Int {
                signed: false,
                width: 32,
            } => "uint".into(),
            Scalar::Int { signed, width } => {
                format!("{}int{width}_t", if signed { "" } else { "u" })
            }
            Scalar::Float { width: 32 } => "float".into(),
            Scalar::Float { width: 64 } => "double".into(),
            Scalar::Float { width } => format!("float{width}_t"),
        }
    }

    /// The prefix of its vectors and samplers (`i` of `ivec4`).
    fn prefix(self) -> &'static str {
        match self {
            Scalar::Bool => "b",
            Scalar::Int { signed: true, .. } => "i",
            Scalar::Int { signed: false, .. } => "u",
            Scalar::Float { width: 64 } => "d",
            Scalar::Float { .. } => "",
        }
    }

    /// Bytes per component, for the locations an input or output takes.
    fn bytes(self) -> u32 {
        match self {
            Scalar::Bool => 4,
            Scalar::Int { width, .. } | Scalar::Float { width } => width.div_ceil(8),
        }
    }
}

/// OpTypeImage's operands that tell `sampler2D` from `sampler2DArray`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Image {
    /// The type a read returns.
    pub sampled_type: Scalar,
    /// Dim: 0 1D, 1 2D, 2 3D, 3 Cube, 4 Rect, 5 Buffer, 6 SubpassData.
    pub dim: u32,
    /// 1: a depth (shadow) image.
    pub depth: u32,
    /// An array image.
    pub arrayed: bool,
    /// Multisampled.
    pub multisampled: bool,
    /// 1: used with a sampler, 2: a storage image.
    pub sampled: u32,
}

impl Image {
    fn dim_name(self) -> String {
        match self.dim {
            0 => "1D".into(),
            1 => "2D".into(),
            2 => "3D".into(),
            3 => "Cube".into(),
            4 => "2DRect".into(),
            5 => "Buffer".into(),
            6 => "SubpassInput".into(),
            d => format!("(Dim {d})"),
        }
    }

    /// `kind` is `sampler`, `texture` or `image`.
    fn spelled(self, kind: &str) -> String {
        format!(
            "{}{kind}{}{}{}{}",
            self.sampled_type.prefix(),
            self.dim_name(),
            if self.multisampled { "MS" } else { "" },
            if self.arrayed { "Array" } else { "" },
            if self.depth == 1 { "Shadow" } else { "" },
        )
    }
}

/// One member of a struct, with the decorations that place it.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    /// OpMemberName; empty where the module has none.
    pub name: String,
    /// Its type.
    pub ty: Type,
    /// The Offset decoration, in bytes from the start of the struct.
    pub offset: Option<u32>,
    /// RowMajor: a matrix laid out by rows.
    pub row_major: bool,
    /// BuiltIn (`gl_Position` in `gl_PerVertex`).
    pub builtin: Option<u32>,
}

/// A type of the interface.
#[derive(Clone, Debug, PartialEq)]
pub enum Type {
    /// A scalar.
    Scalar(Scalar),
    /// A vector of `count` components.
    Vector(Scalar, u32),
    /// A matrix of `columns` column vectors of `rows` components.
    Matrix {
        /// Component type.
        component: Scalar,
        /// Columns.
        columns: u32,
        /// Rows.
        rows: u32,
    },
    /// An array; `length` is `None` for a runtime array or a length the
    /// module does not give as a plain constant.
    Array {
        /// Element type.
        element: Box<Type>,
        /// Elements.
        length: Option<u32>,
        /// The ArrayStride decoration.
        stride: Option<u32>,
    },
    /// A struct (a block, or a struct inside one).
    Struct {
        /// OpName of the struct type (the block's name).
        name: String,
        /// Its members.
        members: Vec<Member>,
        /// Decorated Block (a uniform or push-constant block).
        block: bool,
        /// Decorated BufferBlock (an old-style storage buffer).
        buffer_block: bool,
    },
    /// OpTypeImage: `texture2D`, `image2D`.
    Image(Image),
    /// OpTypeSampledImage: `sampler2D`.
    SampledImage(Image),
    /// OpTypeSampler: `sampler`.
    Sampler,
    /// Anything else, by opcode: nothing phongvk provides is of it.
    Other(u32),
}

impl Type {
    /// The locations an input or output of this type takes (Vulkan
    /// "Location Assignment": a 64-bit vec3 or vec4 takes two).
    #[must_use]
    pub fn locations(&self) -> u32 {
        match self {
            Type::Scalar(_) => 1,
            Type::Vector(s, n) => (s.bytes() * n).div_ceil(16),
            Type::Matrix {
                component,
                columns,
                rows,
            } => columns * (component.bytes() * rows).div_ceil(16),
            Type::Array {
                element, length, ..
            } => element.locations() * length.unwrap_or(1),
            Type::Struct { members, .. } => members.iter().map(|m| m.ty.locations()).sum(),
            _ => 1,
        }
    }
}

impl fmt::Display for Type {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Type::Scalar(s) => f.write_str(&s.name()),
            Type::Vector(s, n) => write!(f, "{}vec{n}", s.prefix()),
            Type::Matrix {
                component,
                columns,
                rows,
            } => {
                let prefix = component.prefix();
                if columns == rows {
                    write!(f, "{prefix}mat{columns}")
                } else {
                    write!(f, "{prefix}mat{columns}x{rows}")
                }
            }
            Type::Array { .. } => {
                // GLSL writes the outer dimension first: T[a][b] is an array
                // of a arrays of b.
                let mut dims = String::new();
                let mut ty: &Type = self;
                while let Type::Array {
                    element, length, ..
                } = ty
                {
                    match length {
                        Some(n) => dims.push_str(&format!("[{n}]")),
                        None => dims.push_str("[]"),
                    }
                    ty = element;
                }
                write!(f, "{ty}{dims}")
            }
            Type::Struct { name, .. } if name.is_empty() => f.write_str("(an unnamed struct)"),
            Type::Struct { name, .. } => f.write_str(name),
            Type::Image(image) if image.sampled == 2 => f.write_str(&image.spelled("image")),
            Type::Image(image) => f.write_str(&image.spelled("texture")),
            Type::SampledImage(image) => f.write_str(&image.spelled("sampler")),
            Type::Sampler => f.write_str("sampler"),
            Type::Other(opcode) => write!(f, "(a SPIR-V type of opcode {opcode})"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLOAT: Scalar = Scalar::Float { width: 32 };
    const INT: Scalar = Scalar::Int {
        signed: true,
        width: 32,
    };

    #[test]
    fn types_are_spelled_as_glsl_spells_them() {
        let ivec4 = Type::Vector(INT, 4);
        let array = Type::Array {
            element: Box::new(ivec4.clone()),
            length: Some(8),
            stride: Some(16),
        };
        let nested = Type::Array {
            element: Box::new(Type::Array {
                element: Box::new(Type::Scalar(FLOAT)),
                length: Some(3),
                stride: None,
            }),
            length: Some(2),
            stride: None,
        };
        let image = Image {
            sampled_type: FLOAT,
            dim: 1,
            depth: 0,
            arrayed: false,
            multisampled: false,
            sampled: 1,
        };
        let spelled: Vec<String> = [
            Type::Scalar(FLOAT),
            Type::Vector(FLOAT, 3),
            ivec4,
            array,
            nested,
            Type::Matrix {
                component: FLOAT,
                columns: 4,
                rows: 4,
            },
            Type::Matrix {
                component: FLOAT,
                columns: 2,
                rows: 3,
            },
            Type::SampledImage(image),
            Type::SampledImage(Image {
                arrayed: true,
                ..image
            }),
            Type::Image(image),
        ]
        .iter()
        .map(ToString::to_string)
        .collect();
        assert_eq!(
            spelled,
            [
                "float",
                "vec3",
                "ivec4",
                "ivec4[8]",
                "float[2][3]",
                "mat4",
                "mat2x3",
                "sampler2D",
                "sampler2DArray",
                "texture2D"
            ]
        );
    }

    #[test]
    fn a_mat4_takes_four_locations_and_a_dvec4_two() {
        let mat4 = Type::Matrix {
            component: FLOAT,
            columns: 4,
            rows: 4,
        };
        assert_eq!(mat4.locations(), 4);
        assert_eq!(Type::Vector(Scalar::Float { width: 64 }, 4).locations(), 2);
        assert_eq!(Type::Vector(FLOAT, 3).locations(), 1);
    }
}
