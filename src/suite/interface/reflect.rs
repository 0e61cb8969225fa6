//! A shader's interface read out of its SPIR-V words: the entry points,
//! the global variables with the decorations that place them (Location,
//! Binding, DescriptorSet, BuiltIn, Flat), their types, and the
//! specialization constants with their SpecIds.
//!
//! The module is read as words (SPIR-V §2.3, "Physical Layout"): a
//! five-word header, then instructions whose first word holds the word
//! count (high 16 bits) and the opcode (low 16 bits); the numbers below are
//! the specification's (§3, "Binary Form").

use std::collections::{HashMap, HashSet};

use super::types::{Image, Member, Scalar, Type};

use crate::suite::spirv_words;

const OP_NAME: u32 = 5;
const OP_MEMBER_NAME: u32 = 6;
const OP_ENTRY_POINT: u32 = 15;
const OP_TYPE_BOOL: u32 = 20;
const OP_TYPE_INT: u32 = 21;
const OP_TYPE_FLOAT: u32 = 22;
const OP_TYPE_VECTOR: u32 = 23;
const OP_TYPE_MATRIX: u32 = 24;
const OP_TYPE_IMAGE: u32 = 25;
const OP_TYPE_SAMPLER: u32 = 26;
const OP_TYPE_SAMPLED_IMAGE: u32 = 27;
const OP_TYPE_ARRAY: u32 = 28;
const OP_TYPE_RUNTIME_ARRAY: u32 = 29;
const OP_TYPE_STRUCT: u32 = 30;
const OP_TYPE_POINTER: u32 = 32;
const OP_CONSTANT: u32 = 43;
const OP_SPEC_CONSTANT_TRUE: u32 = 48;
const OP_SPEC_CONSTANT_FALSE: u32 = 49;
const OP_SPEC_CONSTANT: u32 = 50;
const OP_VARIABLE: u32 = 59;
const OP_DECORATE: u32 = 71;
const OP_MEMBER_DECORATE: u32 = 72;

const DECORATION_SPEC_ID: u32 = 1;
const DECORATION_BLOCK: u32 = 2;
const DECORATION_BUFFER_BLOCK: u32 = 3;
const DECORATION_ROW_MAJOR: u32 = 4;
const DECORATION_ARRAY_STRIDE: u32 = 6;
const DECORATION_BUILTIN: u32 = 11;
const DECORATION_NO_PERSPECTIVE: u32 = 13;
const DECORATION_FLAT: u32 = 14;
const DECORATION_LOCATION: u32 = 30;
const DECORATION_COMPONENT: u32 = 31;
const DECORATION_BINDING: u32 = 33;
const DECORATION_DESCRIPTOR_SET: u32 = 34;
const DECORATION_OFFSET: u32 = 35;

/// The storage classes of the variables an interface is made of.
pub mod storage {
    /// Opaque resources: `sampler2D`, `texture2D`, `image2D`.
    pub const UNIFORM_CONSTANT: u32 = 0;
    /// Stage inputs.
    pub const INPUT: u32 = 1;
    /// Uniform blocks (and old-style `BufferBlock` storage buffers).
    pub const UNIFORM: u32 = 2;
    /// Stage outputs.
    pub const OUTPUT: u32 = 3;
    /// Push-constant blocks.
    pub const PUSH_CONSTANT: u32 = 9;
    /// Storage buffers.
    pub const STORAGE_BUFFER: u32 = 12;
}

/// SPIR-V's execution models of the two stages phongvk runs.
pub mod execution_model {
    /// A vertex shader.
    pub const VERTEX: u32 = 0;
    /// A fragment shader.
    pub const FRAGMENT: u32 = 4;
}

/// BuiltIn Position (`gl_Position`).
pub const BUILTIN_POSITION: u32 = 0;

