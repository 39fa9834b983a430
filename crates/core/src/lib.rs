//! txtmp-core: texture mapping on the CPU, after the 1989 thesis *Texture
//! Mapping on Geometrical Models*.
//!
//! The modules follow the pipeline: [`mesh`] (geometry, §3) → scene
//! description ([`scene`]) → files ([`io`]). See the workspace README for
//! the scene format and the command line.

pub mod error;
pub mod io;
pub mod limits;
pub mod mesh;
pub mod scene;
mod toml_read;

pub use error::{Error, Location, ParamError, Result};
/// The maths types of the API (`DVec3`, `Mat4`, …), re-exported.
pub use glam;
pub use mesh::{Geometry, Mesh, Model, Vertex};
pub use scene::Scene;
