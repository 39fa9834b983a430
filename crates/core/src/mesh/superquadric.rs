//! Barr's superquadrics (thesis §3.2, with DESIGN.md's corrections): powers
//! of cos and sin are signed, `c^e = sign(c)·|c|^e`.
//!
//! With ω the east-west angle (from u) and η the north-south angle (from v):
//! - superellipsoid: `(a1·cos^n η·cos^m ω, a2·cos^n η·sin^m ω, a3·sin^n η)`,
//!   η ∈ [−π/2, π/2], implicit
//!   `((x/a1)^(2/m) + (y/a2)^(2/m))^(m/n) + (z/a3)^(2/n) = 1`;
//! - superhyperboloid of one piece: `(a1·sec^n η·cos^m ω, a2·sec^n η·sin^m ω,
//!   a3·tan^n η)`, η ∈ [−v_max, v_max], implicit `(…)^(m/n) − (z/a3)^(2/n) = 1`;
//! - supertoroid: `(a1·(k + cos^n η)·cos^m ω, a2·(k + cos^n η)·sin^m ω,
//!   a3·sin^n η)`, η ∈ [−π, π] (from the inner equator, under, out, over and
//!   back), implicit `((… )^(m/2) − k)^(2/n) + (z/a3)^(2/n) = 1`.
//!
//! u ∈ [0, 1] runs once around the z axis, ω = −π + 2πu; v ∈ [0, 1] runs from
//! south to north. Angles that are whole quarter turns get exact cos and sin
//! (so poles are points and seams close bit for bit).

use glam::DVec3;

use super::Mesh;
use super::grid::{self, GridSpec};
use crate::error::ParamError;

/// Smallest and largest exponent `m`, `n` accepted.
pub const EXPONENT_RANGE: (f64, f64) = (0.01, 10.0);

/// Largest superhyperboloid truncation `v_max` (radians), short of π/2 where
/// sec and tan diverge.
pub const V_MAX_LIMIT: f64 = 1.55;

/// Which superquadric, with the parameter only it has.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Shape {
    /// Superellipsoid.
    Superellipsoid,
    /// Superhyperboloid of one piece, truncated at η = ±`v_max` radians.
    Superhyperboloid {
        /// Truncation of η, in (0, [`V_MAX_LIMIT`]].
        v_max: f64,
    },
    /// Supertoroid with ring radius `k` (in units of the tube radius), > 1.
    Supertoroid {
        /// Ring radius over tube radius.
        k: f64,
    },
}

/// A superquadric surface and its tessellation (thesis A.1 "SET S-PARS").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Superquadric {
    /// Which surface.
    pub shape: Shape,
    /// East-west exponent, on u (ω).
    pub m: f64,
    /// North-south exponent, on v (η).
    pub n: f64,
    /// Coefficients (a1, a2, a3) of x, y and z.
    pub a: [f64; 3],
    /// Cells along u and v.
    pub segments: [u32; 2],
}

/// `sign(c)·|c|^e`, the signed power of the superquadric equations.
#[must_use]
pub fn signed_pow(c: f64, e: f64) -> f64 {
    if c == 0.0 {
        c
    } else {
        c.signum() * c.abs().powf(e)
    }
}

/// (cos, sin) of the angle 2π·num/den, exact at whole quarter turns.
fn turn_cos_sin(num: i64, den: i64) -> (f64, f64) {
    let num = num.rem_euclid(den);
    if (4 * num) % den == 0 {
        match 4 * num / den {
            0 => (1.0, 0.0),
            1 => (0.0, 1.0),
            2 => (-1.0, 0.0),
            _ => (0.0, -1.0),
        }
    } else {
        let (s, c) = (std::f64::consts::TAU * num as f64 / den as f64).sin_cos();
        (c, s)
    }
}

impl Superquadric {
    /// A superellipsoid with unit coefficients.
    #[must_use]
    pub fn superellipsoid(m: f64, n: f64, segments: [u32; 2]) -> Self {
        Self {
            shape: Shape::Superellipsoid,
            m,
            n,
            a: [1.0; 3],
            segments,
        }
    }

