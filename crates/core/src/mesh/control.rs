//! A rectangular grid of control points for Bézier and B-spline surfaces.
//!
//! Rows advance in v, points within a row advance in u, as in scene files
//! (`control_points` is a list of rows).

use glam::DVec3;

use crate::error::ParamError;

/// `count_u × count_v` control points, row by row (rows advance in v).
///
/// # Guarantees
/// At least 2 points each way, every coordinate finite.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlGrid {
    count_u: usize,
    count_v: usize,
    points: Vec<DVec3>,
}

impl ControlGrid {
    /// A grid from its rows (rows advance in v, points in a row in u).
    ///
    /// # Errors
    /// Fewer than 2 rows or 2 points a row, rows of different lengths, more
    /// than `max` points either way, or a coordinate that is not finite.
    pub fn from_rows(rows: &[Vec<DVec3>], max: usize) -> Result<Self, ParamError> {
        const FIELD: &str = "control_points";
        let count_v = rows.len();
        let count_u = rows.first().map_or(0, Vec::len);
        if count_v < 2 || count_u < 2 {
            return Err(ParamError::new(
                FIELD,
                format!(
                    "needs at least 2 rows of at least 2 points, got {count_v} rows of {count_u}"
                ),
            ));
        }
        if count_u > max || count_v > max {
            return Err(ParamError::limit(
                FIELD,
                format!("{count_u}×{count_v} points; the most is {max} each way"),
            ));
        }
        if let Some((j, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != count_u) {
            return Err(ParamError::new(
                FIELD,
                format!(
                    "row {j} has {} points, row 0 has {count_u}; rows must be equally long",
                    row.len()
                ),
            ));
        }
        let points: Vec<DVec3> = rows.iter().flatten().copied().collect();
        if let Some(k) = points.iter().position(|p| !p.is_finite()) {
            return Err(ParamError::new(
                FIELD,
                format!("point {} of row {} is not finite", k % count_u, k / count_u),
            ));
        }
        Ok(Self {
            count_u,
            count_v,
            points,
        })
    }

    /// Points along u (the length of a row).
    #[must_use]
    pub fn count_u(&self) -> usize {
        self.count_u
    }

    /// Points along v (the number of rows).
    #[must_use]
    pub fn count_v(&self) -> usize {
        self.count_v
    }

    /// Point i along u of row j.
    ///
    /// # Panics
    /// If `i` or `j` is out of range.
    #[must_use]
    pub fn get(&self, i: usize, j: usize) -> DVec3 {
        assert!(
            i < self.count_u && j < self.count_v,
            "control point out of range"
        );
        self.points[j * self.count_u + i]
    }

    /// The rows, for writing files.
    pub fn rows(&self) -> impl Iterator<Item = &[DVec3]> {
        self.points.chunks(self.count_u)
    }

    /// Evaluates the tensor-product surface `Σ_i Σ_j P_ij·Bu_i·Bv_j` on a
    /// grid, given the basis values at each u sample (`basis_u[s]`, one value
    /// per column) and each v sample (`basis_v[t]`, one per row). Returns
    /// points indexed `[t][s]`, flattened. Costs
    /// O(samples_v·points + samples_u·samples_v·count_u).
    pub(crate) fn evaluate_grid(&self, basis_u: &[Vec<f64>], basis_v: &[Vec<f64>]) -> Vec<DVec3> {
        let mut out = Vec::with_capacity(basis_u.len() * basis_v.len());
        let mut column = vec![DVec3::ZERO; self.count_u];
        for bv in basis_v {
            // Curve through the columns at this v.
            for (i, c) in column.iter_mut().enumerate() {
                *c = bv
                    .iter()
                    .enumerate()
                    .filter(|(_, w)| **w != 0.0)
                    .map(|(j, w)| *w * self.points[j * self.count_u + i])
                    .sum();
            }
            for bu in basis_u {
                out.push(
                    bu.iter()
                        .zip(&column)
                        .filter(|(w, _)| **w != 0.0)
                        .map(|(w, c)| *w * *c)
                        .sum(),
                );
            }
        }
        out
    }
}
