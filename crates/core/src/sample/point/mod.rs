//! The nearest texel (`point`). With AVX2 a batch takes eight texels at
//! a time by one gather (`avx2.rs`); otherwise it works out a run's texel
//! indices first and prefetches each texel [`AHEAD`] samples before
//! reading it. Either way the cache misses at scattered positions overlap
//! instead of coming one after another.

#[cfg(target_arch = "x86_64")]
mod avx2;

use super::footprint::Footprint;
use super::tables::{Kernel, Tables};
use super::{Wrap, floor_index, wrap_index};
use crate::texture::{Texture, unpack};

/// Nearest texel.
#[derive(Clone, Copy, Debug, Default)]
pub struct Point;

/// Footprints whose indices are made before their texels are read.
const RUN: usize = 64;

/// Samples between a texel's prefetch and its read.
const AHEAD: usize = 16;

impl Kernel for Point {
    const NEEDS_DERIVATIVES: bool = false;

    #[inline]
    fn sample(&self, tex: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        let tex = &tex.texture;
        unpack(tex.words()[index(tex, wrap, fp) as usize])
    }

    fn mean(&self, tex: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        self.sample(tex, wrap, fp).map(f32::from)
    }

    #[inline]
    fn lanes(&self, _: &Tables) -> usize {
        crate::sample::simd::batch_lanes()
    }

    fn sample_batch(&self, tex: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        let tex = &tex.texture;
        let mut fps = &fps[..fps.len().min(out.len())];
        let mut out = out;
        #[cfg(target_arch = "x86_64")]
        if crate::sample::simd::avx2() {
            // SAFETY: the CPU has AVX2 (checked just now).
            let done = unsafe { avx2::gathered(tex, wrap, fps, out) };
            (fps, out) = (&fps[done..], &mut out[done..]);
        }
        let words = tex.words();
        for (f, o) in fps.chunks(RUN).zip(out.chunks_mut(RUN)) {
            let mut at = [0u32; RUN];
            indices(tex, wrap, f, &mut at);
            let n = f.len().min(o.len());
            for &a in &at[..n.min(AHEAD)] {
                crate::sample::simd::prefetch(&raw const words[a as usize]);
            }
            for (j, o) in o[..n].iter_mut().enumerate() {
                if j + AHEAD < n {
                    crate::sample::simd::prefetch(&raw const words[at[j + AHEAD] as usize]);
                }
                *o = unpack(words[at[j] as usize]);
            }
        }
    }
}

/// The word index of the texel under `fp`'s centre, wrapped by `wrap`:
/// below 2²⁶, as a side is at most
/// [`MAX_TEXTURE_SIDE`](crate::limits::MAX_TEXTURE_SIDE) = 8192, so
/// neither this product nor the vector one overflows.
#[inline]
fn index(tex: &Texture, wrap: Wrap, fp: &Footprint) -> u32 {
    let i = wrap_index(floor_index(fp.s), tex.width(), wrap);
    let k = wrap_index(floor_index(fp.t), tex.height(), wrap);
    k * tex.width() + i
}

/// `at[j]` = [`index`] of `fps[j]`, for up to [`RUN`] footprints.
fn indices(tex: &Texture, wrap: Wrap, fps: &[Footprint], at: &mut [u32; RUN]) {
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    if crate::sample::simd::avx2() {
        for (f, a) in fps.chunks_exact(8).zip(at.chunks_exact_mut(8)) {
            let f: &[Footprint; 8] = f.try_into().unwrap_or_else(|_| unreachable!());
            let a: &mut [u32; 8] = a.try_into().unwrap_or_else(|_| unreachable!());
            // SAFETY: the CPU has AVX2 (checked just now).
            if !unsafe { avx2::indices8(tex, wrap, f, a) } {
                for (a, fp) in a.iter_mut().zip(f) {
                    *a = index(tex, wrap, fp);
                }
            }
        }
        done = fps.len() / 8 * 8;
    }
    for (a, fp) in at[done..].iter_mut().zip(&fps[done..]) {
        *a = index(tex, wrap, fp);
    }
}