    /// Checks every parameter; the error names the offending field.
    ///
    /// # Errors
    /// An exponent outside [`EXPONENT_RANGE`], a coefficient that is not
    /// finite and positive, `k ≤ 1`, `v_max` outside (0, [`V_MAX_LIMIT`]], or
    /// segment counts below the minimum (3 around; 2 south-north for the
    /// superellipsoid, 1 for the superhyperboloid, 3 for the supertoroid) or
    /// beyond [`crate::limits`].
    pub fn validate(&self) -> Result<(), ParamError> {
        let (lo, hi) = EXPONENT_RANGE;
        for (field, e) in [("m", self.m), ("n", self.n)] {
            if !(lo..=hi).contains(&e) {
                return Err(ParamError::new(
                    field,
                    format!("exponent must be between {lo} and {hi}, got {e}"),
                ));
            }
        }
        if let Some(a) = self.a.iter().find(|a| !(a.is_finite() && **a > 0.0)) {
            return Err(ParamError::new(
                "a",
                format!("coefficients must be finite and positive, got {a}"),
            ));
        }
        let min_v = match self.shape {
            Shape::Superellipsoid => 2,
            Shape::Superhyperboloid { v_max } => {
                if !(v_max > 0.0 && v_max <= V_MAX_LIMIT) {
                    return Err(ParamError::new(
                        "v_max",
                        format!("must be in (0, {V_MAX_LIMIT}] radians, got {v_max}"),
                    ));
                }
                1
            }
            Shape::Supertoroid { k } => {
                if !(k.is_finite() && k > 1.0) {
                    return Err(ParamError::new(
                        "k",
                        format!("ring radius must be finite and greater than 1, got {k}"),
                    ));
                }
                3
            }
        };
        grid::check_segments(self.segments, [3, min_v])
    }

    /// The surface point, in f64, at node (i, j) of the `segments` grid:
    /// u = i/nu, v = j/nv. Mesh vertices are these points rounded to f32.
    #[must_use]
    pub fn grid_point(&self, i: u32, j: u32) -> DVec3 {
        let [nu, nv] = self.segments.map(i64::from);
        let (i, j) = (i64::from(i), i64::from(j));
        let (cw, sw) = turn_cos_sin(2 * i - nu, 2 * nu);
        let (cu, su) = (signed_pow(cw, self.m), signed_pow(sw, self.m));
        let [a1, a2, a3] = self.a;
        let (radial, z) = match self.shape {
            Shape::Superellipsoid => {
                let (ce, se) = turn_cos_sin(2 * j - nv, 4 * nv);
                (signed_pow(ce, self.n), signed_pow(se, self.n))
            }
            Shape::Superhyperboloid { v_max } => {
                let eta = -v_max + 2.0 * v_max * (j as f64 / nv as f64);
                let (se, ce) = eta.sin_cos();
                (signed_pow(1.0 / ce, self.n), signed_pow(se / ce, self.n))
            }
            Shape::Supertoroid { k } => {
                let (ce, se) = turn_cos_sin(2 * j - nv, 2 * nv);
                (k + signed_pow(ce, self.n), signed_pow(se, self.n))
            }
        };
        DVec3::new(a1 * radial * cu, a2 * radial * su, a3 * z)
    }

    /// Tessellates the surface: `segments[0] × segments[1]` cells, seams
    /// welded, poles collapsed.
    ///
    /// # Errors
    /// As [`Superquadric::validate`].
    pub fn to_mesh(&self) -> Result<Mesh, ParamError> {
        self.validate()?;
        let [nu, nv] = self.segments;
        let closed = matches!(self.shape, Shape::Superellipsoid);
        let spec = GridSpec {
            nu,
            nv,
            wrap_u: true,
            wrap_v: matches!(self.shape, Shape::Supertoroid { .. }),
            pole_south: closed,
            pole_north: closed,
        };
        Ok(grid::build(spec, |i, j| self.grid_point(i, j)))
    }
}
