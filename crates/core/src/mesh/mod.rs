//! Geometry (thesis §3): every model becomes a [`Mesh`] of triangles with
//! shared vertices, averaged normals and surface parameters (u, v).
//!
//! Generators: [`Superquadric`] (superellipsoid, superhyperboloid of one
//! piece, supertoroid), [`BezierSurface`], [`BSplineSurface`] and the
//! hand-built or imported [`TriangleMesh`]. A [`Model`] pairs one of them
//! with its [`Transform`] steps.
//!
//! Conventions: the world is right-handed with z up; triangles wind
//! counter-clockwise seen from the side their normal points to (outside, for
//! closed surfaces); (u, v) lie in [0, 1]². Generators evaluate in f64 and
//! store f32.

mod bezier;
mod bspline;
pub mod charts;
mod control;
mod grid;
mod model;
mod normals;
mod superquadric;
mod transform;
mod triangles;

pub use bezier::BezierSurface;
pub use bspline::{BSplineSurface, bspline_basis, bspline_knots};
pub use control::ControlGrid;
pub use model::{Geometry, Model};
pub use superquadric::{EXPONENT_RANGE, Shape, Superquadric, V_MAX_LIMIT, signed_pow};
pub use transform::{Transform, world_from_object};
pub use triangles::TriangleMesh;

use glam::{DMat3, DMat4, DVec3, Vec2, Vec3};

/// One shared vertex: position, unit normal and surface parameters.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vertex {
    /// Position (object or world space, as the mesh says).
    pub position: Vec3,
    /// Unit normal: the normalised average of the adjacent face normals.
    pub normal: Vec3,
    /// Surface parameters (u, v) in [0, 1]², used as texture coordinates
    /// (s, t) by the `uv` mapping.
    pub uv: Vec2,
}

/// A triangle mesh with a shared vertex list (thesis §3.1).
///
/// # Guarantees
/// Meshes made by this module have every index in range, finite positions,
/// and unit normals (a vertex whose faces all have zero area gets +z).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// The shared vertices.
    pub vertices: Vec<Vertex>,
    /// Counter-clockwise triangles, as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The three positions of triangle `t`.
    ///
    /// # Panics
    /// If `t` or one of its indices is out of range.
    #[must_use]
    pub fn triangle_positions(&self, t: usize) -> [Vec3; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize].position)
    }

    /// The unit normal of triangle `t` from its winding; for a triangle of
    /// (near) zero area, the normalised mean of its vertex normals, or +z.
    ///
    /// # Panics
    /// If `t` or one of its indices is out of range.
    #[must_use]
    pub fn face_normal(&self, t: usize) -> Vec3 {
        let [a, b, c] = self.triangle_positions(t);
        normals::face_normal(a, b, c).unwrap_or_else(|| {
            let n: Vec3 = self.triangles[t]
                .iter()
                .map(|&i| self.vertices[i as usize].normal)
                .sum();
            n.try_normalize().unwrap_or(Vec3::Z)
        })
    }

    /// Axis-aligned bounds `(min, max)`, or `None` for an empty mesh.
    #[must_use]
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = self.vertices.first()?.position;
        Some(self.vertices.iter().fold((first, first), |(lo, hi), v| {
            (lo.min(v.position), hi.max(v.position))
        }))
    }

    /// Recomputes every vertex normal as the normalised average of the unit
    /// normals of its non-degenerate adjacent faces, welding vertices that
    /// share a position (so seams and poles shade without a crease).
    pub fn compute_normals(&mut self) {
        normals::compute_normals(self);
    }

    /// This mesh moved by `m` (positions by `m`, normals by its inverse
    /// transpose). A mirroring `m` (negative determinant) reverses the
    /// winding so normals still point outward.
    ///
    /// `m` must be invertible; the scene reader guarantees it for scene
    /// transforms. A singular `m` gives +z normals.
    #[must_use]
    pub fn transformed(&self, m: &DMat4) -> Mesh {
        let linear = DMat3::from_mat4(*m);
        let normal_matrix = linear.inverse().transpose();
        let mirror = linear.determinant() < 0.0;
        let vertices = self
            .vertices
            .iter()
            .map(|v| {
                let p = m.transform_point3(v.position.as_dvec3());
                let n = (normal_matrix * v.normal.as_dvec3())
                    .try_normalize()
                    .unwrap_or(DVec3::Z);
                Vertex {
                    position: p.as_vec3(),
                    normal: n.as_vec3(),
                    uv: v.uv,
                }
            })
            .collect();
        let triangles = if mirror {
            self.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect()
        } else {
            self.triangles.clone()
        };
        Mesh {
            vertices,
            triangles,
        }
    }

    /// Appends `other`, offsetting its indices.
    pub fn append(&mut self, other: &Mesh) {
        let base = u32::try_from(self.vertices.len()).unwrap_or(u32::MAX);
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    /// Whether every position, normal and uv is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.vertices
            .iter()
            .all(|v| v.position.is_finite() && v.normal.is_finite() && v.uv.is_finite())
    }
}
