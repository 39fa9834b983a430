//! Williams's mipmap pyramid (thesis §5.2) and trilinear filtering.
//!
//! Level l + 1 halves level l (sides floored, at least 1); each of its
//! texels is the rounded mean of the level below over its area (a 2×2
//! block, or along an odd side three texels with fractional weights, so
//! that each level covers the base exactly; see `pyramid.rs`). The level
//! of detail is log2 of the footprint's width in base texels, in 256ths
//! (`lod.rs`); the two nearest levels are sampled bilinearly and blended
//! with that 8-bit weight, eight footprints at a time in `avx2.rs`.

#[cfg(target_arch = "x86_64")]
mod avx2;
mod lod;
pub(crate) mod pyramid;

use super::bilinear::{bilinear, bilinear_many, bilinear_mean};
use super::footprint::Footprint;
use super::tables::{Kernel, Needs, Tables};
use super::{Wrap, div256_even};
use crate::texture::Texture;
use pyramid::MipPyramid;

/// Trilinear mipmapping (Williams).
#[derive(Clone, Copy, Debug, Default)]
pub struct Trilinear;

/// The finer level and the 8-bit weight of the coarser one for a minified
/// footprint: the level of detail in 256ths (`lod.rs`), clamped to the
/// coarsest level (weight 0 there, and wherever a level is hit exactly).
#[inline]
fn level_pair(mips: &MipPyramid, fp: &Footprint) -> (usize, u32) {
    let top = (256 * (mips.len() - 1)) as i32;
    let code = lod::lod256(lod::width2(fp)).min(top);
    ((code >> 8) as usize, (code & 255) as u32)
}

/// Blends two levels' colours with weight `f`/256 on the coarser, ties to
/// even.
#[inline]
fn mix(a: [u8; 3], b: [u8; 3], f: u32) -> [u8; 3] {
    let mut out = [0u8; 3];
    for c in 0..3 {
        out[c] = div256_even(u32::from(a[c]) * (256 - f) + u32::from(b[c]) * f) as u8;
    }
    out
}

/// The trilinear colour of one footprint on `base` and its pyramid: a
/// magnified one bilinear on the base, a minified one bilinear on its two
/// levels, blended.
fn sample_one(base: &Texture, mips: &MipPyramid, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
    if !fp.is_minified() {
        return bilinear(base, wrap, fp.s, fp.t);
    }
    let (l0, f) = level_pair(mips, fp);
    let at = |l: usize| {
        let (tex, [sx, sy]) = mips.scaled_level(base, l);
        bilinear(tex, wrap, fp.s * sx, fp.t * sy)
    };
    let a = at(l0);
    if f == 0 {
        return a;
    }
    mix(a, at(l0 + 1), f)
}

impl Kernel for Trilinear {
    const NEEDS_DERIVATIVES: bool = true;

    fn needs(&self) -> Needs {
        Needs::MIPS
    }

    fn sample(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        match tables.mips.as_ref() {
            Some(mips) => sample_one(&tables.texture, mips, wrap, fp),
            None => bilinear(&tables.texture, wrap, fp.s, fp.t),
        }
    }

    fn mean(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        let Some(mips) = tables.mips.as_ref().filter(|_| fp.is_minified()) else {
            return bilinear_mean(&tables.texture, wrap, fp.s, fp.t);
        };
        let (l0, f) = level_pair(mips, fp);
        let at = |l: usize| {
            let (tex, [sx, sy]) = mips.scaled_level(&tables.texture, l);
            bilinear_mean(tex, wrap, fp.s * sx, fp.t * sy)
        };
        let a = at(l0);
        if f == 0 {
            return a;
        }
        let b = at(l0 + 1);
        let (fa, fb) = ((256 - f) as f32, f as f32);
        [0, 1, 2].map(|c| (a[c] * fa + b[c] * fb) / 256.0)
    }

    #[inline]
    fn lanes(&self, _: &Tables) -> usize {
        crate::sample::simd::batch_lanes()
    }

    /// Eight at a time with AVX2 where the CPU has it.
    fn sample_batch(&self, tables: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        let Some(mips) = tables.mips.as_ref() else {
            bilinear_many(&tables.texture, wrap, fps, out);
            return;
        };
        #[cfg(target_arch = "x86_64")]
        if crate::sample::simd::avx2() {
            // SAFETY: the CPU has AVX2 (checked just now).
            unsafe { avx2::trilinear_batch(&tables.texture, mips, wrap, fps, out) };
            return;
        }
        for (o, fp) in out.iter_mut().zip(fps) {
            *o = sample_one(&tables.texture, mips, wrap, fp);
        }
    }
}