/// One OpEntryPoint.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EntryPoint {
    /// The execution model ([`execution_model`]).
    pub model: u32,
    /// Its name (`main`).
    pub name: String,
    /// The global variables it lists as its interface.
    pub interface: Vec<u32>,
}

/// One global OpVariable and the decorations that place it.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Its result id.
    pub id: u32,
    /// OpName; empty for an anonymous block's instance.
    pub name: String,
    /// Its storage class ([`storage`]).
    pub storage: u32,
    /// The type it points to.
    pub ty: Type,
    /// Location.
    pub location: Option<u32>,
    /// Component.
    pub component: Option<u32>,
    /// DescriptorSet (0 when not decorated, as Vulkan reads it).
    pub set: Option<u32>,
    /// Binding.
    pub binding: Option<u32>,
    /// BuiltIn, on the variable or on a member of its struct.
    pub builtin: Option<u32>,
    /// `flat`.
    pub flat: bool,
    /// `noperspective`.
    pub noperspective: bool,
}

impl Variable {
    /// The variable as the user declared it, `vec3 texCoord`; a block by
    /// its block name when its instance is anonymous.
    #[must_use]
    pub fn declared(&self) -> String {
        if self.name.is_empty() {
            self.ty.to_string()
        } else {
            format!("{} {}", self.ty, self.name)
        }
    }
}

/// One scalar specialization constant (OpSpecConstant*, decorated SpecId).
#[derive(Clone, Debug, PartialEq)]
pub struct SpecConstant {
    /// Its SpecId (`constant_id`).
    pub id: u32,
    /// OpName.
    pub name: String,
    /// Its type.
    pub ty: Type,
}

/// What a shader module exposes to the pipeline that runs it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Module {
    /// Its entry points.
    pub entry_points: Vec<EntryPoint>,
    /// Its global variables of the interface's storage classes, in order.
    pub variables: Vec<Variable>,
    /// Its specialization constants, in order.
    pub spec_constants: Vec<SpecConstant>,
    /// The ids some function takes a pointer to ([`Module::uses`]).
    pub used: HashSet<u32>,
}

impl Module {
    /// Whether a function of the module reads or writes `variable`.
    /// glslang lists every global in the entry point's interface, used or
    /// not, so use is read from the instructions that take a pointer.
    #[must_use]
    pub fn uses(&self, variable: &Variable) -> bool {
        self.used.contains(&variable.id)
    }
}

/// The operands of the instructions that take a pointer, where a variable
/// is used: OpLoad, OpStore, OpCopyMemory, the access chains,
/// OpImageTexelPointer, OpArrayLength, OpCopyObject, the atomics, and the
/// arguments of OpFunctionCall (glslang passes opaque types by pointer).
fn pointer_operands(opcode: u32, operands: &[u32]) -> &[u32] {
    let from = |i: usize, n: usize| operands.get(i..(i + n).min(operands.len())).unwrap_or(&[]);
    match opcode {
        57 => operands.get(3..).unwrap_or(&[]), // OpFunctionCall
        61 | 60 | 68 | 83 => from(2, 1), // OpLoad, OpImageTexelPointer, OpArrayLength, OpCopyObject
        62 | 228 | 319 => from(0, 1),    // OpStore, OpAtomicStore, OpAtomicFlagClear
        63 | 64 => from(0, 2),           // OpCopyMemory(Sized)
        65..=67 | 70 => from(2, 1),      // the access chains
        227 | 229..=242 | 318 => from(2, 1), // the other atomics
        _ => &[],
    }
}

/// A literal string operand: UTF-8, nul-terminated, padded to a word.
fn string(words: &[u32]) -> (String, usize) {
    let mut bytes = Vec::new();
    for (i, w) in words.iter().enumerate() {
        for b in w.to_le_bytes() {
            if b == 0 {
                return (String::from_utf8_lossy(&bytes).into_owned(), i + 1);
            }
            bytes.push(b);
        }
    }
    (String::from_utf8_lossy(&bytes).into_owned(), words.len())
}

