//! Bézier surfaces (thesis §3.2, eq. 2–4):
//! `P(u, v) = Σ_j Σ_k p_jk·B_j,m(u)·B_k,n(v)` with the Bernstein polynomials
//! `B_i,n(u) = C(n, i)·uⁱ·(1 − u)ⁿ⁻ⁱ`, evaluated by de Casteljau's recurrence
//! (stable, never negative, summing to 1).

use glam::DVec3;

use super::Mesh;
use super::control::ControlGrid;
use super::grid;
use crate::error::ParamError;

/// A Bézier surface of degree (count_u − 1, count_v − 1).
#[derive(Clone, Debug, PartialEq)]
pub struct BezierSurface {
    /// The (m + 1) × (n + 1) control points.
    pub control: ControlGrid,
    /// Cells along u and v.
    pub segments: [u32; 2],
}

/// The `degree + 1` Bernstein basis values at `u`, by de Casteljau's
/// recurrence.
#[must_use]
pub fn bernstein(degree: usize, u: f64) -> Vec<f64> {
    let mut b = vec![0.0; degree + 1];
    b[0] = 1.0;
    for d in 1..=degree {
        for i in (1..=d).rev() {
            b[i] = (1.0 - u) * b[i] + u * b[i - 1];
        }
        b[0] *= 1.0 - u;
    }
    b
}

impl BezierSurface {
    /// Checks the segment counts (the control grid checked itself).
    ///
    /// # Errors
    /// Segment counts of 0 or beyond [`crate::limits`].
    pub fn validate(&self) -> Result<(), ParamError> {
        grid::check_segments(self.segments, [1, 1])
    }

    /// The surface point at (u, v) ∈ [0, 1]².
    #[must_use]
    pub fn eval(&self, u: f64, v: f64) -> DVec3 {
        let bu = bernstein(self.control.count_u() - 1, u);
        let bv = bernstein(self.control.count_v() - 1, v);
        self.control.evaluate_grid(&[bu], &[bv])[0]
    }

    /// The same surface with its u degree raised by one: the new control
    /// points are `q_i = (i/(m+1))·p_(i−1) + (1 − i/(m+1))·p_i`.
    ///
    /// # Errors
    /// If the raised grid would exceed [`crate::limits::MAX_BEZIER_POINTS`].
    pub fn elevate_u(&self) -> Result<Self, ParamError> {
        let (cu, cv) = (self.control.count_u(), self.control.count_v());
        let m1 = cu as f64;
        let rows: Vec<Vec<DVec3>> = (0..cv)
            .map(|j| {
                (0..=cu)
                    .map(|i| {
                        let a = i as f64 / m1;
                        let prev = if i > 0 {
                            self.control.get(i - 1, j)
                        } else {
                            DVec3::ZERO
                        };
                        let here = if i < cu {
                            self.control.get(i, j)
                        } else {
                            DVec3::ZERO
                        };
                        a * prev + (1.0 - a) * here
                    })
                    .collect()
            })
            .collect();
        Ok(Self {
            control: ControlGrid::from_rows(&rows, crate::limits::MAX_BEZIER_POINTS)?,
            segments: self.segments,
        })
    }

    /// Tessellates the surface into `segments[0] × segments[1]` cells.
    ///
    /// # Errors
    /// As [`BezierSurface::validate`].
    pub fn to_mesh(&self) -> Result<Mesh, ParamError> {
        self.validate()?;
        let [nu, nv] = self.segments;
        let basis_u: Vec<Vec<f64>> = (0..=nu)
            .map(|i| bernstein(self.control.count_u() - 1, f64::from(i) / f64::from(nu)))
            .collect();
        let basis_v: Vec<Vec<f64>> = (0..=nv)
            .map(|j| bernstein(self.control.count_v() - 1, f64::from(j) / f64::from(nv)))
            .collect();
        let points = self.control.evaluate_grid(&basis_u, &basis_v);
        Ok(grid::build_open(nu, nv, &points))
    }
}
