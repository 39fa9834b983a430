//! The AVX2 weighing of a plan's corners: [`weigh_lanes`] of `plan.rs`
//! operation for operation, so that a box's mean is the same bits on both
//! paths.
//!
//! [`weigh_lanes`]: super::super::plan::weigh_lanes

use super::super::plan::ENTRY;

/// The entry at byte `at` of `sums`: S at two rows of one column.
///
/// # Safety
/// The CPU must have AVX2, and the entry must lie in `sums`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn entry(sums: &[[u32; 8]], at: usize) -> std::arch::x86_64::__m256i {
    debug_assert!(at.is_multiple_of(ENTRY) && at / ENTRY < sums.len());
    // SAFETY: the entry is in the table (the caller's contract); loadu has
    // no alignment need.
    unsafe { std::arch::x86_64::_mm256_loadu_si256(sums.as_ptr().cast::<u8>().add(at).cast()) }
}

/// The entries of a plan's corners and those right of them, rows (k0,
/// k0 + 1) then (k1, k1 + 1), each at columns i0, i0 + 1, i1, i1 + 1. `at`
/// are the corners' byte offsets: 32 × [`Plan::at`].
///
/// # Safety
/// The CPU must have AVX2, and for every j the entries at bytes `at[j]`
/// and `at[j] + 32` must lie in `sums`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn columns8(sums: &[[u32; 8]], at: [usize; 4]) -> [[std::arch::x86_64::__m256i; 4]; 2] {
    // SAFETY: the caller's contract.
    let e = |a: usize| unsafe { entry(sums, a) };
    [
        [e(at[0]), e(at[0] + ENTRY), e(at[1]), e(at[1] + ENTRY)],
        [e(at[2]), e(at[2] + ENTRY), e(at[3]), e(at[3] + ENTRY)],
    ]
}

/// `cols` with what the seams of a plan add ([`with_seams`]); `extra` in
/// bytes.
///
/// # Safety
/// The CPU must have AVX2, and for every j the entries at bytes `extra[j]`
/// and `extra[j] + 32` must lie in `sums`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn with_seams8(
    mut cols: [[std::arch::x86_64::__m256i; 4]; 2],
    sums: &[[u32; 8]],
    seams: u8,
    extra: [usize; 5],
) -> [[std::arch::x86_64::__m256i; 4]; 2] {
    #[allow(clippy::wildcard_imports)]
    use std::arch::x86_64::*;
    // SAFETY: the caller's contract.
    let e = |a: usize| unsafe { entry(sums, a) };
    // Row H of an entry in both halves.
    let low = |v: __m256i| _mm256_permute2x128_si256::<0x00>(v, v);
    let add = _mm256_add_epi32;
    if seams & 1 != 0 {
        for (row, at) in cols.iter_mut().zip([extra[0], extra[1]]) {
            let v = e(at);
            row[2] = add(row[2], v);
            row[3] = add(row[3], v);
        }
    }
    if seams & 2 != 0 {
        let corner = if seams & 1 != 0 {
            low(e(extra[4]))
        } else {
            _mm256_setzero_si256()
        };
        let top = &mut cols[1];
        top[0] = add(top[0], low(e(extra[2])));
        top[1] = add(top[1], low(e(extra[2] + ENTRY)));
        top[2] = add(top[2], add(low(e(extra[3])), corner));
        top[3] = add(top[3], add(low(e(extra[3] + ENTRY)), corner));
    }
    cols
}

/// [`weigh_lanes`] with AVX2, in lanes 0..3 (lane 3 is 0), for corners
/// at bytes `at` and, when `SEAMS`, a plan's `seams` and `extra` (in
/// bytes); without `SEAMS` those are not read, which keeps the seams'
/// branch out of a loop that has none.
///
/// # Safety
/// The CPU must have AVX2, and for every j the entries at bytes `at[j]`
/// and `at[j] + 32` (and, when `SEAMS`, `extra[j]` and `extra[j] + 32`)
/// must lie in `sums`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) unsafe fn weigh_at8<const SEAMS: bool>(
    sums: &[[u32; 8]],
    at: [usize; 4],
    seams: u8,
    extra: [usize; 5],
    w: [f32; 6],
) -> std::arch::x86_64::__m128 {
    // SAFETY: the caller's contract.
    let mut cols = unsafe { columns8(sums, at) };
    if SEAMS {
        // SAFETY: the caller's contract.
        cols = unsafe { with_seams8(cols, sums, seams, extra) };
    }
    weigh8(&cols, w)
}