/// One decoration and its first literal operand, if it has one.
type Decoration = (u32, Option<u32>);

#[derive(Default)]
struct Decorations {
    /// Per id.
    of: HashMap<u32, Vec<Decoration>>,
    /// Per (struct, member).
    members: HashMap<(u32, u32), Vec<Decoration>>,
}

impl Decorations {
    fn get(&self, id: u32, decoration: u32) -> Option<Option<u32>> {
        self.of
            .get(&id)?
            .iter()
            .find(|(d, _)| *d == decoration)
            .map(|(_, v)| *v)
    }

    fn value(&self, id: u32, decoration: u32) -> Option<u32> {
        self.get(id, decoration).flatten()
    }

    fn has(&self, id: u32, decoration: u32) -> bool {
        self.get(id, decoration).is_some()
    }

    fn member(&self, id: u32, member: u32, decoration: u32) -> Option<Option<u32>> {
        self.members
            .get(&(id, member))?
            .iter()
            .find(|(d, _)| *d == decoration)
            .map(|(_, v)| *v)
    }
}

struct Reader<'a> {
    types: HashMap<u32, (u32, &'a [u32])>,
    constants: HashMap<u32, u32>,
    names: HashMap<u32, String>,
    member_names: HashMap<(u32, u32), String>,
    decorations: Decorations,
}

impl Reader<'_> {
    /// The type `id`; `depth` bounds a malformed module's cycles.
    fn ty(&self, id: u32, depth: u32) -> Type {
        let Some(&(opcode, operands)) = self.types.get(&id) else {
            return Type::Other(0);
        };
        if depth > 32 {
            return Type::Other(opcode);
        }
        let word = |i: usize| operands.get(i).copied().unwrap_or(0);
        let scalar = |id: u32| match self.ty(id, depth + 1) {
            Type::Scalar(s) => Some(s),
            _ => None,
        };
        match opcode {
            OP_TYPE_BOOL => Type::Scalar(Scalar::Bool),
            OP_TYPE_INT => Type::Scalar(Scalar::Int {
                width: word(1),
                signed: word(2) != 0,
            }),
            OP_TYPE_FLOAT => Type::Scalar(Scalar::Float { width: word(1) }),
            OP_TYPE_VECTOR => match scalar(word(1)) {
                Some(s) => Type::Vector(s, word(2)),
                None => Type::Other(opcode),
            },
            OP_TYPE_MATRIX => match self.ty(word(1), depth + 1) {
                Type::Vector(component, rows) => Type::Matrix {
                    component,
                    columns: word(2),
                    rows,
                },
                _ => Type::Other(opcode),
            },
            OP_TYPE_IMAGE => match scalar(word(1)) {
                Some(sampled_type) => Type::Image(Image {
                    sampled_type,
                    dim: word(2),
                    depth: word(3),
                    arrayed: word(4) != 0,
                    multisampled: word(5) != 0,
                    sampled: word(6),
                }),
                None => Type::Other(opcode),
            },
            OP_TYPE_SAMPLER => Type::Sampler,
            OP_TYPE_SAMPLED_IMAGE => match self.ty(word(1), depth + 1) {
                Type::Image(image) => Type::SampledImage(image),
                _ => Type::Other(opcode),
            },
            OP_TYPE_ARRAY | OP_TYPE_RUNTIME_ARRAY => Type::Array {
                element: Box::new(self.ty(word(1), depth + 1)),
                length: if opcode == OP_TYPE_ARRAY {
                    self.constants.get(&word(2)).copied()
                } else {
                    None
                },
                stride: self.decorations.value(id, DECORATION_ARRAY_STRIDE),
            },
            OP_TYPE_STRUCT => Type::Struct {
                name: self.names.get(&id).cloned().unwrap_or_default(),
                members: (1..operands.len())
                    .map(|i| {
                        let m = (i - 1) as u32;
                        Member {
                            name: self.member_names.get(&(id, m)).cloned().unwrap_or_default(),
                            ty: self.ty(operands[i], depth + 1),
                            offset: self.decorations.member(id, m, DECORATION_OFFSET).flatten(),
                            row_major: self
                                .decorations
                                .member(id, m, DECORATION_ROW_MAJOR)
                                .is_some(),
                            builtin: self.decorations.member(id, m, DECORATION_BUILTIN).flatten(),
                        }
                    })
                    .collect(),
                block: self.decorations.has(id, DECORATION_BLOCK),
                buffer_block: self.decorations.has(id, DECORATION_BUFFER_BLOCK),
            },
            _ => Type::Other(opcode),
        }
    }
}

