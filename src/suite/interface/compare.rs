//! A port's interface against phongvk's [`Interface`]: every mismatch as
//! one line in the user's words, naming the file, what it declares (as GLSL
//! spells it) and what phongvk provides there.
//!
//! Everything a file *declares* is compared, used or not: a declaration is
//! the user's statement of the interface, and phongvk's own shaders declare
//! nothing they do not mean. The one exception is where Vulkan itself looks
//! at use: a descriptor the pipeline layout shows to the fragment stage
//! only is an error in the vertex shader only if that shader uses it
//! (phongvk's own `model.vert` declares the texture through
//! `model_lighting.glsl` and never samples it).

use super::contract::{Interface, MemberSpec, Resource, ResourceKind, SpecSpec};
use super::reflect::{execution_model, storage, Module, Variable, BUILTIN_POSITION};
use super::types::{Member, Type};

/// The mismatches of the pair (`vertex`, `fragment`) with `contract`, in
/// the order a reader fixes them: entry points, descriptors, vertex inputs,
/// the two stages between them, the colour output, the constants.
#[must_use]
pub fn mismatches(contract: &Interface, vertex: &Module, fragment: &Module) -> Vec<String> {
    let mut out = Vec::new();
    let files = [
        (contract.vertex_file, vertex, execution_model::VERTEX),
        (contract.fragment_file, fragment, execution_model::FRAGMENT),
    ];
    for (file, module, model) in files {
        entry_points(file, module, model, &mut out);
    }
    for (file, module, model) in files {
        resources(contract, file, module, model, &mut out);
    }
    vertex_inputs(contract, vertex, &mut out);
    if !vertex.variables.iter().any(writes_position) {
        out.push(format!(
            "{}: never writes gl_Position, so nothing would be drawn",
            contract.vertex_file
        ));
    }
    between_stages(contract, vertex, fragment, &mut out);
    fragment_outputs(contract, fragment, &mut out);
    for (file, module, model) in files {
        spec_constants(contract, file, module, model, &mut out);
    }
    let mut seen = std::collections::HashSet::new();
    out.retain(|line| seen.insert(line.clone()));
    out
}

fn stage_name(model: u32) -> String {
    match model {
        execution_model::VERTEX => "a vertex shader".into(),
        execution_model::FRAGMENT => "a fragment shader".into(),
        m => format!("a shader of execution model {m}"),
    }
}