/// [`weigh_lanes`] from the entries [`columns8`] read (and [`with_seams8`]
/// completed).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn weigh8(cols: &[[std::arch::x86_64::__m256i; 4]; 2], w: [f32; 6]) -> std::arch::x86_64::__m128 {
    #[allow(clippy::wildcard_imports)]
    use std::arch::x86_64::*;
    // Each row pair at columns i0 + 1, i1, i1 + 1, less column i0.
    let less_first = |x: &[__m256i; 4]| {
        [
            _mm256_sub_epi32(x[1], x[0]),
            _mm256_sub_epi32(x[2], x[0]),
            _mm256_sub_epi32(x[3], x[0]),
        ]
    };
    let (bottom, top) = (less_first(&cols[0]), less_first(&cols[1]));
    let (x0, x1, x2) = (
        _mm256_set1_ps(w[0]),
        _mm256_set1_ps(w[1]),
        _mm256_set1_ps(w[2]),
    );
    let (mut rb, mut rt) = (_mm256_setzero_ps(), _mm256_setzero_ps());
    for (c, wx) in [x0, x1, x2].into_iter().enumerate() {
        // Row k0 of this column in both halves.
        let base = _mm256_permute2x128_si256::<0x00>(bottom[c], bottom[c]);
        let db = _mm256_cvtepi32_ps(_mm256_sub_epi32(bottom[c], base));
        let dt = _mm256_cvtepi32_ps(_mm256_sub_epi32(top[c], base));
        // As `row` of the definition: ((x0·d1 + x1·d2) + x2·d3).
        (rb, rt) = if c == 0 {
            (_mm256_mul_ps(wx, db), _mm256_mul_ps(wx, dt))
        } else {
            (
                _mm256_add_ps(rb, _mm256_mul_ps(wx, db)),
                _mm256_add_ps(rt, _mm256_mul_ps(wx, dt)),
            )
        };
    }
    let wb = _mm256_set1_ps(w[3]);
    let wt = _mm256_setr_m128(_mm_set1_ps(w[4]), _mm_set1_ps(w[5]));
    let u = _mm256_add_ps(_mm256_mul_ps(wb, rb), _mm256_mul_ps(wt, rt));
    _mm_add_ps(_mm256_castps256_ps128(u), _mm256_extractf128_ps::<1>(u))
}

#[cfg(test)]
mod weigh_tests {
    use super::super::super::plan::{bytes, weigh_lanes, weights};
    use super::weigh_at8;
    use crate::sample::Footprint;
    use crate::sample::Wrap;
    use crate::sample::sat::table::SumTable;
    use crate::sample::testing::{random_texture, xorshift};

    /// The AVX2 weighing gives the definition's bits, for random corner
    /// entries and weights and for the plans of random footprints.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_weighing_equals_the_value_by_value_definition() {
        crate::sample::simd::require_avx2();
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let table = SumTable::new(&random_texture(97, 61, &mut x));
        let n = table.sums.len() as u64;
        let vector = |at: [u32; 4], seams: u8, extra: [u32; 5], w: [f32; 6]| {
            let mut got = [0f32; 4];
            // SAFETY: the CPU has AVX2; every entry read and the one right
            // of it are in the table.
            unsafe {
                let (at, extra) = (bytes(at), bytes(extra));
                let v = weigh_at8::<true>(&table.sums, at, seams, extra, w);
                std::arch::x86_64::_mm_storeu_ps(got.as_mut_ptr(), v);
            }
            assert_eq!(got[3], 0.0, "{at:?} {w:?}");
            [got[0], got[1], got[2]]
        };
        for round in 0..20_000 {
            let mut entry = || (xorshift(&mut x) % (n - 1)) as u32;
            let at = [0; 4].map(|_: u32| entry());
            let extra = [0; 5].map(|_: u32| entry());
            let seams = (round % 4) as u8;
            let w = [0.0; 6].map(|_: f32| (xorshift(&mut x) % 20_001) as f32 / 10_000.0 - 1.0);
            let got = vector(at, seams, extra, w);
            let want = weigh_lanes(&table.sums, at, seams, extra, w);
            assert_eq!(
                got.map(f32::to_bits),
                want.map(f32::to_bits),
                "{at:?} {w:?}"
            );
        }
        let mut planned = 0;
        for _ in 0..5000 {
            let r = xorshift(&mut x);
            let fp = Footprint {
                s: (r % 9700) as f32 / 100.0,
                t: ((r >> 16) % 6100) as f32 / 100.0,
                d_dx: [((r >> 32) % 400) as f32 / 10.0, 0.3],
                d_dy: [-0.2, ((r >> 44) % 300) as f32 / 10.0],
            };
            if let Some(plan) = table.plan(Wrap::Repeat, &fp) {
                planned += 1;
                let (w, p) = (weights(&plan), plan);
                let got = vector(p.at, p.seams, p.extra, w);
                let want = weigh_lanes(&table.sums, p.at, p.seams, p.extra, w);
                assert_eq!(got.map(f32::to_bits), want.map(f32::to_bits), "{fp:?}");
            }
        }
        assert!(planned > 1000, "{planned} boxes took the one-pass path");
    }
}