/// Reads the interface of `spirv` (little-endian bytes); an error says why
/// the bytes are not a SPIR-V module.
pub fn read(spirv: &[u8]) -> Result<Module, String> {
    let words = spirv_words::words(spirv)?;
    let instructions = spirv_words::instructions(&words)?;
    let mut reader = Reader {
        types: HashMap::new(),
        constants: HashMap::new(),
        names: HashMap::new(),
        member_names: HashMap::new(),
        decorations: Decorations::default(),
    };
    let mut module = Module {
        used: instructions
            .iter()
            .flat_map(|&(opcode, operands)| pointer_operands(opcode, operands))
            .copied()
            .collect(),
        ..Module::default()
    };
    for &(opcode, operands) in &instructions {
        match (opcode, operands) {
            (OP_NAME, [id, rest @ ..]) => {
                reader.names.insert(*id, string(rest).0);
            }
            (OP_MEMBER_NAME, [id, member, rest @ ..]) => {
                reader.member_names.insert((*id, *member), string(rest).0);
            }
            (OP_ENTRY_POINT, [model, _function, rest @ ..]) => {
                let (name, used) = string(rest);
                module.entry_points.push(EntryPoint {
                    model: *model,
                    name,
                    interface: rest[used..].to_vec(),
                });
            }
            (OP_DECORATE, [id, decoration, rest @ ..]) => {
                let entry = (*decoration, rest.first().copied());
                reader.decorations.of.entry(*id).or_default().push(entry);
            }
            (OP_MEMBER_DECORATE, [id, member, decoration, rest @ ..]) => {
                let entry = (*decoration, rest.first().copied());
                reader
                    .decorations
                    .members
                    .entry((*id, *member))
                    .or_default()
                    .push(entry);
            }
            (OP_TYPE_BOOL..=OP_TYPE_POINTER, [id, ..]) => {
                reader.types.insert(*id, (opcode, operands));
            }
            (OP_CONSTANT, [_, id, value, ..]) => {
                reader.constants.insert(*id, *value);
            }
            _ => {}
        }
    }
    let pointers: HashMap<u32, u32> = reader
        .types
        .iter()
        .filter(|(_, (opcode, _))| *opcode == OP_TYPE_POINTER)
        .filter_map(|(id, (_, operands))| operands.get(2).map(|&to| (*id, to)))
        .collect();
    let interface_classes: HashSet<u32> = [
        storage::UNIFORM_CONSTANT,
        storage::INPUT,
        storage::UNIFORM,
        storage::OUTPUT,
        storage::PUSH_CONSTANT,
        storage::STORAGE_BUFFER,
    ]
    .into();
    let d = &reader.decorations;
    for &(opcode, operands) in &instructions {
        match (opcode, operands) {
            (OP_VARIABLE, [pointer, id, class, ..]) if interface_classes.contains(class) => {
                let ty = pointers
                    .get(pointer)
                    .map_or(Type::Other(0), |&to| reader.ty(to, 0));
                let member_builtin = match &ty {
                    Type::Struct { members, .. } => members.iter().find_map(|m| m.builtin),
                    _ => None,
                };
                module.variables.push(Variable {
                    id: *id,
                    name: reader.names.get(id).cloned().unwrap_or_default(),
                    storage: *class,
                    location: d.value(*id, DECORATION_LOCATION),
                    component: d.value(*id, DECORATION_COMPONENT),
                    set: d.value(*id, DECORATION_DESCRIPTOR_SET),
                    binding: d.value(*id, DECORATION_BINDING),
                    builtin: d.value(*id, DECORATION_BUILTIN).or(member_builtin),
                    flat: d.has(*id, DECORATION_FLAT),
                    noperspective: d.has(*id, DECORATION_NO_PERSPECTIVE),
                    ty,
                });
            }
            (OP_SPEC_CONSTANT_TRUE | OP_SPEC_CONSTANT_FALSE | OP_SPEC_CONSTANT, [ty, id, ..]) => {
                if let Some(spec_id) = d.value(*id, DECORATION_SPEC_ID) {
                    module.spec_constants.push(SpecConstant {
                        id: spec_id,
                        name: reader.names.get(id).cloned().unwrap_or_default(),
                        ty: reader.ty(*ty, 0),
                    });
                }
            }
            _ => {}
        }
    }
    Ok(module)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vulkan::shaders;

    #[test]
    fn phongvks_vertex_shader_reads_as_glsl_declares_it() {
        let module = read(shaders::MODEL_VERT).unwrap();
        assert_eq!(module.entry_points.len(), 1);
        assert_eq!(module.entry_points[0].model, execution_model::VERTEX);
        assert_eq!(module.entry_points[0].name, "main");
        let input = |location| {
            module
                .variables
                .iter()
                .find(|v| v.storage == storage::INPUT && v.location == Some(location))
                .map(Variable::declared)
        };
        assert_eq!(input(1).as_deref(), Some("vec2 inputTexCoord"));
        let flat = module
            .variables
            .iter()
            .find(|v| v.name == "flatOtherFront")
            .unwrap();
        assert!(flat.flat && flat.storage == storage::OUTPUT && flat.location == Some(7));
        let shading = module.spec_constants.iter().find(|c| c.id == 0).unwrap();
        assert_eq!(
            (shading.name.as_str(), shading.ty.to_string().as_str()),
            ("SHADING", "int")
        );
        let object = module
            .variables
            .iter()
            .find(|v| v.binding == Some(0) && v.storage == storage::UNIFORM)
            .unwrap();
        let Type::Struct {
            name,
            members,
            block,
            ..
        } = &object.ty
        else {
            panic!("{object:?}");
        };
        assert!(*block);
        assert_eq!(name, "Object");
        let flags = members.iter().find(|m| m.name == "flags").unwrap();
        assert_eq!(flags.offset, Some(256));
        assert_eq!(flags.ty.to_string(), "ivec4");
        // The texture is declared in the vertex shader (model_lighting.glsl
        // is included by both) but not used there.
        let texture = module
            .variables
            .iter()
            .find(|v| v.name == "diffuseTexture")
            .unwrap();
        assert_eq!(texture.ty.to_string(), "sampler2D");
        assert!(!module.uses(texture));
        let fragment = read(shaders::MODEL_FRAG).unwrap();
        let texture = fragment
            .variables
            .iter()
            .find(|v| v.name == "diffuseTexture")
            .unwrap();
        assert!(fragment.uses(texture));
        assert!(module
            .variables
            .iter()
            .any(|v| v.builtin == Some(BUILTIN_POSITION)));
    }

    #[test]
    fn garbage_is_refused() {
        assert!(read(&[1, 2, 3]).is_err());
        assert!(read(&[0; 24]).is_err());
        let mut header: Vec<u8> = [spirv_words::MAGIC, 0x0001_0600, 0, 10, 0, 5 << 16]
            .iter()
            .flat_map(|w| w.to_le_bytes())
            .collect();
        assert!(read(&header).is_err(), "an instruction past the end");
        header.truncate(20);
        assert_eq!(read(&header).unwrap().variables, []);
    }
}
