//! Vertex normals as the thesis computes them (§3.1): the normalised average
//! of the unit normals of the faces sharing a vertex.
//!
//! Vertices with the same position are welded for this average, so a seam
//! (u = 0 and u = 1) or a pole, whose vertices are duplicated only to carry
//! different (u, v), shades without a crease. Generators make seam positions
//! bit-identical for this. Faces of (near) zero area have no normal and are
//! left out; a vertex with no other face gets +z.

use std::collections::HashMap;

use glam::{DVec3, Vec3};

use super::Mesh;

/// Relative size below which a cross product counts as zero: the sine of
/// the smallest angle f32 positions can resolve, with margin.
const DEGENERATE_SINE: f64 = 1e-7;

/// Unit normal of the counter-clockwise triangle (a, b, c), computed in f64,
/// or `None` when its area is zero or below what f32 positions can resolve.
#[must_use]
pub(crate) fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Option<Vec3> {
    let (a, b, c) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
    let (e1, e2) = (b - a, c - a);
    let cross = e1.cross(e2);
    let len = cross.length();
    let scale = e1.length() * e2.length();
    (len.is_finite() && len > DEGENERATE_SINE * scale && len > 0.0).then(|| (cross / len).as_vec3())
}

/// Position key for welding: the bits of each coordinate, with −0 taken as +0.
fn key(p: Vec3) -> [u32; 3] {
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

pub(crate) fn compute_normals(mesh: &mut Mesh) {
    let mut group_of: HashMap<[u32; 3], u32> = HashMap::with_capacity(mesh.vertices.len());
    let groups: Vec<u32> = mesh
        .vertices
        .iter()
        .map(|v| {
            let next = u32::try_from(group_of.len()).unwrap_or(u32::MAX);
            *group_of.entry(key(v.position)).or_insert(next)
        })
        .collect();
    let mut sums = vec![DVec3::ZERO; group_of.len()];
    for tri in &mesh.triangles {
        let [a, b, c] = tri.map(|i| mesh.vertices[i as usize].position);
        if let Some(n) = face_normal(a, b, c) {
            let n = n.as_dvec3();
            // A face touches each welded group once, even when two of its
            // corners share a position.
            let g = tri.map(|i| groups[i as usize]);
            sums[g[0] as usize] += n;
            if g[1] != g[0] {
                sums[g[1] as usize] += n;
            }
            if g[2] != g[0] && g[2] != g[1] {
                sums[g[2] as usize] += n;
            }
        }
    }
    for (v, &g) in mesh.vertices.iter_mut().zip(&groups) {
        let s = sums[g as usize];
        v.normal = s.try_normalize().map_or(Vec3::Z, DVec3::as_vec3);
    }
}
