//! The ways input meshes come broken, for the `DegenerateMesh` hazard.

use crate::mesh::Mesh;

/// One way a triangle comes broken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Breakage {
    /// A corner moved onto another: zero area.
    ZeroArea,
    /// A vertex normal zeroed.
    ZeroNormal,
    /// A vertex normal flipped, so the interpolated normal passes through 0.
    FlippedNormal,
}

/// Every breakage, in the order [`degrade`] takes them.
pub const BREAKAGES: [Breakage; 3] = [
    Breakage::ZeroArea,
    Breakage::ZeroNormal,
    Breakage::FlippedNormal,
];

/// Breaks `count` triangles of `mesh`, every 7th from the one at `k` ∈
/// [−1, 1] along the index list, each the next way of [`BREAKAGES`].
pub fn degrade(mesh: &mut Mesh, count: usize, k: f64) {
    let triangles = mesh.indices.len() / 3;
    let start = ((k + 1.0) / 2.0 * triangles as f64) as usize;
    for n in 0..count {
        let t = (start + n * 7) % triangles;
        let [a, b, _] = [0, 1, 2].map(|c| mesh.indices[3 * t + c] as usize);
        match BREAKAGES[n % BREAKAGES.len()] {
            Breakage::ZeroArea => mesh.vertices[b].position = mesh.vertices[a].position,
            Breakage::ZeroNormal => mesh.vertices[a].normal = [0.0; 3],
            Breakage::FlippedNormal => {
                mesh.vertices[a].normal = mesh.vertices[a].normal.map(|x| -x);
            }
        }
    }
}
