//! The thesis's transformations (A.1 "TRANSFORMATIONS"): translation,
//! scaling, and rotation by an angle about an arbitrary axis vector,
//! composed into one `world_from_object` matrix.

use glam::{DMat4, DQuat, DVec3};

use crate::error::ParamError;

/// One transformation step.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Transform {
    /// Adds the vector to every position.
    Translate(DVec3),
    /// Multiplies each coordinate by the matching factor (negative mirrors).
    Scale(DVec3),
    /// Rotates by `angle_deg` degrees, counter-clockwise looking down `axis`
    /// towards the origin (right-hand rule).
    Rotate {
        /// Axis direction (need not be unit length; not zero).
        axis: DVec3,
        /// Angle in degrees.
        angle_deg: f64,
    },
}

impl Transform {
    /// Checks the step: finite values, non-zero scale factors and axis.
    ///
    /// # Errors
    /// A non-finite value, a zero scale factor (it would flatten the model
    /// and lose its normals) or a zero rotation axis.
    pub fn validate(&self) -> Result<(), ParamError> {
        match *self {
            Self::Translate(t) if !t.is_finite() => {
                Err(ParamError::new("translate", "values must be finite"))
            }
            Self::Scale(s) if !s.is_finite() || s.cmpeq(DVec3::ZERO).any() => Err(ParamError::new(
                "scale",
                "factors must be finite and non-zero",
            )),
            Self::Rotate { axis, angle_deg } => {
                if !angle_deg.is_finite() {
                    Err(ParamError::new("angle_deg", "must be finite"))
                } else if !axis.is_finite() || axis.length_squared() == 0.0 {
                    Err(ParamError::new("axis", "must be finite and not zero"))
                } else {
                    Ok(())
                }
            }
            _ => Ok(()),
        }
    }

    /// The step's key in scene files: `translate`, `scale` or `rotate`.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Translate(_) => "translate",
            Self::Scale(_) => "scale",
            Self::Rotate { .. } => "rotate",
        }
    }

    /// This step as a matrix (a zero rotation axis gives the identity).
    #[must_use]
    pub fn matrix(&self) -> DMat4 {
        match *self {
            Self::Translate(t) => DMat4::from_translation(t),
            Self::Scale(s) => DMat4::from_scale(s),
            Self::Rotate { axis, angle_deg } => axis.try_normalize().map_or(DMat4::IDENTITY, |a| {
                DMat4::from_quat(DQuat::from_axis_angle(a, angle_deg.to_radians()))
            }),
        }
    }
}

/// The matrix that applies `steps` in order: the first step listed acts
/// first, so the result is `M_last · … · M_first`.
#[must_use]
pub fn world_from_object(steps: &[Transform]) -> DMat4 {
    steps
        .iter()
        .fold(DMat4::IDENTITY, |acc, step| step.matrix() * acc)
}
