//! SET S-PARS (thesis fig. A.2): the superquadric exponents and
//! coefficients, `k` and `v_max`, control-point and generated-point counts,
//! B-spline orders and the initial location — checked with the core's own
//! limits, field by field.

use txtmp_core::ParamError;
use txtmp_core::glam::DVec3;
use txtmp_core::limits::{MAX_BEZIER_POINTS, MAX_BSPLINE_POINTS};
use txtmp_core::mesh::{BSplineSurface, BezierSurface, ControlGrid, Geometry, Shape, Superquadric};

use crate::doc::Kind;

/// The surface parameters of the Fig. A.2 window.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceParams {
    /// North–south squareness exponent.
    pub m: f64,
    /// West–east squareness exponent.
    pub n: f64,
    /// Coefficients of x, y and z.
    pub a: [f64; 3],
    /// Supertoroid ring radius (> 1).
    pub k: f64,
    /// Superhyperboloid extent, radians.
    pub v_max: f64,
    /// Control points: rows, then points a row.
    pub control: [u32; 2],
    /// Generated points (segments): along u, along v.
    pub generated: [u32; 2],
    /// B-spline orders along u and v.
    pub order: [u32; 2],
    /// Where a new model is placed.
    pub location: DVec3,
}

impl Default for SurfaceParams {
    fn default() -> Self {
        Self {
            m: 1.0,
            n: 1.0,
            a: [1.0; 3],
            k: 3.0,
            v_max: 1.0,
            control: [4, 4],
            generated: [16, 16],
            order: [3, 3],
            location: DVec3::ZERO,
        }
    }
}

impl SurfaceParams {
    /// These parameters with the values `g` carries (so the window opens
    /// on the selected model's own).
    #[must_use]
    pub fn taking(mut self, g: &Geometry) -> Self {
        match g {
            Geometry::Superquadric(q) => {
                (self.m, self.n, self.a, self.generated) = (q.m, q.n, q.a, q.segments);
                match q.shape {
                    Shape::Superhyperboloid { v_max } => self.v_max = v_max,
                    Shape::Supertoroid { k } => self.k = k,
                    _ => {}
                }
            }
            Geometry::Bezier(b) => {
                self.control = counts(&b.control);
                self.generated = b.segments;
            }
            Geometry::BSpline(b) => {
                self.control = counts(&b.control);
                self.generated = b.segments;
                self.order = b.order;
            }
            _ => {}
        }
        self
    }

    /// Control points a surface takes: rows × points a row.
    #[must_use]
    pub fn control_count(&self) -> usize {
        self.control[0] as usize * self.control[1] as usize
    }

    /// A superquadric of `shape` with these parameters.
    #[must_use]
    pub fn superquadric(&self, shape: Shape) -> Superquadric {
        let shape = match shape {
            Shape::Superhyperboloid { .. } => Shape::Superhyperboloid { v_max: self.v_max },
            Shape::Supertoroid { .. } => Shape::Supertoroid { k: self.k },
            other => other,
        };
        Superquadric {
            shape,
            m: self.m,
            n: self.n,
            a: self.a,
            segments: self.generated,
        }
    }

    /// Checks the fields that apply to `kind` with the core's rules: every
    /// superquadric shape, or a surface of these counts.
    ///
    /// # Errors
    /// The first invalid field, named as in scene files.
    pub fn check(&self, kind: Kind) -> Result<(), ParamError> {
        if !self.location.is_finite() {
            return Err(ParamError::new("location", "must be finite"));
        }
        match kind {
            Kind::Superquadric => [
                Shape::Superellipsoid,
                Shape::Superhyperboloid { v_max: 0.0 },
                Shape::Supertoroid { k: 0.0 },
            ]
            .into_iter()
            .try_for_each(|shape| self.superquadric(shape).validate()),
            Kind::Bezier | Kind::BSpline => self.surface(kind, &self.flat_points()).map(drop),
            Kind::Mesh => Ok(()),
        }
    }

