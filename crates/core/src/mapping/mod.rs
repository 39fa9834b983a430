//! The mappings of thesis §4 beyond the surface parameters: for now the
//! templates of the two-part (Bier–Sloan) mapping, [`Template`], with
//! their own (s, t) parameterization and the rays that meet them.

mod template;

pub use template::{Template, TemplateShape};
