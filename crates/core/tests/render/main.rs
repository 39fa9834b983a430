//! Integration tests of the renderer, a module per area. Reference images
//! live in `tests/images/render/`; `TXTMP_BLESS=1 cargo test -p txtmp-core
//! --test render` rewrites them, and a mismatch writes the actual image to
//! `tests/output/` (ignored by git).

mod bumps;
mod frames;
mod mapped_filtering;
mod mappings;
mod pixels;
mod references;
mod rounding;
mod shading;
mod stress;
mod support;
