//! The mappings of thesis §4 beyond the surface parameters: the templates
//! of the two-part (Bier–Sloan) mapping ([`Template`], placed by
//! [`Placement`], reached along a [`Ray`]), environments
//! ([`environment`]), solid textures ([`solid`]), the surface at a pixel
//! they read ([`surface`]) and a layer's mapping there with its footprint
//! ([`Map`], [`Procedural`]).

pub mod cube;
pub mod environment;
mod map;
pub mod solid;
pub mod surface;
mod template;

pub use map::{Coords, Layout, Map, Procedural};

/// The mappings' work in a frame, counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lookups {
    /// Lines met with a template (differences included).
    pub template_hits: u64,
    /// Reflected view rays looked up (environments and `ray = "reflection"`).
    pub reflections: u64,
    /// Noise octaves evaluated by solid textures.
    pub octaves: u64,
    /// Irradiance evaluations (diffuse environments).
    pub irradiance: u64,
}

pub use template::{Placement, Template, TemplateShape};

use crate::named::named_enum;

named_enum! {
    /// The line that carries a surface point to its template (the
    /// "O-mapping" of the two-part mapping).
    Ray {
        /// Along the interpolated surface normal (Bier–Sloan's choice).
        Normal = "normal",
        /// From the object's centroid through the point.
        Centroid = "centroid",
        /// The view ray reflected about the normal.
        Reflection = "reflection",
    }
}

named_enum! {
    /// How an environment-mapped surface reflects its environment.
    Finish {
        /// A mirror: the reflected view ray's texel, filtered by the
        /// pixel's footprint.
        Mirror = "mirror",
        /// A glossy surface: the footprint widened by a lobe of the
        /// layer's roughness.
        Glossy = "glossy",
        /// A white Lambert surface: the environment's irradiance about
        /// the normal (order-2 spherical harmonics).
        Diffuse = "diffuse",
    }
}
