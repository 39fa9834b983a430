//! Helpers of the eight-lane (AVX2) paths: a batch of eight footprints
//! read as one vector a field, and the scalar rules every filter shares
//! (`clean`, `is_minified`, the wrap modes) lane by lane.

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::super::Wrap;
use super::super::footprint::{Footprint, MAX_FOOTPRINT};

/// Four floats of footprint j from float `at` on.
#[target_feature(enable = "avx2")]
#[inline]
fn four_of(fps: &[Footprint; 8], j: usize, at: usize) -> __m128 {
    debug_assert!(at <= 2);
    // SAFETY: a footprint is six f32, so floats at..at + 4 for at ≤ 2 are
    // in bounds; loadu has no alignment need.
    unsafe { _mm_loadu_ps(std::ptr::from_ref(&fps[j]).cast::<f32>().add(at)) }
}

/// Fields at..at + 4 of the eight footprints, one vector a field.
#[target_feature(enable = "avx2")]
#[inline]
fn four_fields(fps: &[Footprint; 8], at: usize) -> [__m256; 4] {
    // Footprints 0..3 in the low halves, 4..7 in the high.
    let a = [
        _mm256_set_m128(four_of(fps, 4, at), four_of(fps, 0, at)),
        _mm256_set_m128(four_of(fps, 5, at), four_of(fps, 1, at)),
        _mm256_set_m128(four_of(fps, 6, at), four_of(fps, 2, at)),
        _mm256_set_m128(four_of(fps, 7, at), four_of(fps, 3, at)),
    ];
    let (lo01, lo23) = (
        _mm256_unpacklo_ps(a[0], a[1]),
        _mm256_unpacklo_ps(a[2], a[3]),
    );
    let (hi01, hi23) = (
        _mm256_unpackhi_ps(a[0], a[1]),
        _mm256_unpackhi_ps(a[2], a[3]),
    );
    [
        _mm256_shuffle_ps::<0x44>(lo01, lo23),
        _mm256_shuffle_ps::<0xEE>(lo01, lo23),
        _mm256_shuffle_ps::<0x44>(hi01, hi23),
        _mm256_shuffle_ps::<0xEE>(hi01, hi23),
    ]
}

/// The six fields of eight footprints as vectors (s, t, d_dx, d_dy): two
/// 16-byte loads a footprint and a transpose (`Footprint` is `repr(C)`).
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn fields(fps: &[Footprint; 8]) -> [__m256; 6] {
    let [s, t, dx0, dx1] = four_fields(fps, 0);
    let [_, _, dy0, dy1] = four_fields(fps, 2);
    [s, t, dx0, dx1, dy0, dy1]
}

#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn abs(v: __m256) -> __m256 {
    _mm256_andnot_ps(_mm256_set1_ps(-0.0), v)
}

/// Lanes whose value is finite (NaN is not).
#[target_feature(enable = "avx2")]
#[inline]
fn finite(v: __m256) -> __m256 {
    _mm256_cmp_ps::<_CMP_LT_OQ>(abs(v), _mm256_set1_ps(f32::INFINITY))
}

/// [`super::clean`] per lane.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn clean(v: __m256) -> __m256 {
    let m = _mm256_set1_ps(MAX_FOOTPRINT);
    let clamped = _mm256_min_ps(_mm256_max_ps(v, _mm256_set1_ps(-MAX_FOOTPRINT)), m);
    _mm256_and_ps(finite(v), clamped)
}

/// Whether a derivative is longer than a texel (squared length finite and
/// over 1), as [`Footprint::is_minified`].
#[target_feature(enable = "avx2")]
#[inline]
fn wide(d0: __m256, d1: __m256) -> __m256 {
    let l2 = sq(d0, d1);
    _mm256_and_ps(
        _mm256_cmp_ps::<_CMP_GT_OQ>(l2, _mm256_set1_ps(1.0)),
        finite(l2),
    )
}

/// Lanes whose footprint is minified, as [`Footprint::is_minified`]; `f`
/// as [`fields`] gives them.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn minified(f: [__m256; 6]) -> __m256 {
    let [s, t, dx0, dx1, dy0, dy1] = f;
    _mm256_and_ps(
        _mm256_or_ps(wide(dx0, dx1), wide(dy0, dy1)),
        _mm256_and_ps(finite(s), finite(t)),
    )
}

/// Each lane's own index, 0 to 7.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn lane_index() -> __m256i {
    _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)
}

/// How many of eight footprints are minified.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn count_minified(fps: &[Footprint; 8]) -> usize {
    _mm256_movemask_ps(minified(fields(fps))).count_ones() as usize
}

#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn lanes_f(v: __m256) -> [f32; 8] {
    let mut a = [0f32; 8];
    // SAFETY: `a` is eight f32, 32 bytes; storeu has no alignment need.
    unsafe { _mm256_storeu_ps(a.as_mut_ptr(), v) };
    a
}