fn entry_points(file: &str, module: &Module, model: u32, out: &mut Vec<String>) {
    match module.entry_points.as_slice() {
        [one] if one.name == "main" && one.model == model => {}
        [one] if one.model != model => out.push(format!(
            "{file}: its entry point is {}, phongvk runs it as {}",
            stage_name(one.model),
            stage_name(model)
        )),
        [one] => out.push(format!(
            "{file}: its entry point is {}, phongvk runs main",
            one.name
        )),
        many => out.push(format!(
            "{file}: has {} entry points ({}), phongvk runs one, main, as {}",
            many.len(),
            many.iter()
                .map(|e| e.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            stage_name(model)
        )),
    }
}

/// `(0, 0) Object, (0, 1) Frame, (1, 0) diffuseTexture`.
fn provided(contract: &Interface) -> String {
    if contract.resources.is_empty() {
        return "no descriptors".into();
    }
    contract
        .resources
        .iter()
        .map(|r| format!("({}, {}) {}", r.set, r.binding, r.name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// What a descriptor variable is, as the user declared it.
fn descriptor(v: &Variable) -> String {
    match (&v.ty, v.storage) {
        (Type::Struct { name, .. }, storage::STORAGE_BUFFER) => format!("storage buffer {name}"),
        (
            Type::Struct {
                name, buffer_block, ..
            },
            storage::UNIFORM,
        ) => {
            if *buffer_block {
                format!("storage buffer {name}")
            } else {
                format!("uniform block {name}")
            }
        }
        _ => v.declared(),
    }
}

/// The name a descriptor goes by: its block's name, or the variable's.
fn descriptor_name(v: &Variable) -> &str {
    match &v.ty {
        Type::Struct { name, .. } if !name.is_empty() => name,
        _ => &v.name,
    }
}

fn resources(contract: &Interface, file: &str, module: &Module, model: u32, out: &mut Vec<String>) {
    for v in &module.variables {
        if v.storage == storage::PUSH_CONSTANT {
            out.push(format!(
                "{file}: declares a push-constant block ({}), but phongvk's pipeline layout has no push constants",
                descriptor_name(v)
            ));
            continue;
        }
        if ![
            storage::UNIFORM,
            storage::UNIFORM_CONSTANT,
            storage::STORAGE_BUFFER,
        ]
        .contains(&v.storage)
        {
            continue;
        }
        // Vulkan reads a missing DescriptorSet or Binding as 0.
        let (set, binding) = (v.set.unwrap_or(0), v.binding.unwrap_or(0));
        let Some(r) = contract
            .resources
            .iter()
            .find(|r| r.set == set && r.binding == binding)
        else {
            let hint = contract
                .resources
                .iter()
                .find(|r| r.name == descriptor_name(v))
                .map(|r| format!("; phongvk binds {} at ({}, {})", r.name, r.set, r.binding))
                .unwrap_or_default();
            out.push(format!(
                "{file}: binding ({set}, {binding}) ({}) is declared but phongvk provides only {}{hint}",
                descriptor(v),
                provided(contract)
            ));
            continue;
        };
        if r.fragment_only && model != execution_model::FRAGMENT && module.uses(v) {
            out.push(format!(
                "{file}: uses binding ({set}, {binding}) ({}), but phongvk shows {} to the fragment shader only",
                v.declared(),
                r.name
            ));
        }
        resource(file, r, v, out);
    }
}

fn resource(file: &str, r: &Resource, v: &Variable, out: &mut Vec<String>) {
    let at = format!("({}, {})", r.set, r.binding);
    match r.kind {
        ResourceKind::Sampler2D => {
            if v.storage != storage::UNIFORM_CONSTANT || v.ty.to_string() != "sampler2D" {
                out.push(format!(
                    "{file}: binding {at} is {}, but phongvk binds one sampler2D ({}) there",
                    descriptor(v),
                    r.name
                ));
            }
        }
        ResourceKind::UniformBlock(specs) => match &v.ty {
            Type::Struct {
                name,
                members,
                block: true,
                buffer_block: false,
            } if v.storage == storage::UNIFORM => {
                if name == r.name {
                    members_against(file, r.name, members, specs, out);
                    return;
                }
                out.push(format!(
                    "{file}: binding {at} is uniform block {name}, but phongvk binds the uniform block {} there (block and member names are compared)",
                    r.name
                ));
                // A renamed block with phongvk's members is still checked
                // member by member; one with none of them is another block.
                if members
                    .iter()
                    .any(|m| specs.iter().any(|s| s.name == m.name))
                {
                    members_against(file, name, members, specs, out);
                }
            }
            _ => out.push(format!(
                "{file}: binding {at} is {}, but phongvk binds the uniform block {} there",
                descriptor(v),
                r.name
            )),
        },
    }
}

/// A user's block (or struct) members against the host's: by name, so a
/// reordered block says which member moved. A member the user leaves out
/// is fine: the host still writes it, the shader just never reads it (an
/// explicit `layout(offset = N)` keeps the others in place).
fn members_against(
    file: &str,
    prefix: &str,
    members: &[Member],
    specs: &[MemberSpec],
    out: &mut Vec<String>,
) {
    for m in members {
        let offset = m
            .offset
            .map_or("no offset".into(), |o| format!("offset {o}"));
        let Some(spec) = specs.iter().find(|s| s.name == m.name) else {
            // The host's member that holds the user's offset.
            let there = specs
                .iter()
                .filter(|s| m.offset.is_some_and(|o| s.offset as u32 <= o))
                .max_by_key(|s| s.offset)
                .map_or_else(
                    || "phongvk writes no member there".into(),
                    |s| {
                        format!(
                            "phongvk writes {} {} at offset {}",
                            s.spelled(),
                            s.name,
                            s.offset
                        )
                    },
                );
            out.push(format!(
                "{file}: {prefix} member {} {} at {offset} is not one of phongvk's ({there}; members are matched by name, so a renamed or reordered block is caught)",
                m.ty, m.name
            ));
            continue;
        };
        let name = format!("{prefix}.{}", m.name);
        let spelled = m.ty.to_string();
        if spelled != spec.spelled() {
            out.push(format!(
                "{file}: {name} is {spelled}, phongvk writes {} there",
                spec.spelled()
            ));
            continue;
        }
        if m.offset != Some(spec.offset as u32) {
            out.push(format!(
                "{file}: {name} at {offset}, expected {}",
                spec.offset
            ));
        }
        if m.row_major {
            out.push(format!(
                "{file}: {name} is row_major, phongvk writes a column-major {spelled}"
            ));
        }
        if let Type::Array {
            element, stride, ..
        } = &m.ty
        {
            if let (Some(expected), Some(stride)) = (spec.stride, stride) {
                if *stride as usize != expected {
                    out.push(format!(
                        "{file}: {name} has an array stride of {stride}, phongvk's elements are {expected} bytes apart"
                    ));
                }
            }
            if let Type::Struct { members, .. } = element.as_ref() {
                members_against(file, &format!("{name}[]"), members, spec.members, out);
            }
        }
    }
}

fn inputs_and_outputs(module: &Module, class: u32) -> Vec<&Variable> {
    let mut v: Vec<&Variable> = module
        .variables
        .iter()
        .filter(|v| v.storage == class && v.builtin.is_none())
        .collect();
    v.sort_by_key(|v| (v.location, v.component));
    v
}

fn writes_position(v: &Variable) -> bool {
    v.storage == storage::OUTPUT
        && (v.builtin == Some(BUILTIN_POSITION)
            || matches!(&v.ty, Type::Struct { members, .. }
                if members.iter().any(|m| m.builtin == Some(BUILTIN_POSITION))))
}

/// `location 2.1` for a variable with a Component decoration.
fn location(v: &Variable) -> String {
    match (v.location, v.component) {
        (Some(l), None | Some(0)) => format!("location {l}"),
        (Some(l), Some(c)) => format!("location {l}.{c}"),
        (None, _) => "no location".into(),
    }
}

fn vertex_inputs(contract: &Interface, vertex: &Module, out: &mut Vec<String>) {
    let file = contract.vertex_file;
    let buffer = contract
        .vertex_inputs
        .iter()
        .map(|i| format!("{} {} {}", i.location, i.name, i.ty))
        .collect::<Vec<_>>()
        .join(", ");
    for v in inputs_and_outputs(vertex, storage::INPUT) {
        let provided = contract
            .vertex_inputs
            .iter()
            .find(|i| Some(i.location) == v.location);
        match provided {
            None => out.push(format!(
                "{file}: input {} ({}) is not provided: the vertex buffer has {buffer}",
                location(v),
                v.declared()
            )),
            Some(i) if v.ty.to_string() != i.ty || v.component.unwrap_or(0) != 0 => {
                out.push(format!(
                    "{file}: input {} is {}, but the vertex buffer provides {} {} there",
                    location(v),
                    v.declared(),
                    i.ty,
                    i.name
                ));
            }
            Some(_) => {}
        }
    }
}

fn interpolation(v: &Variable) -> &'static str {
    match (v.flat, v.noperspective) {
        (true, _) => "flat",
        (false, true) => "noperspective",
        (false, false) => "smooth",
    }
}

fn between_stages(contract: &Interface, vertex: &Module, fragment: &Module, out: &mut Vec<String>) {
    let (vert_file, frag_file) = (contract.vertex_file, contract.fragment_file);
    let outputs = inputs_and_outputs(vertex, storage::OUTPUT);
    let written = || {
        if outputs.is_empty() {
            return "nothing".to_string();
        }
        outputs
            .iter()
            .map(|o| {
                format!(
                    "{} {}",
                    o.location.map_or("?".into(), |l| l.to_string()),
                    o.declared()
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    for input in inputs_and_outputs(fragment, storage::INPUT) {
        let Some(at) = input.location else {
            out.push(format!(
                "{frag_file}: input {} has no location",
                input.declared()
            ));
            continue;
        };
        let component = input.component.unwrap_or(0);
        let covering = outputs.iter().find(|o| {
            o.location
                .is_some_and(|l| l <= at && at < l + o.ty.locations())
                && o.component.unwrap_or(0) == component
        });
        let Some(o) = covering else {
            out.push(format!(
                "{frag_file}: input {} ({}) is not written by {vert_file}: it writes {}",
                location(input),
                input.declared(),
                written()
            ));
            continue;
        };
        if o.location != Some(at) {
            out.push(format!(
                "{frag_file}: input {} is {}, but {vert_file} writes {} at {} there",
                location(input),
                input.declared(),
                o.declared(),
                location(o)
            ));
        } else if o.ty != input.ty && o.ty.to_string() != input.ty.to_string() {
            out.push(format!(
                "{frag_file}: input {} is {}, but {vert_file} writes {} there",
                location(input),
                input.declared(),
                o.ty
            ));
        } else if interpolation(o) != interpolation(input) {
            out.push(format!(
                "{frag_file}: input {} ({}) is {}, but {vert_file}'s output there ({}) is {}",
                location(input),
                input.declared(),
                interpolation(input),
                o.declared(),
                interpolation(o)
            ));
        }
    }
}

fn fragment_outputs(contract: &Interface, fragment: &Module, out: &mut Vec<String>) {
    let file = contract.fragment_file;
    let (at, ty, name) = contract.fragment_output;
    let outputs = inputs_and_outputs(fragment, storage::OUTPUT);
    if !outputs.iter().any(|o| o.location == Some(at)) {
        out.push(format!(
            "{file}: writes no output at location {at}: phongvk's colour attachment takes a {ty} ({name})"
        ));
    }
    for o in outputs {
        if o.location != Some(at) {
            out.push(format!(
                "{file}: output {} ({}) has no attachment: phongvk renders to one colour attachment, location {at} ({ty} {name})",
                location(o),
                o.declared()
            ));
        } else if o.ty.to_string() != ty || o.component.unwrap_or(0) != 0 {
            out.push(format!(
                "{file}: output {} is {}, but phongvk's colour attachment takes a {ty} ({name})",
                location(o),
                o.declared()
            ));
        }
    }
}

fn spec_constants(
    contract: &Interface,
    file: &str,
    module: &Module,
    model: u32,
    out: &mut Vec<String>,
) {
    let sets = if contract.spec_constants.is_empty() {
        "this pipeline sets none".to_string()
    } else {
        let names: Vec<&str> = contract.spec_constants.iter().map(|s| s.name).collect();
        format!(
            "it sets {}..{} ({})",
            contract.spec_constants[0].id,
            contract.spec_constants[names.len() - 1].id,
            names.join(", ")
        )
    };
    for c in &module.spec_constants {
        let named = if c.name.is_empty() {
            String::new()
        } else {
            format!(" ({})", c.name)
        };
        let Some(spec) = contract.spec_constants.iter().find(|s| s.id == c.id) else {
            out.push(format!(
                "{file}: specialization constant {}{named} is not one phongvk sets, so it would keep its default: {sets}",
                c.id
            ));
            continue;
        };
        let spelled = c.ty.to_string();
        if spelled != "int" {
            out.push(format!(
                "{file}: specialization constant {}{named} is {spelled}, phongvk writes {}",
                c.id, spec.writes
            ));
        } else if !c.name.is_empty() && c.name != spec.name {
            out.push(format!(
                "{file}: specialization constant {} is {}, but phongvk writes {} there: {}",
                c.id, c.name, spec.name, spec.writes
            ));
        }
    }
    // The fragment shader is where flat, Gouraud and Phong differ (which
    // input it reads, or whether it lights at all); a vertex shader may
    // light every vertex whatever the shading, so it need not declare it.
    if model != execution_model::FRAGMENT {
        return;
    }
    for spec in contract.spec_constants {
        let declared = module.spec_constants.iter().any(|c| c.id == spec.id);
        if let (Some(why), false) = (spec.required, declared) {
            out.push(required_missing(file, spec, why));
        }
    }
}

fn required_missing(file: &str, spec: &SpecSpec, why: &str) -> String {
    format!(
        "{file}: declares no specialization constant {} ({}), or never uses it: {why}",
        spec.id, spec.name
    )
}
