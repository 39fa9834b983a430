//! txtmp-core: texture mapping on the CPU, after the 1989 thesis *Texture
//! Mapping on Geometrical Models*.
//!
//! The modules follow the pipeline: files ([`io`]) → [`mesh`] (geometry,
//! §3) and [`scene`] → [`render`] (prepare, then per frame: [`view`],
//! clipping, scan conversion, [`sample`] filtering of [`texture`]s,
//! shading, into a [`Target`], written by [`render::write`]) →
//! [`colormap`]. `ARCHITECTURE.md` at the workspace root walks through
//! them; the README has the scene format and the command line.

pub mod color_space;
pub mod colormap;
pub mod error;
mod huge_pages;
pub mod io;
pub mod limits;
pub mod mapping;
pub mod memory;
pub mod mesh;
mod named;
pub mod quality;
pub mod render;
pub mod sample;
pub mod scene;
pub mod texture;
mod toml_read;
pub mod view;

pub use error::{Error, Location, ParamError, Result};
/// The maths types of the API (`DVec3`, `Mat4`, …), re-exported.
pub use glam;
pub use mesh::{Geometry, Mesh, Model, Vertex};
pub use render::{Control, PrepareStats, Prepared, RenderStats, Renderer, Target};
pub use scene::Scene;
