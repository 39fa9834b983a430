//! B-spline surfaces (thesis §3.2, eq. 5–6) with the thesis's open-uniform
//! knots: for control points 0..=n and order t (degree t − 1),
//! `u_j = 0` for j < t, `j − t + 1` for t ≤ j ≤ n, `n − t + 2` for j > n,
//! j = 0 … n + t. The parameter range [0, n − t + 2] is scaled to [0, 1].
//!
//! The basis is Cox–de Boor's recurrence in the triangular form of Piegl &
//! Tiller (The NURBS Book, A2.2), which has no 0/0 terms. The last span is
//! closed on the right, so u = 1 gives the last control point (the
//! thesis's half-open intervals miss it; see DESIGN.md).

use glam::DVec3;

use super::Mesh;
use super::control::ControlGrid;
use super::grid;
use crate::error::ParamError;

/// A B-spline surface of orders (s, t) over a control grid.
#[derive(Clone, Debug, PartialEq)]
pub struct BSplineSurface {
    /// The control points.
    pub control: ControlGrid,
    /// Orders (s along u, t along v); degree is order − 1.
    pub order: [u32; 2],
    /// Cells along u and v.
    pub segments: [u32; 2],
}

/// The thesis's open-uniform knot vector for `count` control points and
/// order `order` (both at least 1, `order ≤ count`): `count + order` knots.
#[must_use]
pub fn bspline_knots(order: usize, count: usize) -> Vec<f64> {
    let n = count - 1;
    (0..=n + order)
        .map(|j| {
            if j < order {
                0.0
            } else if j <= n {
                (j + 1 - order) as f64
            } else {
                (n + 2 - order) as f64
            }
        })
        .collect()
}

/// The `count` basis values `N_i,order` at the normalised parameter
/// `x ∈ [0, 1]` (clamped), for the thesis's knots. Needs
/// `2 ≤ order ≤ count`; otherwise returns `None`.
#[must_use]
pub fn bspline_basis(order: usize, count: usize, x: f64) -> Option<Vec<f64>> {
    if order < 2 || order > count {
        return None;
    }
    let knots = bspline_knots(order, count);
    let mut out = vec![0.0; count];
    let (first, values) = basis_nonzero(&knots, order, count, x);
    out[first..first + order].copy_from_slice(&values);
    Some(out)
}

/// The `order` nonzero basis values at x and the index of the first.
fn basis_nonzero(knots: &[f64], order: usize, count: usize, x: f64) -> (usize, Vec<f64>) {
    let p = order - 1;
    let top = knots[count];
    let u = x.clamp(0.0, 1.0) * top;
    // The span [knots[span], knots[span + 1]) holding u; the last one is
    // closed, so that u = top lands in it.
    let mut span = p;
    while span + 1 < count && knots[span + 1] <= u {
        span += 1;
    }
    let mut n = vec![0.0; order];
    let mut left = vec![0.0; order];
    let mut right = vec![0.0; order];
    n[0] = 1.0;
    for j in 1..=p {
        left[j] = u - knots[span + 1 - j];
        right[j] = knots[span + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
    (span - p, n)
}

impl BSplineSurface {
    /// Checks orders against the control counts, and the segment counts.
    ///
    /// # Errors
    /// An order below 2 or above the number of control points along its
    /// direction; segment counts of 0 or beyond [`crate::limits`].
    pub fn validate(&self) -> Result<(), ParamError> {
        let counts = [self.control.count_u(), self.control.count_v()];
        for ((&order, count), axis) in self.order.iter().zip(counts).zip(["u", "v"]) {
            if order < 2 || order as usize > count {
                return Err(ParamError::new(
                    "order",
                    format!(
                        "order along {axis} must be from 2 to the {count} control points along {axis}, got {order}"
                    ),
                ));
            }
        }
        grid::check_segments(self.segments, [1, 1])
    }

    /// The dense basis along `axis` (0 = u, 1 = v) at normalised `x`.
    fn basis(&self, axis: usize, x: f64) -> Vec<f64> {
        let count = [self.control.count_u(), self.control.count_v()][axis];
        bspline_basis(self.order[axis] as usize, count, x).unwrap_or_default()
    }

    fn basis_rows(&self, axis: usize, samples: u32) -> Vec<Vec<f64>> {
        (0..=samples)
            .map(|s| self.basis(axis, f64::from(s) / f64::from(samples)))
            .collect()
    }

    /// The surface point at normalised (u, v) ∈ [0, 1]².
    ///
    /// # Errors
    /// As [`BSplineSurface::validate`].
    pub fn eval(&self, u: f64, v: f64) -> Result<DVec3, ParamError> {
        self.validate()?;
        Ok(self
            .control
            .evaluate_grid(&[self.basis(0, u)], &[self.basis(1, v)])[0])
    }

    /// Tessellates the surface into `segments[0] × segments[1]` cells.
    ///
    /// # Errors
    /// As [`BSplineSurface::validate`].
    pub fn to_mesh(&self) -> Result<Mesh, ParamError> {
        self.validate()?;
        let [nu, nv] = self.segments;
        let points = self
            .control
            .evaluate_grid(&self.basis_rows(0, nu), &self.basis_rows(1, nv));
        Ok(grid::build_open(nu, nv, &points))
    }
}
