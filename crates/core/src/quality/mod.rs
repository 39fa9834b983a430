//! Measuring a frame's error: ground-truth references (exact for planar
//! scenes, dense supersampling for any), the error metrics the quality
//! harness reports, and the time–error frontier.

mod area;
mod metrics;
mod pareto;
mod truth;

pub use area::AreaTexture;
pub use metrics::{Errors, compare};
pub use pareto::{frontier, slowdown};
pub use truth::{Reference, dense, exact};
