//! Texture filters (thesis §5) behind one interface: a [`Sampler`] takes
//! the pixel's [`Footprint`] and the texture with its prefiltered
//! [`Tables`] and returns a colour; [`Tables::sample`] and
//! [`Tables::sample_batch`] filter in the tables' colour space (RGB, or
//! linear light and U\*V\*W\*).
//!
//! Footprints are in texel units of the layer (s·W, t·H after repeat and
//! flip); texel centres are at half-integers. Colour arithmetic is fixed
//! point where it can be: bilinear weights are 8-bit fractions (x/256),
//! products are summed in u32 and rounded once, so a constant texture comes
//! back exactly. Table filters sum integers exactly and divide once.
//!
//! Degenerate footprints: non-finite derivatives count as zero (the pixel
//! is treated as magnified) and derivatives are clamped to
//! [`MAX_FOOTPRINT`] texels, so every filter returns a finite colour within
//! the texture's range for any input. At magnification (a footprint under
//! one texel) every filter reconstructs bilinearly.
//!
//! # Layout
//! Shared rules first — `footprint`, `wrap`, `round` (the one rounding to a
//! byte), `params` (typed filter payloads), `simd` (the one CPU-feature
//! check and the eight-lane helpers) — then `tables` (the prefiltered
//! tables and the sealed `Kernel` trait), then one folder or file per
//! filter, then `filter` (the [`Filter`] enum and its one dispatch to a
//! sampler type). Adding a filter: its folder, a sampler type with a
//! `Kernel` impl that says which tables it `Needs`, and one arm in
//! `Filter` (name, parse, display, `with_sampler`).
//!
//! In a filter's folder, `mod.rs` is the sampler type and its `Kernel`
//! impl, which picks the vector path or the definition; the definition
//! sits beside it (`scalar.rs`, `table.rs`, `plan.rs`, `walk.rs`). An
//! `avx2.rs` (or `avx2/`, for `sat`) imports the definition, never the
//! reverse, and only the folder's `mod.rs` calls it, after `simd::avx2()`. Every vector path has
//! a unit test (named `…avx2…`) that it equals its definition bit for bit;
//! on a CPU without AVX2 that test fails with a message saying so (skip it
//! with `--skip avx2`) rather than passing without comparing. The crate's
//! test `layout.rs` checks that these imports have no cycle and that no
//! module here imports the scene layer.

mod adaptive;
mod auto;
mod bilinear;
mod ewa;
mod filter;
mod footprint;
mod mip;
mod params;
mod point;
mod repeated;
mod round;
pub(crate) use round::{div_even, div256_even};
mod sat;
pub(crate) mod simd;
mod supersample;
mod tables;
#[cfg(test)]
pub(crate) mod testing;
mod wrap;

pub use crate::color_space::FilterSpace;
pub use adaptive::SatAdaptive;
pub use auto::Auto;
pub use bilinear::Bilinear;
pub use ewa::Ewa;
pub use filter::Filter;
pub(crate) use filter::WithSampler;
pub use footprint::{Footprint, MAX_FOOTPRINT};
pub use mip::Trilinear;
pub use mip::pyramid::MipPyramid;
pub use params::{Level, MAX_SUPERSAMPLES, Order, Samples};
pub use point::Point;
pub use repeated::Repeated;
pub use repeated::table::{MAX_WIDTH, RepeatedTable, pad};
pub use sat::Sat;
pub use sat::table::SumTable;
pub use supersample::{Jitter, Super};
pub use tables::{Sampler, Tables};
pub(crate) use wrap::{INDEX_LIMIT, floor_clamped, floor_index};
pub use wrap::{Wrap, wrap_index, wrap_pair};
