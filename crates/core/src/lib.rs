//! txtmp-core: texture mapping on the CPU, after the 1989 thesis *Texture
//! Mapping on Geometrical Models*.
//!
//! The modules follow the pipeline: [`mesh`] (geometry, §3) and [`scene`]
//! → [`render`] (prepare, then per frame: [`view`], clipping, scan
//! conversion, [`sample`] filtering of [`texture`]s, shading) → [`target`]
//! → files ([`io`]). See the workspace README for the scene format and the
//! command line.

mod clip;
pub mod color_space;
pub mod colormap;
pub mod error;
mod huge_pages;
pub mod io;
pub mod limits;
pub mod mesh;
mod named;
mod pool;
pub mod quality;
mod raster;
pub mod render;
pub mod sample;
pub mod scene;
pub mod target;
pub mod texture;
mod toml_read;
pub mod view;

pub use error::{Error, Location, ParamError, Result};
/// The maths types of the API (`DVec3`, `Mat4`, …), re-exported.
pub use glam;
pub use mesh::{Geometry, Mesh, Model, Vertex};
pub use render::{Control, PrepareStats, Prepared, RenderStats, Renderer};
pub use scene::Scene;
pub use target::Target;
