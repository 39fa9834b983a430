//! A model: one surface description (the parameters, not its triangles)
//! and the transformation steps that place it in the world.

use glam::DMat4;

use super::{BSplineSurface, BezierSurface, Mesh, Shape, Superquadric, Transform, TriangleMesh};
use crate::error::ParamError;

/// The surface description of a model, one variant per scene `kind`.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Geometry {
    /// `superellipsoid`, `superhyperboloid` or `supertoroid`.
    Superquadric(Superquadric),
    /// `bezier`.
    Bezier(BezierSurface),
    /// `bspline`.
    BSpline(BSplineSurface),
    /// `mesh`: hand-built or imported triangles.
    Mesh(TriangleMesh),
}

impl Geometry {
    /// The scene-file `kind` of this geometry.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Superquadric(q) => match q.shape {
                Shape::Superellipsoid => "superellipsoid",
                Shape::Superhyperboloid { .. } => "superhyperboloid",
                Shape::Supertoroid { .. } => "supertoroid",
            },
            Self::Bezier(_) => "bezier",
            Self::BSpline(_) => "bspline",
            Self::Mesh(_) => "mesh",
        }
    }

    /// Checks every parameter.
    ///
    /// # Errors
    /// The first invalid parameter, named as in scene files.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            Self::Superquadric(q) => q.validate(),
            Self::Bezier(b) => b.validate(),
            Self::BSpline(b) => b.validate(),
            Self::Mesh(m) => m.validate(),
        }
    }

    /// Tessellates the surface in object space.
    ///
    /// # Errors
    /// As [`Geometry::validate`].
    pub fn to_mesh(&self) -> Result<Mesh, ParamError> {
        match self {
            Self::Superquadric(q) => q.to_mesh(),
            Self::Bezier(b) => b.to_mesh(),
            Self::BSpline(b) => b.to_mesh(),
            Self::Mesh(m) => m.to_mesh(),
        }
    }
}

/// A geometry and its placement.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The surface.
    pub geometry: Geometry,
    /// Transformation steps, applied in order.
    pub transform: Vec<Transform>,
}

impl Model {
    /// A model with no transformation.
    #[must_use]
    pub fn new(geometry: Geometry) -> Self {
        Self {
            geometry,
            transform: Vec::new(),
        }
    }

    /// The composed transformation steps.
    #[must_use]
    pub fn world_from_object(&self) -> DMat4 {
        super::world_from_object(&self.transform)
    }

    /// Checks the geometry and every step.
    ///
    /// # Errors
    /// The first invalid parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.geometry.validate()?;
        self.transform.iter().try_for_each(Transform::validate)
    }

    /// The tessellated model in world space.
    ///
    /// # Errors
    /// As [`Model::validate`].
    pub fn world_mesh(&self) -> Result<Mesh, ParamError> {
        // The geometry checks itself as it tessellates.
        self.transform.iter().try_for_each(Transform::validate)?;
        let mesh = self.geometry.to_mesh()?;
        Ok(if self.transform.is_empty() {
            mesh
        } else {
            mesh.transformed(&self.world_from_object())
        })
    }
}
