//! txtmp: fast, accurate texture mapping on the CPU (re-exports txtmp-core).

pub use txtmp_core::*;
