//! Trilinear filtering of eight footprints at once with AVX2, taken when
//! the CPU has it (detected at run time); the result equals
//! [`Trilinear`](super::Trilinear)'s one at a time bit for bit. The
//! levels of detail come from `lod.rs`'s operations lane by lane; the
//! eight are sampled on each level their pairs touch by the bilinear
//! group (two or three levels, as the pixels of a row mostly share one),
//! and a group spread over more levels goes one footprint at a time.

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::super::Wrap;
use super::super::bilinear::bilinear8;
use super::super::footprint::{Footprint, MAX_FOOTPRINT};
use super::super::simd::lanes::{fields, lanes_i, minified, sq};
use super::lod::{C1, C3, C5, C7, SQRT_HALF_BITS};
use super::pyramid::MipPyramid;
use super::{mix, sample_one};
use crate::texture::Texture;

/// `lod::width2` per lane.
#[target_feature(enable = "avx2")]
#[inline]
fn width2(d: [__m256; 4]) -> __m256 {
    let len2 = |a: __m256, b: __m256| {
        let l2 = sq(a, b);
        let finite = _mm256_cmp_ps::<_CMP_LT_OQ>(l2, _mm256_set1_ps(f32::INFINITY));
        _mm256_and_ps(
            finite,
            _mm256_min_ps(l2, _mm256_set1_ps(MAX_FOOTPRINT * MAX_FOOTPRINT)),
        )
    };
    _mm256_mul_ps(
        _mm256_add_ps(len2(d[0], d[1]), len2(d[2], d[3])),
        _mm256_set1_ps(0.5),
    )
}

/// `lod::lod256` per lane.
#[target_feature(enable = "avx2")]
#[inline]
fn lod256(x: __m256) -> __m256i {
    let bits = _mm256_castps_si256(x);
    let k = _mm256_srai_epi32::<23>(_mm256_sub_epi32(bits, _mm256_set1_epi32(SQRT_HALF_BITS)));
    let m = _mm256_castsi256_ps(_mm256_sub_epi32(bits, _mm256_slli_epi32::<23>(k)));
    let one = _mm256_set1_ps(1.0);
    let z = _mm256_div_ps(_mm256_sub_ps(m, one), _mm256_add_ps(m, one));
    let z2 = _mm256_mul_ps(z, z);
    let step = |c: f32, p: __m256| _mm256_add_ps(_mm256_set1_ps(c), _mm256_mul_ps(z2, p));
    let log2m = _mm256_mul_ps(z, step(C1, step(C3, step(C5, _mm256_set1_ps(C7)))));
    let v = _mm256_mul_ps(
        _mm256_set1_ps(128.0),
        _mm256_add_ps(_mm256_cvtepi32_ps(k), log2m),
    );
    let v = _mm256_add_ps(_mm256_max_ps(v, _mm256_setzero_ps()), _mm256_set1_ps(0.5));
    _mm256_cvttps_epi32(v)
}

