//! Bilinear reconstruction (the [`Bilinear`] filter, and the fallback of
//! every filter at magnification): the definition in `scalar.rs`, eight at
//! a time in `avx2.rs`.

#[cfg(target_arch = "x86_64")]
mod avx2;
pub(crate) mod scalar;

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::bilinear8_words;

use super::Wrap;
use super::footprint::Footprint;
use super::tables::{Kernel, Tables};
use crate::texture::Texture;
pub(crate) use scalar::{bilinear, bilinear_mean};

/// Bilinear interpolation of the four texels around the position.
#[derive(Clone, Copy, Debug, Default)]
pub struct Bilinear;

impl Kernel for Bilinear {
    const NEEDS_DERIVATIVES: bool = false;

    #[inline]
    fn sample(&self, tex: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        bilinear(&tex.texture, wrap, fp.s, fp.t)
    }

    #[inline]
    fn lanes(&self, _: &Tables) -> usize {
        crate::sample::simd::batch_lanes()
    }

    fn sample_batch(&self, tex: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        bilinear_many(&tex.texture, wrap, fps, out);
    }

    fn mean(&self, tex: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        bilinear_mean(&tex.texture, wrap, fp.s, fp.t)
    }
}

/// [`bilinear`] at each footprint's position (derivatives unused), eight
/// at a time with AVX2 where the CPU has it.
pub(crate) fn bilinear_many(tex: &Texture, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
    let n = fps.len().min(out.len());
    let (fps, out) = (&fps[..n], &mut out[..n]);
    #[cfg(target_arch = "x86_64")]
    if crate::sample::simd::avx2() {
        // SAFETY: the CPU has AVX2 (checked just now).
        unsafe { avx2::bilinear_batch(tex, wrap, fps, out) };
        return;
    }
    for (o, fp) in out.iter_mut().zip(fps) {
        *o = bilinear(tex, wrap, fp.s, fp.t);
    }
}
