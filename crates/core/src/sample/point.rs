//! The nearest texel (`point`). Batches work out a run's texel indices
//! first (eight at a time with AVX2 where the CPU has it) and prefetch
//! each texel [`AHEAD`] samples before reading it, so that cache misses at
//! scattered positions overlap instead of coming one after another.

use super::Wrap;
use super::{Footprint, Kernel, Tables, floor_index, wrap_index};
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

    fn sample_batch(&self, tex: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        let tex = &tex.texture;
        let words = tex.words();
        for (f, o) in fps.chunks(RUN).zip(out.chunks_mut(RUN)) {
            let mut at = [0u32; RUN];
            indices(tex, wrap, f, &mut at);
            let n = f.len().min(o.len());
            for &a in &at[..n.min(AHEAD)] {
                super::prefetch(&raw const words[a as usize]);
            }
            for (j, o) in o[..n].iter_mut().enumerate() {
                if j + AHEAD < n {
                    super::prefetch(&raw const words[at[j + AHEAD] as usize]);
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
    if std::arch::is_x86_feature_detected!("avx2") {
        for (f, a) in fps.chunks_exact(8).zip(at.chunks_exact_mut(8)) {
            let f: &[Footprint; 8] = f.try_into().unwrap_or_else(|_| unreachable!());
            let a: &mut [u32; 8] = a.try_into().unwrap_or_else(|_| unreachable!());
            // SAFETY: the CPU has AVX2 (checked just now).
            unsafe { indices8(tex, wrap, f, a) };
        }
        done = fps.len() / 8 * 8;
    }
    for (a, fp) in at[done..].iter_mut().zip(&fps[done..]) {
        *a = index(tex, wrap, fp);
    }
}

/// [`index`] of eight footprints: vector floors and one multiply-add when
/// every texel is inside the texture (no wrapping to do), else lane by
/// lane.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn indices8(tex: &Texture, wrap: Wrap, fps: &[Footprint; 8], at: &mut [u32; 8]) {
    use super::lanes8::{all_below, floor_clamped8, positions, row_major};
    let (s, t) = positions(fps);
    let floor = |v| floor_clamped8(v, super::INDEX_LIMIT);
    let (x, y) = (floor(s), floor(t));
    let (w, h) = (tex.width() as i32, tex.height() as i32);
    if all_below(x, y, w, h) {
        // Inside, so non-negative.
        *at = row_major(x, y, w).map(i32::cast_unsigned);
    } else {
        for (a, fp) in at.iter_mut().zip(fps) {
            *a = index(tex, wrap, fp);
        }
    }
}