/// `out[i]` = the trilinear colour of `fps[i]` on `base` and its pyramid,
/// eight at a time (the last few one at a time).
#[target_feature(enable = "avx2")]
pub(crate) fn trilinear_batch(
    base: &Texture,
    mips: &MipPyramid,
    wrap: Wrap,
    fps: &[Footprint],
    out: &mut [[u8; 3]],
) {
    let top = _mm256_set1_epi32((256 * (mips.len() - 1)) as i32);
    let mut o8 = out.chunks_exact_mut(8);
    let f8 = fps.chunks_exact(8);
    for (f, o) in f8.clone().zip(&mut o8) {
        let f: &[Footprint; 8] = f.try_into().unwrap_or_else(|_| unreachable!());
        let o: &mut [[u8; 3]; 8] = o.try_into().unwrap_or_else(|_| unreachable!());
        let v = fields(f);
        // Magnified lanes take level 0 at weight 0: bilinear on the base.
        let code = _mm256_and_si256(
            _mm256_castps_si256(minified(v)),
            _mm256_min_epi32(lod256(width2([v[2], v[3], v[4], v[5]])), top),
        );
        let code = lanes_i(code);
        let level = |c: u32| (c >> 8) as usize;
        let lo = code.iter().map(|&c| level(c)).min().unwrap_or(0);
        let hi = code.iter().map(|&c| level(c)).max().unwrap_or(0);
        // The coarser level of the finest pair too, when it is weighed.
        let last = if code.iter().any(|&c| level(c) == hi && c & 255 != 0) {
            hi + 1
        } else {
            hi
        };
        if last - lo > 2 {
            for (o, fp) in o.iter_mut().zip(f) {
                *o = sample_one(base, mips, wrap, fp);
            }
            continue;
        }
        let mut at = [[[0u8; 3]; 8]; 3];
        for (l, colours) in (lo..=last).zip(&mut at) {
            let (tex, [sx, sy]) = mips.scaled_level(base, l);
            let s = _mm256_mul_ps(v[0], _mm256_set1_ps(sx));
            let t = _mm256_mul_ps(v[1], _mm256_set1_ps(sy));
            bilinear8(tex, wrap, s, t, colours);
        }
        for (j, (o, &c)) in o.iter_mut().zip(&code).enumerate() {
            let (l, w) = (level(c) - lo, c & 255);
            *o = if w == 0 {
                at[l][j]
            } else {
                mix(at[l][j], at[l + 1][j], w)
            };
        }
    }
    for (o, fp) in o8.into_remainder().iter_mut().zip(f8.remainder()) {
        *o = sample_one(base, mips, wrap, fp);
    }
}

#[cfg(test)]
mod tests {
    use super::super::pyramid::MipPyramid;
    use super::super::sample_one;
    use super::trilinear_batch;
    use crate::sample::testing::{random_texture, unit_f32};
    use crate::sample::{Footprint, Wrap};

    /// The AVX2 batch gives the one-at-a-time colours bit for bit: on a
    /// texture with odd sides, at every wrap, for footprints magnified and
    /// minified up to past the coarsest level, rows of neighbours sharing
    /// a level and scattered ones, NaN and infinite derivatives and
    /// positions, and the remainder.
    #[test]
    fn avx2_trilinear_equals_one_at_a_time() {
        crate::sample::simd::require_avx2();
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let tex = random_texture(61, 37, &mut x);
        let mips = MipPyramid::new(&tex);
        let odd = [f32::NAN, f32::INFINITY, -1e30, 60.5, 4.2e6, 0.0];
        for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
            for len in [1, 7, 8, 24, 203] {
                let coherent = len > 100;
                let fps: Vec<Footprint> = (0..len)
                    .map(|k| {
                        let mut at = |scale: f32| unit_f32(&mut x) * 3.0 * scale - scale;
                        let (s, t) = (at(61.0), at(37.0));
                        // Widths from 1/4 to 2¹⁰ texels, all one way or
                        // growing along the row.
                        let e = if coherent {
                            k as f32 / 20.0 - 2.0
                        } else {
                            unit_f32(&mut x) * 12.0 - 2.0
                        };
                        let w = e.exp2();
                        let a = unit_f32(&mut x) * 6.3;
                        let mut fp = Footprint {
                            s,
                            t,
                            d_dx: [w * a.cos(), w * a.sin()],
                            d_dy: [-0.5 * w * a.sin(), 0.5 * w * a.cos()],
                        };
                        match k % 23 {
                            3 => fp.s = odd[k % odd.len()],
                            5 => fp.d_dx[0] = odd[k % odd.len()],
                            7 => fp.d_dy[1] = odd[(k + 1) % odd.len()],
                            _ => {}
                        }
                        fp
                    })
                    .collect();
                let mut out = vec![[0u8; 3]; len];
                // SAFETY: require_avx2 passed.
                unsafe { trilinear_batch(&tex, &mips, wrap, &fps, &mut out) };
                for (o, fp) in out.iter().zip(&fps) {
                    assert_eq!(
                        *o,
                        sample_one(&tex, &mips, wrap, fp),
                        "{wrap:?} {len} {fp:?}"
                    );
                }
            }
        }
    }
}
