//! Tessellation of a parametric surface over a regular (u, v) grid into
//! counter-clockwise triangles (normal along ∂P/∂u × ∂P/∂v).
//!
//! Closed directions (`wrap_u`, `wrap_v`) repeat the first column or row's
//! positions bit for bit in the last, so normals weld across the seam while
//! (u, v) run to 1. A pole row (`pole_south`, `pole_north`: the whole row is
//! one point) gets one vertex per cell at the cell's mid u, and its cells
//! become single triangles instead of a quad with a zero-area half.

use glam::{DVec3, Vec2};

use super::{Mesh, Vertex};

/// The shape of a grid: cell counts and which edges close or collapse.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GridSpec {
    pub nu: u32,
    pub nv: u32,
    pub wrap_u: bool,
    pub wrap_v: bool,
    pub pole_south: bool,
    pub pole_north: bool,
}

/// Builds the mesh of `spec`, with positions from `eval(i, j)` for grid
/// node (i, j), i in 0..=nu along u, j in 0..=nv along v. For a wrapped
/// direction the last node is evaluated as the first. Normals are computed.
pub(crate) fn build(spec: GridSpec, mut eval: impl FnMut(u32, u32) -> DVec3) -> Mesh {
    let GridSpec { nu, nv, .. } = spec;
    let cols = nu as usize + 1;
    let rows = nv as usize + 1;
    let mut vertices = Vec::with_capacity(cols * rows);
    let mut triangles = Vec::with_capacity(2 * nu as usize * nv as usize);

    // Row j of the regular grid starts at index row_start[j]; a pole row
    // holds nu vertices instead of nu + 1.
    let mut row_start = Vec::with_capacity(rows);
    for j in 0..=nv {
        row_start.push(u32::try_from(vertices.len()).unwrap_or(u32::MAX));
        let jv = if spec.wrap_v && j == nv { 0 } else { j };
        let v = j as f32 / nv as f32;
        let is_pole = (j == 0 && spec.pole_south) || (j == nv && spec.pole_north);
        if is_pole {
            let p = eval(0, jv).as_vec3();
            for i in 0..nu {
                let u = (i as f32 + 0.5) / nu as f32;
                vertices.push(vertex(p, u, v));
            }
        } else {
            for i in 0..=nu {
                let iu = if spec.wrap_u && i == nu { 0 } else { i };
                let p = eval(iu, jv).as_vec3();
                vertices.push(vertex(p, i as f32 / nu as f32, v));
            }
        }
    }

    for j in 0..nv {
        let (lo, hi) = (row_start[j as usize], row_start[j as usize + 1]);
        let south_pole = j == 0 && spec.pole_south;
        let north_pole = j + 1 == nv && spec.pole_north;
        for i in 0..nu {
            match (south_pole, north_pole) {
                (true, true) => {} // a single cell between two poles has no area
                (true, false) => triangles.push([lo + i, hi + i + 1, hi + i]),
                (false, true) => triangles.push([lo + i, lo + i + 1, hi + i]),
                (false, false) => {
                    let (a, b, c, d) = (lo + i, lo + i + 1, hi + i + 1, hi + i);
                    triangles.push([a, b, c]);
                    triangles.push([a, c, d]);
                }
            }
        }
    }

    let mut mesh = Mesh {
        vertices,
        triangles,
    };
    mesh.compute_normals();
    mesh
}

/// Builds an open (unwrapped, pole-free) grid mesh from its
/// `(nu + 1)·(nv + 1)` node positions, row by row along u.
pub(crate) fn build_open(nu: u32, nv: u32, points: &[DVec3]) -> Mesh {
    let spec = GridSpec {
        nu,
        nv,
        wrap_u: false,
        wrap_v: false,
        pole_south: false,
        pole_north: false,
    };
    let cols = nu as usize + 1;
    build(spec, |i, j| points[j as usize * cols + i as usize])
}

fn vertex(p: glam::Vec3, u: f32, v: f32) -> Vertex {
    Vertex {
        position: p,
        normal: glam::Vec3::Z,
        uv: Vec2::new(u, v),
    }
}

/// Checks a `segments = [nu, nv]` pair: at least `min` cells each way, at
/// most [`crate::limits::MAX_SEGMENTS`] each way and
/// [`crate::limits::MAX_CELLS`] in all.
pub(crate) fn check_segments(
    segments: [u32; 2],
    min: [u32; 2],
) -> Result<(), crate::error::ParamError> {
    use crate::error::ParamError;
    use crate::limits::{MAX_CELLS, MAX_SEGMENTS};
    for (axis, (&s, &lo)) in ["u", "v"].iter().zip(segments.iter().zip(&min)) {
        if s < lo {
            return Err(ParamError::new(
                "segments",
                format!("needs at least {lo} segments along {axis}, got {s}"),
            ));
        }
        if s > MAX_SEGMENTS {
            return Err(ParamError::limit(
                "segments",
                format!("{s} segments along {axis}; the most is {MAX_SEGMENTS}"),
            ));
        }
    }
    let cells = u64::from(segments[0]) * u64::from(segments[1]);
    if cells > MAX_CELLS {
        return Err(ParamError::limit(
            "segments",
            format!("{cells} cells in all; the most is {MAX_CELLS}"),
        ));
    }
    Ok(())
}
