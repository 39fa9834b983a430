//! What the vector paths share: the one CPU-feature check ([`avx2`]),
//! prefetching, and (x86-64) the eight-lane helpers of `lanes` and the
//! colour words of `rgb`.

#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes;
#[cfg(target_arch = "x86_64")]
pub(crate) mod rgb;

/// Asks the cache for the line holding `p`: only a hint, which reads
/// nothing and cannot fault, so any address will do (none is
/// dereferenced). Nothing off x86-64.
#[inline(always)]
pub(crate) fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: SSE is part of x86-64's baseline, and a prefetch reads
        // nothing: any address is sound.
        unsafe { _mm_prefetch::<_MM_HINT_T0>(p.cast::<i8>()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// Whether the CPU has AVX2: the one check before every vector path
/// (std caches the answer, so it is a load and a test).
#[inline(always)]
pub(crate) fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// The group a vector batch path takes at once: eight with AVX2, else one
/// (see [`Kernel::lanes`](crate::sample::tables::Kernel::lanes)).
#[inline]
pub(crate) fn batch_lanes() -> usize {
    if avx2() { 8 } else { 1 }
}

/// For the unit tests that compare a vector path with its definition:
/// fails, saying why, on a CPU without AVX2, rather than letting the test
/// pass without comparing anything.
#[cfg(test)]
#[track_caller]
pub(crate) fn require_avx2() {
    assert!(
        avx2(),
        "this test compares an AVX2 path with its definition and needs a CPU with AVX2; \
         skip it there with `--skip avx2`"
    );
}
