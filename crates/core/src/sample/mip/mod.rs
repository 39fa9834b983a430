//! Williams's mipmap pyramid (thesis §5.2) and trilinear filtering.
//!
//! Level l + 1 halves level l (sides floored, at least 1); each of its
//! texels is the rounded mean of the level below over its area (a 2×2
//! block, or along an odd side three texels with fractional weights, so
//! that each level covers the base exactly; see `pyramid.rs`). The level of detail is log2 of the
//! footprint's width in base texels; the two nearest levels are sampled
//! bilinearly and blended with an 8-bit weight.

pub(crate) mod pyramid;

use super::Wrap;
use super::bilinear::{bilinear, bilinear_many, bilinear_mean};
use super::footprint::Footprint;
use super::tables::{Kernel, Needs, Tables};
use pyramid::MipPyramid;

/// Bilinear at level `l`, with base-texel coordinates (s, t).
fn at_level(tables: &Tables, mips: &MipPyramid, wrap: Wrap, l: usize, s: f32, t: f32) -> [u8; 3] {
    let (tex, [sx, sy]) = mips.scaled_level(&tables.texture, l);
    bilinear(tex, wrap, s * sx, t * sy)
}

/// Trilinear mipmapping (Williams).
#[derive(Clone, Copy, Debug, Default)]
pub struct Trilinear;

/// The finer level and the 8-bit weight of the coarser one for a minified
/// footprint (`None` when it is magnified or there is no pyramid).
#[inline]
fn levels(mips: Option<&MipPyramid>, fp: &Footprint) -> Option<(usize, u32)> {
    let mips = mips.filter(|_| fp.is_minified())?;
    Some(level_pair(mips, fp))
}

/// [`levels`] for a footprint known to be minified.
#[inline]
fn level_pair(mips: &MipPyramid, fp: &Footprint) -> (usize, u32) {
    // A minified footprint is at least a texel wide: lod ≥ 0, so `as`
    // floors and + ½ rounds (floor and round are libm calls on baseline
    // x86-64).
    let lod = fp.width().log2().min((mips.len() - 1) as f32);
    let l0 = lod as usize;
    let f = ((lod - l0 as f32) * 256.0 + 0.5) as u32;
    // Weight 0 or no coarser level: the finer level alone.
    let f = if l0 + 1 >= mips.len() { 0 } else { f };
    (l0, f)
}

/// Blends two levels' colours with weight `f`/256 on the coarser.
#[inline]
fn mix(a: [u8; 3], b: [u8; 3], f: u32) -> [u8; 3] {
    let mut out = [0u8; 3];
    for c in 0..3 {
        out[c] = ((u32::from(a[c]) * (256 - f) + u32::from(b[c]) * f + 128) >> 8) as u8;
    }
    out
}

impl Kernel for Trilinear {
    const NEEDS_DERIVATIVES: bool = true;

    fn needs(&self) -> Needs {
        Needs::MIPS
    }

    fn sample(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        let Some(mips) = tables.mips.as_ref().filter(|_| fp.is_minified()) else {
            return bilinear(&tables.texture, wrap, fp.s, fp.t);
        };
        let (l0, f) = level_pair(mips, fp);
        let a = at_level(tables, mips, wrap, l0, fp.s, fp.t);
        if f == 0 {
            return a;
        }
        mix(a, at_level(tables, mips, wrap, l0 + 1, fp.s, fp.t), f)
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

    /// Runs of footprints on the same level pair go through the bilinear
    /// batch on each level, then blend: the same colours as one at a time.
    fn sample_batch(&self, tables: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        const GROUP: usize = 64;
        let mips = tables.mips.as_ref();
        let mut sub = [Footprint::default(); GROUP];
        let mut fine = [[0u8; 3]; GROUP];
        let mut coarse = [[0u8; 3]; GROUP];
        for (f, o) in fps.chunks(GROUP).zip(out.chunks_mut(GROUP)) {
            let n = f.len().min(o.len());
            let mut chosen = [None; GROUP];
            for (c, fp) in chosen.iter_mut().zip(&f[..n]) {
                *c = levels(mips, fp);
            }
            let mut k = 0;
            while k < n {
                let level = chosen[k].map(|(l, _)| l);
                let mut e = k + 1;
                while e < n && chosen[e].map(|(l, _)| l) == level {
                    e += 1;
                }
                match (level, mips) {
                    (Some(l0), Some(mips)) => {
                        let scaled = |l: usize, sub: &mut [Footprint]| {
                            let (tex, [sx, sy]) = mips.scaled_level(&tables.texture, l);
                            for (s, fp) in sub.iter_mut().zip(&f[k..e]) {
                                s.s = fp.s * sx;
                                s.t = fp.t * sy;
                            }
                            tex
                        };
                        let tex = scaled(l0, &mut sub[..e - k]);
                        bilinear_many(tex, wrap, &sub[..e - k], &mut fine[..e - k]);
                        if chosen[k..e].iter().any(|c| c.is_some_and(|(_, w)| w > 0)) {
                            let tex = scaled(l0 + 1, &mut sub[..e - k]);
                            bilinear_many(tex, wrap, &sub[..e - k], &mut coarse[..e - k]);
                        }
                        for j in k..e {
                            let w = chosen[j].map_or(0, |(_, w)| w);
                            o[j] = if w == 0 {
                                fine[j - k]
                            } else {
                                mix(fine[j - k], coarse[j - k], w)
                            };
                        }
                    }
                    _ => bilinear_many(&tables.texture, wrap, &f[k..e], &mut o[k..e]),
                }
                k = e;
            }
        }
    }
}
