//! A triangle mesh given vertex by vertex: built by hand as in thesis §3.4
//! and A.2 (each new triangle attached to the nearest free edge), or
//! imported from an OBJ file.
//!
//! Without explicit (u, v), the mesh gets continuous ones, chart by chart
//! ([`super::charts`]), so every mesh can carry a texture.

use glam::{DVec2, DVec3, Vec2};

use super::{Mesh, Vertex};
use crate::error::ParamError;
use crate::limits::{MAX_MESH_TRIANGLES, MAX_MESH_VERTICES};

/// Positions, optional (u, v) per vertex, and counter-clockwise triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Surface parameters per vertex, or `None` for conformal charts.
    pub uvs: Option<Vec<DVec2>>,
    /// Triangles as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
}

/// Distance from `p` to the segment [a, b].
fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + t * ab).distance(p)
}

impl TriangleMesh {
    /// An empty mesh.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    fn push_vertex(&mut self, p: DVec3) -> u32 {
        self.positions.push(p);
        if let Some(uvs) = &mut self.uvs {
            uvs.push(DVec2::ZERO);
        }
        u32::try_from(self.positions.len() - 1).unwrap_or(u32::MAX)
    }

    /// Adds a free-standing triangle (a, b, c), counter-clockwise; its
    /// index.
    pub fn add_triangle(&mut self, a: DVec3, b: DVec3, c: DVec3) -> usize {
        let tri = [a, b, c].map(|p| self.push_vertex(p));
        self.triangles.push(tri);
        self.triangles.len() - 1
    }

    /// The boundary edge (used by one triangle only, as its directed edge
    /// `[from, to]`) nearest to `p`; ties go to the earliest. `None` when
    /// the mesh has no boundary edge.
    #[must_use]
    pub fn nearest_edge(&self, p: DVec3) -> Option<[u32; 2]> {
        let mut uses: std::collections::HashMap<[u32; 2], u32> = std::collections::HashMap::new();
        for &[a, b, c] in &self.triangles {
            for (x, y) in [(a, b), (b, c), (c, a)] {
                *uses.entry([x.min(y), x.max(y)]).or_insert(0) += 1;
            }
        }
        let mut best: Option<([u32; 2], f64)> = None;
        for &[a, b, c] in &self.triangles {
            for (x, y) in [(a, b), (b, c), (c, a)] {
                if uses[&[x.min(y), x.max(y)]] != 1 {
                    continue;
                }
                let d = segment_distance(p, self.positions[x as usize], self.positions[y as usize]);
                if best.is_none_or(|(_, bd)| d < bd) {
                    best = Some(([x, y], d));
                }
            }
        }
        best.map(|(e, _)| e)
    }

    /// Attaches a new triangle joining `p` to the nearest boundary edge,
    /// wound to match its neighbour (thesis A.2); returns its index, or
    /// `None` when there is no edge to attach to (add a triangle first).
    pub fn attach(&mut self, p: DVec3) -> Option<usize> {
        let [from, to] = self.nearest_edge(p)?;
        let new = self.push_vertex(p);
        // The neighbour runs from → to; the new triangle runs to → from.
        self.triangles.push([to, from, new]);
        Some(self.triangles.len() - 1)
    }

    /// Removes the last triangle added (thesis A.2, middle button) and the
    /// vertices at the end of the list that no triangle uses any more.
    /// Returns whether there was one.
    pub fn remove_last(&mut self) -> bool {
        if self.triangles.pop().is_none() {
            return false;
        }
        while let Some(last) = self.positions.len().checked_sub(1) {
            let last = last as u32;
            if self.triangles.iter().any(|t| t.contains(&last)) {
                break;
            }
            self.positions.pop();
            if let Some(uvs) = &mut self.uvs {
                uvs.pop();
            }
        }
        true
    }

    /// Checks sizes, indices and values.
    ///
    /// # Errors
    /// No triangles, an index out of range, a non-finite coordinate, a `uvs`
    /// list of the wrong length, or more than [`crate::limits`] allow.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.positions.len() > MAX_MESH_VERTICES {
            return Err(ParamError::limit(
                "vertices",
                format!(
                    "{} vertices; the most is {MAX_MESH_VERTICES}",
                    self.positions.len()
                ),
            ));
        }
        if self.triangles.len() > MAX_MESH_TRIANGLES {
            return Err(ParamError::limit(
                "triangles",
                format!(
                    "{} triangles; the most is {MAX_MESH_TRIANGLES}",
                    self.triangles.len()
                ),
            ));
        }
        if self.triangles.is_empty() {
            return Err(ParamError::new(
                "triangles",
                "a mesh needs at least one triangle",
            ));
        }
        let fits = |xs: &[f64]| xs.iter().all(|&x| crate::limits::fits_f32(x));
        if let Some(k) = self.positions.iter().position(|p| !fits(&p.to_array())) {
            return Err(ParamError::new(
                "vertices",
                format!("vertex {k} is not finite (or beyond ±3.4e38, the f32 range)"),
            ));
        }
        let n = self.positions.len();
        for (t, tri) in self.triangles.iter().enumerate() {
            if let Some(i) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(ParamError::new(
                    "triangles",
                    format!("triangle {t} uses vertex {i}, but there are {n} vertices"),
                ));
            }
        }
        if let Some(uvs) = &self.uvs {
            if uvs.len() != n {
                return Err(ParamError::new(
                    "uvs",
                    format!("{} uv pairs for {n} vertices", uvs.len()),
                ));
            }
            if let Some(k) = uvs.iter().position(|uv| !fits(&uv.to_array())) {
                return Err(ParamError::new(
                    "uvs",
                    format!("uv {k} is not finite (or beyond ±3.4e38, the f32 range)"),
                ));
            }
        }
        Ok(())
    }

    /// The render mesh: shared vertices, averaged normals; without (u, v),
    /// the conformal charts of [`super::charts::parameterize`] (vertices
    /// split along the charts' seams, each copy keeping the shared
    /// normal).
    ///
    /// # Errors
    /// As [`TriangleMesh::validate`].
    pub fn to_mesh(&self) -> Result<Mesh, ParamError> {
        self.validate()?;
        let vertex = |p: &DVec3, uv: DVec2| Vertex {
            position: p.as_vec3(),
            normal: glam::Vec3::Z,
            uv: Vec2::new(uv.x as f32, uv.y as f32),
        };
        let mut mesh = Mesh {
            vertices: self
                .positions
                .iter()
                .enumerate()
                .map(|(k, p)| vertex(p, self.uvs.as_ref().map_or(DVec2::ZERO, |uv| uv[k])))
                .collect(),
            triangles: self.triangles.clone(),
        };
        mesh.compute_normals();
        if self.uvs.is_some() {
            return Ok(mesh);
        }
        let charts = super::charts::parameterize(&self.positions, &self.triangles);
        let vertices = charts
            .source
            .iter()
            .zip(&charts.uv)
            .map(|(&v, &uv)| Vertex {
                uv: Vec2::new(uv.x as f32, uv.y as f32),
                ..mesh.vertices[v as usize]
            })
            .collect();
        Ok(Mesh {
            vertices,
            triangles: charts.triangles.clone(),
        })
    }
}
