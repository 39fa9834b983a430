//! Bilinear reconstruction of eight footprints at once with AVX2, taken
//! when the CPU has it (detected at run time); the result equals
//! [`super::bilinear`] bit for bit (same fixed-point split, same wrapping,
//! same integer weights, one rounding).

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::{Footprint, bilinear};
use crate::scene::Wrap;
use crate::texture::{Texture, unpack};

/// floor((x − 0.5) · 256) per lane as (texel index, 8-bit fraction), with
/// the scalar path's clamp and NaN rule.
#[target_feature(enable = "avx2")]
#[inline]
fn fixed8(x: __m256) -> (__m256i, __m256i) {
    let limit = (1 << 30) as f32;
    let v = _mm256_mul_ps(_mm256_sub_ps(x, _mm256_set1_ps(0.5)), _mm256_set1_ps(256.0));
    let v = _mm256_and_ps(v, _mm256_cmp_ps::<_CMP_ORD_Q>(v, v));
    let v = _mm256_min_ps(
        _mm256_max_ps(v, _mm256_set1_ps(-limit)),
        _mm256_set1_ps(limit),
    );
    let i = _mm256_cvttps_epi32(v);
    let i = _mm256_add_epi32(
        i,
        _mm256_castps_si256(_mm256_cmp_ps::<_CMP_GT_OQ>(_mm256_cvtepi32_ps(i), v)),
    );
    (
        _mm256_srai_epi32::<8>(i),
        _mm256_and_si256(i, _mm256_set1_epi32(255)),
    )
}

/// `out[i]` = the bilinear colour of `fps[i]`, eight at a time (the last
/// few one at a time).
#[target_feature(enable = "avx2")]
pub(super) fn bilinear_batch(tex: &Texture, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
    let mut f8 = fps.chunks_exact(8);
    let mut o8 = out.chunks_exact_mut(8);
    for (f, o) in (&mut f8).zip(&mut o8) {
        let f: &[Footprint; 8] = f.try_into().unwrap_or_else(|_| unreachable!());
        let mut words = [0u32; 8];
        bilinear8(tex, wrap, f, &mut words);
        for (o, w) in o.iter_mut().zip(words) {
            *o = unpack(w);
        }
    }
    for (o, fp) in o8.into_remainder().iter_mut().zip(f8.remainder()) {
        *o = bilinear(tex, wrap, fp.s, fp.t);
    }
}

/// The eight bilinear colours of `fps` as packed words.
#[target_feature(enable = "avx2")]
#[inline]
fn bilinear8(tex: &Texture, wrap: Wrap, fps: &[Footprint; 8], out: &mut [u32; 8]) {
    // Eight loads each (a gather is slower here).
    let s = _mm256_setr_ps(
        fps[0].s, fps[1].s, fps[2].s, fps[3].s, fps[4].s, fps[5].s, fps[6].s, fps[7].s,
    );
    let t = _mm256_setr_ps(
        fps[0].t, fps[1].t, fps[2].t, fps[3].t, fps[4].t, fps[5].t, fps[6].t, fps[7].t,
    );
    let ((x, fu), (y, fv)) = (fixed8(s), fixed8(t));
    let (w, h) = (tex.width() as i32, tex.height() as i32);
    let (ia, ib) = wrap8(x, w, wrap);
    let (ka, kb) = wrap8(y, h, wrap);
    let wv = _mm256_set1_epi32(w);
    let (rowa, rowb) = (_mm256_mullo_epi32(ka, wv), _mm256_mullo_epi32(kb, wv));
    let words = tex.words().as_ptr().cast::<i32>();
    // SAFETY: wrapped indices satisfy 0 ≤ i < w and 0 ≤ k < h, so every
    // k·w + i is below w·h, the number of words.
    let (c00, c10, c01, c11) = unsafe {
        (
            _mm256_i32gather_epi32::<4>(words, _mm256_add_epi32(rowa, ia)),
            _mm256_i32gather_epi32::<4>(words, _mm256_add_epi32(rowa, ib)),
            _mm256_i32gather_epi32::<4>(words, _mm256_add_epi32(rowb, ia)),
            _mm256_i32gather_epi32::<4>(words, _mm256_add_epi32(rowb, ib)),
        )
    };
    let w11 = _mm256_mullo_epi32(fu, fv);
    let (fu8, fv8) = (_mm256_slli_epi32::<8>(fu), _mm256_slli_epi32::<8>(fv));
    let w10 = _mm256_sub_epi32(fu8, w11);
    let w01 = _mm256_sub_epi32(fv8, w11);
    let w00 = _mm256_add_epi32(
        _mm256_sub_epi32(_mm256_sub_epi32(_mm256_set1_epi32(65536), fu8), fv8),
        w11,
    );
    let byte = _mm256_set1_epi32(255);
    let channel = |c: __m256i, shift: i32| -> __m256i {
        // Shift counts are immediates; three channels, three arms.
        match shift {
            0 => _mm256_and_si256(c, byte),
            8 => _mm256_and_si256(_mm256_srli_epi32::<8>(c), byte),
            _ => _mm256_and_si256(_mm256_srli_epi32::<16>(c), byte),
        }
    };
    let mut packed = _mm256_set1_epi32(0);
    for shift in [0, 8, 16] {
        let sum = _mm256_add_epi32(
            _mm256_add_epi32(
                _mm256_mullo_epi32(channel(c00, shift), w00),
                _mm256_mullo_epi32(channel(c10, shift), w10),
            ),
            _mm256_add_epi32(
                _mm256_mullo_epi32(channel(c01, shift), w01),
                _mm256_mullo_epi32(channel(c11, shift), w11),
            ),
        );
        let v = _mm256_srli_epi32::<16>(_mm256_add_epi32(sum, _mm256_set1_epi32(1 << 15)));
        let v = match shift {
            0 => v,
            8 => _mm256_slli_epi32::<8>(v),
            _ => _mm256_slli_epi32::<16>(v),
        };
        packed = _mm256_or_si256(packed, v);
    }
    // SAFETY: `out` is eight u32, 32 bytes; storeu has no alignment need.
    unsafe { _mm256_storeu_si256(out.as_mut_ptr().cast::<__m256i>(), packed) };
}