#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn lanes_i(v: __m256i) -> [u32; 8] {
    let mut a = [0u32; 8];
    // SAFETY: `a` is eight u32, 32 bytes; storeu has no alignment need.
    unsafe { _mm256_storeu_si256(a.as_mut_ptr().cast::<__m256i>(), v) };
    a
}

/// a² + b² per lane.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn sq(a: __m256, b: __m256) -> __m256 {
    _mm256_add_ps(_mm256_mul_ps(a, a), _mm256_mul_ps(b, b))
}

/// [`super::floor_clamped`] per lane: floor(x) clamped to ±`limit` (under
/// 2³¹), NaN going to 0.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn floor_clamped8(x: __m256, limit: f32) -> __m256i {
    let x = _mm256_and_ps(x, _mm256_cmp_ps::<_CMP_ORD_Q>(x, x));
    let x = _mm256_min_ps(
        _mm256_max_ps(x, _mm256_set1_ps(-limit)),
        _mm256_set1_ps(limit),
    );
    // Exact: the floor of a float under 2³¹ in magnitude is an i32.
    _mm256_cvttps_epi32(_mm256_floor_ps(x))
}

/// Eight f32 as a vector.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn load_f(v: &[f32; 8]) -> __m256 {
    // SAFETY: eight f32, 32 bytes; loadu has no alignment need.
    unsafe { _mm256_loadu_ps(v.as_ptr()) }
}

/// Eight i32 as a vector.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn load_i(v: &[i32; 8]) -> __m256i {
    // SAFETY: eight i32, 32 bytes; loadu has no alignment need.
    unsafe { _mm256_loadu_si256(v.as_ptr().cast::<__m256i>()) }
}

/// The positions (s, t) of eight footprints as two vectors: four 16-byte
/// loads and a transpose (`Footprint` is `repr(C)`, s and t first).
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn positions(fps: &[Footprint; 8]) -> (__m256, __m256) {
    let load = |j: usize| {
        // SAFETY: a footprint is six f32, so its first four are in bounds;
        // loadu has no alignment need.
        unsafe { _mm_loadu_ps(std::ptr::from_ref(&fps[j]).cast::<f32>()) }
    };
    // [s_j t_j · · | s_j+4 t_j+4 · ·]
    let a = [0, 1, 2, 3].map(|j| _mm256_set_m128(load(j + 4), load(j)));
    let lo01 = _mm256_unpacklo_ps(a[0], a[1]);
    let lo23 = _mm256_unpacklo_ps(a[2], a[3]);
    (
        _mm256_shuffle_ps::<0x44>(lo01, lo23),
        _mm256_shuffle_ps::<0xEE>(lo01, lo23),
    )
}

/// Whether 0 ≤ x < w and 0 ≤ y < h in every lane.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn all_below(x: __m256i, y: __m256i, w: i32, h: i32) -> bool {
    let inside = _mm256_and_si256(
        _mm256_and_si256(
            _mm256_cmpgt_epi32(x, _mm256_set1_epi32(-1)),
            _mm256_cmpgt_epi32(_mm256_set1_epi32(w), x),
        ),
        _mm256_and_si256(
            _mm256_cmpgt_epi32(y, _mm256_set1_epi32(-1)),
            _mm256_cmpgt_epi32(_mm256_set1_epi32(h), y),
        ),
    );
    _mm256_movemask_epi8(inside) == -1
}

/// The row-major index y·w + x of each lane.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn row_major(x: __m256i, y: __m256i, w: i32) -> [i32; 8] {
    let idx = _mm256_add_epi32(_mm256_mullo_epi32(y, _mm256_set1_epi32(w)), x);
    let mut at = [0i32; 8];
    // SAFETY: `at` is eight i32, 32 bytes; storeu has no alignment need.
    unsafe { _mm256_storeu_si256(at.as_mut_ptr().cast::<__m256i>(), idx) };
    at
}

/// The lanes whose bit is set in `mask`, lowest first.
#[inline]
pub(crate) fn bits(mask: i32) -> impl Iterator<Item = usize> {
    let mut left = mask;
    std::iter::from_fn(move || {
        let j = (left != 0).then(|| left.trailing_zeros() as usize)?;
        left &= left - 1;
        Some(j)
    })
}

/// Largest |x| [`rem8`] takes.
pub(crate) const REM8_LIMIT: u32 = 1 << 22;

/// x mod n in [0, n) per lane, for |x| ≤ [`REM8_LIMIT`] and 1 ≤ n ≤ 2¹⁶
/// (the f32 quotient may be one off; one correction each way makes it
/// exact).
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
pub(crate) fn wrap8(x: __m256i, n: i32, wrap: Wrap) -> (__m256i, __m256i) {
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
