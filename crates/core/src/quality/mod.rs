//! Measuring a frame's error: ground-truth references (exact for planar
//! scenes, dense supersampling for any) and the error metrics the quality
//! harness reports.

mod area;
mod metrics;
mod truth;

pub use area::AreaTexture;
pub use metrics::{Errors, compare};
pub use truth::{Reference, dense, exact};