    /// A placeholder grid of the right counts, for checking.
    fn flat_points(&self) -> Vec<DVec3> {
        let [rows, cols] = self.control;
        let cap = MAX_BSPLINE_POINTS as u32 + 1;
        (0..rows.min(cap))
            .flat_map(|j| {
                (0..cols.min(cap)).map(move |i| DVec3::new(f64::from(i), f64::from(j), 0.0))
            })
            .collect()
    }

    /// The surface of `kind` through `points` (row by row, `control[1]` a
    /// row); `None`-like errors for counts that do not fit.
    ///
    /// # Errors
    /// Counts, orders or segments the core refuses.
    pub fn surface(&self, kind: Kind, points: &[DVec3]) -> Result<Geometry, ParamError> {
        let [rows, cols] = self.control.map(|c| c as usize);
        let max = if kind == Kind::BSpline {
            MAX_BSPLINE_POINTS
        } else {
            MAX_BEZIER_POINTS
        };
        if rows > max || cols > max {
            return Err(ParamError::limit(
                "control_points",
                format!("{rows}×{cols} points; the most is {max} each way"),
            ));
        }
        let grid: Vec<Vec<DVec3>> = points.chunks(cols.max(1)).map(<[DVec3]>::to_vec).collect();
        let control = ControlGrid::from_rows(&grid, max)?;
        let g = match kind {
            Kind::BSpline => Geometry::BSpline(BSplineSurface {
                control,
                order: self.order,
                segments: self.generated,
            }),
            _ => Geometry::Bezier(BezierSurface {
                control,
                segments: self.generated,
            }),
        };
        g.validate()?;
        Ok(g)
    }

    /// `g` with these parameters where they apply (its own control points
    /// kept); `None` for a mesh, which has none.
    ///
    /// # Errors
    /// A combination the core refuses (a B-spline order above its points).
    pub fn apply_to(&self, g: &Geometry) -> Result<Option<Geometry>, ParamError> {
        let out = match g {
            Geometry::Superquadric(q) => Geometry::Superquadric(self.superquadric(q.shape)),
            Geometry::Bezier(b) => Geometry::Bezier(BezierSurface {
                control: b.control.clone(),
                segments: self.generated,
            }),
            Geometry::BSpline(b) => Geometry::BSpline(BSplineSurface {
                control: b.control.clone(),
                order: self.order,
                segments: self.generated,
            }),
            _ => return Ok(None),
        };
        out.validate()?;
        Ok(Some(out))
    }
}

fn counts(c: &ControlGrid) -> [u32; 2] {
    [c.count_v() as u32, c.count_u() as u32]
}

/// The control points of a Bézier or B-spline geometry, row by row.
#[must_use]
pub fn control_points(g: &Geometry) -> Option<&ControlGrid> {
    match g {
        Geometry::Bezier(b) => Some(&b.control),
        Geometry::BSpline(b) => Some(&b.control),
        _ => None,
    }
}

/// `g` with control point `index` (row by row) moved to `p`.
///
/// # Errors
/// Not a control-point surface, or an index out of range.
pub fn with_point(g: &Geometry, index: usize, p: DVec3) -> Result<Geometry, String> {
    let grid = control_points(g).ok_or("the model has no control points")?;
    let mut rows: Vec<Vec<DVec3>> = grid.rows().map(<[DVec3]>::to_vec).collect();
    let cols = grid.count_u();
    let row = rows.get_mut(index / cols).ok_or("no such control point")?;
    row[index % cols] = p;
    let max = MAX_BSPLINE_POINTS.max(MAX_BEZIER_POINTS);
    let control = ControlGrid::from_rows(&rows, max).map_err(|e| e.to_string())?;
    Ok(match g {
        Geometry::Bezier(b) => Geometry::Bezier(BezierSurface {
            control,
            segments: b.segments,
        }),
        Geometry::BSpline(b) => Geometry::BSpline(BSplineSurface {
            control,
            order: b.order,
            segments: b.segments,
        }),
        _ => return Err("the model has no control points".into()),
    })
}