/// x mod n in [0, n) per lane, for |x| ≤ 2²² and 1 ≤ n ≤ 2¹⁶ (the f32
/// quotient may be one off; one correction each way makes it exact).
#[target_feature(enable = "avx2")]
#[inline]
fn rem8(x: __m256i, n: i32) -> __m256i {
    if n & (n - 1) == 0 {
        // A power of two: two's complement makes the mask the remainder.
        return _mm256_and_si256(x, _mm256_set1_epi32(n - 1));
    }
    let nv = _mm256_set1_epi32(n);
    let q = _mm256_floor_ps(_mm256_div_ps(
        _mm256_cvtepi32_ps(x),
        _mm256_set1_ps(n as f32),
    ));
    let r = _mm256_sub_epi32(x, _mm256_mullo_epi32(_mm256_cvttps_epi32(q), nv));
    let zero = _mm256_setzero_si256();
    let r = _mm256_add_epi32(r, _mm256_and_si256(nv, _mm256_cmpgt_epi32(zero, r)));
    let too_big = _mm256_cmpgt_epi32(r, _mm256_sub_epi32(nv, _mm256_set1_epi32(1)));
    _mm256_sub_epi32(r, _mm256_and_si256(nv, too_big))
}

/// Texel index x and its neighbour x + 1 wrapped into [0, n) by `wrap`,
/// per lane: [`super::wrap_pair`] in vector form.
#[target_feature(enable = "avx2")]
#[inline]
fn wrap8(x: __m256i, n: i32, wrap: Wrap) -> (__m256i, __m256i) {
    let one = _mm256_set1_epi32(1);
    let next = _mm256_add_epi32(x, one);
    let last = _mm256_set1_epi32(n - 1);
    // All eight pairs inside (0 ≤ x < n − 1): every mode is the identity.
    let inside = _mm256_and_si256(
        _mm256_cmpgt_epi32(x, _mm256_set1_epi32(-1)),
        _mm256_cmpgt_epi32(last, x),
    );
    if _mm256_movemask_epi8(inside) == -1 {
        return (x, next);
    }
    match wrap {
        Wrap::Repeat => {
            let a = rem8(x, n);
            let b = _mm256_add_epi32(a, one);
            // a + 1 = n wraps to 0.
            let b = _mm256_andnot_si256(_mm256_cmpgt_epi32(b, last), b);
            (a, b)
        }
        Wrap::Clamp => {
            let zero = _mm256_setzero_si256();
            let clamp = |v| _mm256_max_epi32(zero, _mm256_min_epi32(v, last));
            (clamp(x), clamp(next))
        }
        Wrap::Mirror => {
            let fold = |v| {
                let m = rem8(v, 2 * n);
                let back = _mm256_sub_epi32(_mm256_set1_epi32(2 * n - 1), m);
                let past = _mm256_cmpgt_epi32(m, last);
                _mm256_or_si256(_mm256_andnot_si256(past, m), _mm256_and_si256(past, back))
            };
            (fold(x), fold(next))
        }
    }
}
