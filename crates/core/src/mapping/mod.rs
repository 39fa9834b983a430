//! The mappings of thesis §4 beyond the surface parameters: for now the
//! templates of the two-part (Bier–Sloan) mapping, [`Template`], with
//! their own (s, t) parameterization and the rays that meet them, and how
//! a layer places one ([`Placement`], [`Ray`]).

mod template;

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
