//! A model: one surface description (the parameters, not its triangles)
//! and the transformation steps that place it in the world.

use glam::{DMat4, Vec3};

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

    /// Upper bounds on the vertices and triangles [`Geometry::to_mesh`]
    /// makes, from the parameters alone (nothing is tessellated).
    #[must_use]
    pub fn mesh_size(&self) -> (u64, u64) {
        let grid = |[nu, nv]: [u32; 2]| {
            let (nu, nv) = (u64::from(nu), u64::from(nv));
            ((nu + 1) * (nv + 1), 2 * nu * nv)
        };
        match self {
            Self::Superquadric(q) => grid(q.segments),
            Self::Bezier(b) => grid(b.segments),
            Self::BSpline(b) => grid(b.segments),
            Self::Mesh(m) => (m.positions.len() as u64, m.triangles.len() as u64),
        }
    }

    /// The field whose values set the surface's size, named when the
    /// tessellated surface overflows.
    #[must_use]
    pub fn size_field(&self) -> &'static str {
        match self {
            Self::Superquadric(_) => "a",
            Self::Bezier(_) | Self::BSpline(_) => "control_points",
            Self::Mesh(_) => "vertices",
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
    ///
    /// Positions, normals and (u, v) are checked finite in the f32 they
    /// are stored in: a surface whose size overflows names its size field
    /// (`a`, `control_points`, `vertices`), a step that overflows is named
    /// by its index and kind.
    pub fn world_mesh(&self) -> Result<Mesh, ParamError> {
        self.world_mesh_and_object_bounds().map(|(mesh, _)| mesh)
    }

    /// As [`Model::world_mesh`], with the bounds of the mesh before its
    /// transform (in object space): what the mappings' templates fit.
    ///
    /// # Errors
    /// As [`Model::world_mesh`].
    pub fn world_mesh_and_object_bounds(&self) -> Result<(Mesh, Option<(Vec3, Vec3)>), ParamError> {
        // The geometry checks itself as it tessellates.
        self.transform.iter().try_for_each(Transform::validate)?;
        let mesh = self.geometry.to_mesh()?;
        if !mesh.is_finite() {
            return Err(ParamError::new(
                self.geometry.size_field(),
                "the tessellated surface overflows: positions beyond ±3.4e38, the range of \
                 the f32 they are stored in",
            ));
        }
        let bounds = mesh.bounds();
        if self.transform.is_empty() {
            return Ok((mesh, bounds));
        }
        let world = mesh.transformed(&self.world_from_object());
        if world.is_finite() {
            return Ok((world, bounds));
        }
        Err(ParamError::new("transform", self.overflowing_step(&mesh)))
    }

    /// Which step takes the object-space `mesh` past the f32 range: the
    /// first whose partial product maps a corner of the bounds there (an
    /// affine map's extremes over a box are at its corners).
    fn overflowing_step(&self, mesh: &Mesh) -> String {
        let (lo, hi) = mesh.bounds().unwrap_or_default();
        let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
        let corners = (0..8).map(|c: u32| {
            glam::DVec3::new(
                if c & 1 == 0 { lo.x } else { hi.x },
                if c & 2 == 0 { lo.y } else { hi.y },
                if c & 4 == 0 { lo.z } else { hi.z },
            )
        });
        let mut m = DMat4::IDENTITY;
        let mut culprit = self.transform.len() - 1;
        for (i, step) in self.transform.iter().enumerate() {
            m = step.matrix() * m;
            let out = |p: glam::DVec3| {
                let q = m.transform_point3(p);
                !q.to_array().into_iter().all(crate::limits::fits_f32)
            };
            if corners.clone().any(out) {
                culprit = i;
                break;
            }
        }
        format!(
            "step {culprit} ({}) takes the model's positions beyond ±3.4e38, the range of the \
             f32 they are stored in",
            self.transform[culprit].kind()
        )
    }
}
