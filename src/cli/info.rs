//! `phongvk info FILE` (and `render --obj FILE --list`): what the OBJ reader
//! made of a file — parts, materials, textures, counts, bounds — and every
//! warning, without rendering.

use std::path::{Path, PathBuf};

use clap::Args;

use phongvk::error::Result;
use phongvk::mesh::{read_obj, Materials, ObjFile};

#[derive(Args)]
pub struct InfoArgs {
    /// The OBJ file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Fail (exit 1) if the file needed any repair.
    #[arg(long)]
    pub strict: bool,
}

pub fn run(args: &InfoArgs) -> Result<()> {
    let file = read_obj(&args.file, Materials::Read)?;
    print!("{}", describe(&file));
    if args.strict {
        phongvk::mesh::strict(&file.warnings)?;
    }
    Ok(())
}

/// `render --obj FILE --list`: the report of the file `--material` would
/// draw (its MTL files read unless `--material lecture`).
pub fn list(args: &super::render::args::RenderArgs) -> Result<()> {
    let Some(path) = &args.obj else {
        return Ok(());
    };
    let materials = match args.material {
        super::render::args::MaterialArg::File => Materials::Read,
        super::render::args::MaterialArg::Lecture => Materials::Ignore,
    };
    let file = read_obj(path, materials)?;
    print!("{}", describe(&file));
    if args.strict {
        phongvk::mesh::strict(&file.warnings)?;
    }
    Ok(())
}

/// The report, as printed.
#[must_use]
pub fn describe(file: &ObjFile) -> String {
    let mut out = String::new();
    let c = file.counts;
    let merged = file.merged();
    let (centre, radius) = merged.bounding_sphere();
    let (lo, hi) = merged.vertices.iter().fold(
        ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]),
        |(lo, hi), v| {
            (
                [0, 1, 2].map(|k| lo[k].min(v.position[k])),
                [0, 1, 2].map(|k| hi[k].max(v.position[k])),
            )
        },
    );
    out += &format!("{} ({})\n", file.path.display(), file.encoding);
    out += &format!(
        "  statements: {} v, {} vt, {} vn, {} f, {} o/g\n",
        c.positions, c.tex_coords, c.normals, c.faces, c.groups
    );
    out += &format!(
        "  mesh: {} triangles, {} vertices\n",
        merged.triangle_count(),
        merged.vertices.len()
    );
    out += &format!(
        "  bounds: {} .. {}; bounding sphere centre {} radius {}\n",
        triple(lo),
        triple(hi),
        triple(centre.as_vec3().to_array()),
        short(radius)
    );
    if file.mtl_files.is_empty() {
        out += "  MTL files: none\n";
    }
    for mtl in &file.mtl_files {
        let count = file.materials.iter().filter(|m| &m.file == mtl).count();
        out += &format!("  MTL file: {} ({count} materials)\n", mtl.display());
    }
    out += &format!("  parts: {}\n", file.parts.len());
    for part in &file.parts {
        let name = part
            .material
            .as_ref()
            .map_or("(default material)".to_owned(), |m| format!("{:?}", m.name));
        out += &format!(
            "    {name}: {} triangles, {} vertices",
            part.mesh.triangle_count(),
            part.mesh.vertices.len()
        );
        if let Some(m) = &part.material {
            if let Some(kd) = m.diffuse {
                out += &format!(", Kd {}", triple(kd.value));
            }
            if let Some(ns) = m.shininess {
                out += &format!(", Ns {}", ns.value);
            }
            if let Some(t) = &m.diffuse_texture {
                out += &format!(", map_Kd {}{}", t.path.display(), dimensions(&t.path));
            }
        }
        let groups: Vec<&str> = part
            .groups
            .iter()
            .map(|g| if g.is_empty() { "(none)" } else { g.as_str() })
            .collect();
        out += &format!("; groups: {}\n", groups.join(", "));
    }
    if file.warnings.is_empty() {
        out += "  warnings: none\n";
    } else {
        out += &format!("  warnings: {}\n", file.warnings.len());
        for w in &file.warnings {
            out += &format!("    {w}\n");
        }
    }
    out
}

/// ` (W×H)` of an image file, or why it cannot be read.
fn dimensions(path: &Path) -> String {
    match image::image_dimensions(path) {
        Ok((w, h)) => format!(" ({w}x{h})"),
        Err(e) => format!(" (unreadable: {e})"),
    }
}

fn triple(v: [f32; 3]) -> String {
    format!(
        "({}, {}, {})",
        short(f64::from(v[0])),
        short(f64::from(v[1])),
        short(f64::from(v[2]))
    )
}

/// Six significant digits, without trailing zeros.
fn short(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}
